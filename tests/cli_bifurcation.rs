//! `peel bifurcation` end to end through the built binary: the files, the series of both
//! legs, resuming after a kill (a torn last line included) to the same bytes, and the
//! refusals.

use std::fs;
use std::path::Path;

mod common;
use common::{peel, stderr};

/// Three values of m at I = 1e-2, V = 4, where the paper grid's points are stable cycles
/// (results/paper-fig5: periodic at m = 0.01 and 0.1), with short times.
fn args(out: &Path) -> Vec<String> {
    [
        "bifurcation",
        "-I",
        "1e-2",
        "-m",
        "0.02:0.1",
        "-V",
        "4",
        "--steps",
        "3",
        "--log",
        "--both-ways",
        "--transient",
        "20",
        "--record",
        "10",
        "--lyapunov",
        "10",
        "-q",
        "-o",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.to_str().unwrap().to_string()])
    .collect()
}

fn run(out: &Path) -> std::process::Output {
    let a = args(out);
    peel(&a.iter().map(String::as_str).collect::<Vec<_>>())
}

fn records(out: &Path) -> Vec<serde_json::Value> {
    fs::read_to_string(out.join("bifurcation.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

mod slow {
    use super::*;

    /// The files, both legs in order, a stick-slip cycle at every point, resuming after a kill
    /// to the same bytes, `--draw-only`, and the refusal of another line. About 26 s of CPU
    /// (measured 2026-12-22), so `#[ignore]`d: `just test-slow` runs it, and CI.
    #[test]
    #[ignore = "slow: about 26 s of CPU; run by `just test-slow`"]
    fn both_legs_are_written_and_a_killed_run_resumes_to_the_same_file() {
        let out = common::tmp_dir("cli-bifurcation", "legs");
        let o = run(&out);
        assert!(o.status.success(), "{}", stderr(&o));
        for f in [
            "bifurcation.json",
            "bifurcation.jsonl",
            "bifurcation.svg",
            "bifurcation.png",
        ] {
            assert!(out.join(f).is_file(), "{f} missing");
        }
        let r = records(&out);
        let walk: Vec<(String, u64)> = r
            .iter()
            .map(|p| {
                (
                    p["leg"].as_str().unwrap().to_string(),
                    p["index"].as_u64().unwrap(),
                )
            })
            .collect();
        let expect: Vec<(String, u64)> = [
            ("up", 0),
            ("up", 1),
            ("up", 2),
            ("down", 2),
            ("down", 1),
            ("down", 0),
        ]
        .iter()
        .map(|(l, i)| (l.to_string(), *i))
        .collect();
        assert_eq!(walk, expect, "walk order: up, then down");
        let m = [0.02, 0.1f64.sqrt() * 0.02f64.sqrt(), 0.1];
        for p in &r {
            let i = p["index"].as_u64().unwrap() as usize;
            assert!((p["value"].as_f64().unwrap() - m[i]).abs() < 1e-12 * m[i]);
            // A stick-slip cycle: crossings, forces between f's extremes at V = 4 (291.5 and
            // 306.6 N, docs/model.md) widened by the overshoot, and a negative λ1.
            assert!(p["crossings"].as_u64().unwrap() > 100, "{p}");
            let sec = p["section"].as_array().unwrap();
            assert!(
                !sec.is_empty()
                    && sec
                        .iter()
                        .all(|f| (200.0..400.0).contains(&f.as_f64().unwrap()))
            );
            assert!(p["lambda1"].as_f64().unwrap() < 0.0, "{p}");
            assert_eq!(p["band"], "periodic", "{p}");
            assert!(p["error"].is_null());
        }
        let full = fs::read(out.join("bifurcation.jsonl")).unwrap();

        // Killed after three points, the fourth torn mid-line: the rerun recomputes from the
        // recorded final states and ends with the same bytes.
        let text = String::from_utf8(full.clone()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let torn = format!(
            "{}\n{}\n{}\n{}",
            lines[0],
            lines[1],
            lines[3],
            &lines[4][..40]
        );
        fs::write(out.join("bifurcation.jsonl"), torn).unwrap();
        let o = run(&out);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(fs::read(out.join("bifurcation.jsonl")).unwrap(), full);

        // --draw-only redraws from the file, also from part of it, computing nothing.
        fs::write(out.join("bifurcation.jsonl"), format!("{}\n", lines[0])).unwrap();
        fs::remove_file(out.join("bifurcation.png")).unwrap();
        let mut draw = args(&out);
        draw.push("--draw-only".into());
        let o = peel(&draw.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains("1 of 6 points"), "{}", stderr(&o));
        assert!(out.join("bifurcation.png").is_file());
        assert_eq!(records(&out).len(), 1, "nothing computed");

        // Another line in the same directory is refused; --force-new moves it aside.
        let mut other = args(&out);
        other[2] = "2e-2".into();
        let o = peel(&other.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("different"), "{}", stderr(&o));
    }
}

#[test]
fn exactly_one_parameter_is_a_range() {
    let out = common::tmp_dir("cli-bifurcation", "usage");
    let o = peel(&[
        "bifurcation",
        "-I",
        "1e-3:1e-2",
        "-m",
        "0.01:0.1",
        "-V",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("exactly one parameter"),
        "{}",
        stderr(&o)
    );
    let o = peel(&["bifurcation", "-I", "1e-2", "-m", "0.01:x", "-V", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a number"), "{}", stderr(&o));
    let o = peel(&[
        "bifurcation",
        "-I",
        "1e-2",
        "-m",
        "-1:0.1",
        "-V",
        "1",
        "--log",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
