//! What a run of a refined sweep classifies next ([`next`]): the plan from the results in the
//! results directory, and the run's part of the level to classify.
//!
//! A run without a shard reads its own `points.jsonl` and classifies level after level. A
//! shard also reads the other shards' files and `points.jsonl` (read only; a torn last line
//! of a file being written is skipped), since a level depends on every point of the levels
//! before it. Its part of a level is the level's points dealt as a sweep's points are
//! ([`crate::shard::assign`], by expected cost), so every level is balanced over the shards.

use std::collections::HashSet;
use std::path::Path;

use peel_model::Params;

use super::plan::{Known, Plan, RefineSummary};
use crate::key::PointKey;
use crate::shard::{assign, read_shard_file, shard_indices, Shard};
use crate::store::{read_points_checked, POINTS_FILE};
use crate::{PointResult, SweepDefinition, SweepError};

/// The plan, and what the run does next.
#[derive(Debug)]
pub(crate) struct Next {
    pub plan: Plan,
    /// Every point of the run's part of the planned levels: the records its points file may
    /// hold.
    pub all: Vec<Params>,
    /// The level to classify now and the run's points of it, or `None` when the run has
    /// nothing left to do (the refinement is complete, or the run's part of the pending
    /// level is done and the other shards' is not).
    pub run: Option<(usize, Vec<Params>)>,
}

/// The run's part of `points` (all of them without a shard).
fn share(points: Vec<Params>, shard: Option<Shard>) -> Vec<Params> {
    let Some(s) = shard else { return points };
    let owner = assign(&points, s.count);
    points
        .into_iter()
        .zip(owner)
        .filter(|&(_, o)| o == s.index)
        .map(|(p, _)| p)
        .collect()
}

/// The results a plan is made from: the run's own points file, and for a shard every other
/// points file of `dir` of this sweep. Also the keys of the points in the run's own file.
fn known_results(
    def: &SweepDefinition,
    dir: &Path,
    own: &Path,
    shard: Option<Shard>,
) -> Result<(Known, HashSet<PointKey>), SweepError> {
    let (mine, _) = read_points_checked(own)?;
    let own_keys = mine.iter().map(PointKey::of_record).collect();
    let mut known: Known = mine.into_iter().collect();
    if let Some(s) = shard {
        let fingerprint = def.fingerprint();
        let mut others = vec![dir.join(POINTS_FILE)];
        for j in shard_indices(dir)? {
            // A shard without its shard file has not claimed its part yet: nothing to read.
            if j == s.index || !dir.join(format!("shard.{j}.json")).exists() {
                continue;
            }
            let meta = read_shard_file(dir, j)?;
            if meta.fingerprint != fingerprint {
                return Err(SweepError::ForeignShard {
                    path: dir.join(format!("points.{j}.jsonl")),
                    found: meta.fingerprint,
                    expected: fingerprint,
                });
            }
            others.push(dir.join(format!("points.{j}.jsonl")));
        }
        for path in others.iter().filter(|p| p.exists()) {
            for r in read_points_checked(path)?.0 {
                known.add(r);
            }
        }
    }
    Ok((known, own_keys))
}

/// What the run writing `own` in `dir` classifies next: the pending level (or only `level`,
/// given for a shard run one level at a time, as by a job array per level).
///
/// Refused, naming the level: `level` while an earlier level is incomplete.
pub(crate) fn next(
    def: &SweepDefinition,
    dir: &Path,
    own: &Path,
    shard: Option<Shard>,
    level: Option<usize>,
) -> Result<Next, SweepError> {
    let (known, own_keys) = known_results(def, dir, own, shard)?;
    let plan = Plan::new(def, &known);
    // Each level is dealt on its own, as its shards run it.
    let all = (0..plan.levels.len())
        .flat_map(|l| share(plan.points(l), shard))
        .collect();
    let pending = plan.pending_level();
    let target = match (level, pending) {
        (Some(k), Some(p)) if p < k => {
            let missing = plan.levels[p]
                .iter()
                .filter(|n| known.get(&plan.lattice.key(n)).is_none())
                .count();
            return Err(SweepError::ShardConflict {
                path: dir.to_path_buf(),
                message: format!(
                    "level {k} depends on level {p}, which has {missing} of {} points without \
                     a result: run level {p} of every shard first",
                    plan.levels[p].len()
                ),
            });
        }
        (Some(k), _) => k,
        (None, Some(p)) => p,
        (None, None) => {
            return Ok(Next {
                plan,
                all,
                run: None,
            })
        }
    };
    let points: Vec<Params> = share(plan.points(target), shard)
        .into_iter()
        .filter(|p| !own_keys.contains(&PointKey::of(p)))
        .collect();
    let run = (!points.is_empty()).then_some((target, points));
    Ok(Next { plan, all, run })
}

/// What classifying one batch, or all the batches of a run, did.
#[derive(Debug)]
pub(crate) struct Batch {
    /// Every result of the run's points file.
    pub results: Vec<PointResult>,
    /// Points classified.
    pub computed: usize,
    /// Points found finished at the start.
    pub resumed: usize,
    pub threads: usize,
}

/// Runs a refined sweep's levels: plans them from the results so far ([`next`]) and has
/// `run(all, points, level, first)` classify the run's `points` of the pending level (or of
/// `level`, for a shard run one level at a time) with `all` the records its file may hold,
/// until nothing is left for it. `first` marks the first batch of the run.
pub(crate) fn run_levels(
    def: &SweepDefinition,
    dir: &Path,
    own: &Path,
    shard: Option<Shard>,
    level: Option<usize>,
    mut run: impl FnMut(&[Params], &[Params], usize, bool) -> Result<Batch, SweepError>,
) -> Result<(Batch, RefineSummary), SweepError> {
    let (mut computed, mut resumed, mut threads) = (0, None, 0);
    let mut last = None;
    loop {
        let next = next(def, dir, own, shard, level)?;
        let (k, points) = next
            .run
            .unwrap_or_else(|| (next.plan.levels.len() - 1, Vec::new()));
        // A level's points are in the points file once classified, so the same batch
        // planned twice means the file lost them: stop rather than loop.
        if !points.is_empty() && last == Some((k, points.len())) {
            return Err(SweepError::Corrupt {
                path: own.to_path_buf(),
                line: 0,
                message: format!(
                    "level {k}: {} points classified but not found in the file",
                    points.len()
                ),
            });
        }
        last = Some((k, points.len()));
        // The last call (no points) reads back every result for the run's summary.
        let b = run(&next.all, &points, k, resumed.is_none())?;
        resumed.get_or_insert(b.resumed);
        computed += b.computed;
        threads = threads.max(b.threads);
        if points.is_empty() {
            let all = Batch {
                computed,
                resumed: resumed.unwrap_or(0),
                threads,
                ..b
            };
            return Ok((all, next.plan.summary()));
        }
    }
}
