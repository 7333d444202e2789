//! # peel-sweep: classify (I, m, V) points and sweep the I–m plane in parallel
//!
//! - [`classify()`]: one point → [`PointResult`] with its [`Class`] and evidence.
//! - [`definition`]: [`SweepDefinition`], read from a JSON file; its points and fingerprint.
//! - [`runner`]: [`run()`] a definition on a rayon pool, appending each result to a
//!   resumable `points.jsonl`, then sorting it and writing `summary.json`.
//! - [`shard`]: a deterministic, cost-balanced partition of a sweep into shards (one per
//!   machine or Slurm array task), and [`shard::merge`] of their results.
//! - [`SweepError`]: the crate's one error type.
//!
//! Nothing here draws: the phase diagram of a results directory is `peel-figures`' job,
//! called by the front end after [`run()`] or [`merge`].

mod classify;
pub mod definition;
mod error;
mod result;
pub mod runner;
pub mod shard;

pub use classify::{classify, ClassifierSettings};
pub use definition::{Axes, Axis, Range, SweepDefinition};
pub use error::SweepError;
pub use result::{Class, PointResult};
pub use runner::{run, run_with, ClassCounts, Progress, RunOptions, SweepSummary};
pub use shard::{merge, MergeReport, Shard};
