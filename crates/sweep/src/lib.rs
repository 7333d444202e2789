//! # peel-sweep: classify (I, m, V) points and sweep the I–m plane in parallel
//!
//! Classifies points of the tape model into classes with the evidence for each, and runs
//! sweeps of them: resumable, sharded over machines, refined where the classes change,
//! walked as continuations; and orbit diagrams along a line.
//!
//! # Map
//!
//! - Read: [`SweepDefinition`] (its [`Axes`] of [`Axis`] values or [`Range`]s, a
//!   [`refine::Refine`], a continuation's [`bifurcation::ParamAxis`]; `sweep.json`) and the
//!   [`ClassifierSettings`] it holds, also a file alone ([`ClassifierSettings::from_file`]).
//! - Written, the [`record`] types: [`PointResult`] (a `points.jsonl` line) with its [`Class`],
//!   [`Attractor`]s, [`ExponentKind`]s, [`record::Evidence`] and [`PointError`] (a
//!   [`ClassifyError`] as recorded, by its [`ErrorKind`]); [`SweepSummary`] (`summary.json`)
//!   with its [`ClassCounts`].
//! - Classify: [`classify()`] one point, [`classify::classify_seeded`] from a neighbour's
//!   final state; [`mod@classify`] is the pipeline of named stages.
//! - Run: [`Runner`] (`Runner::new(def, opts).classifier(..).cancel(..).progress(..).run()`;
//!   [`RunOptions`], [`Progress`]) a definition on a rayon pool into its results directory
//!   ([`store`]), resumable; one [`Shard`] per machine, then [`merge()`] ([`MergeReport`]); a
//!   refined sweep level by level ([`refine::Plan`] on a [`refine::Lattice`]); a continuation
//!   sweep's lines, each point seeded by its neighbour ([`continuation`], the seeds recorded
//!   as [`Seeds`]). A [`Classifier`] (point, settings, seed) does the work: the tape model's
//!   [`TapeClassifier`] by default, the synthetic ones of [`testing`] for the machinery;
//!   [`classify_list`] a list of points without a results directory. [`PointKey`] is a
//!   point's identity in every file.
//! - [`request`]: what the front ends ask for, checked: the tolerances, a trajectory or a
//!   Lyapunov spectrum of one point, a sweep's threads and shard ([`request::RangeError`]).
//! - Around the results: [`table`] (typed columns), [`parquet`] (`points.parquet`),
//!   [`schema`] (the JSON Schemas of every file).
//! - [`bifurcation`]: orbit diagrams along one parameter, [`bifurcation::BifurcationDef`] →
//!   [`bifurcation::BifurcationPoint`]s, walked up and down as a continuation.
//! - [`SweepError`]: what reading, running and writing a sweep can meet.
//!
//! # Layers
//!
//! Within the crate a file uses only files below it; no two use each other. Bottom up:
//!
//! - `class` and `error`; `fields` (reading JSON with errors that name the field) on `error`.
//! - `record`, the file-format types, on those three alone.
//! - `classify` on `record`. Inside: `ctx` (what the stages share) under the stages, which are
//!   under `pipeline` (one start's run), under `multistart` (every start), under `point` (the
//!   entry points).
//! - `continuation` alone (the walk); `bifurcation` on it, its `format` under its work.
//! - `axis` on `fields`; `refine`'s `spec` (the refine object's reader) on `axis` and
//!   `fields`; `definition` on those, the settings reader and `bifurcation`'s `ParamAxis`.
//! - `refine`'s `rule` on the records. On the definition: `shard`'s partition, `refine`'s
//!   lattice and plan (which splits cells by the rule and deals its levels by the
//!   partition); `summary` on the plan's summary; `store` on the records and the summary;
//!   `shard`'s files on the store; `refine`'s step on the store and the shards. `lock` on
//!   `error` alone.
//! - `key` (a point's identity) on the records; `jsonl` (the one JSON-lines store: torn line,
//!   appends, atomic rewrite, move-aside) on `error` and `fields`, under `store` and
//!   `bifurcation`'s store; `classifier` (the trait) on `classify`; `testing` on it.
//! - On top: `table` (the records) under `parquet` (and the store); `schema`;
//!   `continuation`'s `lines` (the classifier's walk of a line); `merge` (the shards, the
//!   store, the plan, the lock, `parquet`); `runner` (the classifier, the lines, the
//!   refinement, the shards, the store, the lock, `parquet`), with its options, the guarded
//!   call and the workers in files of their own.
//!
//! Nothing here draws: the phase diagram of a results directory is `peel-figures`' job,
//! called by the front end after [`Runner::run`] or [`merge()`].

mod axis;
pub mod bifurcation;
mod class;
mod classifier;
pub mod classify;
pub mod continuation;
pub mod definition;
mod error;
mod fields;
mod jsonl;
mod key;
mod lock;
pub mod merge;
pub mod parquet;
pub mod record;
pub mod refine;
pub mod request;
pub mod runner;
pub mod schema;
pub mod shard;
pub mod store;
pub mod summary;
pub mod table;
pub mod testing;

pub use class::Class;
pub use classifier::{Classifier, TapeClassifier};
pub use classify::classify;
pub use definition::{Axes, Axis, Range, SweepDefinition};
pub use error::{ClassifyError, ErrorKind, SweepError, REST_V_REL};
pub use key::PointKey;
pub use merge::{merge, MergeReport};
pub use record::{Attractor, ClassifierSettings, ExponentKind, PointError, PointResult, Seeds};
pub use runner::{classify_list, Progress, RunOptions, Runner};
pub use shard::Shard;
pub use summary::{ClassCounts, SweepSummary};
