//! The results directory under stress, through the built binary: a full disk (a real,
//! tiny tmpfs). The sweeps use the fake classifier (`--fake-classify-ms`), identical in
//! every run.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{lines_without_timing, peel, stderr, write};

/// 32 points.
const TINY: &str = r#"{"name": "tiny", "axes": {"inertia": [1e-5, 1e-4, 1e-3, 1e-2],
    "mass": [1e-4, 1e-3, 1e-2, 0.1], "velocity": [1, 4]}}"#;

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("cli-store", name)
}

fn sweep(def: &str, out: &Path) -> std::process::Output {
    peel(&[
        "sweep",
        def,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
        "-q",
        "--fake-classify-ms",
        "0",
    ])
}

/// A tmpfs mounted for the life of the value.
struct Tmpfs(PathBuf);

impl Tmpfs {
    /// Mounts a tmpfs of `kib` KiB at `dir`, or says why it cannot.
    fn mount(dir: &Path, kib: u32) -> Result<Tmpfs, String> {
        fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(dir)
            .output()
            .map_err(|e| format!("cannot run mount: {e}"))?;
        if !o.status.success() {
            return Err(String::from_utf8_lossy(&o.stderr).trim().to_string());
        }
        Ok(Tmpfs(dir.to_path_buf()))
    }

    fn resize(&self, kib: u32) {
        let o = Command::new("mount")
            .args(["-o", &format!("remount,size={kib}k")])
            .arg(&self.0)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// The names in `dir` that look like temporary files.
fn temporaries(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .filter(|n| n.contains(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn a_full_disk_is_reported_once_leaves_no_temporary_file_and_resumes() {
    let dir = tmp("full-disk");
    let def = write(&dir, "tiny.json", TINY);
    let reference = dir.join("reference");
    assert_eq!(sweep(&def, &reference).status.code(), Some(0));
    let reference = lines_without_timing(&reference.join("points.jsonl"));

    let probe = match Tmpfs::mount(&dir.join("probe"), 64) {
        Ok(m) => m,
        Err(why) => {
            eprintln!("skipping the full-disk test: cannot mount a tmpfs ({why})");
            return;
        }
    };
    drop(probe);
    // From too small for a few records to too small for the sorted copy of all of them:
    // both the appends and the final rewrite meet the full disk at some size.
    let mut failed_at = Vec::new();
    for kib in (8..=60).step_by(4) {
        let mount = Tmpfs::mount(&dir.join(format!("disk-{kib}k")), kib).unwrap();
        let out = mount.0.join("out");
        let o = sweep(&def, &out);
        if o.status.success() {
            continue;
        }
        let err = stderr(&o);
        let said: Vec<&str> = err.lines().filter(|l| l.starts_with("peel: ")).collect();
        assert_eq!(o.status.code(), Some(1), "{kib} KiB: {err}");
        assert_eq!(said.len(), 1, "{kib} KiB: one error line: {err}");
        assert_eq!(
            said[0].matches("No space left on device").count(),
            1,
            "{kib} KiB: the OS message once: {}",
            said[0]
        );
        assert_eq!(temporaries(&out), Vec::<String>::new(), "{kib} KiB");
        // Only whole records: a half-written one was cut off.
        let done = match fs::read_to_string(out.join("points.jsonl")) {
            Ok(t) => {
                assert!(t.is_empty() || t.ends_with('\n'), "{kib} KiB: a torn line");
                t.lines().count()
            }
            Err(_) => 0,
        };
        failed_at.push(said[0].to_string());

        mount.resize(4096);
        let o = sweep(&def, &out);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{kib} KiB, rerun: {err}");
        if done > 0 {
            assert!(
                err.contains(&format!("resuming, {done} of 32 points already done")),
                "{kib} KiB, rerun: {err}"
            );
        }
        assert_eq!(lines_without_timing(&out.join("points.jsonl")), reference);
    }
    assert!(
        failed_at.iter().any(|m| m.contains("cannot append to")),
        "some size fails while appending: {failed_at:#?}"
    );
    assert!(
        failed_at.iter().any(|m| m.contains(".tmp")),
        "some size fails while writing a temporary file: {failed_at:#?}"
    );
}
