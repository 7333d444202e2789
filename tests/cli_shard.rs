//! `peel sweep --shard`, `peel merge` and `peel slurm` (without submitting) through the built
//! binary, on one machine; `tests/slurm.rs` runs them on a real Slurm cluster. The sweeps
//! use the fake classifier (`--fake-classify-ms`), identical in every run.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::{cmd, lines_without_timing as lines, peel, spawn, stderr, write, PEEL};

/// 18 points, 3 of them (V = 6) stable.
const GRID: &str = r#"{"name": "grid", "axes": {
    "inertia": [1e-3, 1e-2, 0.1], "mass": [1e-3, 0.1], "velocity": [1, 3, 6]}}"#;

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("cli-shard", name)
}

fn shard(def: &str, out: &Path, s: &str) -> Output {
    peel(&[
        "sweep",
        def,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        s,
        "-q",
        "--fake-classify-ms",
        "0",
    ])
}

fn single(def: &str, out: &Path) {
    let o = peel(&[
        "sweep",
        def,
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--fake-classify-ms",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn shards_started_together_merge_to_the_single_machine_file() {
    let dir = tmp("together");
    let def = write(&dir, "grid.json", GRID);
    let reference = dir.join("single");
    single(&def, &reference);
    let out = dir.join("sharded");
    // Three shards starting at the same moment into a directory that does not exist yet:
    // they share (and race to create) sweep.json.
    let children: Vec<_> = (0..3)
        .map(|i| {
            spawn(&[
                "sweep",
                &def,
                "--out",
                out.to_str().unwrap(),
                "--shard",
                &format!("{i}/3"),
                "-q",
                "--fake-classify-ms",
                "50",
            ])
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    assert!(
        !out.join("summary.json").exists(),
        "shards write no summary"
    );
    assert!(!out.join("points.jsonl").exists());
    let mut seen = BTreeSet::new();
    for i in 0..3 {
        let l = lines(&out.join(format!("points.{i}.jsonl")));
        assert_eq!(l.len(), 6, "18 points in 3 shards of 6");
        for x in l {
            assert!(seen.insert(x), "a point in two shards");
        }
        let meta: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join(format!("shard.{i}.json"))).unwrap())
                .unwrap();
        assert_eq!(
            (meta["shard"].as_u64(), meta["shards"].as_u64()),
            (Some(i), Some(3))
        );
    }
    assert_eq!(seen.len(), 18);
    let leftovers: Vec<_> = fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    let o = peel(&["merge", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("18 of 18 points"), "{}", stderr(&o));
    // The fake's record names its delay, so compare with a reference of the same delay.
    let strip = |v: Vec<String>| -> Vec<String> {
        v.into_iter()
            .map(|l| l.replace("--fake-classify-ms 50", "--fake-classify-ms 0"))
            .collect()
    };
    assert_eq!(
        strip(lines(&out.join("points.jsonl"))),
        lines(&reference.join("points.jsonl"))
    );
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let reference_summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(reference.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["counts"], reference_summary["counts"]);
    assert_eq!(summary["merge"]["shards"], serde_json::json!([3]));
    assert!(out.join("phase-diagram.svg").exists() && out.join("phase-diagram.png").exists());
    assert!(String::from_utf8_lossy(&o.stdout).contains("total"));

    // Merging again is idempotent (points.jsonl is read too, and agrees).
    let before = fs::read(out.join("points.jsonl")).unwrap();
    let o = peel(&["merge", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(fs::read(out.join("points.jsonl")).unwrap(), before);
}

#[test]
fn merge_reports_missing_points_and_a_rerun_shard_completes_it() {
    let dir = tmp("missing");
    let def = write(&dir, "grid.json", GRID);
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    for s in ["0/3", "2/3"] {
        let o = shard(&def, &out, s);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    // Shard 0 lost its last point and was killed while writing the one before.
    let p0 = out.join("points.0.jsonl");
    let text = fs::read_to_string(&p0).unwrap();
    let kept: Vec<&str> = text.lines().take(5).collect();
    fs::write(&p0, format!("{}\n{{\"inertia\":0.1,\"ma", kept.join("\n"))).unwrap();

    let o = peel(&["merge", out_s]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("MISSING 7 of 18 points"), "{err}");
    assert_eq!(err.matches("(shard 1/3)").count(), 6, "{err}");
    assert_eq!(err.matches("(shard 0/3)").count(), 2, "{err}"); // 1 point + its file
    assert!(err.contains("shard 1/3 has not started"), "{err}");
    assert!(err.contains("rerun shards 0/3, 1/3"), "{err}");
    assert!(err.contains("torn last line"), "{err}");
    assert_eq!(
        lines(&out.join("points.jsonl")).len(),
        11,
        "what there is is written"
    );

    for s in ["1/3", "0/3"] {
        let o = shard(&def, &out, s);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let reference = dir.join("single");
    single(&def, &reference);
    assert_eq!(
        lines(&out.join("points.jsonl")),
        lines(&reference.join("points.jsonl"))
    );
}

#[test]
fn slurm_array_variables_select_the_shard() {
    let dir = tmp("env");
    let def = write(&dir, "grid.json", GRID);
    let out = dir.join("out");
    let run = |id: &str, n: &str| {
        cmd(&[
            "sweep",
            &def,
            "--out",
            out.to_str().unwrap(),
            "-q",
            "--fake-classify-ms",
            "0",
        ])
        .env("SLURM_ARRAY_TASK_ID", id)
        .env("SLURM_ARRAY_TASK_COUNT", n)
        .output()
        .unwrap()
    };
    let o = run("1", "3");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("shard 1/3 (from SLURM_ARRAY_TASK_ID"),
        "{}",
        stderr(&o)
    );
    assert_eq!(lines(&out.join("points.1.jsonl")).len(), 6);
    assert!(!out.join("points.jsonl").exists());
    // An array numbered from 1 would never run shard 0: refused.
    let o = run("3", "3");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--array=0-2"), "{}", stderr(&o));
    // --shard wins over the environment.
    let o = cmd(&[
        "sweep",
        &def,
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--fake-classify-ms",
        "0",
        "--shard",
        "2/3",
    ])
    .env("SLURM_ARRAY_TASK_ID", "0")
    .env("SLURM_ARRAY_TASK_COUNT", "3")
    .output()
    .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("points.2.jsonl").exists() && !out.join("points.0.jsonl").exists());
}

#[test]
fn foreign_shards_conflicts_and_other_partitions_are_refused() {
    let dir = tmp("refuse");
    let def = write(&dir, "grid.json", GRID);
    let other = write(
        &dir,
        "other.json",
        &GRID.replace("[1e-3, 0.1]", "[1e-3, 1e-2]"),
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    for s in ["0/3", "1/3", "2/3"] {
        assert_eq!(shard(&def, &out, s).status.code(), Some(0));
    }
    for bad in ["3/3", "1", "a/3", "0/0"] {
        let o = shard(&def, &out, bad);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--shard"), "{}", stderr(&o));
    }
    // The same directory with another N: shard 0's file belongs to 0/3.
    let o = shard(&def, &out, "0/2");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("belongs to shard 0/3"),
        "{}",
        stderr(&o)
    );
    let o = peel(&[
        "sweep",
        &def,
        "--out",
        out_s,
        "--shard",
        "0/3",
        "--force-new",
        "--fake-classify-ms",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // Another definition into this directory: refused (sweep.json differs).
    let o = shard(&other, &out, "0/3");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("different sweep"), "{}", stderr(&o));

    // A shard of another sweep copied in: refused by merge.
    let elsewhere = dir.join("elsewhere");
    assert_eq!(shard(&other, &elsewhere, "0/3").status.code(), Some(0));
    fs::copy(elsewhere.join("points.0.jsonl"), out.join("points.7.jsonl")).unwrap();
    let meta = fs::read_to_string(elsewhere.join("shard.0.json"))
        .unwrap()
        .replace("\"shard\": 0", "\"shard\": 7");
    fs::write(out.join("shard.7.json"), meta).unwrap();
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("points.7.jsonl belongs to a different sweep"),
        "{}",
        stderr(&o)
    );
    assert!(!out.join("points.jsonl").exists(), "nothing written");
    // Without its shard.7.json it cannot be identified: refused too.
    fs::remove_file(out.join("shard.7.json")).unwrap();
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("has no shard.7.json"), "{}", stderr(&o));
    fs::remove_file(out.join("points.7.jsonl")).unwrap();

    // Identical duplicates are kept once; conflicting ones stop the merge.
    let p1 = fs::read_to_string(out.join("points.1.jsonl")).unwrap();
    let first = p1.lines().next().unwrap().to_string();
    fs::write(out.join("points.2.jsonl"), {
        let mut t = fs::read_to_string(out.join("points.2.jsonl")).unwrap();
        t.push_str(&first);
        t.push('\n');
        t
    })
    .unwrap();
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1 point found more than once"),
        "{}",
        stderr(&o)
    );
    let merged = fs::read(out.join("points.jsonl")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&first).unwrap();
    v["class"] = serde_json::json!("failed");
    fs::write(out.join("points.2.jsonl"), {
        let mut t = fs::read_to_string(out.join("points.2.jsonl")).unwrap();
        t.push_str(&v.to_string());
        t.push('\n');
        t
    })
    .unwrap();
    let o = peel(&["merge", out_s]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("CONFLICT"), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing written"), "{}", stderr(&o));
    assert_eq!(fs::read(out.join("points.jsonl")).unwrap(), merged);

    // Nothing to merge.
    let o = peel(&["merge", dir.join("nope").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = peel(&["merge", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "no sweep.json: {}", stderr(&o));
}

#[test]
fn slurm_writes_the_array_and_merge_scripts() {
    let dir = tmp("scripts");
    let def = write(&dir, "grid.json", GRID);
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let o = peel(&[
        "slurm",
        &def,
        "--tasks",
        "3",
        "--out",
        out_s,
        "--partition",
        "short",
        "--time",
        "1:00:00",
        "--cpus-per-task",
        "2",
        "--sbatch-option",
        "--mem=2G",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("sweep script: ") && !stdout.contains("array job"),
        "{stdout}"
    );
    let sweep = fs::read_to_string(out.join("slurm/sweep.sbatch")).unwrap();
    let exe = fs::canonicalize(PEEL).unwrap();
    let def_abs = fs::canonicalize(&def).unwrap();
    for want in [
        "#!/bin/bash\n".to_string(),
        "#SBATCH --array=0-2\n".into(),
        "#SBATCH --cpus-per-task=2\n".into(),
        "#SBATCH --partition=short\n".into(),
        "#SBATCH --time=1:00:00\n".into(),
        "#SBATCH --mem=2G\n".into(),
        format!("#SBATCH --output={out_s}/slurm/sweep-%A_%a.out\n"),
        format!("#SBATCH --error={out_s}/slurm/sweep-%A_%a.err\n"),
        format!(
            "exec {} sweep {} --out {out_s} --quiet --threads \"${{SLURM_CPUS_PER_TASK:-2}}\" \
             --shard \"${{SLURM_ARRAY_TASK_ID}}/3\"\n",
            exe.display(),
            def_abs.display()
        ),
    ] {
        assert!(sweep.contains(&want), "{want:?} not in\n{sweep}");
    }
    let merge = fs::read_to_string(out.join("slurm/merge.sbatch")).unwrap();
    for want in [
        "#SBATCH --kill-on-invalid-dep=yes\n".to_string(),
        format!("#SBATCH --output={out_s}/slurm/merge-%j.out\n"),
        format!("exec {} merge {out_s}\n", exe.display()),
    ] {
        assert!(merge.contains(&want), "{want:?} not in\n{merge}");
    }
    let submit = fs::read_to_string(out.join("slurm/submit.sh")).unwrap();
    assert!(
        submit.contains("--dependency=afterok:\"$array\""),
        "{submit}"
    );
    for f in ["sweep.sbatch", "merge.sbatch", "submit.sh"] {
        let o = Command::new("bash")
            .args(["-n", out.join("slurm").join(f).to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{f}: {}", stderr(&o));
    }

    for bad in [
        vec!["--tasks", "0"],
        vec!["--tasks", "19"],
        vec!["--tasks", "2", "--time", "1 h"],
        vec!["--tasks", "2", "--cpus-per-task", "0"],
    ] {
        let mut args = vec!["slurm", def.as_str(), "--out", out_s];
        args.extend(bad.iter());
        let o = peel(&args);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
    }
    // A directory holding a 3-way partition: --tasks 2 would be refused by every task.
    assert_eq!(shard(&def, &out, "1/3").status.code(), Some(0));
    let o = peel(&["slurm", &def, "--tasks", "2", "--out", out_s]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("3-way partition"), "{}", stderr(&o));
    let other = write(&dir, "other.json", &GRID.replace("[1, 3, 6]", "[1, 3]"));
    let o = peel(&["slurm", &other, "--tasks", "2", "--out", out_s]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("different sweep"), "{}", stderr(&o));
}
