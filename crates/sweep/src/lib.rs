//! # peel-sweep: classify (I, m, V) points and sweep the I–m plane in parallel
//!
//! - [`classify()`]: one point → [`PointResult`] with its [`Class`] and evidence.
//! - [`bifurcation`]: orbit diagrams along one parameter, walked up and down as a
//!   continuation, resumable ([`bifurcation::run`]).
//! - [`continuation`]: walking one parameter up and down, each point seeded by the last
//!   one's final state ([`classify::classify_seeded`]).
//! - [`definition`]: [`SweepDefinition`], read from a JSON file; its points and fingerprint.
//!   [`ClassifierSettings::from_file`] reads a classifier settings file the same way.
//! - [`store`]: the results directory (`sweep.json`, the points files, atomic rewrites,
//!   resume with a torn last line tolerated); one writer per points file, by a lock.
//! - [`runner`]: [`run()`] a definition on a rayon pool, appending each result to a
//!   resumable `points.jsonl`, then sorting it and writing `summary.json`.
//! - [`summary`]: [`SweepSummary`] (`summary.json`) and [`ClassCounts`].
//! - [`refine`]: refined sweeps, level by level where the classes change: the lattice of
//!   points, the [`refine::Plan`] of levels from the results, the split rule
//!   ([`refine::same_region`]).
//! - [`request`]: what the front ends ask for, checked: the tolerances, a trajectory or a
//!   Lyapunov spectrum of one point, a sweep's threads and shard ([`request::RangeError`]).
//! - [`schema`]: the JSON Schemas of definitions, settings, points lines and summaries.
//! - [`table`]: the points as flattened, typed columns; [`parquet`] writes them to
//!   `points.parquet` when a sweep or a merge finishes.
//! - [`shard`]: a deterministic, cost-balanced partition of a sweep into [`Shard`]s (one per
//!   machine or Slurm array task), and [`merge()`] of their results ([`MergeReport`]).
//! - [`SweepError`]: what reading, running and writing a sweep can meet;
//!   [`ClassifyError`]: why a point has no class, recorded as a [`PointError`] by its
//!   [`ErrorKind`].
//!
//! Within the crate a module uses only those below it. At the bottom `class` and `error`,
//! then `result` (which shares `ClassifierSettings` with `classify`, the one pair that
//! use each other); `definition` uses its `axis` and `settings` readers (and their
//! `fields` helpers) and the `refine` object's reader; `refine`'s lattice, rule and plan
//! use the definition and results, `summary` the plan's summary; `store` the definition,
//! results and summary; `shard` the store; `refine`'s step the store and the shards;
//! `merge` the shards, the store, the plan and the `lock`; `continuation` stands alone (the
//! walk), `bifurcation` uses it and the error type (the definition takes its `ParamAxis`),
//! `lines` the classifier and the results; `runner` all of them. `table` uses the
//! results; `parquet` the table and the store; `schema` the definition, results and
//! summary (the settings' schema is `result`'s, beside the settings every record holds).
//!
//! Nothing here draws: the phase diagram of a results directory is `peel-figures`' job,
//! called by the front end after [`run()`] or [`merge()`].

mod axis;
pub mod bifurcation;
mod class;
pub mod classify;
pub mod continuation;
pub mod definition;
mod error;
mod fields;
mod lines;
mod lock;
pub mod merge;
pub mod parquet;
pub mod refine;
pub mod request;
mod result;
pub mod runner;
pub mod schema;
mod settings;
pub mod shard;
pub mod store;
pub mod summary;
pub mod table;

pub use class::Class;
pub use classify::{classify, ClassifierSettings};
pub use definition::{Axes, Axis, Range, SweepDefinition};
pub use error::{ClassifyError, ErrorKind, SweepError, REST_V_REL};
pub use lines::Seeded;
pub use merge::{merge, MergeReport};
pub use result::{Attractor, ExponentKind, PointError, PointResult};
pub use runner::{run, run_seeded, run_until, run_with, Progress, RunOptions};
pub use shard::Shard;
pub use summary::{ClassCounts, SweepSummary};
