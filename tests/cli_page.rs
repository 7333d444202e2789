//! The commands of `phase-diagram.html` reproduce their points: a small sweep with the real
//! classifier and a non-default setting, the page's command of every point run through `sh`
//! (with this build as `peel`), and its result compared with the point's record.

use std::fs;
use std::path::Path;
use std::process::Command;

mod common;
use common::{peel, stderr, write, PEEL};

/// Two cheap points inside the Hopf window (periodic) and two outside (fixed points).
const DEF: &str = r#"{"name": "page", "axes": {
    "inertia": [1e-2], "mass": [0.1, 0.3], "velocity": [4, 6]},
  "classifier": {"fixed_point_tol": 2e-6}}"#;

#[test]
fn page_commands_classify_their_points_again() {
    let dir = common::tmp_dir("cli-page", "commands");
    let def = write(&dir, "page.json", DEF);
    let out = dir.join("out");
    let o = peel(&["sweep", &def, "--out", out.to_str().unwrap(), "-q"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = fs::read_to_string(out.join("phase-diagram.html")).unwrap();
    let data = peel_figures::diagram::page_data(&html).expect("the page's data");
    let records: Vec<serde_json::Value> = fs::read_to_string(out.join("points.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let commands = data["commands"].as_array().unwrap();
    assert_eq!(commands.len(), records.len());
    let bin = Path::new(PEEL).parent().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    for (cmd, want) in commands.iter().zip(&records) {
        let cmd = cmd.as_str().unwrap();
        assert!(cmd.contains("--settings /dev/stdin"), "{cmd}");
        let o = Command::new("sh")
            .arg("-c")
            .arg(format!("{cmd} --json"))
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(o.status.success(), "{cmd}: {}", stderr(&o));
        let got: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for k in [
            "inertia",
            "mass",
            "velocity",
            "class",
            "exponents",
            "period",
            "settings",
        ] {
            assert_eq!(got[k], want[k], "{cmd}: {k}");
        }
    }
}
