//! A run stopped through its cancel flag ([`run_until`], a front end's Ctrl-C): it returns
//! `Interrupted` at once after the points in flight, keeps every finished point in
//! `points.jsonl`, and a rerun resumes to the file an uninterrupted run writes.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use peel_model::Params;
use peel_sweep::store::{read_points, POINTS_FILE, SUMMARY_FILE};
use peel_sweep::{
    run_until, run_with, Class, ClassifierSettings, PointResult, Progress, RunOptions,
    SweepDefinition, SweepError,
};

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-cancel")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

/// 4 × 3 × 2 = 24 points.
const DEF: &str = r#"{"name": "c", "axes": {
    "inertia": {"log": {"from": 1e-5, "to": 1e-2, "count": 4}},
    "mass": [1e-3, 1e-2, 0.1],
    "velocity": [1, 2]}}"#;

fn fake(p: &Params) -> PointResult {
    std::thread::sleep(std::time::Duration::from_millis(5));
    PointResult {
        inertia: p.inertia,
        mass: p.mass,
        velocity: p.velocity,
        class: Class::Periodic,
        exponents: vec![0.0, -p.mass],
        stderr: vec![0.0, 0.0],
        period: Some(p.inertia.sqrt()),
        section_points: Some(1),
        t_transient: 1.0,
        t_measured: 2.0,
        liouville_mismatch: None,
        stats: Default::default(),
        wall_s: 0.0,
        settings: ClassifierSettings::default(),
        version: "test".into(),
        error: None,
    }
}

fn zero_wall(dir: &Path) -> Vec<PointResult> {
    read_points(&dir.join(POINTS_FILE))
        .unwrap()
        .iter()
        .map(PointResult::without_timing)
        .collect()
}

#[test]
fn a_cancelled_run_stops_keeps_its_points_and_resumes() {
    let def = SweepDefinition::from_json_str(DEF, "c.json").unwrap();
    let full = tmp("full");
    run_with(&def, &RunOptions::new(&full), fake, |_: &Progress<'_>| {}).unwrap();

    let dir = tmp("cancelled");
    let cancel = AtomicBool::new(false);
    let mut opts = RunOptions::new(&dir);
    opts.threads = 1;
    // The flag goes up after the fifth point, as a Ctrl-C would, from the progress hook.
    let err = run_until(
        &def,
        &opts,
        fake,
        |p: &Progress<'_>| {
            if p.done == 5 {
                cancel.store(true, Ordering::Relaxed);
            }
        },
        &cancel,
    )
    .unwrap_err();
    match &err {
        SweepError::Interrupted { done, total, .. } => {
            assert_eq!((*done, *total), (5, 24), "{err}");
        }
        e => panic!("expected Interrupted, got {e}"),
    }
    assert!(
        err.to_string()
            .ends_with("5 of 24 points done; rerun to resume"),
        "{err}"
    );
    assert!(!err.is_usage());
    assert_eq!(read_points(&dir.join(POINTS_FILE)).unwrap().len(), 5);
    assert!(
        !dir.join(SUMMARY_FILE).exists(),
        "no summary for a stopped run"
    );

    let summary = run_with(&def, &RunOptions::new(&dir), fake, |_: &Progress<'_>| {}).unwrap();
    assert_eq!((summary.resumed, summary.computed), (5, 19));
    assert_eq!(zero_wall(&dir), zero_wall(&full));
}
