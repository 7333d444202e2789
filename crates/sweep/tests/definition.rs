//! Sweep definitions: parsing, validation messages, points and fingerprints.

use std::path::Path;

use peel_sweep::{SweepDefinition, SweepError};

fn parse(text: &str) -> Result<SweepDefinition, SweepError> {
    SweepDefinition::from_json_str(text, "defs/test.json")
}

/// The field named by a definition error, and its one-line message.
fn field_error(text: &str) -> (String, String) {
    match parse(text) {
        Err(e @ SweepError::Field { .. }) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "one line: {msg}");
            assert!(msg.starts_with("defs/test.json: "), "names the file: {msg}");
            assert!(e.is_usage());
            let SweepError::Field { field, .. } = e else {
                unreachable!()
            };
            (field, msg)
        }
        other => panic!("expected a field error, got {other:?}"),
    }
}

const GOOD: &str = r#"{
  "name": "t",
  "axes": {
    "inertia": {"log": {"from": 1e-5, "to": 1e-2, "count": 4}},
    "mass": [0.1, 1e-3],
    "velocity": {"linear": {"from": 1, "to": 4, "count": 4}}
  }
}"#;

#[test]
fn good_definition_and_point_order() {
    let d = parse(GOOD).unwrap();
    assert_eq!(d.name, "t");
    assert_eq!(d.len(), 32);
    assert_eq!(d.default_output(), Path::new("results/t"));
    assert_eq!(d.classifier, peel_sweep::ClassifierSettings::default());
    let pts = d.points();
    assert_eq!(pts.len(), 32);
    // V outermost, then I, then m, each ascending.
    let triples: Vec<(f64, f64, f64)> = pts
        .iter()
        .map(|p| (p.velocity, p.inertia, p.mass))
        .collect();
    assert_eq!(triples[0], (1.0, 1e-5, 1e-3));
    assert_eq!(triples[1], (1.0, 1e-5, 0.1));
    assert_eq!(triples[2], (1.0, 1e-4, 1e-3));
    assert_eq!(triples[8], (2.0, 1e-5, 1e-3));
    assert_eq!(triples[31], (4.0, 1e-2, 0.1));
    let mut sorted = triples.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        sorted, triples,
        "points() is in the order of the final points.jsonl"
    );
    assert_eq!(d.points(), pts, "deterministic");
}

#[test]
fn generated_values_are_clean() {
    let d = parse(
        r#"{"name": "t", "axes": {"inertia": {"log": {"from": 1e-5, "to": 1e-2, "count": 7}},
            "mass": {"linear": {"from": 0.5, "to": 5, "count": 10}}, "velocity": [1]}}"#,
    )
    .unwrap();
    let i = d.axes.inertia.values();
    assert_eq!(i.len(), 7);
    assert_eq!(i[0], 1e-5);
    assert_eq!(i[2], 1e-4);
    assert_eq!(i[4], 1e-3);
    assert_eq!(i[6], 1e-2);
    assert_eq!(i[1], 3.16227766017e-5);
    let m = d.axes.mass.values();
    assert_eq!(m, vec![0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]);
}

#[test]
fn unknown_fields_are_named() {
    let (f, m) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": [1]}, "colour": 1}"#,
    );
    assert_eq!(f, "colour");
    assert!(m.contains("unknown field"), "{m}");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": [1], "k": [1]}}"#,
    );
    assert_eq!(f, "axes.k");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": {"log": {"from": 1, "to": 2, "count": 2, "base": 10}}, "mass": [1], "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.inertia.log.base");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": {"geometric": {}}, "mass": [1], "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.inertia.geometric");
    let (f, m) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": [1]}, "classifier": {"rtoll": 1e-6}}"#,
    );
    assert_eq!(f, "classifier.rtoll");
    assert!(m.contains("rtoll"), "{m}");
}

