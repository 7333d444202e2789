//! What the CLI tests share: the built binary, scratch directories and reading
//! `points.jsonl` with the timing field aside.

// Each test crate uses its own subset of these.
#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

pub const PEEL: &str = env!("CARGO_BIN_EXE_peel");

/// A fresh, empty `target/tmp/<group>/<name>`.
pub fn tmp_dir(group: &str, name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// `peel ARGS` with no standard input and no Slurm array variables (a test run inside a
/// Slurm job must not pick a shard from its environment).
pub fn cmd(args: &[&str]) -> Command {
    let mut c = Command::new(PEEL);
    c.args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .stdin(Stdio::null());
    c
}

/// `peel ARGS` started in the background, stdout discarded, stderr kept for the message of
/// a failure.
pub fn spawn(args: &[&str]) -> std::process::Child {
    cmd(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start peel")
}

pub fn peel(args: &[&str]) -> Output {
    cmd(args).output().expect("run peel")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Writes `dir/name` and returns its path as a string (for the command line).
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// The lines of a points file with `wall_s` zeroed: what must not depend on the run.
pub fn lines_without_timing(path: &Path) -> Vec<String> {
    fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v["wall_s"] = serde_json::json!(0.0);
            v.to_string()
        })
        .collect()
}
