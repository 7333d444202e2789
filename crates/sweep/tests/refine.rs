//! Refined sweeps against a classifier with a known boundary: a circle in the
//! (log10 I, log10 m) plane. The points the refinement should evaluate are computed here
//! independently, by brute force on the finest lattice (positions as integers, classes
//! from the circle's equation), and compared with what the runner evaluated.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use peel_model::Params;
use peel_sweep::refine::{same_region, Known, Plan, Stop};
use peel_sweep::runner::failed_record;
use peel_sweep::store::{read_points, read_sweep_file, POINTS_FILE};
use peel_sweep::testing::{ignoring_seed, Circle};
use peel_sweep::Classifier;
use peel_sweep::{
    Attractor, Class, ClassifierSettings, ClassifyError, PointResult, Progress, RunOptions, Runner,
    SweepDefinition, SweepSummary,
};

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-refine")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

/// The coarse grid: I from 1e-5 to 1e-1 and m from 1e-4 to 1 by decades (5 × 5), at V = 1
/// (inside the Hopf window) and V = 6 (outside: a fixed point everywhere).
const LEVELS: u32 = 4;
const FINE: i64 = 1 << LEVELS;
const LOG_I0: f64 = -5.0;
const LOG_M0: f64 = -4.0;
const COARSE: i64 = 5;

fn definition(extra: &str) -> SweepDefinition {
    let text = format!(
        r#"{{"name": "circle", "axes": {{
            "inertia": {{"log": {{"from": 1e-5, "to": 1e-1, "count": 5}}}},
            "mass": {{"log": {{"from": 1e-4, "to": 1, "count": 5}}}},
            "velocity": [1, 6]}},
          "refine": {{"axes": ["inertia", "mass"], "levels": {LEVELS}{extra}}}}}"#
    );
    SweepDefinition::from_json_str(&text, "circle.json").unwrap()
}

/// The circle: centre (log10 I, log10 m) = (-3.1, -1.9), radius 1.35 decades. No node of the
/// finest lattice lies within 2e-4 decades of it (checked below), far beyond the rounding of
/// the coordinates to 12 digits.
const CENTRE: (f64, f64) = (-3.1, -1.9);
const RADIUS: f64 = 1.35;

fn inside_log(li: f64, lm: f64) -> bool {
    (li - CENTRE.0).powi(2) + (lm - CENTRE.1).powi(2) < RADIUS * RADIUS
}

/// A result of `class` at `p`: the runner's record of a failed point, with the class put in.
fn result(p: &Params, class: Class) -> PointResult {
    let note = ClassifyError::Synthetic {
        note: "test".into(),
    };
    PointResult {
        class,
        error: None,
        ..failed_record(p, &ClassifierSettings::default(), note)
    }
}

/// The classifier of the test: a fixed point at V = 6, chaotic inside the circle at V = 1,
/// periodic outside.
const CIRCLE: Circle = Circle {
    log_inertia: CENTRE.0,
    log_mass: CENTRE.1,
    radius: RADIUS,
    fixed_above: 5.0,
};

fn circle(p: &Params) -> PointResult {
    CIRCLE.classify(p, &ClassifierSettings::default(), None)
}

fn opts(dir: &Path, threads: usize) -> RunOptions {
    RunOptions {
        threads,
        ..RunOptions::new(dir)
    }
}

