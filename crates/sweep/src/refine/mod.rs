//! Refined sweeps: a coarse grid, refined level by level where the classes change.
//!
//! A definition with `"refine": {"axes": ["inertia", "mass"], "levels": L, "max_points": N}`
//! ([`Refine`]) classifies its grid (level 0), then splits every cell of the I–m plane (in
//! log coordinates, at each V) whose corners are not in one region ([`same_region`]: a
//! different class, or an `undecided` or `failed` corner) and classifies the cell's centre
//! and edge midpoints (level 1), and so on up to level `L` or `max_points` ([`Plan`]).
//!
//! - [`lattice`]: where the points of every level lie ([`Lattice`], [`Node`], [`Cell`]),
//!   each with exact coordinates, so that points are keyed by their bits as a grid's are.
//! - [`plan`]: the levels as a function of the results ([`Plan`], [`Known`], [`Stop`]).
//! - `rule`: when a cell is split ([`same_region`], [`splits`]).
//! - `step`: what a run (or a shard, one level at a time) classifies next, and
//!   `run_levels`, the loop over levels the runner hands its classifier to, so a killed
//!   run resumes at the level it was in.
//! - `spec`: reading the `refine` object of a definition; the definition uses it alone,
//!   the rest of `refine` uses the definition.
//!
//! Everything a level needs is in the points files, so a refined sweep resumes, shards and
//! merges like a grid: a shard's part of each level is dealt by expected cost, and
//! [`crate::merge()`] plans the levels from all the shards' results.

pub mod lattice;
pub mod plan;
mod rule;
pub(crate) mod spec;
mod step;

pub use lattice::{Cell, Lattice, Node};
pub use plan::{Known, Plan, RefineSummary, Stop};
pub use rule::{same_region, splits};
pub use spec::{Refine, MAX_LEVELS, REFINED_AXES};

pub(crate) use step::{run_levels, Batch};
