//! Running a sweep: every point of a [`SweepDefinition`] classified on a dedicated rayon
//! pool, each result appended to `points.jsonl` as soon as it is known.
//!
//! # The output directory
//!
//! - `sweep.json`: the definition and its fingerprint, written when the sweep starts.
//! - `points.jsonl`: one [`PointResult`] per line. While the sweep runs, lines are appended
//!   in the order the points finish, each with one `write` under a mutex, so a killed run
//!   loses only the points in flight. At the end the file is rewritten (temporary file +
//!   rename) sorted by (velocity, inertia, mass): the same bytes whatever the thread count
//!   or completion order, `wall_s` aside.
//! - `summary.json`: counts per class, a per-V table, wall times ([`SweepSummary`]).
//!
//! A sharded run ([`RunOptions::shard`], see [`crate::shard`]) classifies only its shard's
//! points, into `points.<I>.jsonl` (same appending, resume and final sort), records its
//! partition in `shard.<I>.json`, and writes no `summary.json`: [`crate::shard::merge`]
//! combines the shards. Several shards may start at once in one directory: `sweep.json` is
//! created atomically (temporary file hard-linked into place) and an identical existing one
//! is accepted.
//!
//! # Resume
//!
//! Rerunning a definition into a directory that holds a `sweep.json` with the same
//! fingerprint resumes: the points already in `points.jsonl` (matched on
//! (inertia, mass, velocity) bit for bit) are skipped; a torn last line (a run killed while
//! writing it) is cut off. A different fingerprint is refused ([`SweepError::Changed`])
//! unless [`RunOptions::force_new`] is set, which moves the old directory aside to
//! `<dir>.old-N`.
//!
//! # Determinism
//!
//! Each point is classified independently by a function of its parameters and the
//! settings, so the results do not depend on which thread ran it or when; the runner only
//! fixes the order of the final file.

use std::collections::{BTreeMap, HashMap};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use peel_model::Params;
use rayon::prelude::*;
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};

use crate::shard::{self, MergeInfo, Shard};
use crate::{classify, Class, ClassifierSettings, PointResult, SweepDefinition, SweepError};

/// File names inside an output directory.
pub const POINTS_FILE: &str = "points.jsonl";
pub const SWEEP_FILE: &str = "sweep.json";
pub const SUMMARY_FILE: &str = "summary.json";

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output directory.
    pub out_dir: PathBuf,
    /// Worker threads; 0 = rayon's default (all cores, or `RAYON_NUM_THREADS`).
    pub threads: usize,
    /// Move an existing output directory aside (to `<dir>.old-N`) and start afresh.
    /// Refused for a sharded run (the other shards share the directory).
    pub force_new: bool,
    /// Classify only this shard's points, into `points.<I>.jsonl` (no `summary.json`).
    pub shard: Option<Shard>,
}

impl RunOptions {
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            threads: 0,
            force_new: false,
            shard: None,
        }
    }
}

/// Points per class, for every class (zeros included).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClassCounts([usize; 8]);

fn class_index(c: Class) -> usize {
    Class::ALL
        .iter()
        .position(|&x| x == c)
        .expect("Class::ALL has every class")
}

impl ClassCounts {
    pub fn get(&self, c: Class) -> usize {
        self.0[class_index(c)]
    }

    pub fn add(&mut self, c: Class) {
        self.0[class_index(c)] += 1;
    }

    pub fn total(&self) -> usize {
        self.0.iter().sum()
    }

    /// `(class, count)` in the order of [`Class::ALL`].
    pub fn iter(&self) -> impl Iterator<Item = (Class, usize)> + '_ {
        Class::ALL.iter().map(|&c| (c, self.get(c)))
    }

    /// The non-zero counts as `"periodic 3, chaotic 1"` (or `"none"`).
    pub fn brief(&self) -> String {
        let parts: Vec<String> = self
            .iter()
            .filter(|&(_, n)| n > 0)
            .map(|(c, n)| format!("{c} {n}"))
            .collect();
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join(", ")
        }
    }
}

impl Serialize for ClassCounts {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(8))?;
        for (c, n) in self.iter() {
            m.serialize_entry(c.as_str(), &n)?;
        }
        m.end()
    }
}

