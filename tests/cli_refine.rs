//! Refined sweeps through the built binary, with the fake classifier's known boundary
//! (`--fake-circle`): killed with SIGKILL in every level and resumed, sharded per level
//! (one level at a time, or every shard on its own as far as the others allow), merged,
//! and the scripts `peel slurm` writes for them.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{cmd, lines_without_timing as lines, peel, spawn, stderr, write};

/// 5 × 5 points by decades at V = 1 (inside the Hopf window) and V = 6 (a fixed point
/// everywhere), refined 3 levels.
const DEF: &str = r#"{"name": "circle", "axes": {
    "inertia": {"log": {"from": 1e-5, "to": 1e-1, "count": 5}},
    "mass": {"log": {"from": 1e-4, "to": 1, "count": 5}},
    "velocity": [1, 6]},
  "refine": {"axes": ["inertia", "mass"], "levels": 3}}"#;
const LEVELS: u32 = 3;
const CIRCLE: &str = "-3.1,-1.9,1.35";

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("cli-refine", name)
}

fn sweep_args<'a>(def: &'a str, out: &'a str, ms: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        def,
        "--out",
        out,
        "-q",
        "--fake-classify-ms",
        ms,
        "--fake-circle",
        CIRCLE,
    ]
}

/// A run on one machine; `ms` as in the run it is compared with (the fake's note names it).
fn local(def: &str, out: &Path, ms: &str) {
    let o = peel(&sweep_args(def, out.to_str().unwrap(), ms));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// The level of a point of `points.jsonl`, from its coordinates: its position on the finest
/// lattice (1/8 decade) and the coarsest level whose lattice holds it.
fn level(line: &str) -> u32 {
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    let step = |x: f64, origin: f64| {
        let k = ((x.log10() - origin) * (1 << LEVELS) as f64).round() as u64;
        if k == 0 {
            LEVELS
        } else {
            k.trailing_zeros().min(LEVELS)
        }
    };
    let zeros =
        step(v["inertia"].as_f64().unwrap(), -5.0).min(step(v["mass"].as_f64().unwrap(), -4.0));
    LEVELS - zeros
}

fn per_level(path: &Path) -> BTreeMap<u32, usize> {
    let mut m = BTreeMap::new();
    for l in fs::read_to_string(path).unwrap_or_default().lines() {
        if serde_json::from_str::<serde_json::Value>(l).is_ok() {
            *m.entry(level(l)).or_default() += 1;
        }
    }
    m
}

/// The points files of two results directories are the same, `wall_s` aside.
fn same_points(a: &Path, b: &Path) {
    assert_eq!(
        lines(&a.join("points.jsonl")),
        lines(&b.join("points.jsonl"))
    );
}

fn kill(mut child: Child) {
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
}

#[test]
fn killed_in_every_level_and_resumed_gives_the_same_points_file() {
    let dir = tmp("kill");
    let def = write(&dir, "circle.json", DEF);
    let reference = dir.join("reference");
    local(&def, &reference, "20");
    let want = per_level(&reference.join("points.jsonl"));
    assert_eq!(want.len(), LEVELS as usize + 1, "{want:?}");

    let out = dir.join("killed");
    let points = out.join("points.jsonl");
    for k in 0..=LEVELS {
        // 20 ms a point on 2 threads: slow enough to kill in the middle of every level.
        let mut args = sweep_args(&def, out.to_str().unwrap(), "20");
        args.extend(["--threads", "2"]);
        let child = cmd(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while per_level(&points).get(&k).copied().unwrap_or(0) == 0 {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "level {k} never started"
            );
            std::thread::sleep(Duration::from_millis(2));
        }
        kill(child);
        let have = per_level(&points);
        let done = have.get(&k).copied().unwrap_or(0);
        assert!(
            done < want[&k],
            "killed in level {k}: {done} of {} points",
            want[&k]
        );
        assert!(
            have.keys().all(|&l| l <= k),
            "no point of a later level: {have:?}"
        );
    }
    let o = peel(&sweep_args(&def, out.to_str().unwrap(), "20"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("level {LEVELS}: ")),
        "{}",
        stderr(&o)
    );
    same_points(&out, &reference);
}

/// Runs shard `i` of `n`, at `level` if given; returns the exit code and stderr.
fn shard(def: &str, out: &Path, i: usize, n: usize, level: Option<u32>) -> (i32, String) {
    let s = format!("{i}/{n}");
    let mut args = sweep_args(def, out.to_str().unwrap(), "0");
    args.extend(["--shard", &s]);
    let l = level.map(|l| l.to_string());
    if let Some(l) = &l {
        args.extend(["--level", l]);
    }
    let o = peel(&args);
    (o.status.code().unwrap(), stderr(&o))
}

#[test]
fn shards_level_by_level_merge_to_the_local_file() {
    let dir = tmp("shards");
    let def = write(&dir, "circle.json", DEF);
    let reference = dir.join("reference");
    local(&def, &reference, "0");
    let out = dir.join("sharded");
    let out_s = out.to_str().unwrap();

    // Level 1 before level 0 is complete: refused, naming the level.
    assert_eq!(shard(&def, &out, 0, 3, Some(0)).0, 0);
    let (code, err) = shard(&def, &out, 1, 3, Some(1));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("level 1 depends on level 0"), "{err}");
    // A merge now lists level 0's missing points with their shards, and exits 1.
    let o = peel(&["merge", out_s]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("(shard 1/3, level 0)") && err.contains("--level 0"),
        "{err}"
    );

    for k in 0..=LEVELS {
        for i in 0..3 {
            let (code, err) = shard(&def, &out, i, 3, Some(k));
            assert_eq!(code, 0, "level {k} shard {i}: {err}");
        }
    }
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("refined: "), "{}", stderr(&o));
    same_points(&out, &reference);
    // Every shard has a part of every level: the levels are dealt one by one.
    for i in 0..3 {
        let levels = per_level(&out.join(format!("points.{i}.jsonl")));
        assert_eq!(levels.len(), LEVELS as usize + 1, "shard {i}: {levels:?}");
    }
}

