//! A continuation sweep (`"continuation": {"axis": "mass"}`) through `peel sweep`: each
//! point's record shows the seeds its legs started from, and they are its neighbours' final
//! states (the lower one's on the up leg, the upper one's on the down leg). Once with the
//! hidden synthetic classifier, whose final state is the point itself, so the seeds name
//! the neighbours exactly; once with the tape model's classifier on stable points (V = 6,
//! above the Hopf window, cheap), whose final states are the classifier's own.

use std::fs;
use std::path::Path;

mod common;
use common::{peel, stderr, write};

fn records(dir: &Path) -> Vec<serde_json::Value> {
    fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn state(v: &serde_json::Value) -> Option<Vec<f64>> {
    v.as_array()
        .map(|a| a.iter().map(|x| x.as_f64().unwrap()).collect())
}

const MASSES: [f64; 4] = [1e-3, 3e-3, 1e-2, 3e-2];

fn definition(velocity: f64) -> String {
    format!(
        r#"{{"name": "line", "axes": {{"inertia": [1e-2], "mass": [1e-3, 3e-3, 1e-2, 3e-2],
            "velocity": [{velocity}]}}, "continuation": {{"axis": "mass"}},
            "classifier": {{"lyap_max_s": 200}}}}"#
    )
}

#[test]
fn each_point_is_seeded_by_its_neighbours_on_both_legs() {
    let dir = common::tmp_dir("cli-continuation", "synthetic");
    let def = write(&dir, "line.json", &definition(2.0));
    let out = dir.join("out");
    let o = peel(&[
        "sweep",
        &def,
        "--out",
        out.to_str().unwrap(),
        "--fake-classify-ms",
        "0",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rs = records(&out);
    assert_eq!(rs.len(), MASSES.len());
    for (i, r) in rs.iter().enumerate() {
        assert_eq!(r["mass"].as_f64().unwrap(), MASSES[i]);
        let neighbour = |j: usize| Some(vec![1e-2, MASSES[j], 2.0, 0.0]);
        let up = state(&r["seeds"]["up"]);
        let down = state(&r["seeds"]["down"]);
        assert_eq!(up, if i > 0 { neighbour(i - 1) } else { None }, "point {i}");
        let top = MASSES.len() - 1;
        assert_eq!(
            down,
            if i < top { neighbour(i + 1) } else { None },
            "point {i}"
        );
    }
    // The line's ends have one seed each; the records say so, not a missing key only.
    assert!(rs[0]["seeds"]["up"].is_null() && rs[3]["seeds"]["down"].is_null());
}

#[test]
fn the_tape_models_classifier_is_seeded_too() {
    let dir = common::tmp_dir("cli-continuation", "tape");
    let def = write(&dir, "line.json", &definition(6.0));
    let out = dir.join("out");
    let o = peel(&[
        "sweep",
        &def,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rs = records(&out);
    assert_eq!(rs.len(), MASSES.len());
    for (i, r) in rs.iter().enumerate() {
        assert_eq!(r["class"], "fixed_point", "point {i}: {r}");
        let up = state(&r["seeds"]["up"]);
        if i == 0 {
            assert_eq!(up, None);
        } else {
            // The up leg's seed is the lower neighbour's final state, bit for bit.
            assert_eq!(up, state(&rs[i - 1]["final_state"]), "point {i}");
            assert!(up.is_some(), "point {i} has a seed");
        }
        let starts: Vec<&str> = r["attractors"][0]["starts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap())
            .collect();
        // The seed ran as a start (named by its leg) beside the settings' starts.
        if i > 0 {
            assert!(starts.contains(&"up"), "point {i}: {starts:?}");
        }
        if i + 1 < rs.len() {
            assert!(starts.contains(&"down"), "point {i}: {starts:?}");
        }
    }
}