/// What the progress callback sees: once before the first point (with `last` = `None`) and
/// after each finished point. Calls are serialised (never two at once).
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Points finished, the resumed ones included.
    pub done: usize,
    pub total: usize,
    /// Points found finished in `points.jsonl` at the start.
    pub resumed: usize,
    pub counts: &'a ClassCounts,
    /// The point just finished.
    pub last: Option<&'a PointResult>,
    /// Where an existing directory was moved by `force_new` (first call only).
    pub moved_aside: Option<&'a Path>,
    /// Whether a torn last line was cut off `points.jsonl` (first call only).
    pub torn_line_dropped: bool,
}

/// One row of the per-V table.
#[derive(Debug, Clone, Serialize)]
pub struct VelocityRow {
    pub velocity: f64,
    pub points: usize,
    pub counts: ClassCounts,
    /// Sum of the points' `wall_s`.
    pub wall_s: f64,
}

/// The summary of a sweep, written to `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepSummary {
    pub name: String,
    pub fingerprint: String,
    pub version: String,
    pub points: usize,
    /// Points classified by this run.
    pub computed: usize,
    /// Points found finished at the start.
    pub resumed: usize,
    /// Worker threads of this run (0 when only summarised, e.g. by `peel diagram`).
    pub threads: usize,
    pub counts: ClassCounts,
    pub per_velocity: Vec<VelocityRow>,
    /// Wall time of this run (s).
    pub wall_s_run: f64,
    /// Sum of the points' `wall_s` (s): the sweep's cost on one thread.
    pub wall_s_points: f64,
    /// Share of `wall_s_points` spent on the points of each class.
    pub wall_share: BTreeMap<&'static str, f64>,
    /// For a summary written by [`crate::shard::merge`]: what was merged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merge: Option<MergeInfo>,
    #[serde(skip)]
    pub out_dir: PathBuf,
    #[serde(skip)]
    pub moved_aside: Option<PathBuf>,
}

impl SweepSummary {
    /// The summary of a set of results (in any order).
    pub fn from_points(name: &str, fingerprint: &str, points: &[PointResult]) -> SweepSummary {
        let mut counts = ClassCounts::default();
        let mut wall_class = [0.0f64; 8];
        let mut rows: Vec<VelocityRow> = Vec::new();
        let mut by_v: Vec<&PointResult> = points.iter().collect();
        by_v.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
        for p in by_v {
            counts.add(p.class);
            wall_class[class_index(p.class)] += p.wall_s;
            match rows.last_mut() {
                Some(r) if r.velocity.to_bits() == p.velocity.to_bits() => {
                    r.points += 1;
                    r.counts.add(p.class);
                    r.wall_s += p.wall_s;
                }
                _ => {
                    let mut c = ClassCounts::default();
                    c.add(p.class);
                    rows.push(VelocityRow {
                        velocity: p.velocity,
                        points: 1,
                        counts: c,
                        wall_s: p.wall_s,
                    });
                }
            }
        }
        let total_wall: f64 = wall_class.iter().sum();
        let wall_share = Class::ALL
            .iter()
            .map(|&c| {
                let w = wall_class[class_index(c)];
                (
                    c.as_str(),
                    if total_wall > 0.0 {
                        w / total_wall
                    } else {
                        0.0
                    },
                )
            })
            .collect();
        SweepSummary {
            name: name.to_string(),
            fingerprint: fingerprint.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            points: points.len(),
            computed: 0,
            resumed: 0,
            threads: 0,
            counts,
            per_velocity: rows,
            wall_s_run: 0.0,
            wall_s_points: total_wall,
            wall_share,
            merge: None,
            out_dir: PathBuf::new(),
            moved_aside: None,
        }
    }

    /// A text table: one row per V, one column per class that occurs, and a total row.
    pub fn table(&self) -> String {
        let classes: Vec<Class> = Class::ALL
            .iter()
            .copied()
            .filter(|&c| self.counts.get(c) > 0)
            .collect();
        let mut header: Vec<String> = vec!["V (m/s)".into(), "points".into()];
        header.extend(classes.iter().map(|c| c.as_str().to_string()));
        header.push("wall (s)".into());
        let mut rows: Vec<Vec<String>> = vec![header];
        let mut row_of = |label: String, n: usize, counts: &ClassCounts, wall: f64| {
            let mut r = vec![label, n.to_string()];
            r.extend(classes.iter().map(|&c| counts.get(c).to_string()));
            r.push(format!("{wall:.1}"));
            rows.push(r);
        };
        for v in &self.per_velocity {
            row_of(format!("{}", v.velocity), v.points, &v.counts, v.wall_s);
        }
        row_of(
            "total".into(),
            self.points,
            &self.counts,
            self.wall_s_points,
        );
        let widths: Vec<usize> = (0..rows[0].len())
            .map(|j| rows.iter().map(|r| r[j].chars().count()).max().unwrap_or(0))
            .collect();
        let mut out = String::new();
        for r in &rows {
            let cells: Vec<String> = r
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(j, (c, &w))| {
                    if j == 0 {
                        format!("{c:<w$}")
                    } else {
                        format!("{c:>w$}")
                    }
                })
                .collect();
            out.push_str(cells.join("  ").trim_end());
            out.push('\n');
        }
        out
    }
}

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
    let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Read {
        path: path.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
        path,
        line: e.line(),
        message: e.to_string(),
    })
}

