//! Merging the shards of a sweep ([`crate::shard`]) into one `points.jsonl` and
//! `summary.json`.
//!
//! [`merge()`] reads `sweep.json`, every `points.<I>.jsonl` with its `shard.<I>.json` (and
//! `points.jsonl` if there is one, e.g. from an earlier merge), and:
//!
//! - refuses a shard whose `shard.<I>.json` is missing or has another fingerprint
//!   ([`SweepError::ForeignShard`]), and a record of a point that is not in the sweep;
//! - keeps one copy of a point found twice with the same result (`wall_s` aside) and
//!   reports a point found twice with different results as a [`Conflict`] (nothing is
//!   written then);
//! - writes `points.jsonl` (sorted by (V, I, m), the bytes a single-machine run writes,
//!   `wall_s` aside) and `summary.json` from the points it has, and lists the [`Missing`]
//!   points with the shard each belongs to, so that rerunning those shards and merging again
//!   completes the sweep.
//!
//! For a refined sweep the points are those of the levels the results found determine
//! ([`crate::refine::Plan`]): the missing ones are the first incomplete level's, each with
//! its level and its shard in that level's partition.
//!
//! It holds the lock of `points.jsonl` meanwhile ([`SweepError::Busy`] if a run writes
//! it). What it found is the [`MergeReport`].

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

use peel_model::Params;

use crate::lock::lock_points;
use crate::refine::{Known, Plan, RefineSummary};
use crate::shard::{assign, read_shard_file, shard_indices, Shard};
use crate::store::{
    foreign_record, read_points_checked, read_sweep_file, write_sorted_points, write_summary,
    PointIndex, POINTS_FILE, SWEEP_FILE,
};
use crate::summary::MergeInfo;
use crate::{PointResult, SweepDefinition, SweepError, SweepSummary};

/// One input of a merge.
#[derive(Debug, Clone)]
pub struct MergeSource {
    pub path: PathBuf,
    /// The shard, for a `points.<I>.jsonl` (`None` for `points.jsonl`).
    pub shard: Option<Shard>,
    /// Records read.
    pub records: usize,
    /// Whether a torn last line (a task killed while writing) was skipped.
    pub torn: bool,
}

/// A point found twice with different results.
#[derive(Debug, Clone)]
pub struct Conflict {
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    /// The two files it was found in.
    pub first: PathBuf,
    pub second: PathBuf,
}

/// A point of the sweep that no shard has.
#[derive(Debug, Clone)]
pub struct Missing {
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    /// The shard it belongs to (when the shards agree on `N`).
    pub shard: Option<Shard>,
    /// Its level, for a refined sweep.
    pub level: Option<usize>,
}

/// What [`merge()`] found and did.
#[derive(Debug, Clone)]
pub struct MergeReport {
    pub dir: PathBuf,
    pub name: String,
    pub fingerprint: String,
    /// Points of the definition.
    pub total: usize,
    /// The files read, `points.jsonl` (if any) first, then the shards by index.
    pub sources: Vec<MergeSource>,
    /// The `N`s the shards were run with (one, normally).
    pub shard_counts: BTreeSet<usize>,
    /// Points found more than once in the shards with the same result (kept once; a
    /// `points.jsonl` repeating the shards, as after an earlier merge, is not counted).
    pub duplicates: usize,
    /// Points found more than once with different results: nothing is written.
    pub conflicts: Vec<Conflict>,
    /// Points of the sweep that no file has, in the order of the definition.
    pub missing: Vec<Missing>,
    /// Shards `0..N` that have neither a `points.<I>.jsonl` nor a `shard.<I>.json` (for a
    /// single `N`).
    pub absent_shards: Vec<Shard>,
    /// The summary written (`None` when nothing was written, i.e. on conflicts).
    pub summary: Option<SweepSummary>,
    /// For a refined sweep: the levels as far as the results found determine them (the
    /// missing points are those of the level still pending).
    pub refine: Option<RefineSummary>,
}

impl MergeReport {
    /// Every point present once, no conflicts.
    pub fn complete(&self) -> bool {
        self.missing.is_empty() && self.conflicts.is_empty()
    }

    /// The shards the missing points belong to, ascending.
    pub fn shards_to_rerun(&self) -> Vec<Shard> {
        let set: BTreeSet<Shard> = self.missing.iter().filter_map(|m| m.shard).collect();
        set.into_iter().collect()
    }
}