fn run(def: &SweepDefinition, dir: &Path, threads: usize) -> SweepSummary {
    Runner::new(def, opts(dir, threads))
        .classifier(&ignoring_seed(circle))
        .progress(|_: &Progress<'_>| {})
        .run()
        .unwrap()
}

/// A record's position on the finest lattice, `(a along I, b along m)`, read off its
/// coordinates (which must lie on the lattice to 1e-9 of a step).
fn position(r: &PointResult) -> (i64, i64) {
    let on = |log: f64, origin: f64| {
        let x = (log - origin) * FINE as f64;
        let k = x.round();
        assert!((x - k).abs() < 1e-9, "{log} is not on the lattice");
        k as i64
    };
    (on(r.inertia.log10(), LOG_I0), on(r.mass.log10(), LOG_M0))
}

/// The inside of the circle at a lattice position.
fn inside_at(a: i64, b: i64) -> bool {
    inside_log(
        LOG_I0 + a as f64 / FINE as f64,
        LOG_M0 + b as f64 / FINE as f64,
    )
}

/// The points the refinement must evaluate at V = 1, by recursive descent on the finest
/// lattice: every corner of every cell reached, a cell reached when its parent is and the
/// parent's corners are on both sides of the circle (and the parent is above the finest
/// level). Written from the rule, not from the implementation's frontier of levels.
fn brute_force() -> BTreeSet<(i64, i64)> {
    fn visit(a: i64, b: i64, s: i64, out: &mut BTreeSet<(i64, i64)>) {
        let corners = [(a, b), (a, b + s), (a + s, b), (a + s, b + s)];
        out.extend(corners);
        let sides: BTreeSet<bool> = corners.iter().map(|&(x, y)| inside_at(x, y)).collect();
        if s > 1 && sides.len() > 1 {
            let h = s / 2;
            for (da, db) in [(0, 0), (0, h), (h, 0), (h, h)] {
                visit(a + da, b + db, h, out);
            }
        }
    }
    let mut out = BTreeSet::new();
    for i in 0..COARSE - 1 {
        for j in 0..COARSE - 1 {
            visit(i * FINE, j * FINE, FINE, &mut out);
        }
    }
    out
}

#[test]
fn the_lattice_keeps_clear_of_the_boundary() {
    let n = (COARSE - 1) * FINE;
    let closest = (0..=n)
        .flat_map(|a| (0..=n).map(move |b| (a, b)))
        .map(|(a, b)| {
            let (li, lm) = (
                LOG_I0 + a as f64 / FINE as f64,
                LOG_M0 + b as f64 / FINE as f64,
            );
            ((li - CENTRE.0).hypot(lm - CENTRE.1) - RADIUS).abs()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(closest > 2e-4, "{closest}");
}

#[test]
fn refinement_finds_the_circle_to_the_finest_spacing() {
    let def = definition("");
    let dir = tmp("circle");
    let summary = run(&def, &dir, 2);
    let points = read_points(&dir.join(POINTS_FILE)).unwrap();
    let at = |v: f64| -> BTreeSet<(i64, i64)> {
        points
            .iter()
            .filter(|r| r.velocity == v)
            .map(position)
            .collect()
    };
    // Outside the window every corner agrees: the coarse grid alone.
    let coarse: BTreeSet<(i64, i64)> = (0..COARSE)
        .flat_map(|i| (0..COARSE).map(move |j| (i * FINE, j * FINE)))
        .collect();
    assert_eq!(at(6.0), coarse);
    let expected = brute_force();
    let found = at(1.0);
    assert_eq!(found, expected, "the points evaluated at V = 1");
    assert_eq!(expected.len(), 647, "the count docs/sweeps.md quotes");
    assert_eq!(points.len(), expected.len() + coarse.len());

    // Every finest cell that the circle crosses has its four corners evaluated: the
    // boundary is located to 1/16 decade all the way round.
    let mut crossed = 0;
    for a in 0..(COARSE - 1) * FINE {
        for b in 0..(COARSE - 1) * FINE {
            let corners = [(a, b), (a, b + 1), (a + 1, b), (a + 1, b + 1)];
            let sides: BTreeSet<bool> = corners.iter().map(|&(x, y)| inside_at(x, y)).collect();
            if sides.len() > 1 {
                crossed += 1;
                for c in corners {
                    assert!(
                        found.contains(&c),
                        "corner {c:?} of crossed cell ({a}, {b})"
                    );
                }
            }
        }
    }
    // A circle of radius 1.35 decades crosses about 2π·1.35·16·(4/π) ≈ 173 cells of 1/16
    // decade (the perimeter over the spacing, times the mean of |cos| + |sin|).
    assert!((150..200).contains(&crossed), "{crossed}");
    assert_eq!(crossed, 172, "the count docs/sweeps.md quotes");

    // The summary counts per level, against a full 65 × 65 grid per V.
    let r = summary.refine.expect("a refined summary");
    assert_eq!(r.points_per_level.iter().sum::<usize>(), points.len());
    assert_eq!(
        r.points_per_level,
        [50, 46, 80, 160, 336],
        "as docs/sweeps.md quotes"
    );
    assert_eq!(r.points_per_level.len(), LEVELS as usize + 1);
    assert_eq!(r.stop, Stop::Finest);
    assert_eq!(r.full_grid_points, 2 * 65 * 65);
    let saved = points.len() as f64 / r.full_grid_points as f64;
    assert!((saved - r.fraction_of_full_grid).abs() < 1e-12);
    println!(
        "refine: {} points ({:?} per level) against {} of a full grid at 1/16 decade ({:.1}%); \
         {crossed} finest cells on the circle",
        points.len(),
        r.points_per_level,
        r.full_grid_points,
        100.0 * saved
    );
    let written: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written["refine"]["stop"], "finest");
    assert_eq!(written["refine"]["points_per_level"][0], 50);
}

#[test]
fn one_and_two_threads_evaluate_the_same_points() {
    let def = definition("");
    let (one, two) = (tmp("threads-1"), tmp("threads-2"));
    run(&def, &one, 1);
    run(&def, &two, 2);
    let read = |d: &Path| -> Vec<PointResult> {
        read_points(&d.join(POINTS_FILE))
            .unwrap()
            .iter()
            .map(PointResult::without_timing)
            .collect()
    };
    assert_eq!(read(&one), read(&two));
}

#[test]
fn a_rerun_of_a_finished_refinement_computes_nothing() {
    let def = definition("");
    let dir = tmp("rerun");
    let first = run(&def, &dir, 2);
    let again = run(&def, &dir, 2);
    assert_eq!(again.computed, 0);
    assert_eq!(again.resumed, first.points);
    assert_eq!(again.refine, first.refine);
}

#[test]
fn max_points_keeps_whole_levels() {
    let full_dir = tmp("max-full");
    let full = run(&definition(""), &full_dir, 2).refine.unwrap();
    let upto2: usize = full.points_per_level[..3].iter().sum();
    // One point short of level 3: the refinement stops after level 2.
    let max = upto2 + full.points_per_level[3] - 1;
    let dir = tmp("max");
    let def = definition(&format!(", \"max_points\": {max}"));
    let r = run(&def, &dir, 2).refine.unwrap();
    assert_eq!(r.stop, Stop::MaxPoints);
    assert_eq!(r.points_per_level, full.points_per_level[..3].to_vec());
    assert_eq!(r.refused, full.points_per_level[3]);
    assert_eq!(read_points(&dir.join(POINTS_FILE)).unwrap().len(), upto2);
}

#[test]
fn undecided_and_failed_corners_split_their_cells() {
    // Everything periodic but the centre of the 5 × 5 grid, at (I, m) = (1e-3, 1e-2): the
    // four cells around it split at level 1, adding their 4 centres and the midpoints of
    // the 12 edges of the 2 × 2 block.
    for odd in [Class::Undecided, Class::Failed] {
        let def = definition("");
        let dir = tmp(&format!("split-{odd}"));
        let f = |p: &Params| {
            let centre =
                (p.inertia.log10() + 3.0).abs() < 1e-9 && (p.mass.log10() + 2.0).abs() < 1e-9;
            result(
                p,
                if centre && p.velocity < 5.0 {
                    odd
                } else {
                    Class::Periodic
                },
            )
        };
        let s = Runner::new(&def, opts(&dir, 2))
            .classifier(&ignoring_seed(f))
            .progress(|_: &Progress<'_>| {})
            .run()
            .unwrap();
        let r = s.refine.unwrap();
        assert_eq!(r.points_per_level[1], 16, "{odd}: {:?}", r.points_per_level);
        // Further down, only the 4 cells that have the point as a corner split each level.
        assert_eq!(r.points_per_level[2..], [16, 16, 16], "{odd}");
    }
}

#[test]
fn same_region_needs_a_verdict() {
    let p = Params::new(1e-3, 1e-2, 1.0).unwrap();
    let r = |c| result(&p, c);
    assert!(same_region(&r(Class::Periodic), &r(Class::Periodic)));
    assert!(!same_region(&r(Class::Periodic), &r(Class::Chaotic)));
    for odd in [Class::Undecided, Class::Failed] {
        assert!(!same_region(&r(odd), &r(odd)), "{odd}");
        assert!(!same_region(&r(Class::Periodic), &r(odd)), "{odd}");
    }
}

/// Two multistable points lie in one region when the same classes coexist at both.
#[test]
fn multistable_corners_agree_when_the_same_classes_coexist() {
    let p = Params::new(1e-3, 1e-2, 1.0).unwrap();
    let with = |classes: &[Class]| {
        let mut r = result(&p, Class::Multistable);
        r.attractors = classes.iter().map(|&c| Attractor::of_class(c)).collect();
        r
    };
    let (pc, pp) = (
        with(&[Class::Periodic, Class::Chaotic]),
        with(&[Class::Chaotic, Class::Periodic]),
    );
    assert!(same_region(&pc, &pp), "the order found does not matter");
    assert!(!same_region(
        &pc,
        &with(&[Class::Periodic, Class::LongPeriodic])
    ));
    assert!(!same_region(&pc, &result(&p, Class::Periodic)));
}

#[test]
fn refine_objects_are_checked() {
    let base = r#"{"name": "x", "axes": {"inertia": [1e-3, 1e-2], "mass": [1e-3, 1e-2],
        "velocity": [1]}, "refine": "#;
    for (refine, field, says) in [
        (
            r#"{"axes": ["inertia"], "levels": 2}"#,
            "refine.axes",
            "I–m plane",
        ),
        (
            r#"{"axes": ["inertia", "velocity"], "levels": 2}"#,
            "refine.axes",
            "I–m plane",
        ),
        (
            r#"{"axes": ["inertia", "mass"]}"#,
            "refine.levels",
            "missing",
        ),
        (
            r#"{"axes": ["inertia", "mass"], "levels": 11}"#,
            "refine.levels",
            "0 to 10",
        ),
        (
            r#"{"axes": ["inertia", "mass"], "levels": -1}"#,
            "refine.levels",
            "0 to 10",
        ),
        (
            r#"{"axes": ["inertia", "mass"], "levels": 2, "max_points": 3}"#,
            "refine.max_points",
            "fewer than the 4",
        ),
        (
            r#"{"axes": ["inertia", "mass"], "levels": 2, "split": 1}"#,
            "refine.split",
            "unknown field",
        ),
    ] {
        let e = SweepDefinition::from_json_str(&format!("{base}{refine}}}"), "r.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("`{field}`")) && e.contains(says),
            "{refine}: {e}"
        );
    }
    let refine = r#""refine": {"axes": ["mass", "inertia"], "levels": 2}}"#;
    for (inertia, field, says) in [
        ("[1e-3]", "axes.inertia", "two values"),
        ("[1e-3, 1.000000001e-3]", "axes.inertia", "too close"),
    ] {
        let text = format!(
            r#"{{"name": "x", "axes": {{"inertia": {inertia}, "mass": [1e-3, 1e-2],
                "velocity": [1]}}, {refine}"#
        );
        let e = SweepDefinition::from_json_str(&text, "r.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("`{field}`")) && e.contains(says),
            "{inertia}: {e}"
        );
    }
}

