//! Sharding a sweep over many machines (e.g. a Slurm job array): the partition and the
//! files that say which partition a shard's points belong to. [`crate::merge()`] combines
//! the shards.
//!
//! # The partition
//!
//! [`Shard`] `I/N` (0-based: `0/4` … `3/4`, as `SLURM_ARRAY_TASK_ID` of `--array=0-3`) is
//! a deterministic part of the sweep's points: the points are ordered by their
//! [`expected_cost`], most expensive first (ties in the order of
//! [`crate::SweepDefinition::points`]), and dealt round-robin, rank `r` to shard `r mod N`. Every
//! shard gets a mix of expensive and cheap points, the parts differ in size by at most one
//! point, and the partition depends only on the points and `N` (not on the machine, the
//! thread count or the classifier settings).
//!
//! # The files
//!
//! All shards write into the one output directory, which they share:
//!
//! - `sweep.json`: written by whichever shard starts first (created atomically: a temporary
//!   file hard-linked into place, so shards starting together never see a partial file;
//!   an identical existing file is accepted, a different one refused).
//! - `points.<I>.jsonl`: shard `I`'s results, with the append-and-flush and resume of
//!   `points.jsonl` (see [`crate::store`]); sorted when the shard finishes.
//! - `shard.<I>.json`: [`ShardFile`], which sweep (fingerprint) and which partition (`N`)
//!   `points.<I>.jsonl` belongs to. A shard rerun with a different `N` or definition into
//!   the same directory is refused.
//!
//! A shard writes neither `summary.json` nor the diagram: the merge does, from all shards.
//!
//! `partition` holds the partition ([`Shard`], [`assign`]), `files` the shard files; the
//! partition uses only the definition, so a refined sweep's plan deals its levels with it
//! below the store.

mod files;
mod partition;

pub use files::{existing_shard_counts, read_shard_file, shard_indices, ShardFile};
pub use partition::{assign, expected_cost, shard_points, shard_sizes, Shard, MAX_SHARDS};

pub(crate) use files::claim;
