//! The sweep runner with injected classifiers: resume, torn lines, changed definitions,
//! failures and panics, independence from the thread count, and a run stopped through its
//! cancel flag.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use peel_model::Params;
use peel_sweep::store::{read_points, read_sweep_file, POINTS_FILE, SUMMARY_FILE};
use peel_sweep::testing::{ignoring_seed, Mosaic};
use peel_sweep::Classifier;
use peel_sweep::{
    Class, ClassifierSettings, ErrorKind, PointError, PointResult, Progress, RunOptions, Runner,
    SweepDefinition, SweepError,
};

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-runner")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    for n in 1..5 {
        let _ = fs::remove_dir_all(format!("{}.old-{n}", d.display()));
    }
    fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

fn def(text: &str) -> SweepDefinition {
    SweepDefinition::from_json_str(text, "test.json").unwrap()
}

/// 3 × 3 × 3 = 27 points.
const DEF: &str = r#"{"name": "t", "axes": {
    "inertia": {"log": {"from": 1e-4, "to": 1e-2, "count": 3}},
    "mass": [1e-3, 1e-2, 0.1],
    "velocity": [1, 2, 6]}}"#;

/// A deterministic fake result for a point.
/// The synthetic classifier of these tests: every field a function of the point.
fn fake(p: &Params) -> PointResult {
    Mosaic.classify(p, &ClassifierSettings::default(), None)
}

fn opts(dir: &Path, threads: usize) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        threads,
        force_new: false,
        shard: None,
        level: None,
    }
}

fn quiet(_: &Progress<'_>) {}

/// The points file with every `wall_s` zeroed.
fn without_timing(dir: &Path) -> String {
    let mut out = String::new();
    for line in fs::read_to_string(dir.join(POINTS_FILE)).unwrap().lines() {
        let r: PointResult = serde_json::from_str(line).unwrap();
        out.push_str(&serde_json::to_string(&r.without_timing()).unwrap());
        out.push('\n');
    }
    out
}

fn keys(points: &[PointResult]) -> Vec<(u64, u64, u64)> {
    points
        .iter()
        .map(|r| (r.velocity.to_bits(), r.inertia.to_bits(), r.mass.to_bits()))
        .collect()
}

fn expected_keys(d: &SweepDefinition) -> Vec<(u64, u64, u64)> {
    d.points()
        .iter()
        .map(|p| (p.velocity.to_bits(), p.inertia.to_bits(), p.mass.to_bits()))
        .collect()
}

#[test]
fn fresh_run_writes_everything() {
    let dir = tmp("fresh");
    let d = def(DEF);
    let calls = Mutex::new(Vec::new());
    let summary = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(fake))
        .progress(|p: &Progress<'_>| {
            calls
                .lock()
                .unwrap()
                .push((p.done, p.total, p.counts.total(), p.last.is_some()));
        })
        .run()
        .unwrap();
    let calls = calls.into_inner().unwrap();
    assert_eq!(calls.len(), 28);
    assert_eq!(calls[0], (0, 27, 0, false));
    for (j, c) in calls.iter().enumerate().skip(1) {
        assert_eq!(*c, (j, 27, j, true));
    }
    assert_eq!(
        (
            summary.points,
            summary.computed,
            summary.resumed,
            summary.threads
        ),
        (27, 27, 0, 2)
    );
    assert_eq!(summary.counts.total(), 27);
    assert_eq!(summary.per_velocity.len(), 3);
    assert!(summary.per_velocity.iter().all(|r| r.points == 9));
    let pts = read_points(&dir.join(POINTS_FILE)).unwrap();
    assert_eq!(
        keys(&pts),
        expected_keys(&d),
        "sorted by (V, I, m), each point once"
    );
    for r in &pts {
        let mut want = fake(&Params::new(r.inertia, r.mass, r.velocity).unwrap());
        want.wall_s = r.wall_s;
        assert_eq!(*r, want);
    }
    assert_eq!(read_sweep_file(&dir).unwrap().fingerprint, d.fingerprint());
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join(SUMMARY_FILE)).unwrap()).unwrap();
    assert_eq!(s["points"], 27);
    assert_eq!(
        s["counts"].as_object().unwrap().len(),
        Class::ALL.len(),
        "every class, zeros included"
    );
    assert_eq!(s["per_velocity"].as_array().unwrap().len(), 3);
    assert!(s["wall_share"].is_object() && s["wall_s_run"].is_number());
    let table = summary.table();
    assert!(
        table.lines().count() == 5 && table.contains("total"),
        "{table}"
    );
}