#[test]
fn refinement_changes_the_fingerprint_and_a_grid_keeps_its_own() {
    let refined = definition("");
    let grid = SweepDefinition::from_json_str(
        r#"{"name": "circle", "axes": {
            "inertia": {"log": {"from": 1e-5, "to": 1e-1, "count": 5}},
            "mass": {"log": {"from": 1e-4, "to": 1, "count": 5}},
            "velocity": [1, 6]}}"#,
        "grid.json",
    )
    .unwrap();
    assert_ne!(refined.fingerprint(), grid.fingerprint());
    assert_eq!(refined.points(), grid.points(), "level 0 is the grid");
    // A grid recorded by an older peel still carries the fingerprint its definition gives:
    // the fixture is the sweep.json of the Rodas4 paper grid from three starts (committed as
    // results/paper-fig5 until the NDF became the default), which leaves `integrator` out,
    // so a change of the fingerprint or of how a recorded definition is read shows here.
    let dir = fixtures().join("paper-fig5");
    let sf = read_sweep_file(&dir).unwrap();
    let def = SweepDefinition::from_recorded(&sf.definition, "sweep.json").unwrap();
    assert_eq!(def.fingerprint(), sf.fingerprint);
}

/// The repository's test fixtures: small files cut from the committed results.
fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

