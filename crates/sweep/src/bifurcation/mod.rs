//! Orbit (bifurcation) diagrams along one parameter: at each value, after a transient, the
//! chosen state variable at every upward crossing of the section `v = V`, and the largest
//! non-trivial Lyapunov exponent `λ1` by QR with the flow direction as the exact zero
//! (Benettin et al. 1980; the zero as in the classifier), walked as a continuation
//! ([`crate::continuation`]): up the values from the perturbed fixed point, and down them
//! from it, each point started where the previous one ended, so that coexisting attractors
//! show as two branches.
//!
//! Each point gets a [`Band`] from its own numbers, a quick indication and not the
//! classifier's verdict: `fixed_point` (the section velocity stays within `1e-5 V`),
//! `periodic` (at most 16 distinct section values, each seen twice, and `λ1` not
//! significantly positive), `chaotic` (`λ1 > max(zero_tol, 3 stderr)`), else `aperiodic`.
//! `peel classify` at a point gives the verdict with its evidence.
//!
//! - [`BifurcationDef`]: the line along a [`ParamAxis`], the [`Variable`] recorded, the times
//!   and tolerances (`bifurcation.json`); [`BifurcationPoint`]: one value of one leg with its
//!   [`Band`] (a line of `bifurcation.jsonl`). Both in `format`, below the work on them.
//! - [`point`]: the work of one step; [`run()`]: the legs in parallel, resumable.

mod format;
mod point;
mod store;

pub use format::{Band, BifurcationDef, BifurcationPoint, ParamAxis, Variable};
pub use point::point;
pub use store::{read_points, run, BIFURCATION_FILE, DEFINITION_FILE};
