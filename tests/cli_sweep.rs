//! `peel sweep`, `peel classify`, `peel check` and `peel diagram` through the built binary.
//!
//! The kill-and-resume test uses the hidden `--fake-classify-ms N` flag (a synthetic,
//! deterministic classifier that sleeps N ms per point), so that a run is slow enough to be
//! killed mid-way whatever the speed of the real classifier. The other sweeps use the real
//! classifier on stable points (V outside the Hopf window), which are cheap.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{peel, stderr, stdout, write, PEEL};

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("cli-sweep", name)
}

/// A sweep of stable points: the real classifier settles them quickly.
const STABLE: &str = r#"{"name": "stable", "axes": {
    "inertia": [1e-3, 1e-2], "mass": [1e-2, 0.1], "velocity": [0.3, 6]}}"#;

/// The lines of points.jsonl with `wall_s` zeroed.
fn without_timing(dir: &Path) -> Vec<String> {
    common::lines_without_timing(&dir.join("points.jsonl"))
}

fn point_keys(dir: &Path) -> Vec<(f64, f64, f64)> {
    fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                v["velocity"].as_f64().unwrap(),
                v["inertia"].as_f64().unwrap(),
                v["mass"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn bad_sweep_files_exit_2_with_one_line() {
    let dir = tmp("bad");
    let cases = [
        (
            "unknown.json",
            r#"{"name": "x", "axes": {"inertia": [1], "mass": [1], "velocity": [1]}, "colour": "red"}"#,
            "`colour`",
        ),
        (
            "wrong-type.json",
            r#"{"name": "x", "axes": {"inertia": [1], "mass": "0.1", "velocity": [1]}}"#,
            "`axes.mass`",
        ),
        (
            "empty.json",
            r#"{"name": "x", "axes": {"inertia": [1], "mass": [1], "velocity": []}}"#,
            "`axes.velocity`",
        ),
        (
            "negative.json",
            r#"{"name": "x", "axes": {"inertia": [1e-3, -1e-3], "mass": [1], "velocity": [1]}}"#,
            "`axes.inertia[1]`",
        ),
        (
            "count0.json",
            r#"{"name": "x", "axes": {"inertia": {"log": {"from": 1e-5, "to": 1e-2, "count": 0}}, "mass": [1], "velocity": [1]}}"#,
            "`axes.inertia.log.count`",
        ),
        ("syntax.json", r#"{"name": "x", "axes": "#, "invalid JSON"),
    ];
    for (file, text, needle) in cases {
        let path = write(&dir, file, text);
        let out = peel(&["sweep", &path, "--out", dir.join("out").to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert_eq!(err.lines().count(), 1, "{file}: one line: {err}");
        assert!(
            err.contains(&path) && err.contains(needle),
            "{file}: names the file and {needle}: {err}"
        );
        assert!(
            !dir.join("out").exists(),
            "nothing written for a bad definition"
        );
    }
    let out = peel(&["sweep", dir.join("missing.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let out = peel(&["sweep", "--threads", "0", &write(&dir, "ok.json", STABLE)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn killed_run_resumes_with_every_point_once() {
    let dir = tmp("kill");
    let def = write(
        &dir,
        "slow.json",
        r#"{"name": "slow", "axes": {"inertia": {"log": {"from": 1e-5, "to": 1e-2, "count": 4}},
            "mass": [1e-3, 0.1], "velocity": [1, 2, 3]}}"#,
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let mut child = Command::new(PEEL)
        .args([
            "sweep",
            &def,
            "--out",
            out_s,
            "--threads",
            "2",
            "--quiet",
            "--fake-classify-ms",
            "150",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let points = out.join("points.jsonl");
    let start = Instant::now();
    loop {
        let n = fs::read_to_string(&points)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 4 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the sweep did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let after_kill = fs::read_to_string(&points).unwrap();
    let n_killed = after_kill.lines().count();
    assert!(
        (4..24).contains(&n_killed),
        "killed mid-run: {n_killed} of 24 points"
    );
    // As if the kill had come in the middle of a write.
    fs::write(
        &points,
        format!("{after_kill}{{\"inertia\":1e-5,\"mass\":0.0"),
    )
    .unwrap();

    let o = peel(&[
        "sweep",
        &def,
        "--out",
        out_s,
        "--threads",
        "2",
        "--fake-classify-ms",
        "1",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains(&format!("resuming, {n_killed} of 24 points already done")),
        "{err}"
    );
    assert!(err.contains("torn last line"), "{err}");
    let keys = point_keys(&out);
    assert_eq!(keys.len(), 24);
    let distinct: BTreeSet<String> = keys.iter().map(|k| format!("{k:?}")).collect();
    assert_eq!(distinct.len(), 24, "every point exactly once");
    let mut sorted = keys.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(keys, sorted, "sorted by (V, I, m)");
    for f in [
        "sweep.json",
        "summary.json",
        "phase-diagram.svg",
        "phase-diagram.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The table on stdout.
    let table = stdout(&o);
    assert!(
        table.starts_with("V (m/s)") && table.contains("total"),
        "{table}"
    );
}

#[test]
fn one_and_two_threads_give_the_same_file() {
    let dir = tmp("threads");
    let def = write(&dir, "stable.json", STABLE);
    let mut files = Vec::new();
    for t in ["1", "2"] {
        let out = dir.join(format!("out-{t}"));
        let o = peel(&[
            "sweep",
            &def,
            "--out",
            out.to_str().unwrap(),
            "--threads",
            t,
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        files.push(without_timing(&out));
    }
    assert_eq!(files[0].len(), 8);
    assert_eq!(files[0], files[1]);
    let first: serde_json::Value = serde_json::from_str(&files[0][0]).unwrap();
    assert_eq!(first["class"], "fixed_point", "V = 0.3 is stable: {first}");
}

#[test]
fn a_changed_definition_is_refused_and_force_new_moves_it_aside() {
    let dir = tmp("changed");
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let a = write(&dir, "a.json", STABLE);
    let b = write(&dir, "b.json", &STABLE.replace("[1e-3, 1e-2]", "[1e-2]"));
    assert_eq!(
        peel(&["sweep", &a, "--out", out_s, "-q"]).status.code(),
        Some(0)
    );
    let o = peel(&["sweep", &b, "--out", out_s, "-q"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("different sweep") && err.contains("--force-new"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 2, "the banner and the error: {err}");
    let o = peel(&["sweep", &b, "--out", out_s, "-q", "--force-new"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(point_keys(&out).len(), 4);
    assert_eq!(point_keys(&dir.join("out.old-1")).len(), 8);
}

#[test]
fn default_sweep_is_the_built_in_quick_one() {
    let dir = tmp("default");
    let out = dir.join("out");
    let o = peel(&[
        "sweep",
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--fake-classify-ms",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sf: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(sf["definition"]["name"], "quick");
    let quick = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/quick.json");
    let n = peel_sweep::SweepDefinition::from_file(quick).unwrap().len();
    assert_eq!(point_keys(&out).len(), n);
}

#[test]
fn diagram_redraws_without_recomputing() {
    let dir = tmp("diagram");
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let def = write(&dir, "stable.json", STABLE);
    assert_eq!(
        peel(&["sweep", &def, "--out", out_s, "-q"]).status.code(),
        Some(0)
    );
    fs::remove_file(out.join("phase-diagram.png")).unwrap();
    fs::remove_file(out.join("phase-diagram.svg")).unwrap();
    let before = fs::read(out.join("points.jsonl")).unwrap();
    let o = peel(&["diagram", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("phase-diagram.png").exists() && out.join("phase-diagram.svg").exists());
    assert_eq!(fs::read(out.join("points.jsonl")).unwrap(), before);
    assert!(stdout(&o).contains("fixed_point"), "{}", stdout(&o));
    let o = peel(&["diagram", dir.join("nope").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn classify_json_has_the_points_jsonl_keys() {
    let o = peel(&[
        "classify",
        "--inertia",
        "1e-3",
        "--mass",
        "1e-2",
        "--velocity",
        "6",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    let keys: BTreeSet<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let want: BTreeSet<&str> = [
        "inertia",
        "mass",
        "velocity",
        "class",
        "exponents",
        "stderr",
        "exponent_kinds",
        "period",
        "section_points",
        "t_transient",
        "t_measured",
        "liouville_mismatch",
        "flow_tangent_defect",
        "measured_rtol",
        "attractors",
        "final_state",
        "evidence",
        "stats",
        "wall_s",
        "settings",
        "version",
        "error",
    ]
    .into_iter()
    .collect();
    assert_eq!(keys, want);
    assert_eq!(
        (
            v["inertia"].as_f64(),
            v["mass"].as_f64(),
            v["velocity"].as_f64()
        ),
        (Some(1e-3), Some(1e-2), Some(6.0))
    );
    let o = peel(&["classify", "-I", "1e-3", "-m", "1e-2", "-V", "6"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stdout(&o).contains("V = 6 m/s: fixed_point"),
        "{}",
        stdout(&o)
    );
    let o = peel(&["classify", "-I", "-1", "-m", "1e-2", "-V", "6"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn negative_values_reach_the_validator() {
    // A negative number after a flag is its value, not a flag: the check that names the
    // problem answers, in one line, with exit code 2.
    for (args, needle) in [
        (
            &["classify", "-I", "1e-2", "-m", "0.1", "-V", "-1"][..],
            "invalid velocity V = -1",
        ),
        (
            &["classify", "--inertia", "-1e-3", "-m", "0.1", "-V", "1"][..],
            "invalid inertia I = -0.001",
        ),
        (
            &[
                "simulate",
                "-I",
                "1e-2",
                "-m",
                "0.1",
                "-V",
                "1",
                "--perturb",
                "-2",
            ][..],
            "--perturb must be finite and > -1, got -2",
        ),
        (
            &["plot", "force", "-V", "1,-4", "--v-max", "12"][..],
            "invalid velocity V = -4",
        ),
        (
            &["plot", "force", "--v-max", "-12"][..],
            "--v-max must be finite and > 0, got -12",
        ),
    ] {
        let o = peel(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(
            err.starts_with("peel: ") && err.contains(needle),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn check_compares_with_known_answers() {
    let dir = tmp("check");
    let good = write(
        &dir,
        "good.json",
        r#"[{"inertia": 1e-2, "mass": 0.1, "velocity": 0.3, "expected": "fixed_point", "source": "stability"},
            {"inertia": 1e-3, "mass": 1e-2, "velocity": 6, "expected": "fixed_point", "source": "stability"}]"#,
    );
    let o = peel(&["check", &good]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let bad = write(
        &dir,
        "bad.json",
        r#"[{"inertia": 1e-2, "mass": 0.1, "velocity": 0.3, "expected": "fixed_point", "source": "stability"},
            {"inertia": 1e-3, "mass": 1e-2, "velocity": 6, "expected": "chaotic", "source": "made up"}]"#,
    );
    let o = peel(&["check", &bad]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("MISMATCH") && text.contains("expected chaotic, found fixed_point"),
        "{text}"
    );
    assert!(text.contains("exponents (1/s)"), "the evidence: {text}");
    let typo = write(
        &dir,
        "typo.json",
        r#"[{"inertia": 1e-2, "mass": 0.1, "velocity": 0.3, "expected": "chaos", "source": "x"}]"#,
    );
    let o = peel(&["check", &typo]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // The shipped file parses (classifying its chaotic and periodic points takes minutes:
    // that is `peel check` itself, not this test).
    let known = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/known.json");
    let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(known).unwrap()).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 6);
}
