//! The output directory made ready for a run, and the run's end: the sorted points file,
//! `points.parquet` and the summary.

use std::path::PathBuf;

use peel_model::Params;

use super::options::RunOptions;
use crate::lock::{self, WriterLock};
use crate::{jsonl, shard, store, PointResult, SweepDefinition, SweepError, SweepSummary};

/// The output directory made ready for a run.
pub(super) struct Prepared {
    pub points_path: PathBuf,
    /// The run's points (the shard's, for a sharded run), in the definition's order.
    pub all: Vec<Params>,
    pub moved_aside: Option<PathBuf>,
    /// Held until the run ends: one writer per points file.
    _lock: WriterLock,
}

/// Moves an old directory aside (`force_new`, refused while a run writes in it) or checks
/// that it holds this sweep, takes the lock of the points file, writes `sweep.json`, and
/// claims the shard.
pub(super) fn prepare(def: &SweepDefinition, opts: &RunOptions) -> Result<Prepared, SweepError> {
    let dir = opts.out_dir.as_path();
    let fingerprint = def.fingerprint();
    let points_name = opts.points_name();
    if def.continuation.is_some() && opts.shard.is_some() {
        return Err(SweepError::ShardConflict {
            path: dir.to_path_buf(),
            message: "a continuation sweep runs its lines whole; it cannot be sharded".into(),
        });
    }
    if opts.force_new && opts.shard.is_some() {
        return Err(SweepError::ShardConflict {
            path: dir.to_path_buf(),
            message: "a sharded run cannot start afresh (force_new): the other shards share \
                      the directory; move it aside before starting the shards"
                .into(),
        });
    }
    let moved_aside = if opts.force_new && dir.is_dir() && store::is_results_dir(dir) {
        let _writers = lock::lock_all(dir)?;
        Some(jsonl::move_aside(dir)?)
    } else {
        store::check_out_dir(dir, &fingerprint, &points_name)?;
        None
    };
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
    let lock = lock::lock_points(dir, &points_name)?;
    store::ensure_sweep_file(dir, def, &fingerprint)?;
    let all = match opts.shard {
        Some(s) => {
            let mine = shard::shard_points(def, s);
            shard::claim(dir, def, s, mine.len())?;
            mine
        }
        None => def.points(),
    };
    Ok(Prepared {
        points_path: dir.join(points_name),
        all,
        moved_aside,
        _lock: lock,
    })
}

/// Rewrites the points file sorted and returns the summary of the results (written to
/// `summary.json` by the caller, except for a shard: the merge writes it).
pub(super) fn finish(
    def: &SweepDefinition,
    opts: &RunOptions,
    prepared: &Prepared,
    mut results: Vec<PointResult>,
) -> Result<SweepSummary, SweepError> {
    store::write_sorted_points(&prepared.points_path, &mut results)?;
    if opts.shard.is_none() {
        crate::parquet::write_parquet(&opts.out_dir, &results)?;
    }
    let mut summary = SweepSummary::from_points(&def.name, &def.fingerprint(), &results);
    summary.out_dir = opts.out_dir.clone();
    summary.moved_aside = prepared.moved_aside.clone();
    Ok(summary)
}