/// Merges the shards of `dir` into `points.jsonl` and `summary.json` (see the module docs).
///
/// Errors: no `sweep.json` or no points at all, a shard of another sweep, a record of a
/// point outside the sweep, unreadable files. Missing points and conflicts are not errors:
/// they are in the report ([`MergeReport::complete`]).
pub fn merge(dir: &Path) -> Result<MergeReport, SweepError> {
    let start = Instant::now();
    if !dir.is_dir() {
        return Err(SweepError::Read {
            path: dir.to_path_buf(),
            cause: std::io::Error::new(std::io::ErrorKind::NotFound, "not a directory"),
        });
    }
    let (def, fingerprint) = recorded_definition(dir)?;
    // points.jsonl is read and rewritten: not under a run writing it, nor another merge.
    let _lock = lock_points(dir, POINTS_FILE)?;
    let inputs = inputs(dir, &fingerprint)?;
    let plan = match def.refine {
        Some(_) => Some(plan_of(&def, &inputs)?),
        None => None,
    };
    let all = plan.as_ref().map_or_else(|| def.points(), Plan::all_points);
    let found = collect(&inputs, &all, &dir.join(SWEEP_FILE))?;
    let shard_counts: BTreeSet<usize> =
        inputs.iter().filter_map(|s| s.1).map(|s| s.count).collect();
    let indices: BTreeSet<usize> = inputs.iter().filter_map(|s| s.1).map(|s| s.index).collect();
    let single_n = (shard_counts.len() == 1).then(|| *shard_counts.iter().next().unwrap());
    let mut report = MergeReport {
        dir: dir.to_path_buf(),
        name: def.name.clone(),
        fingerprint,
        total: all.len(),
        missing: missing(&all, &found.results, single_n, plan.as_ref()),
        absent_shards: absent_shards(&indices, single_n),
        sources: found.sources,
        shard_counts,
        duplicates: found.duplicates,
        conflicts: found.conflicts,
        summary: None,
        refine: plan.as_ref().map(Plan::summary),
    };
    if !report.conflicts.is_empty() {
        return Ok(report);
    }
    let results: Vec<PointResult> = found
        .results
        .into_iter()
        .flatten()
        .map(|(r, _)| r)
        .collect();
    report.summary = Some(write_merged(&report, results, start)?);
    Ok(report)
}

/// The levels of a refined sweep planned from the results of every input.
fn plan_of(def: &SweepDefinition, inputs: &[(PathBuf, Option<Shard>)]) -> Result<Plan, SweepError> {
    let mut known = Known::new();
    for (path, _) in inputs.iter().filter(|(p, _)| p.exists()) {
        for r in read_points_checked(path)?.0 {
            known.add(r);
        }
    }
    Ok(Plan::new(def, &known))
}

/// The definition recorded in `dir/sweep.json`, checked against the fingerprint recorded
/// beside it, and that fingerprint.
fn recorded_definition(dir: &Path) -> Result<(SweepDefinition, String), SweepError> {
    let sweep_path = dir.join(SWEEP_FILE);
    let sf = read_sweep_file(dir)?;
    let def = SweepDefinition::from_recorded(&sf.definition, &sweep_path)?;
    if def.fingerprint() != sf.fingerprint {
        return Err(SweepError::Corrupt {
            path: sweep_path,
            line: 1,
            message: format!(
                "its definition has fingerprint {}, the file says {} (written by another \
                 version of peel?)",
                def.fingerprint(),
                sf.fingerprint
            ),
        });
    }
    Ok((def, sf.fingerprint))
}

/// The files to merge: `points.jsonl` (an earlier merge or a single-machine run into the
/// same directory), then every shard of `dir` by index, each checked against its
/// `shard.<I>.json`.
fn inputs(dir: &Path, fingerprint: &str) -> Result<Vec<(PathBuf, Option<Shard>)>, SweepError> {
    let mut inputs = Vec::new();
    if dir.join(POINTS_FILE).exists() {
        inputs.push((dir.join(POINTS_FILE), None));
    }
    for i in shard_indices(dir)? {
        let shard = recorded_shard(dir, i, fingerprint)?;
        inputs.push((dir.join(shard.points_file()), Some(shard)));
    }
    Ok(inputs)
}

/// Shard `i` of `dir` as its `shard.<i>.json` records it, refused if that file is missing,
/// of another sweep or inconsistent.
fn recorded_shard(dir: &Path, i: usize, fingerprint: &str) -> Result<Shard, SweepError> {
    let points_path = dir.join(format!("points.{i}.jsonl"));
    let meta_path = dir.join(format!("shard.{i}.json"));
    let meta = match read_shard_file(dir, i) {
        Ok(m) => m,
        Err(SweepError::Read { cause, .. }) if cause.kind() == std::io::ErrorKind::NotFound => {
            return Err(SweepError::ShardConflict {
                path: points_path,
                message: format!(
                    "has no shard.{i}.json: cannot tell which sweep it belongs to; refusing \
                     to merge it"
                ),
            })
        }
        Err(e) => return Err(e),
    };
    if meta.fingerprint != fingerprint {
        return Err(SweepError::ForeignShard {
            path: points_path,
            found: meta.fingerprint,
            expected: fingerprint.to_string(),
        });
    }
    let shard = Shard::new(meta.shard, meta.shards).map_err(|m| SweepError::Corrupt {
        path: meta_path.clone(),
        line: 1,
        message: m,
    })?;
    if shard.index != i {
        return Err(SweepError::Corrupt {
            path: meta_path,
            line: 1,
            message: format!("says it is shard {shard}"),
        });
    }
    Ok(shard)
}