#[test]
fn wrong_types_are_named() {
    let (f, m) =
        field_error(r#"{"name": "t", "axes": {"inertia": "1e-3", "mass": [1], "velocity": [1]}}"#);
    assert_eq!(f, "axes.inertia");
    assert!(m.contains("a string"), "{m}");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1, "2"], "mass": [1], "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.inertia[1]");
    let (f, _) =
        field_error(r#"{"name": 5, "axes": {"inertia": [1], "mass": [1], "velocity": [1]}}"#);
    assert_eq!(f, "name");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": {"log": {"from": 1, "to": 2, "count": 2.5}}, "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.mass.log.count");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": [1]}, "classifier": {"rtol": "small"}}"#,
    );
    assert_eq!(f, "classifier.rtol");
    let (f, _) = field_error(r#"{"name": "t", "axes": [1, 2, 3]}"#);
    assert_eq!(f, "axes");
    let (f, _) = field_error(r#"[1]"#);
    assert_eq!(f, "(top level)");
}

#[test]
fn bad_values_are_named() {
    let (f, m) =
        field_error(r#"{"name": "t", "axes": {"inertia": [], "mass": [1], "velocity": [1]}}"#);
    assert_eq!(f, "axes.inertia");
    assert!(m.contains("empty"), "{m}");
    let (f, m) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1e-3, -1e-3], "mass": [1], "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.inertia[1]");
    assert!(m.contains("> 0"), "{m}");
    let (f, _) =
        field_error(r#"{"name": "t", "axes": {"inertia": [1], "mass": [0], "velocity": [1]}}"#);
    assert_eq!(f, "axes.mass[0]");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": {"linear": {"from": 1, "to": 4, "count": 0}}}}"#,
    );
    assert_eq!(f, "axes.velocity.linear.count");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1], "velocity": {"linear": {"from": -1, "to": 4, "count": 3}}}}"#,
    );
    assert_eq!(f, "axes.velocity.linear.from");
    let (f, _) = field_error(
        r#"{"name": "t", "axes": {"inertia": [1], "mass": [1, 2, 1], "velocity": [1]}}"#,
    );
    assert_eq!(f, "axes.mass[2]");
    let (f, _) = field_error(r#"{"name": "t", "axes": {"inertia": [1], "velocity": [1]}}"#);
    assert_eq!(f, "axes.mass");
    let (f, _) =
        field_error(r#"{"name": "../x", "axes": {"inertia": [1], "mass": [1], "velocity": [1]}}"#);
    assert_eq!(f, "name");
    let (f, _) = field_error(r#"{"axes": {"inertia": [1], "mass": [1], "velocity": [1]}}"#);
    assert_eq!(f, "name");
}

#[test]
fn non_finite_and_bad_json() {
    // JSON has no NaN or infinity; an out-of-range number is a syntax error with a position.
    match parse(r#"{"name": "t", "axes": {"inertia": [1e999], "mass": [1], "velocity": [1]}}"#) {
        Err(e @ SweepError::Syntax { .. }) => {
            assert!(e.is_usage());
            assert!(
                e.to_string()
                    .starts_with("defs/test.json: invalid JSON at line 1"),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(parse("{"), Err(SweepError::Syntax { .. })));
    let e = SweepDefinition::from_file("/nonexistent/sweep.json").unwrap_err();
    assert!(
        e.is_usage() && e.to_string().contains("/nonexistent/sweep.json"),
        "{e}"
    );
}

#[test]
fn fingerprint_is_stable_and_sensitive() {
    let a = parse(GOOD).unwrap();
    assert_eq!(a.fingerprint(), parse(GOOD).unwrap().fingerprint());
    assert_eq!(a.fingerprint().len(), 16);
    // Same points written differently, another name or output: same sweep.
    let b = parse(
        r#"{"name": "other", "output": "elsewhere", "classifier": {"rtol": 1e-8},
            "axes": {"inertia": [1e-2, 1e-3, 1e-4, 1e-5], "mass": [1e-3, 0.1], "velocity": [1, 2, 3, 4]}}"#,
    )
    .unwrap();
    assert_eq!(a.fingerprint(), b.fingerprint());
    assert_eq!(b.output.as_deref(), Some(Path::new("elsewhere")));
    // Other points, or other classifier settings: another sweep.
    let c = parse(&GOOD.replace("[0.1, 1e-3]", "[0.1, 2e-3]")).unwrap();
    assert_ne!(a.fingerprint(), c.fingerprint());
    let d = parse(&GOOD.replace(
        "\"name\": \"t\",",
        "\"name\": \"t\", \"classifier\": {\"rtol\": 1e-9},",
    ))
    .unwrap();
    assert_ne!(a.fingerprint(), d.fingerprint());
    // The canonical JSON sorts keys and has no whitespace.
    let cj = a.canonical_json();
    assert!(cj.starts_with(r#"{"axes":{"inertia":[0.00001,0.0001,0.001,0.01],"mass":[0.001,0.1],"velocity":[1.0,2.0,3.0,4.0]},"classifier":{"#), "{cj}");
}

#[test]
fn shipped_sweeps_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps");
    let fig5 = SweepDefinition::from_file(dir.join("paper-fig5.json")).unwrap();
    assert_eq!(fig5.len(), 64);
    assert_eq!(fig5.axes.inertia.values(), vec![1e-5, 1e-4, 1e-3, 1e-2]);
    assert_eq!(fig5.axes.mass.values(), vec![1e-4, 1e-3, 1e-2, 0.1]);
    assert_eq!(fig5.axes.velocity.values(), vec![1.0, 2.0, 3.0, 4.0]);
    let overnight = SweepDefinition::from_file(dir.join("overnight.json")).unwrap();
    let i = overnight.axes.inertia.values();
    let m = overnight.axes.mass.values();
    assert_eq!((i[0], *i.last().unwrap()), (1e-5, 1e-1));
    assert_eq!((m[0], *m.last().unwrap()), (1e-4, 0.3));
    assert_eq!(
        overnight.axes.velocity.values(),
        vec![0.5, 1.0, 2.0, 3.0, 4.0, 4.5, 5.0]
    );
    // Half-decade steps in I (0.497 decade in m) refined 3 levels: 1/16 decade (0.062).
    let refine = overnight.refine.as_ref().expect("overnight is refined");
    let finest = |v: &[f64]| (v[1] / v[0]).log10() / (1u32 << refine.levels) as f64;
    assert!((finest(&i) - 1.0 / 16.0).abs() < 1e-12, "{}", finest(&i));
    assert!((finest(&m) - 1.0 / 16.0).abs() < 0.001, "{}", finest(&m));
    let example = SweepDefinition::from_file(dir.join("refine-example.json")).unwrap();
    assert_eq!(example.refine.as_ref().map(|r| r.levels), Some(1));
    let quick = SweepDefinition::from_file(dir.join("quick.json")).unwrap();
    assert!((4..=6).contains(&quick.len()));
    let (lo, hi) = peel_model::unstable_window();
    let pts = quick.points();
    assert!(pts.iter().all(|p| p.mass >= 1e-2 && p.inertia >= 1e-3));
    assert!(pts.iter().any(|p| p.velocity == 1.0) && pts.iter().any(|p| p.velocity == 4.0));
    assert!(
        pts.iter().any(|p| p.velocity < lo || p.velocity > hi),
        "a stable point"
    );
}

/// The repository's root, where `results/` and `sweeps/` are.
fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Every committed results directory's recorded definition reads back with the fingerprint it
/// was stored with. The Rosenbrock ones leave `integrator` out, so this fails if a recorded
/// definition took the classifier's default (the NDF) for a missing key.
#[test]
fn committed_definitions_keep_their_fingerprints() {
    let mut seen = 0;
    for entry in std::fs::read_dir(root().join("results")).unwrap() {
        let dir = entry.unwrap().path();
        if !dir.join("sweep.json").exists() {
            continue;
        }
        let sf = peel_sweep::store::read_sweep_file(&dir).unwrap();
        let def = SweepDefinition::from_recorded(&sf.definition, dir.join("sweep.json")).unwrap();
        assert_eq!(def.fingerprint(), sf.fingerprint, "{}", dir.display());
        seen += 1;
    }
    assert!(seen >= 5, "{seen} committed results directories");
}

/// A sweep file and the committed results directory of the same name hold the same sweep, so
/// that `peel sweep sweeps/<name>.json` resumes the committed results instead of refusing them.
#[test]
fn sweep_files_match_their_committed_results() {
    let mut seen = Vec::new();
    for entry in std::fs::read_dir(root().join("sweeps")).unwrap() {
        let file = entry.unwrap().path();
        let def = SweepDefinition::from_file(&file).unwrap();
        let dir = root().join(def.default_output());
        if !dir.join("sweep.json").exists() {
            continue;
        }
        let sf = peel_sweep::store::read_sweep_file(&dir).unwrap();
        assert_eq!(
            def.fingerprint(),
            sf.fingerprint,
            "{} against {}",
            file.display(),
            dir.display()
        );
        seen.push(file);
    }
    assert!(seen.len() >= 4, "{seen:?}");
}