/// The records of a `points.jsonl`, and what was found at its end.
#[derive(Debug)]
struct Loaded {
    points: Vec<PointResult>,
    /// Bytes of the file up to the end of the last good record.
    good_len: u64,
    /// A torn (unreadable, unterminated or last) line followed the good records.
    torn: bool,
    /// The last good record had no newline after it.
    needs_newline: bool,
}

fn load_points(path: &Path) -> Result<Loaded, SweepError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(Loaded {
                points: vec![],
                good_len: 0,
                torn: false,
                needs_newline: false,
            })
        }
        Err(e) => return Err(SweepError::io("read", path, e)),
    };
    let mut points = Vec::new();
    let mut pos = 0usize;
    let mut good_len = 0usize;
    let mut line_no = 0usize;
    let mut needs_newline = false;
    while pos < bytes.len() {
        line_no += 1;
        let (end, next, terminated) = match bytes[pos..].iter().position(|&b| b == b'\n') {
            Some(k) => (pos + k, pos + k + 1, true),
            None => (bytes.len(), bytes.len(), false),
        };
        let line = &bytes[pos..end];
        let is_last = next >= bytes.len();
        if line.iter().all(|b| b.is_ascii_whitespace()) {
            pos = next;
            if terminated {
                good_len = next;
            }
            continue;
        }
        match serde_json::from_slice::<PointResult>(line) {
            Ok(p) => {
                points.push(p);
                good_len = next;
                needs_newline = !terminated;
            }
            Err(e) if is_last => {
                // A run killed while writing its last line; the point is recomputed.
                let _ = e;
                return Ok(Loaded {
                    points,
                    good_len: good_len as u64,
                    torn: true,
                    needs_newline: false,
                });
            }
            Err(e) => {
                return Err(SweepError::Corrupt {
                    path: path.to_path_buf(),
                    line: line_no,
                    message: format!("unreadable record ({e}); only a torn last line is tolerated"),
                })
            }
        }
        pos = next;
    }
    Ok(Loaded {
        points,
        good_len: good_len as u64,
        torn: false,
        needs_newline,
    })
}

