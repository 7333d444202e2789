//! A sweep end to end on 1 and on 2 worker threads: wall time, speed-up, per-point cost by
//! class, and the peak memory of the process.
//!
//! `cargo bench -p peel-sweep --bench sweep` (plain harness: prints markdown tables).
//!
//! The work is a sweep definition (default `sweeps/bench-threads.json`: 12 points at
//! m = 1e-2 and 0.1, a few seconds to a minute each, periodic and chaotic, so that the two
//! threads have comparable loads; `PEEL_SWEEP_BENCH_FILE` to change it), run with the real
//! classifier through [`peel_sweep::Runner`] into a fresh directory each time. The
//! thread counts alternate (1, 2, then 2, 1, …) over `PEEL_SWEEP_BENCH_REPEATS` (default 3)
//! repeats, so that a change in the machine's load hits both alike; the speed-up is the
//! ratio of the medians. Each run's sorted `points.jsonl`, timing aside, must equal the
//! first run's: the bench fails otherwise (results independent of the thread count).
//!
//! Memory: the peak resident set of the bench process (`VmHWM` of `/proc/self/status`), read
//! after the runs, bounds what a point needs (a point's state is O(1): section points and
//! running sums, never the trajectory). Whole-sweep figures (the 64-point paper grid under
//! `/usr/bin/time -v`) are in `BENCHMARKS.md`.
//!
//! Without `--bench` (`cargo test --benches`) it runs a two-point smoke version once per
//! thread count.