/// The records of the inputs, matched to the sweep's points.
struct Found {
    /// Per point of the sweep: its result and the index of the source it came from.
    results: Vec<Option<(PointResult, usize)>>,
    sources: Vec<MergeSource>,
    duplicates: usize,
    conflicts: Vec<Conflict>,
}

/// Reads every input and matches its records to `all` (the points of the sweep of
/// `sweep_path`), keeping the first copy of each point.
fn collect(
    inputs: &[(PathBuf, Option<Shard>)],
    all: &[Params],
    sweep_path: &Path,
) -> Result<Found, SweepError> {
    let index = PointIndex::new(all);
    let whose = format!(" of {}", sweep_path.display());
    let mut found = Found {
        results: vec![None; all.len()],
        sources: Vec::with_capacity(inputs.len()),
        duplicates: 0,
        conflicts: Vec::new(),
    };
    for (path, shard) in inputs {
        let (records, torn) = if path.exists() {
            read_points_checked(path)?
        } else {
            (vec![], false)
        };
        let n = records.len();
        for (line, r) in records.into_iter().enumerate() {
            let i = index
                .of(&r)
                .ok_or_else(|| foreign_record(path, line + 1, &r, &whose))?;
            found.add(i, r, path, *shard);
        }
        found.sources.push(MergeSource {
            path: path.clone(),
            shard: *shard,
            records: n,
            torn,
        });
    }
    Ok(found)
}

impl Found {
    /// Records `r` as point `i`, read from `path` (the source being read, not yet in
    /// `sources`): kept if it is the first, else counted as a duplicate or a conflict.
    fn add(&mut self, i: usize, r: PointResult, path: &Path, shard: Option<Shard>) {
        let Some((prev, src)) = &self.results[i] else {
            self.results[i] = Some((r, self.sources.len()));
            return;
        };
        let first = self.sources.get(*src).map(|s| (&s.path, s.shard));
        if prev.without_timing() == r.without_timing() {
            // points.jsonl repeating the shards (an earlier merge) is expected.
            let from_merge = first.map_or(shard.is_none(), |(_, s)| s.is_none());
            if !from_merge {
                self.duplicates += 1;
            }
        } else {
            self.conflicts.push(Conflict {
                inertia: r.inertia,
                mass: r.mass,
                velocity: r.velocity,
                first: first.map_or_else(|| path.to_path_buf(), |(p, _)| p.clone()),
                second: path.to_path_buf(),
            });
        }
    }
}

/// The points of `all` not found, each with its shard when the shards agree on `N` (and its
/// level, for a refined sweep's `plan`).
fn missing(
    all: &[Params],
    found: &[Option<(PointResult, usize)>],
    single_n: Option<usize>,
    plan: Option<&Plan>,
) -> Vec<Missing> {
    let owner = single_n.map(|n| (plan.map_or_else(|| assign(all, n), |p| p.assign(n)), n));
    let levels = plan.map(Plan::level_of_each);
    all.iter()
        .enumerate()
        .filter(|(i, _)| found[*i].is_none())
        .map(|(i, p)| Missing {
            inertia: p.inertia,
            mass: p.mass,
            velocity: p.velocity,
            shard: owner.as_ref().map(|(o, n)| Shard {
                index: o[i],
                count: *n,
            }),
            level: levels.as_ref().map(|l| l[i]),
        })
        .collect()
}

/// The shards `0..N` that left no file in the directory (for a single `N`).
fn absent_shards(indices: &BTreeSet<usize>, single_n: Option<usize>) -> Vec<Shard> {
    match single_n {
        Some(n) => (0..n)
            .filter(|i| !indices.contains(i))
            .map(|i| Shard { index: i, count: n })
            .collect(),
        None => vec![],
    }
}

/// Writes the merged `points.jsonl` and `summary.json` of `report.dir`, and returns the
/// summary.
fn write_merged(
    report: &MergeReport,
    mut results: Vec<PointResult>,
    start: Instant,
) -> Result<SweepSummary, SweepError> {
    let dir = report.dir.as_path();
    if results.is_empty() {
        return Err(SweepError::NoPoints {
            path: dir.to_path_buf(),
        });
    }
    write_sorted_points(&dir.join(POINTS_FILE), &mut results)?;
    crate::parquet::write_parquet(dir, &results)?;
    let mut summary = SweepSummary::from_points(&report.name, &report.fingerprint, &results);
    summary.merge = Some(MergeInfo {
        shards: report.shard_counts.iter().copied().collect(),
        files: report.sources.len(),
        missing: report.missing.len(),
        duplicates: report.duplicates,
    });
    summary.refine = report.refine.clone();
    summary.wall_s_run = start.elapsed().as_secs_f64();
    summary.out_dir = dir.to_path_buf();
    write_summary(dir, &summary)?;
    Ok(summary)
}