#[test]
fn thread_count_and_completion_order_do_not_matter() {
    let d = def(DEF);
    // Later points finish first: the completion order differs from the point order.
    let slow = |p: &Params| {
        let k = d.points().iter().position(|q| q == p).unwrap();
        std::thread::sleep(Duration::from_millis((27 - k as u64) % 5));
        fake(p)
    };
    let mut files = Vec::new();
    for threads in [1, 2, 4] {
        let dir = tmp(&format!("threads-{threads}"));
        Runner::new(&d, opts(&dir, threads))
            .classifier(&ignoring_seed(slow))
            .progress(quiet)
            .run()
            .unwrap();
        files.push(without_timing(&dir));
    }
    assert_eq!(files[0], files[1]);
    assert_eq!(files[0], files[2]);
    assert_eq!(files[0].lines().count(), 27);
}

#[test]
fn resume_skips_finished_points_and_drops_a_torn_line() {
    let d = def(DEF);
    let full = tmp("resume-full");
    Runner::new(&d, opts(&full, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let reference = without_timing(&full);

    // A run killed after 10 points, while writing the 11th: the first 10 lines in
    // completion (here: reversed) order and half a line.
    let dir = tmp("resume");
    Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let text = fs::read_to_string(dir.join(POINTS_FILE)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut partial: String = lines[..10].iter().rev().map(|l| format!("{l}\n")).collect();
    partial.push_str(&lines[10][..lines[10].len() / 2]);
    fs::write(dir.join(POINTS_FILE), partial).unwrap();

    let calls = AtomicUsize::new(0);
    let first = Mutex::new(None);
    let s = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(|p: &Params| {
            calls.fetch_add(1, Ordering::SeqCst);
            fake(p)
        }))
        .progress(|p: &Progress<'_>| {
            if p.last.is_none() {
                *first.lock().unwrap() =
                    Some((p.done, p.resumed, p.torn_line_dropped, p.counts.total()));
            }
        })
        .run()
        .unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 17);
    assert_eq!(first.into_inner().unwrap(), Some((10, 10, true, 10)));
    assert_eq!((s.points, s.computed, s.resumed), (27, 17, 10));
    assert_eq!(
        without_timing(&dir),
        reference,
        "every point exactly once, same results"
    );

    // Resuming a finished sweep computes nothing and keeps the file.
    let calls = AtomicUsize::new(0);
    let s = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(|p: &Params| {
            calls.fetch_add(1, Ordering::SeqCst);
            fake(p)
        }))
        .progress(quiet)
        .run()
        .unwrap();
    assert_eq!((calls.load(Ordering::SeqCst), s.resumed), (0, 27));
    assert_eq!(without_timing(&dir), reference);
}