use cpu_time::ProcessTime;
use peel_sweep::store;
use peel_sweep::{Class, PointResult, SweepDefinition};
use peel_sweep::{RunOptions, Runner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Run {
    threads: usize,
    wall: f64,
    cpu: f64,
    /// vCPU time the hypervisor gave to other guests while this run was waiting (`steal`).
    steal: f64,
    load_before: String,
    load_after: String,
    points: Vec<PointResult>,
}

/// The machine's total `steal` time (s): time this guest's vCPUs wanted to run and the
/// hypervisor ran another guest instead (`/proc/stat`, field 8 of the `cpu` line, in
/// `USER_HZ` = 100 per second on Linux). On a shared VM it caps any speed-up.
fn steal_s() -> f64 {
    std::fs::read_to_string("/proc/stat")
        .ok()
        .and_then(|s| {
            let line = s.lines().next()?.to_string();
            line.split_whitespace().nth(8)?.parse::<f64>().ok()
        })
        .map(|ticks| ticks / 100.0)
        .unwrap_or(f64::NAN)
}

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// A line of `/proc/self/status` in MiB (`VmHWM`: peak resident set; `VmRSS`: now).
fn status_mib(key: &str) -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn run_once(def: &SweepDefinition, threads: usize, dir: &Path) -> Run {
    let _ = std::fs::remove_dir_all(dir);
    let mut opts = RunOptions::new(dir);
    opts.threads = threads;
    let load_before = loadavg();
    let steal0 = steal_s();
    let cpu0 = ProcessTime::now();
    let t0 = Instant::now();
    Runner::new(def, opts).run().expect("the sweep runs");
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu0.elapsed().as_secs_f64();
    let steal = steal_s() - steal0;
    let load_after = loadavg();
    let mut points =
        store::read_points(&dir.join(store::POINTS_FILE)).expect("points.jsonl reads back");
    store::sort_points(&mut points);
    Run {
        threads,
        wall,
        cpu,
        steal,
        load_before,
        load_after,
        points,
    }
}

fn canonical(points: &[PointResult]) -> Vec<String> {
    points
        .iter()
        .map(|p| serde_json::to_string(&p.without_timing()).expect("serializable"))
        .collect()
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let def = if full {
        let file = std::env::var("PEEL_SWEEP_BENCH_FILE")
            .map(PathBuf::from)
            .unwrap_or_else(|_| root.join("sweeps/bench-threads.json"));
        SweepDefinition::from_file(&file).expect("the bench's sweep definition")
    } else {
        SweepDefinition::from_json_str(
            r#"{"name": "bench-smoke", "axes": {"inertia": [1e-2], "mass": [0.1], "velocity": [4, 6]}}"#,
            "bench-smoke.json",
        )
        .expect("the smoke definition")
    };
    let repeats: usize = if full {
        std::env::var("PEEL_SWEEP_BENCH_REPEATS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3)
    } else {
        1
    };
    let base = std::env::temp_dir().join(format!("peel-sweep-bench-{}", std::process::id()));
    let hwm_start = status_mib("VmHWM:");

    let mut runs = Vec::new();
    for r in 0..repeats {
        let order: [usize; 2] = if r % 2 == 0 { [1, 2] } else { [2, 1] };
        for threads in order {
            let dir = base.join(format!("r{r}-t{threads}"));
            let run = run_once(&def, threads, &dir);
            eprintln!(
                "repeat {r}, {threads} thread(s): {:.1} s wall, {:.1} s CPU, {:.1} s vCPU stolen (load {} -> {})",
                run.wall, run.cpu, run.steal, run.load_before, run.load_after
            );
            let _ = std::fs::remove_dir_all(&dir);
            runs.push(run);
        }
    }
    let _ = std::fs::remove_dir_all(&base);

    // Results must not depend on the thread count or the order of completion.
    let reference = canonical(&runs[0].points);
    for run in &runs[1..] {
        assert_eq!(
            canonical(&run.points),
            reference,
            "{} thread(s) gave different points from the first run",
            run.threads
        );
    }

    let hwm_end = status_mib("VmHWM:");
    println!(
        "## Sweep `{}`: {} points, {repeats} repeat(s) per thread count\n",
        def.name,
        def.len()
    );
    println!("| threads | wall (s), runs in order | median wall (s) | median CPU (s) | CPU / wall | vCPU stolen (s), median | load before → after |");
    println!("|---|---|---|---|---|---|---|");
    let mut med = BTreeMap::new();
    for threads in [1usize, 2] {
        let mine: Vec<&Run> = runs.iter().filter(|r| r.threads == threads).collect();
        let walls: Vec<f64> = mine.iter().map(|r| r.wall).collect();
        let cpus: Vec<f64> = mine.iter().map(|r| r.cpu).collect();
        let (mw, mc) = (median(walls.clone()), median(cpus));
        let ms = median(mine.iter().map(|r| r.steal).collect());
        med.insert(threads, mw);
        let loads: Vec<String> = mine
            .iter()
            .map(|r| format!("{} → {}", r.load_before, r.load_after))
            .collect();
        println!(
            "| {threads} | {} | {mw:.1} | {mc:.1} | {:.2} | {ms:.1} | {} |",
            walls
                .iter()
                .map(|w| format!("{w:.1}"))
                .collect::<Vec<_>>()
                .join(", "),
            mc / mw,
            loads.join("; ")
        );
    }
    println!(
        "\nSpeed-up, 2 threads over 1 (ratio of median walls): **{:.2}×**; every run's sorted \
         points.jsonl identical (timing aside). Work: the 2-thread runs' process CPU over the \
         1-thread runs' = {:.3} (1 = no parallel overhead).\n",
        med[&1] / med[&2],
        median(
            runs.iter()
                .filter(|r| r.threads == 2)
                .map(|r| r.cpu)
                .collect()
        ) / median(
            runs.iter()
                .filter(|r| r.threads == 1)
                .map(|r| r.cpu)
                .collect()
        )
    );
    // The longest point bounds the two-thread makespan from below.
    let one: Vec<&Run> = runs.iter().filter(|r| r.threads == 1).collect();
    let per_point_sum = median(
        one.iter()
            .map(|r| r.points.iter().map(|p| p.wall_s).sum())
            .collect(),
    );
    let longest = median(
        one.iter()
            .map(|r| r.points.iter().map(|p| p.wall_s).fold(0.0, f64::max))
            .collect(),
    );
    println!(
        "One thread: sum of point walls {per_point_sum:.1} s (median over runs), longest point \
         {longest:.1} s, so 2 threads can at best reach {:.2}×.\n",
        per_point_sum / (0.5 * per_point_sum).max(longest)
    );

    println!("| I | m | V | class | wall (s), 1 thread, median | steps |");
    println!("|---|---|---|---|---|---|");
    let mut by_class: BTreeMap<&'static str, (usize, f64)> = BTreeMap::new();
    for (i, p) in one[0].points.iter().enumerate() {
        let w = median(one.iter().map(|r| r.points[i].wall_s).collect());
        println!(
            "| {:e} | {:e} | {} | {} | {w:.2} | {} |",
            p.inertia,
            p.mass,
            p.velocity,
            p.class.as_str(),
            p.stats.n_steps
        );
        let e = by_class.entry(p.class.as_str()).or_default();
        e.0 += 1;
        e.1 += w;
    }
    let total: f64 = by_class.values().map(|v| v.1).sum();
    println!("\n| class | points | wall (s) | share |\n|---|---|---|---|");
    for c in Class::ALL {
        if let Some((n, w)) = by_class.get(c.as_str()) {
            println!(
                "| {} | {n} | {w:.1} | {:.0}% |",
                c.as_str(),
                100.0 * w / total.max(1e-300)
            );
        }
    }
    println!(
        "\nPeak resident set of the bench process (VmHWM): {:.1} MiB at start, {:.1} MiB after \
         all runs.",
        hwm_start.unwrap_or(f64::NAN),
        hwm_end.unwrap_or(f64::NAN)
    );
}