#[test]
fn shards_on_their_own_go_as_far_as_the_others_allow() {
    let dir = tmp("auto");
    let def = write(&dir, "circle.json", DEF);
    let reference = dir.join("reference");
    local(&def, &reference, "5");
    let out = dir.join("sharded");
    // Rounds of the three shards started together, without --level, until the merge is
    // complete: each runs the pending level's part and stops where the others are behind.
    let mut rounds = 0;
    loop {
        rounds += 1;
        assert!(
            rounds <= 2 * (LEVELS + 1),
            "no progress after {rounds} rounds"
        );
        let children: Vec<Child> = (0..3)
            .map(|i| {
                let s = format!("{i}/3");
                let mut args = sweep_args(&def, out.to_str().unwrap(), "5");
                args.extend(["--shard", &s]);
                spawn(&args)
            })
            .collect();
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        }
        if peel(&["merge", out.to_str().unwrap()]).status.code() == Some(0) {
            break;
        }
    }
    same_points(&out, &reference);
}

#[test]
fn level_flag_is_checked() {
    let dir = tmp("flags");
    let def = write(&dir, "circle.json", DEF);
    let grid = write(
        &dir,
        "grid.json",
        r#"{"name": "g", "axes": {"inertia": [1e-3], "mass": [1e-3], "velocity": [1]}}"#,
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    for (args, says) in [
        (
            vec!["sweep", &def, "--out", out_s, "--level", "1"],
            "--shard I/N",
        ),
        (
            vec![
                "sweep", &grid, "--out", out_s, "--shard", "0/2", "--level", "0",
            ],
            "refined sweeps",
        ),
        (
            vec![
                "sweep", &def, "--out", out_s, "--shard", "0/2", "--level", "4",
            ],
            "levels 0 to 3",
        ),
        (
            vec!["sweep", &def, "--out", out_s, "--fake-circle", "1,2", "-q"],
            "--fake-circle",
        ),
    ] {
        let o = peel(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn slurm_scripts_chain_one_array_per_level() {
    let dir = tmp("slurm");
    let def = write(&dir, "circle.json", DEF);
    let out = dir.join("out");
    let o = peel(&[
        "slurm",
        &def,
        "--tasks",
        "40",
        "--out",
        out.to_str().unwrap(),
        "--fake-circle",
        CIRCLE,
    ]);
    // More tasks than coarse points is fine: the later levels have more points.
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sweep = fs::read_to_string(out.join("slurm/sweep.sbatch")).unwrap();
    for want in [
        "#SBATCH --array=0-39",
        "#SBATCH --kill-on-invalid-dep=yes",
        "--shard \"${SLURM_ARRAY_TASK_ID}/40\" --level \"${1:?usage: sbatch sweep.sbatch LEVEL}\"",
        "--fake-circle -3.1,-1.9,1.35",
    ] {
        assert!(sweep.contains(want), "{want:?} not in\n{sweep}");
    }
    let submit = fs::read_to_string(out.join("slurm/submit.sh")).unwrap();
    assert!(
        submit.contains("for level in $(seq \"$first\" 3); do"),
        "{submit}"
    );

    // submit.sh against a stand-in sbatch that logs its arguments and prints job ids:
    // levels 0 to 3 in order, each after the one before, then the merge.
    let bin = dir.join("bin");
    fs::create_dir_all(&bin).unwrap();
    let log = dir.join("sbatch.log");
    let fake = format!(
        "#!/bin/bash\necho \"$*\" >> {}\necho $((100 + $(wc -l < {})))\n",
        log.display(),
        log.display()
    );
    let sbatch = write(&bin, "sbatch", &fake);
    std::process::Command::new("chmod")
        .args(["+x", &sbatch])
        .status()
        .unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let o = std::process::Command::new("bash")
        .arg(out.join("slurm/submit.sh"))
        .arg("1")
        .env("PATH", path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let calls: Vec<String> = fs::read_to_string(&log)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let script = out.join("slurm/sweep.sbatch");
    let merge = out.join("slurm/merge.sbatch");
    assert_eq!(
        calls,
        vec![
            format!("--parsable {} 1", script.display()),
            format!("--parsable --dependency=afterok:101 {} 2", script.display()),
            format!("--parsable --dependency=afterok:102 {} 3", script.display()),
            format!("--parsable --dependency=afterok:103 {}", merge.display()),
        ]
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("array job (level 3): 103") && stdout.contains("merge job: 104"),
        "{stdout}"
    );
}
