//! `peel slurm`, `peel sweep --shard` and `peel merge` against a real single-node Slurm
//! cluster on localhost (started by `tests/slurm/cluster.sh`, torn down by PID when the test
//! ends, also on failure).
//!
//! Needs root and Debian's slurmctld, slurmd, slurm-client and munge, so it is built only with
//! the feature `slurm-test`: `bash tests/slurm/ci.sh` (CI, `just test-slurm`) installs the
//! packages and runs `cargo test --profile ci --features slurm-test --test slurm`. Without the
//! feature `cargo test` and `cargo test -- --ignored` (`just test-long`) neither build nor
//! list it. `PEEL_SLURM_TEST_REAL=0` leaves out the real-classifier comparison, the slow part.
//!
//! What it checks:
//!
//! - The quick sweep (`sweeps/quick.json`) as a 4-task array submitted by
//!   `peel slurm --submit` (so the generated scripts are what runs), the merge as the
//!   dependent job; the merged `points.jsonl` must equal a single-machine run point for
//!   point (`wall_s` aside). Both runs use the fake classifier (`--fake-classify-ms`), and
//!   then the same again with the real classifier.
//! - A refined sweep (the fake classifier's circle, two levels) submitted the same way:
//!   one array per level chained with afterok, then the merge; the merged file must equal
//!   a single-machine run's.
//! - One task cancelled mid-run (`scancel JOB_I`): the merge job is cancelled with it
//!   (afterok), `peel merge` reports the missing points and exits 1, rerunning that task
//!   (`sbatch --array=I sweep.sbatch`) resumes its shard, and merging again gives the
//!   single-machine result.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use peel_sweep::{Shard, SweepDefinition};

mod common;
use common::{peel, PEEL};
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// Per point, for the fake classifier.
const FAKE_MS: &str = "200";
/// Per point in the run with a cancelled task: slow enough to cancel it between two points.
const SLOW_MS: &str = "1000";
const TIMEOUT: Duration = Duration::from_secs(300);

/// A running cluster; stopped (by the PIDs in its pid files) when dropped.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