/// Reads the records of a `points.jsonl` without changing it; a torn last line is skipped.
pub fn read_points(path: &Path) -> Result<Vec<PointResult>, SweepError> {
    if !path.exists() {
        return Err(SweepError::Read {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Ok(load_points(path)?.points)
}

/// [`read_points`], and whether a torn last line was skipped.
pub fn read_points_checked(path: &Path) -> Result<(Vec<PointResult>, bool), SweepError> {
    let loaded = load_points(path)?;
    Ok((loaded.points, loaded.torn))
}

/// The key points are matched on: the bits of (velocity, inertia, mass).
type Key = (u64, u64, u64);

fn key_of(inertia: f64, mass: f64, velocity: f64) -> Key {
    (velocity.to_bits(), inertia.to_bits(), mass.to_bits())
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

/// The record of a point that could not be classified.
pub fn failed_record(params: &Params, settings: &ClassifierSettings, error: String) -> PointResult {
    PointResult {
        inertia: params.inertia,
        mass: params.mass,
        velocity: params.velocity,
        class: Class::Failed,
        exponents: vec![],
        stderr: vec![],
        period: None,
        section_points: None,
        t_transient: 0.0,
        t_measured: 0.0,
        liouville_mismatch: None,
        stats: Default::default(),
        wall_s: 0.0,
        settings: settings.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        error: Some(error),
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

/// JSON writes a non-finite number as `null`, which would not read back into an `f64`: such
/// a result is recorded as failed, with the offending fields named and cleared.
fn json_safe(mut r: PointResult) -> PointResult {
    let mut bad: Vec<&str> = Vec::new();
    let vec_ok = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !vec_ok(&r.exponents) {
        bad.push("exponents");
        r.exponents.clear();
    }
    if !vec_ok(&r.stderr) {
        bad.push("stderr");
        r.stderr.clear();
    }
    for (name, x) in [
        ("t_transient", &mut r.t_transient),
        ("t_measured", &mut r.t_measured),
        ("wall_s", &mut r.wall_s),
    ] {
        if !x.is_finite() {
            bad.push(name);
            *x = 0.0;
        }
    }
    for (name, x) in [
        ("period", &mut r.period),
        ("liouville_mismatch", &mut r.liouville_mismatch),
    ] {
        if x.is_some_and(|v| !v.is_finite()) {
            bad.push(name);
            *x = None;
        }
    }
    if bad.is_empty() {
        return r;
    }
    let msg = format!(
        "classifier returned non-finite {} (class was {}){}",
        bad.join(", "),
        r.class,
        r.error
            .as_deref()
            .map(|e| format!("; {e}"))
            .unwrap_or_default()
    );
    r.class = Class::Failed;
    r.error = Some(msg);
    r
}

/// Classifies one point: panics become failed records, the parameters are the point's bit
/// for bit, `wall_s` is the time the call took.
fn run_point<F>(params: &Params, settings: &ClassifierSettings, classify_fn: &F) -> PointResult
where
    F: Fn(&Params) -> PointResult + Sync,
{
    let start = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(|| classify_fn(params)));
    let wall = start.elapsed().as_secs_f64();
    let mut r = match out {
        Ok(r) => r,
        Err(payload) => failed_record(
            params,
            settings,
            format!("classifier panicked: {}", panic_message(&*payload)),
        ),
    };
    r.inertia = params.inertia;
    r.mass = params.mass;
    r.velocity = params.velocity;
    r.wall_s = wall;
    json_safe(r)
}

fn to_line(r: &PointResult) -> Result<String, serde_json::Error> {
    let mut s = serde_json::to_string(r)?;
    s.push('\n');
    Ok(s)
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub(crate) fn write_atomic(path: &Path, tmp_name: &str, bytes: &[u8]) -> Result<(), SweepError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let tmp = dir.join(tmp_name);
    let mut f = File::create(&tmp).map_err(|e| SweepError::io("create", &tmp, e))?;
    f.write_all(bytes)
        .map_err(|e| SweepError::io("write", &tmp, e))?;
    f.sync_all().map_err(|e| SweepError::io("sync", &tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| SweepError::io("rename into place", path, e))
}

/// `<dir>.old-N` for the first N that does not exist.
fn aside_name(dir: &Path) -> PathBuf {
    let base = dir
        .as_os_str()
        .to_string_lossy()
        .trim_end_matches('/')
        .to_string();
    (1..)
        .map(|n| PathBuf::from(format!("{base}.old-{n}")))
        .find(|p| !p.exists())
        .expect("some name is free")
}

/// Runs a sweep with the real classifier ([`crate::classify()`]) and writes the summary.
pub fn run<P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    progress: P,
) -> Result<SweepSummary, SweepError>
where
    P: Fn(&Progress<'_>) + Sync,
{
    let settings = def.classifier.clone();
    run_with(
        def,
        opts,
        move |p: &Params| classify(p, &settings),
        progress,
    )
}

/// [`run`] with the classifier given: `classify_fn` must be a deterministic function of the
/// point (it may panic; the panic is recorded as a failed point).
pub fn run_with<F, P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    classify_fn: F,
    progress: P,
) -> Result<SweepSummary, SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    let start = Instant::now();
    let dir = opts.out_dir.as_path();
    let fingerprint = def.fingerprint();
    let points_name = match opts.shard {
        Some(s) => s.points_file(),
        None => POINTS_FILE.to_string(),
    };
    if opts.force_new && opts.shard.is_some() {
        return Err(SweepError::ShardConflict {
            path: dir.to_path_buf(),
            message: "a sharded run cannot start afresh (force_new): the other shards share \
                      the directory; move it aside before starting the shards"
                .into(),
        });
    }

    // 1. The directory: move aside, refuse, or resume.
    let mut moved_aside = None;
    if dir.exists() {
        if !dir.is_dir() {
            return Err(SweepError::Read {
                path: dir.to_path_buf(),
                source: std::io::Error::other("exists and is not a directory"),
            });
        }
        // Only a results directory is moved aside (never, say, a working directory given
        // as --out by mistake); any other directory is simply written into.
        let is_results = dir.join(SWEEP_FILE).exists() || dir.join(POINTS_FILE).exists();
        if opts.force_new && is_results {
            let aside = aside_name(dir);
            std::fs::rename(dir, &aside).map_err(|e| SweepError::io("move aside", dir, e))?;
            moved_aside = Some(aside);
        } else if dir.join(SWEEP_FILE).exists() {
            match read_sweep_file(dir) {
                Ok(sf) if sf.fingerprint == fingerprint => {}
                Ok(sf) => {
                    return Err(SweepError::Changed {
                        dir: dir.to_path_buf(),
                        found: sf.fingerprint,
                        expected: fingerprint,
                    })
                }
                Err(e) => {
                    return Err(SweepError::Unidentified {
                        dir: dir.to_path_buf(),
                        reason: e.to_string(),
                    })
                }
            }
        } else if [POINTS_FILE, points_name.as_str()]
            .iter()
            .any(|f| std::fs::metadata(dir.join(f)).is_ok_and(|m| m.len() > 0))
        {
            return Err(SweepError::Unidentified {
                dir: dir.to_path_buf(),
                reason: "no sweep.json".into(),
            });
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
    ensure_sweep_file(dir, def, &fingerprint)?;
    let all = match opts.shard {
        Some(s) => {
            let mine = shard::shard_points(def, s);
            shard::claim(dir, def, s, mine.len())?;
            mine
        }
        None => def.points(),
    };

    // 2. What is done already.
    let points_path = dir.join(&points_name);
    let loaded = load_points(&points_path)?;
    let index: HashMap<Key, usize> = all
        .iter()
        .enumerate()
        .map(|(i, p)| (key_of(p.inertia, p.mass, p.velocity), i))
        .collect();
    let mut done = vec![false; all.len()];
    let mut results: Vec<PointResult> = Vec::with_capacity(all.len());
    for (line, r) in loaded.points.into_iter().enumerate() {
        let Some(&i) = index.get(&key_of(r.inertia, r.mass, r.velocity)) else {
            return Err(SweepError::Corrupt {
                path: points_path.clone(),
                line: line + 1,
                message: format!(
                    "point (I = {}, m = {}, V = {}) is not in the sweep{}",
                    r.inertia,
                    r.mass,
                    r.velocity,
                    opts.shard
                        .map(|s| format!(" (shard {s})"))
                        .unwrap_or_default()
                ),
            });
        };
        // A point recorded twice (e.g. two runs at once) is kept once.
        if !done[i] {
            done[i] = true;
            results.push(r);
        }
    }
    let resumed = results.len();
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&points_path)
        .map_err(|e| SweepError::io("open", &points_path, e))?;
    if loaded.torn {
        file.set_len(loaded.good_len)
            .map_err(|e| SweepError::io("truncate the torn last line of", &points_path, e))?;
    }
    if loaded.needs_newline {
        file.write_all(b"\n")
            .map_err(|e| SweepError::io("write", &points_path, e))?;
    }

    // 3. The pending points, on a dedicated pool, most expensive first: the workers take the
    // next point as they come free (greedy list scheduling in LPT order, Graham 1969), so a
    // long m = 1e-4 point does not start last and leave the other threads idle at the end.
    // The order changes only when points finish, never what they are: the file is sorted.
    let mut pending: Vec<&Params> = all
        .iter()
        .zip(&done)
        .filter(|(_, &d)| !d)
        .map(|(p, _)| p)
        .collect();
    pending
        .sort_by(|a, b| crate::shard::expected_cost(b).total_cmp(&crate::shard::expected_cost(a)));
    let computed = pending.len();
    let mut counts = ClassCounts::default();
    for r in &results {
        counts.add(r.class);
    }
    progress(&Progress {
        done: resumed,
        total: all.len(),
        resumed,
        counts: &counts,
        last: None,
        moved_aside: moved_aside.as_deref(),
        torn_line_dropped: loaded.torn,
    });
    struct Shared {
        file: File,
        results: Vec<PointResult>,
        counts: ClassCounts,
    }
    let shared = Mutex::new(Shared {
        file,
        results,
        counts,
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .thread_name(|i| format!("peel-sweep-{i}"))
        .stack_size(16 << 20)
        .build()
        .map_err(|e| SweepError::ThreadPool {
            threads: opts.threads,
            message: e.to_string(),
        })?;
    let threads = pool.current_num_threads();
    let total = all.len();
    let settings = &def.classifier;
    pool.install(|| {
        pending
            .iter()
            .par_bridge()
            .try_for_each(|&p| -> Result<(), SweepError> {
                let r = run_point(p, settings, &classify_fn);
                let line = to_line(&r).map_err(|e| {
                    SweepError::io(
                        "serialise a record for",
                        &points_path,
                        std::io::Error::other(e),
                    )
                })?;
                let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
                g.file
                    .write_all(line.as_bytes())
                    .and_then(|_| g.file.flush())
                    .map_err(|e| SweepError::io("append to", &points_path, e))?;
                g.counts.add(r.class);
                g.results.push(r);
                let g = &*g;
                progress(&Progress {
                    done: g.results.len(),
                    total,
                    resumed,
                    counts: &g.counts,
                    last: g.results.last(),
                    moved_aside: None,
                    torn_line_dropped: false,
                });
                Ok(())
            })
    })?;
    let Shared {
        file, mut results, ..
    } = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    file.sync_data()
        .map_err(|e| SweepError::io("sync", &points_path, e))?;
    drop(file);

    // 4. The sorted file and the summary (a shard's summary is only returned: the merge
    // writes summary.json).
    write_sorted_points(&points_path, &mut results)?;
    let mut summary = SweepSummary::from_points(&def.name, &fingerprint, &results);
    summary.computed = computed;
    summary.resumed = resumed;
    summary.threads = threads;
    summary.wall_s_run = start.elapsed().as_secs_f64();
    summary.out_dir = dir.to_path_buf();
    summary.moved_aside = moved_aside;
    if opts.shard.is_none() {
        write_summary(dir, &summary)?;
    }
    Ok(summary)
}

/// Sorts `results` by (V, I, m) ([`sort_points`]) and writes them to `path`, one JSON line
/// each, through a temporary file and a rename (`<stem>.sorted.jsonl.tmp`, which matches
/// `.gitignore`'s `/results/*/points.*.jsonl.tmp`). The bytes depend only on the results.
pub fn write_sorted_points(path: &Path, results: &mut [PointResult]) -> Result<(), SweepError> {
    sort_points(results);
    let mut text = String::with_capacity(results.len() * 600);
    for r in results.iter() {
        let line = to_line(r).map_err(|e| {
            SweepError::io("serialise a record for", path, std::io::Error::other(e))
        })?;
        text.push_str(&line);
    }
    let stem = path
        .file_name()
        .and_then(|n| n.to_str())
        .and_then(|n| n.strip_suffix(".jsonl"))
        .unwrap_or("points");
    write_atomic(path, &format!("{stem}.sorted.jsonl.tmp"), text.as_bytes())
}

/// Makes sure `dir/sweep.json` describes `def`: creates it if absent, atomically even
/// against other processes creating it at the same moment (a temporary file hard-linked
/// into place, which fails if the file exists), and accepts an existing file only with the
/// same fingerprint.
fn ensure_sweep_file(
    dir: &Path,
    def: &SweepDefinition,
    fingerprint: &str,
) -> Result<(), SweepError> {
    let path = dir.join(SWEEP_FILE);
    let check = || match read_sweep_file(dir) {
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
    };
    if path.exists() {
        return check();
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
    let write_tmp = || -> Result<(), SweepError> {
        let mut f = File::create(&tmp).map_err(|e| SweepError::io("create", &tmp, e))?;
        f.write_all(text.as_bytes())
            .and_then(|_| f.sync_all())
            .map_err(|e| SweepError::io("write", &tmp, e))
    };
    write_tmp()?;
    let linked = std::fs::hard_link(&tmp, &path);
    let _ = std::fs::remove_file(&tmp);
    match linked {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => check(),
        // A file system without hard links: rename (the last writer wins; they agree if
        // they pass the check).
        Err(_) => {
            write_atomic(&path, &tmp_name, text.as_bytes())?;
            check()
        }
    }
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(dir: &Path, summary: &SweepSummary) -> Result<(), SweepError> {
    let mut text = serde_json::to_string_pretty(summary).expect("serialisable");
    text.push('\n');
    write_atomic(&dir.join(SUMMARY_FILE), "summary.json.tmp", text.as_bytes())
}
