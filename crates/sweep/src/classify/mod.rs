//! Classification of one (I, m, V) point as a pipeline of named stages, each recording its
//! evidence ([`Evidence`], the `evidence` object of a points.jsonl line, with the chain of
//! it in words):
//!
//! 1. **stability** (`stability`): where the fixed point is stable, does the perturbed start
//!    come back, judged against the eigenvalues' decay rate → `fixed_point`.
//! 2. **transient** (`transient`, `windows`): until the window statistics (envelopes and
//!    levels of `α`, `F` and the section) pass a trend test over several windows long against
//!    the slowest time scale, or a cycle is certified at the end of a window (stage 4).
//! 3. **section** (`section`): the Poincaré section `v = V` upward; its near-repeats (lag
//!    `p ≤ max_long_period`, within `shoot_seed_tol`) seed
//! 4. **the cycle's certificate** (`certify`): Newton's method on the Poincaré map by
//!    multiple shooting, at two tolerances, the multipliers stable and the trajectory not
//!    receding → `periodic` (`p ≤ max_period`) or `long_periodic`, decided as soon as it
//!    holds.
//! 5. **exponents** (`exponents`): QR with the exact zero, a sequential test at a few horizons
//!    with honest error bars (`verdict`) → `chaotic`, `marginally_chaotic`, `quasi_periodic`,
//!    `long_periodic`; the attractor watched all along (a change restarts the measurement).
//!    At each look the weighted Birkhoff averages of the section points are the torus
//!    certificate: super-convergent with `λa` consistent with 0 → `quasi_periodic` there.
//! 6. **second indicators**: the 0–1 test on the section series, the power spectrum of `F`
//!    and the Birkhoff digits must not contradict the exponents.
//! 7. **tolerance re-check**: a non-periodic verdict is measured again with every tolerance
//!    divided by `recheck_factor`; a different class there makes the point `undecided`.
//!
//! The files, bottom up: `ctx` (what the stages share: the model, settings, evidence, budget)
//! under the stages' files, under `pipeline` (one start's run: `settle` through
//! stages 1–2, `decide` through 3–7), under `multistart` (every start, and the attractors
//! they reached), under `point` ([`classify()`] and [`classify_seeded`]). What they record is
//! [`crate::record`]'s: the types re-exported here are defined there.
//!
//! Every decision depends on simulated quantities only, so a point's result is the same on
//! any machine and thread count; the wall-time budget is a safety net whose hit is reported
//! as `undecided` with the reason.

pub mod attractors;
mod certify;
mod ctx;
mod exponents;
mod multistart;
mod pipeline;
mod point;
#[doc(hidden)]
pub mod probe;
mod section;
mod spiral;
mod stability;
mod starts;
mod student_t;
mod transient;
mod verdict;
mod windows;

pub use crate::record::{
    ClassifierSettings, Evidence, ExponentEvidence, Fingerprint, Indication, IndicatorEvidence,
    Look, PeriodEvidence, RecheckEvidence, StabilityEvidence, StartKind, TransientEvidence, Trend,
};
pub use attractors::{Placed, Survey};
pub use point::{classify, classify_seeded};

pub use student_t::critical_value;
pub use verdict::{birkhoff_indication, exponents_class, torus_certified};
pub use windows::{WindowStats, STAT_NAMES};
