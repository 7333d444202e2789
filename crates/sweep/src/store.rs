//! The results directory of a sweep: what is in it, how it is read back and how it is
//! written so that a killed run loses only the points in flight.
//!
//! # The files
//!
//! - `sweep.json` ([`SweepFile`]): the definition and its fingerprint, written when the
//!   sweep starts. Several shards may start at once in one directory, so it is created
//!   atomically (a temporary file hard-linked into place) and an identical existing one is
//!   accepted; one with another fingerprint is refused ([`SweepError::Changed`]).
//! - `points.jsonl` (or a shard's `points.<I>.jsonl`): one [`PointResult`] per line. While a
//!   run goes on, lines are appended in the order the points finish, each with one `write`,
//!   so a killed run loses only the points in flight. At the end the file is rewritten
//!   ([`write_sorted_points`]: temporary file + rename) sorted by (velocity, inertia, mass):
//!   the same bytes whatever the thread count or completion order, `wall_s` aside.
//! - `summary.json` ([`SweepSummary`]), written by [`write_summary`].
//!
//! # Resume
//!
//! The records already in a points file are matched to the sweep's points on
//! (inertia, mass, velocity) bit for bit, so a rerun skips them. A torn last line (a run
//! killed while writing it) is cut off and its point recomputed; an unreadable line before
//! the last is an error ([`SweepError::Corrupt`]), since it cannot be the trace of a kill.
//!
//! Each points file has one writer at a time: a run (or a merge) holds the lock
//! `<points file>.lock` while it writes (see the crate's `lock` module, which says who holds
//! it when a second writer is refused).
//!
//! Rewrites go through a temporary file and a rename, so a reader sees the old file or the
//! new one, never half of either.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use peel_model::Params;
use serde::{Deserialize, Serialize};

use crate::fields::{one_line, read_text};
use crate::jsonl::{self, write_atomic, write_new_file, Appender};
use crate::key::PointKey;
use crate::{PointResult, SweepDefinition, SweepError, SweepSummary};

/// File names inside an output directory.
pub const POINTS_FILE: &str = "points.jsonl";
pub const SWEEP_FILE: &str = "sweep.json";
pub const SUMMARY_FILE: &str = "summary.json";

/// What `sweep.json` holds.
#[derive(Debug, Serialize, Deserialize)]
pub struct SweepFile {
    pub fingerprint: String,
    pub version: String,
    pub definition: serde_json::Value,
}

/// Reads `sweep.json` of an output directory.
pub fn read_sweep_file(dir: &Path) -> Result<SweepFile, SweepError> {
    read_json_file(dir.join(SWEEP_FILE))
}

/// A whole JSON file as `T`: a missing file is `Read`, bad JSON `Corrupt` with its line.
pub(crate) fn read_json_file<T: serde::de::DeserializeOwned>(
    path: PathBuf,
) -> Result<T, SweepError> {
    let text = read_text(&path)?;
    serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
        path,
        line: e.line(),
        message: one_line(&e.to_string()),
    })
}

/// Whether `dir` holds the results of a sweep (and not, say, a working directory given as
/// `--out` by mistake, which must never be moved aside).
pub(crate) fn is_results_dir(dir: &Path) -> bool {
    dir.join(SWEEP_FILE).exists() || dir.join(POINTS_FILE).exists()
}

/// `sweep.json` of `dir` has `fingerprint`: [`SweepError::Changed`] if it has another one,
/// [`SweepError::Unidentified`] if it cannot be read.
fn check_sweep_file(dir: &Path, fingerprint: &str) -> Result<(), SweepError> {
    match read_sweep_file(dir) {
        Ok(sf) if sf.fingerprint == fingerprint => Ok(()),
        Ok(sf) => Err(SweepError::Changed {
            dir: dir.to_path_buf(),
            found: sf.fingerprint,
            expected: fingerprint.to_string(),
        }),
        Err(e) => Err(SweepError::Unidentified {
            dir: dir.to_path_buf(),
            reason: e.to_string(),
        }),
    }
}

/// Checks that a run of the sweep with `fingerprint` may write `points_name` into `dir`
/// (which need not exist): `dir` is a directory, and its `sweep.json`, if any, is this
/// sweep's; points without a `sweep.json` cannot be told apart, so they are refused.
pub(crate) fn check_out_dir(
    dir: &Path,
    fingerprint: &str,
    points_name: &str,
) -> Result<(), SweepError> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(SweepError::Read {
            path: dir.to_path_buf(),
            cause: std::io::Error::other("exists and is not a directory"),
        });
    }
    if dir.join(SWEEP_FILE).exists() {
        return check_sweep_file(dir, fingerprint);
    }
    let has_points = [POINTS_FILE, points_name]
        .iter()
        .any(|f| std::fs::metadata(dir.join(f)).is_ok_and(|m| m.len() > 0));
    if has_points {
        return Err(SweepError::Unidentified {
            dir: dir.to_path_buf(),
            reason: "no sweep.json".into(),
        });
    }
    Ok(())
}