#[test]
fn a_last_line_without_newline_is_kept() {
    let d = def(DEF);
    let dir = tmp("no-newline");
    Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let reference = without_timing(&dir);
    let text = fs::read_to_string(dir.join(POINTS_FILE)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    fs::write(dir.join(POINTS_FILE), lines[..5].join("\n")).unwrap();
    let s = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    assert_eq!((s.resumed, s.computed), (5, 22));
    assert_eq!(without_timing(&dir), reference);
}

#[test]
fn a_changed_definition_is_refused_or_moved_aside() {
    let dir = tmp("changed");
    let a = def(DEF);
    Runner::new(&a, opts(&dir, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let before = fs::read_to_string(dir.join(POINTS_FILE)).unwrap();
    let b = def(&DEF.replace("[1e-3, 1e-2, 0.1]", "[1e-3, 1e-2]"));
    let err = Runner::new(&b, opts(&dir, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap_err();
    assert!(matches!(err, SweepError::Changed { .. }), "{err:?}");
    assert!(err.is_usage());
    let msg = err.to_string();
    assert!(
        msg.contains("force_new")
            && msg.contains("output directory")
            && msg.contains(&a.fingerprint()),
        "{msg}"
    );
    assert_eq!(
        fs::read_to_string(dir.join(POINTS_FILE)).unwrap(),
        before,
        "untouched"
    );
    // Other classifier settings are another sweep too.
    let c = def(&DEF.replace(
        "\"name\": \"t\",",
        "\"name\": \"t\", \"classifier\": {\"atol\": 1e-12},",
    ));
    assert!(matches!(
        Runner::new(&c, opts(&dir, 2))
            .classifier(&ignoring_seed(fake))
            .progress(quiet)
            .run(),
        Err(SweepError::Changed { .. })
    ));

    let mut o = opts(&dir, 2);
    o.force_new = true;
    let s = Runner::new(&b, o)
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let aside = PathBuf::from(format!("{}.old-1", dir.display()));
    assert_eq!(s.moved_aside.as_deref(), Some(aside.as_path()));
    assert_eq!(fs::read_to_string(aside.join(POINTS_FILE)).unwrap(), before);
    assert_eq!((s.points, s.resumed), (18, 0));
    assert_eq!(read_sweep_file(&dir).unwrap().fingerprint, b.fingerprint());
}

#[test]
fn points_without_a_sweep_file_are_refused() {
    let dir = tmp("unidentified");
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join(POINTS_FILE), "{}\n").unwrap();
    let err = Runner::new(&def(DEF), opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap_err();
    assert!(
        matches!(err, SweepError::Unidentified { .. }) && err.is_usage(),
        "{err:?}"
    );
    // An empty directory is fine.
    let dir = tmp("empty-dir");
    fs::create_dir_all(&dir).unwrap();
    Runner::new(&def(DEF), opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
}

#[test]
fn a_corrupt_middle_line_is_an_error() {
    let d = def(DEF);
    let dir = tmp("corrupt");
    Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let text = fs::read_to_string(dir.join(POINTS_FILE)).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[3] = "{\"inertia\": garbage".into();
    fs::write(dir.join(POINTS_FILE), lines.join("\n") + "\n").unwrap();
    let err = Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap_err();
    assert!(
        matches!(err, SweepError::Corrupt { line: 4, .. }),
        "{err:?}"
    );
    assert!(err.is_usage(), "a bad input file: exit code 2");
}

#[test]
fn failures_and_panics_are_recorded_and_the_sweep_goes_on() {
    let d = def(DEF);
    let dir = tmp("failures");
    let pts = d.points();
    let (fail_at, panic_at, nan_at) = (pts[3], pts[7], pts[11]);
    let classify = |p: &Params| {
        if *p == panic_at {
            panic!("injected panic at V = {}", p.velocity);
        }
        let mut r = fake(p);
        if *p == fail_at {
            r.class = Class::Failed;
            r.error = Some(PointError {
                kind: ErrorKind::Solver,
                message: "integration failed: step size too small".into(),
            });
        }
        if *p == nan_at {
            r.exponents[1] = f64::NAN;
            r.period = Some(f64::INFINITY);
        }
        r
    };
    // (The default hook prints the injected panic's message; that is expected.)
    let s = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(classify))
        .progress(quiet)
        .run()
        .unwrap();
    assert_eq!(s.points, 27);
    assert_eq!(s.counts.get(Class::Failed), 3);
    let got = read_points(&dir.join(POINTS_FILE)).unwrap();
    assert_eq!(keys(&got), expected_keys(&d));
    let find = |p: Params| {
        got.iter()
            .find(|r| r.inertia == p.inertia && r.mass == p.mass && r.velocity == p.velocity)
            .unwrap()
    };
    let error = |p: Params| {
        let f = find(p);
        assert_eq!(f.class, Class::Failed);
        let e = f.error.clone().unwrap();
        (e.kind, e.message)
    };
    assert_eq!(
        error(fail_at),
        (
            ErrorKind::Solver,
            "integration failed: step size too small".to_string()
        )
    );
    let (kind, e) = error(panic_at);
    assert!(
        kind == ErrorKind::Panic && e == "classifier panicked: injected panic at V = 1",
        "{kind:?} {e}"
    );
    let (kind, e) = error(nan_at);
    assert!(
        kind == ErrorKind::NonFinite
            && e.contains("non-finite")
            && e.contains("exponents")
            && e.contains("period"),
        "{kind:?} {e}"
    );
    let f = find(nan_at);
    // The file reads back (no `null` where a number belongs).
    assert!(f.exponents.is_empty() && f.period.is_none());
}

#[test]
fn force_new_never_moves_a_directory_that_is_not_a_results_directory() {
    let dir = tmp("not-results");
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("notes.txt"), "mine").unwrap();
    let mut o = opts(&dir, 1);
    o.force_new = true;
    let s = Runner::new(&def(DEF), o)
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    assert!(s.moved_aside.is_none());
    assert_eq!(fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
    assert!(!Path::new(&format!("{}.old-1", dir.display())).exists());
}

#[test]
fn errors_are_recorded_by_kind_and_old_string_errors_still_read() {
    let d = def(DEF);
    let dir = tmp("error-shapes");
    let pts = d.points();
    let with_error = |p: &Params| {
        let mut r = fake(p);
        if *p == pts[0] {
            r.class = Class::Undecided;
            r.error = Some(peel_sweep::ClassifyError::NoCrossing { t: 1.5 }.into());
        }
        r
    };
    Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(with_error))
        .progress(quiet)
        .run()
        .unwrap();
    let text = fs::read_to_string(dir.join(POINTS_FILE)).unwrap();
    let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(
        first["error"],
        serde_json::json!({"kind": "no_crossing",
            "message": "no crossing of the section v = V in 1.5 s and the fixed point is not the attractor"})
    );
    // A directory written before errors had kinds: the message alone, as a string.
    let old: Vec<String> = text
        .lines()
        .take(3)
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            if let Some(e) = v["error"].get("message").cloned() {
                v["error"] = e;
            }
            v.to_string()
        })
        .collect();
    assert!(old[0].contains(r#""error":"no crossing"#), "{}", old[0]);
    fs::write(dir.join(POINTS_FILE), old.join("\n") + "\n").unwrap();
    let s = Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(with_error))
        .progress(quiet)
        .run()
        .unwrap();
    assert_eq!((s.resumed, s.computed), (3, 24));
    assert_eq!(
        fs::read_to_string(dir.join(POINTS_FILE))
            .unwrap()
            .lines()
            .next(),
        text.lines().next(),
        "read back with its kind, rewritten in the new shape"
    );
    for (message, kind) in [
        ("classifier panicked: boom", ErrorKind::Panic),
        ("wall budget of 10 s exceeded", ErrorKind::WallBudget),
        (
            "fake classifier (--fake-classify-ms 0)",
            ErrorKind::Synthetic,
        ),
        ("step size 1e-20 too small at t = 3", ErrorKind::Unknown),
    ] {
        let e: PointError = serde_json::from_value(serde_json::json!(message)).unwrap();
        assert_eq!((e.kind, e.message.as_str()), (kind, message));
    }
    let bad = serde_json::from_value::<PointError>(serde_json::json!({"kind": "solver"}));
    assert!(bad
        .unwrap_err()
        .to_string()
        .contains("a string or an object"));
}

#[test]
fn a_cancelled_run_stops_keeps_its_points_and_resumes() {
    // run_until, as a front end's Ctrl-C uses it: Interrupted after the points in flight,
    // every finished point kept, and a rerun resumes to the uninterrupted run's file.
    let d = def(DEF);
    let full = tmp("cancel-full");
    Runner::new(&d, opts(&full, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    let dir = tmp("cancelled");
    let cancel = AtomicBool::new(false);
    // The flag goes up after the fifth point, from the progress hook; one thread, so no
    // other point is in flight then.
    let stop_after_5 = |p: &Progress<'_>| {
        if p.done == 5 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let err = Runner::new(&d, opts(&dir, 1))
        .classifier(&ignoring_seed(fake))
        .progress(stop_after_5)
        .cancel(&cancel)
        .run()
        .unwrap_err();
    assert!(
        matches!(
            err,
            SweepError::Interrupted {
                done: 5,
                total: 27,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string()
            .ends_with("5 of 27 points done; rerun to resume"),
        "{err}"
    );
    assert!(!err.is_usage());
    assert_eq!(read_points(&dir.join(POINTS_FILE)).unwrap().len(), 5);
    assert!(
        !dir.join(SUMMARY_FILE).exists(),
        "no summary for a stopped run"
    );
    let summary = Runner::new(&d, opts(&dir, 2))
        .classifier(&ignoring_seed(fake))
        .progress(quiet)
        .run()
        .unwrap();
    assert_eq!((summary.resumed, summary.computed), (5, 22));
    assert_eq!(without_timing(&dir), without_timing(&full));
}
