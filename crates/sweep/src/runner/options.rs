//! What a run is asked to do ([`RunOptions`]) and what it reports as it goes ([`Progress`]).

use std::path::{Path, PathBuf};

use crate::shard::Shard;
use crate::{store, ClassCounts, PointResult};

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
    /// A refined sweep's shard: classify only this level (the earlier ones must be complete
    /// in the directory), as a job array per level does. Otherwise every level in turn.
    pub level: Option<usize>,
}

impl RunOptions {
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            threads: 0,
            force_new: false,
            shard: None,
            level: None,
        }
    }

    /// The points file this run writes: `points.jsonl`, or the shard's.
    pub(super) fn points_name(&self) -> String {
        match self.shard {
            Some(s) => s.points_file(),
            None => store::POINTS_FILE.to_string(),
        }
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
    /// The level being classified, for a refined sweep (`total` counts the levels so far).
    pub level: Option<usize>,
    /// Where an existing directory was moved by `force_new` (first call only).
    pub moved_aside: Option<&'a Path>,
    /// Whether a torn last line was cut off `points.jsonl` (first call only).
    pub torn_line_dropped: bool,
}