/// Makes sure `dir/sweep.json` describes `def`: creates it if absent, atomically even
/// against other processes creating it at the same moment (a temporary file hard-linked
/// into place, which fails if the file exists), and accepts an existing file only with the
/// same fingerprint.
pub(crate) fn ensure_sweep_file(
    dir: &Path,
    def: &SweepDefinition,
    fingerprint: &str,
) -> Result<(), SweepError> {
    let path = dir.join(SWEEP_FILE);
    if path.exists() {
        return check_sweep_file(dir, fingerprint);
    }
    let sf = SweepFile {
        fingerprint: fingerprint.to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        definition: serde_json::to_value(def)
            .map_err(|e| SweepError::io("serialise", &path, std::io::Error::other(e)))?,
    };
    let mut text = serde_json::to_string_pretty(&sf).expect("serialisable");
    text.push('\n');
    // Unique among processes, also on different hosts sharing the directory.
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    let tmp_name = format!("sweep.json.tmp.{}.{nanos}", std::process::id());
    let tmp = dir.join(&tmp_name);
    write_new_file(&tmp, text.as_bytes())?;
    let linked = std::fs::hard_link(&tmp, &path);
    let _ = std::fs::remove_file(&tmp);
    match linked {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            check_sweep_file(dir, fingerprint)
        }
        // A file system without hard links: rename (the last writer wins; they agree if
        // they pass the check).
        Err(_) => {
            write_atomic(&path, &tmp_name, text.as_bytes())?;
            check_sweep_file(dir, fingerprint)
        }
    }
}

/// Reads the records of a `points.jsonl` without changing it; a torn last line is skipped.
pub fn read_points(path: &Path) -> Result<Vec<PointResult>, SweepError> {
    if !path.exists() {
        return Err(SweepError::Read {
            path: path.to_path_buf(),
            cause: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Ok(jsonl::load::<PointResult>(path)?.records)
}

/// [`read_points`], and whether a torn last line was skipped.
pub fn read_points_checked(path: &Path) -> Result<(Vec<PointResult>, bool), SweepError> {
    let loaded = jsonl::load::<PointResult>(path)?;
    Ok((loaded.records, loaded.torn))
}

/// The points of a sweep by their keys, for matching the records read back to them.
#[derive(Debug)]
pub(crate) struct PointIndex(HashMap<PointKey, usize>);

impl PointIndex {
    pub(crate) fn new(points: &[Params]) -> PointIndex {
        PointIndex(
            points
                .iter()
                .enumerate()
                .map(|(i, p)| (PointKey::of(p), i))
                .collect(),
        )
    }

    /// The position of `r`'s point among the sweep's points.
    pub(crate) fn of(&self, r: &PointResult) -> Option<usize> {
        self.0.get(&PointKey::of_record(r)).copied()
    }
}

/// The error for a record of a point that is not in the sweep; `whose` says which
/// sweep (or shard) it was looked for in.
pub(crate) fn foreign_record(path: &Path, line: usize, r: &PointResult, whose: &str) -> SweepError {
    SweepError::Corrupt {
        path: path.to_path_buf(),
        line,
        message: format!(
            "point (I = {}, m = {}, V = {}) is not in the sweep{whose}",
            r.inertia, r.mass, r.velocity
        ),
    }
}

/// What a points file already holds of a run's points, ready to append the rest.
#[derive(Debug)]
pub(crate) struct Resumed {
    /// The finished results, each point once.
    pub results: Vec<PointResult>,
    /// Which of the run's points are finished.
    pub done: Vec<bool>,
    /// Whether a torn last line was cut off.
    pub torn: bool,
    pub appender: Appender,
}

/// Loads the finished points of `points` from the points file at `path` and opens it for
/// appending the others (cutting off a torn last line). `whose` names the sweep or shard
/// in the error for a record of another point.
pub(crate) fn resume(path: &Path, points: &[Params], whose: &str) -> Result<Resumed, SweepError> {
    let mut loaded = jsonl::load::<PointResult>(path)?;
    let index = PointIndex::new(points);
    let mut done = vec![false; points.len()];
    let mut results = Vec::with_capacity(points.len());
    for (line, r) in std::mem::take(&mut loaded.records).into_iter().enumerate() {
        let i = index
            .of(&r)
            .ok_or_else(|| foreign_record(path, line + 1, &r, whose))?;
        // A point recorded twice (e.g. two runs at once) is kept once.
        if !done[i] {
            done[i] = true;
            results.push(r);
        }
    }
    Ok(Resumed {
        results,
        done,
        torn: loaded.torn,
        appender: Appender::open(path, &loaded)?,
    })
}

/// Sorts by (velocity, inertia, mass), the order of [`SweepDefinition::points`].
pub fn sort_points(points: &mut [PointResult]) {
    points.sort_by(|a, b| {
        a.velocity
            .total_cmp(&b.velocity)
            .then(a.inertia.total_cmp(&b.inertia))
            .then(a.mass.total_cmp(&b.mass))
    });
}

/// Sorts `results` by (V, I, m) ([`sort_points`]) and writes them to `path`, one JSON line
/// each, through a temporary file and a rename (`<stem>.sorted.jsonl.tmp`, which matches
/// `.gitignore`'s `/results/*/points.*.jsonl.tmp`). The bytes depend only on the results.
pub fn write_sorted_points(path: &Path, results: &mut [PointResult]) -> Result<(), SweepError> {
    sort_points(results);
    let stem = path
        .file_name()
        .and_then(|n| n.to_str())
        .and_then(|n| n.strip_suffix(".jsonl"))
        .unwrap_or("points");
    jsonl::rewrite(path, &format!("{stem}.sorted.jsonl.tmp"), results)
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(dir: &Path, summary: &SweepSummary) -> Result<(), SweepError> {
    let mut text = serde_json::to_string_pretty(summary).expect("serialisable");
    text.push('\n');
    write_atomic(&dir.join(SUMMARY_FILE), "summary.json.tmp", text.as_bytes())
}
