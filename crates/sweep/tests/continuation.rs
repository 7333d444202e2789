//! A continuation sweep (`"continuation": {"axis": "mass"}`) with a synthetic seeded
//! classifier that has the attractors of the Bautin normal form (`testing::Bautin`; solver
//! catalogue, `problems::Bautin`): with μ = log10(m / 1e-2), a focus stable for μ < 0 and a cycle that
//! exists for μ > −1/2, so up and down legs disagree exactly on (−1/2, 0). The real flow's
//! walk is checked in `tests/attractors.rs`; here the sweep's lines: their order, seeding,
//! merge into multistable records, resume and thread-count independence.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use peel_model::Params;
use peel_sweep::classify::StartKind;
use peel_sweep::store::{read_points, read_sweep_file, POINTS_FILE};
use peel_sweep::testing::Bautin;
use peel_sweep::{
    Class, Classifier, ClassifierSettings, PointResult, RunOptions, Runner, SweepDefinition,
};

const FOLD: f64 = Bautin::FOLD;

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("continuation")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

/// 20 values of μ = −0.95, −0.85, …, 0.95 along m, two lines (V = 1, 2).
fn definition() -> SweepDefinition {
    let m: Vec<String> = (0..20)
        .map(|i| format!("{:e}", 1e-2 * 10f64.powf(-0.95 + 0.1 * i as f64)))
        .collect();
    SweepDefinition::from_json_str(
        &format!(
            r#"{{"name": "c", "axes": {{"inertia": [1e-2], "mass": [{}], "velocity": [1, 2]}},
               "continuation": {{"axis": "mass"}}}}"#,
            m.join(", ")
        ),
        "c.json",
    )
    .unwrap()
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

#[test]
fn up_and_down_legs_disagree_on_the_hysteresis_interval() {
    let def = definition();
    let dir = tmp("legs");
    let calls = AtomicUsize::new(0);
    let counted = |p: &Params, s: &ClassifierSettings, seed| {
        calls.fetch_add(1, Ordering::Relaxed);
        Bautin.classify(p, s, seed)
    };
    let summary = Runner::new(&def, opts(&dir, 2))
        .classifier(&counted)
        .progress(|_: &_| {})
        .run()
        .unwrap();
    // Each line: 20 points up, 19 down (the top's down record is the up leg's).
    assert_eq!(calls.load(Ordering::Relaxed), 2 * (20 + 19));
    let points = read_points(&dir.join(POINTS_FILE)).unwrap();
    assert_eq!(points.len(), 40);
    for r in &points {
        let mu = (r.mass / 1e-2).log10();
        let expect = if mu > FOLD && mu < 0.0 {
            Class::Multistable
        } else if mu >= 0.0 {
            Class::Periodic
        } else {
            Class::FixedPoint
        };
        assert_eq!(r.class, expect, "μ = {mu}");
        if expect == Class::Multistable {
            // Up from the focus, down from the cycle.
            let (f, c) = (&r.attractors[0], &r.attractors[1]);
            assert_eq!((f.class, c.class), (Class::FixedPoint, Class::Periodic));
            assert_eq!(
                (f.starts.as_slice(), c.starts.as_slice()),
                (&[StartKind::Up][..], &[StartKind::Down][..])
            );
        }
    }
    assert_eq!(
        summary.counts.get(Class::Multistable),
        2 * 5,
        "μ = −0.45 … −0.05 on both lines"
    );
    // sweep.json holds the definition, continuation included, and reads back to it.
    let sf = read_sweep_file(&dir).unwrap();
    let again = SweepDefinition::from_json_str(&sf.definition.to_string(), "sweep.json").unwrap();
    assert_eq!(again.fingerprint(), def.fingerprint());
    assert_eq!(again.continuation, def.continuation);
    // The same file with one thread, and after a kill that left half the points.
    let one = tmp("one");
    Runner::new(&def, opts(&one, 1))
        .classifier(&Bautin)
        .progress(|_: &_| {})
        .run()
        .unwrap();
    let text = |d: &Path| {
        read_points(&d.join(POINTS_FILE))
            .unwrap()
            .iter()
            .map(|r| {
                serde_json::to_string(&PointResult {
                    wall_s: 0.0,
                    ..r.clone()
                })
                .unwrap()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(text(&dir), text(&one));
    let file = dir.join(POINTS_FILE);
    let all = fs::read_to_string(&file).unwrap();
    let half: Vec<&str> = all.lines().take(25).collect();
    fs::write(&file, half.join("\n") + "\n").unwrap();
    Runner::new(&def, opts(&dir, 2))
        .classifier(&Bautin)
        .progress(|_: &_| {})
        .run()
        .unwrap();
    assert_eq!(text(&dir), text(&one));
}

#[test]
fn a_continuation_is_not_refined_and_names_its_axis() {
    let base = r#"{"name": "x", "axes": {"inertia": [1e-2], "mass": [1e-3, 1e-2], "velocity": [1]}, "continuation": "#;
    for (c, says) in [
        (r#"{"axis": "time"}"#, "\"time\""),
        (r#"{}"#, "missing"),
        (r#"{"axis": "mass", "extra": 1}"#, "extra"),
    ] {
        let e = SweepDefinition::from_json_str(&format!("{base}{c}}}"), "x.json").unwrap_err();
        assert!(e.to_string().contains(says), "{c}: {e}");
    }
    let refined = r#"{"name": "x", "axes": {"inertia": [1e-3, 1e-2], "mass": [1e-3, 1e-2], "velocity": [1]},
        "refine": {"axes": ["inertia", "mass"], "levels": 1}, "continuation": {"axis": "mass"}}"#;
    let e = SweepDefinition::from_json_str(refined, "x.json").unwrap_err();
    assert!(e.to_string().contains("cannot be refined"), "{e}");
}