fn script() -> PathBuf {
    Path::new(ROOT).join("tests/slurm/cluster.sh")
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let o = Command::new("bash")
            .arg(script())
            .args(["start", dir.to_str().unwrap()])
            .output()
            .expect("run cluster.sh");
        assert!(
            o.status.success(),
            "cluster.sh start failed: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        Cluster {
            dir: dir.to_path_buf(),
            conf: dir.join("slurm.conf"),
        }
    }

    /// A command that talks to this cluster (and not to an outer Slurm, if any).
    fn cmd(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf)
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("SLURM_JOB_ID")
            .stdin(Stdio::null());
        c
    }

    fn run(&self, program: &str, args: &[&str]) -> Output {
        self.cmd(program)
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {program}: {e}"))
    }

    /// Polls `squeue` until none of `jobs` is pending or running.
    fn wait_gone(&self, jobs: &[&str]) -> Duration {
        let start = Instant::now();
        let list = jobs.join(",");
        loop {
            let o = self.run("squeue", &["-h", "-j", &list, "-o", "%i %t"]);
            let out = String::from_utf8_lossy(&o.stdout);
            if out.trim().is_empty() {
                return start.elapsed();
            }
            assert!(
                start.elapsed() < TIMEOUT,
                "jobs {list} still queued after {TIMEOUT:?}: {out}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// `JobState` of each job or array task of `job` (`scontrol show job`; there is no
    /// accounting database, so no `sacct`), as `(ArrayTaskId or "", state)`.
    fn states(&self, job: &str) -> Vec<(String, String)> {
        let o = self.run("scontrol", &["show", "job", "-o", job]);
        assert!(o.status.success(), "scontrol: {}", text(&o.stderr));
        text(&o.stdout)
            .lines()
            .map(|l| {
                let field = |k: &str| {
                    l.split_whitespace()
                        .find_map(|w| w.strip_prefix(k))
                        .unwrap_or("")
                        .to_string()
                };
                (field("ArrayTaskId="), field("JobState="))
            })
            .collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let start = Instant::now();
        let o = Command::new("bash")
            .arg(script())
            .args(["stop", self.dir.to_str().unwrap()])
            .output();
        match o {
            Ok(o) if o.status.success() => {
                eprintln!("slurm test: cluster stopped in {:.1?}", start.elapsed())
            }
            Ok(o) => eprintln!("slurm test: cluster.sh stop failed: {}", text(&o.stderr)),
            Err(e) => eprintln!("slurm test: cannot run cluster.sh stop: {e}"),
        }
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The lines of `dir/points.jsonl` with `wall_s` zeroed.
fn points(dir: &Path) -> Vec<String> {
    common::lines_without_timing(&dir.join("points.jsonl"))
}

fn counts(dir: &Path) -> serde_json::Value {
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    s["counts"].clone()
}

/// `key: value` from the stdout of `peel slurm`.
fn field(out: &str, key: &str) -> String {
    out.lines()
        .find_map(|l| l.strip_prefix(&format!("{key}: ")))
        .unwrap_or_else(|| panic!("no {key:?} in {out}"))
        .trim()
        .to_string()
}

/// `peel slurm FILE --tasks 4 --out DIR --submit [extra]`: (array job, merge job).
fn submit(c: &Cluster, def: &str, out: &Path, extra: &[&str]) -> (String, String) {
    let stdout = submit_out(c, def, out, extra);
    (field(&stdout, "array job"), field(&stdout, "merge job"))
}

/// `peel slurm FILE --tasks 4 --out DIR --submit [extra]`: what it printed.
fn submit_out(c: &Cluster, def: &str, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "slurm",
        def,
        "--tasks",
        "4",
        "--out",
        out.to_str().unwrap(),
        "--time",
        "10:00",
        "--submit",
    ];
    args.extend_from_slice(extra);
    let o = c.run(PEEL, &args);
    let stdout = text(&o.stdout);
    assert!(
        o.status.success(),
        "peel slurm: {}{stdout}",
        text(&o.stderr)
    );
    stdout
}

/// A single-machine run of the sweep, started in the background (it runs while the array
/// does, which halves the wall time of the real-classifier comparison on 2 cores).
struct Single {
    child: std::process::Child,
    out: PathBuf,
}

impl Single {
    fn spawn(def: &str, out: &Path, extra: &[&str]) -> Single {
        let mut args = vec!["sweep", def, "--out", out.to_str().unwrap(), "--quiet"];
        args.extend_from_slice(extra);
        let child = common::cmd(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run peel sweep");
        Single {
            child,
            out: out.to_path_buf(),
        }
    }

    fn wait(self) -> PathBuf {
        let o = self.child.wait_with_output().unwrap();
        assert!(
            o.status.success(),
            "single-machine sweep: {}",
            text(&o.stderr)
        );
        self.out
    }
}

/// The array and the merge job both completed; the merge wrote the full result.
fn check_completed(c: &Cluster, out: &Path, array: &str, merge: &str) {
    let tasks = c.states(array);
    assert_eq!(tasks.len(), 4, "{tasks:?}");
    assert!(
        tasks.iter().all(|(_, s)| s == "COMPLETED"),
        "array tasks: {tasks:?}; logs in {}",
        out.join("slurm").display()
    );
    assert_eq!(c.states(merge), vec![(String::new(), "COMPLETED".into())]);
    let log = fs::read_to_string(out.join("slurm").join(format!("merge-{merge}.err"))).unwrap();
    assert!(log.contains("peel merge: 6 of 6 points"), "{log}");
    for i in 0..4 {
        assert!(out.join(format!("points.{i}.jsonl")).exists());
        assert!(out
            .join("slurm")
            .join(format!("sweep-{array}_{i}.err"))
            .exists());
    }
    for f in ["summary.json", "phase-diagram.svg", "phase-diagram.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
}

/// Wall time per phase, printed at the end (where the test's minutes go).
struct Laps {
    start: Instant,
    last: Instant,
    timings: Vec<(String, Duration)>,
}

impl Laps {
    fn new() -> Laps {
        let now = Instant::now();
        Laps {
            start: now,
            last: now,
            timings: Vec::new(),
        }
    }

    fn lap(&mut self, what: &str) {
        let now = Instant::now();
        eprintln!("slurm test: {what}: {:.1?}", now - self.last);
        self.timings.push((what.to_string(), now - self.last));
        self.last = now;
    }

    fn print(&self) {
        eprintln!("slurm test: timings");
        for (what, d) in &self.timings {
            eprintln!("  {what:<45} {:>6.1} s", d.as_secs_f64());
        }
        let total = self.start.elapsed().as_secs_f64();
        eprintln!("  {:<45} {total:>6.1} s", "total");
    }
}

/// The generated array script runs this binary on the shard of its task, with the options
/// `peel slurm` was given.
fn check_sweep_script(out: &Path) {
    let script = fs::read_to_string(out.join("slurm/sweep.sbatch")).unwrap();
    for want in [
        "#SBATCH --array=0-3",
        "#SBATCH --time=10:00",
        &format!("#SBATCH --output={}/slurm/sweep-%A_%a.out", out.display()),
        &format!("exec {}", fs::canonicalize(PEEL).unwrap().display()),
        "--shard \"${SLURM_ARRAY_TASK_ID}/4\"",
    ] {
        assert!(script.contains(want), "{want:?} not in\n{script}");
    }
}

/// Submits the sweep `def` as a 4-task array with `extra` options into `out`, waits for the
/// array and its merge job, and checks the merged result against `single`, the same sweep
/// run on one machine alongside.
fn array_matches_single_machine(
    c: &Cluster,
    def: &str,
    out: &Path,
    single: Single,
    extra: &[&str],
) {
    let (array, merge) = submit(c, def, out, extra);
    check_sweep_script(out);
    let waited = c.wait_gone(&[&array, &merge]);
    eprintln!("slurm test: array {array} and merge {merge} gone from squeue after {waited:.1?}");
    let reference = single.wait();
    check_completed(c, out, &array, &merge);
    let merged = points(out);
    assert_eq!(merged.len(), 6);
    assert_eq!(
        merged,
        points(&reference),
        "merged = single machine, point for point ({extra:?})"
    );
    assert_eq!(counts(out), counts(&reference));
}

/// The fake classifier with the circle as its boundary.
const CIRCLE: [&str; 4] = [
    "--fake-classify-ms",
    FAKE_MS,
    "--fake-circle",
    "-3.1,-1.9,1.35",
];

/// A refined sweep of the fake classifier's circle: 3 × 3 coarse points at V = 1, two levels.
const REFINED: &str = r#"{"name": "circle", "axes": {
    "inertia": {"log": {"from": 1e-5, "to": 1e-1, "count": 3}},
    "mass": {"log": {"from": 1e-4, "to": 1, "count": 3}},
    "velocity": [1]},
  "refine": {"axes": ["inertia", "mass"], "levels": 2}}"#;

/// The refined sweep submitted by `peel slurm --submit`: one 4-task array per level, each
/// after the one before (afterok), then the merge; every task and the merge complete, and
/// the merged file equals the single-machine run's.
fn refined_arrays_match_single_machine(c: &Cluster, def: &str, out: &Path, single: Single) {
    let stdout = submit_out(c, def, out, &CIRCLE);
    let arrays: Vec<String> = (0..=2)
        .map(|k| field(&stdout, &format!("array job (level {k})")))
        .collect();
    let merge = field(&stdout, "merge job");
    let mut jobs: Vec<&str> = arrays.iter().map(String::as_str).collect();
    jobs.push(&merge);
    let waited = c.wait_gone(&jobs);
    eprintln!("slurm test: refined arrays {arrays:?} and merge {merge} gone after {waited:.1?}");
    for (k, a) in arrays.iter().enumerate() {
        let tasks = c.states(a);
        assert_eq!(tasks.len(), 4, "level {k}: {tasks:?}");
        assert!(
            tasks.iter().all(|(_, s)| s == "COMPLETED"),
            "level {k}: {tasks:?}; logs in {}",
            out.join("slurm").display()
        );
    }
    assert_eq!(c.states(&merge), vec![(String::new(), "COMPLETED".into())]);
    let reference = single.wait();
    assert_eq!(points(out), points(&reference), "merged = single machine");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["refine"]["points_per_level"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(out.join("phase-diagram.html").exists());
}

/// A shard of the quick sweep with at least two points, so that its task can be cancelled
/// between them.
fn victim_shard(def: &SweepDefinition) -> Shard {
    (0..4)
        .map(|i| Shard::new(i, 4).unwrap())
        .find(|&s| peel_sweep::shard::shard_points(def, s).len() >= 2)
        .expect("a shard of 2 points")
}

/// Waits until `file` holds at least one line (a finished point).
fn wait_for_first_point(file: &Path, shard: Shard) {
    let start = Instant::now();
    while fs::read_to_string(file)
        .map(|t| t.lines().count())
        .unwrap_or(0)
        < 1
    {
        assert!(
            start.elapsed() < TIMEOUT,
            "shard {shard} never wrote a point"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// After `scancel` of the victim's task: the other tasks completed, the victim and the merge
/// job were cancelled (afterok), and `peel merge` lists the victim's missing points, exits 1
/// and writes the points it has. Returns how many points the victim had finished.
fn check_cancelled(
    c: &Cluster,
    out: &Path,
    array: &str,
    merge: &str,
    victim: Shard,
    size: usize,
) -> usize {
    let tasks = c.states(array);
    for (id, state) in &tasks {
        let want = if *id == victim.index.to_string() {
            "CANCELLED"
        } else {
            "COMPLETED"
        };
        assert_eq!(state, want, "task {id}: {tasks:?}");
    }
    assert_eq!(
        c.states(merge),
        vec![(String::new(), "CANCELLED".into())],
        "the merge never runs after a failed task"
    );
    let done = fs::read_to_string(out.join(victim.points_file()))
        .unwrap()
        .lines()
        .count();
    assert!(done < size, "cancelled after {done} of {size} points");
    let o = peel(&["merge", out.to_str().unwrap()]);
    let err = text(&o.stderr);
    eprintln!("{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
    let missing = size - done;
    assert!(
        err.contains(&format!("MISSING {missing} of 6 points")),
        "{err}"
    );
    assert_eq!(
        err.lines()
            .filter(|l| l.contains("kg m²") && l.ends_with(&format!("(shard {victim})")))
            .count(),
        missing,
        "each missing point with its shard: {err}"
    );
    assert!(
        err.contains(&format!("sbatch --array={}", victim.index)),
        "{err}"
    );
    assert_eq!(
        points(out).len(),
        6 - missing,
        "the points it has are written"
    );
    done
}

/// Reruns the victim's task with the generated script: it resumes its shard from the `done`
/// points it had, and merging again succeeds.
fn rerun_and_merge(c: &Cluster, out: &Path, victim: Shard, done: usize, size: usize) {
    let o = c.run(
        "sbatch",
        &[
            "--parsable",
            &format!("--array={}", victim.index),
            out.join("slurm/sweep.sbatch").to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "sbatch: {}", text(&o.stderr));
    let rerun = text(&o.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap()
        .to_string();
    c.wait_gone(&[&rerun]);
    assert_eq!(c.states(&rerun)[0].1, "COMPLETED");
    let log = fs::read_to_string(
        out.join("slurm")
            .join(format!("sweep-{rerun}_{}.err", victim.index)),
    )
    .unwrap();
    assert!(
        log.contains(&format!("resuming, {done} of {size} points already done")),
        "{log}"
    );
    let o = peel(&["merge", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn slurm_array_sweep_merges_to_the_single_machine_result() {
    let mut laps = Laps::new();
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("slurm-test");
    let _ = fs::remove_dir_all(&work);
    fs::create_dir_all(&work).unwrap();
    let quick = Path::new(ROOT).join("sweeps/quick.json");
    let quick_s = quick.to_str().unwrap();
    let def = SweepDefinition::from_file(&quick).unwrap();
    assert_eq!(def.len(), 6);

    let c = Cluster::start(&work.join("cluster"));
    laps.lap("cluster start");

    // The single-machine references of the fake-classifier runs start now and run while
    // the arrays do.
    let fake = ["--fake-classify-ms", FAKE_MS];
    let slow = ["--fake-classify-ms", SLOW_MS];
    let single = Single::spawn(quick_s, &work.join("single-fake"), &fake);
    let single_slow = Single::spawn(quick_s, &work.join("single-slow"), &slow);
    array_matches_single_machine(&c, quick_s, &work.join("array-fake"), single, &fake);
    laps.lap("array of 4 + merge job (fake classifier)");

    let refined = work.join("circle.json");
    fs::write(&refined, REFINED).unwrap();
    let refined_s = refined.to_str().unwrap();
    let single = Single::spawn(refined_s, &work.join("single-refined"), &CIRCLE);
    refined_arrays_match_single_machine(&c, refined_s, &work.join("array-refined"), single);
    laps.lap("refined sweep: an array of 4 per level + merge (fake classifier)");

    if std::env::var("PEEL_SLURM_TEST_REAL").as_deref() != Ok("0") {
        let single_real = Single::spawn(quick_s, &work.join("single-real"), &[]);
        array_matches_single_machine(&c, quick_s, &work.join("array-real"), single_real, &[]);
        laps.lap("array of 4 + merge job, and single-machine run (real classifier)");
    }

    let victim = victim_shard(&def);
    let size = peel_sweep::shard::shard_points(&def, victim).len();
    let out = work.join("array-cancelled");
    let (array, merge) = submit(&c, quick_s, &out, &slow);
    wait_for_first_point(&out.join(victim.points_file()), victim);
    let task = format!("{array}_{}", victim.index);
    let o = c.run("scancel", &[&task]);
    assert!(o.status.success(), "scancel {task}: {}", text(&o.stderr));
    c.wait_gone(&[&array, &merge]);
    laps.lap("array with a cancelled task");
    let done = check_cancelled(&c, &out, &array, &merge, victim, size);
    rerun_and_merge(&c, &out, victim, done, size);
    laps.lap("rerun of the cancelled task and merge");
    assert_eq!(
        points(&out),
        points(&single_slow.wait()),
        "complete after the rerun"
    );

    drop(c);
    laps.lap("cluster stop");
    laps.print();
}