/// The committed refined example against its definition, from a fixture cut from
/// results/refine-example: its sweep.json and summary.json as they are, and each point's
/// class (`jq -r '[.inertia, .mass, .velocity, .class] | @tsv'
/// results/refine-example/points.jsonl > tests/fixtures/refine-example/classes.tsv`), which
/// is all a plan reads of a point outside the multistable class.
#[test]
fn the_committed_example_is_its_definition_refined() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let def = SweepDefinition::from_file(root.join("sweeps/refine-example.json")).unwrap();
    let dir = fixtures().join("refine-example");
    assert_eq!(
        read_sweep_file(&dir).unwrap().fingerprint,
        def.fingerprint()
    );
    let points: Vec<PointResult> = fs::read_to_string(dir.join("classes.tsv"))
        .unwrap()
        .lines()
        .map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            let x = |i: usize| f[i].parse::<f64>().unwrap();
            let class: Class = serde_json::from_value(serde_json::json!(f[3])).unwrap();
            assert_ne!(class, Class::Multistable, "{line}: needs its attractors");
            result(&Params::new(x(0), x(1), x(2)).unwrap(), class)
        })
        .collect();
    assert_eq!(points.len(), 25);
    // The levels planned again from the committed results are the ones they hold.
    let plan = Plan::new(&def, &points.iter().cloned().collect::<Known>());
    assert_eq!(plan.stop, Stop::Finest);
    assert_eq!(
        plan.levels.iter().map(Vec::len).collect::<Vec<_>>(),
        [9, 16]
    );
    assert_eq!(plan.len(), points.len());
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["refine"]["points_per_level"],
        serde_json::json!([9, 16])
    );
    assert_eq!(summary["refine"]["full_grid_points"], 25);
}
