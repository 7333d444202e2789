//! The paper's Fig. 2 study, computed without plotting: the singular `m → 0` model
//! ([`TapeDae`](crate::TapeDae)) started on its constraint where a stick phase of the ODE
//! starts, integrated until it breaks down at a fold of `f`, and the ODE from the same state
//! as `m` decreases.
//!
//! - [`folds`] → [`Fold`]: the extrema of `f(·, V)`, where the DAE stops being of index 1.
//! - [`Grid`], [`sample_run`], [`sample_all`] → [`Samples`]: a run sampled every `dt` from
//!   the dense output; [`SlipDetector`]: upward crossings of `v = V` in the samples.
//! - [`ode_state_at_min_v`], [`dae_start`] → a consistent start; [`dae_run`] → [`DaeRun`]
//!   with its [`StepRecord`]s and [`Breakdown`]; [`ode_from_dae_start`] →
//!   [`DaeComparison`].
//!
//! Errors are [`StudyError`](crate::StudyError)s: a bad parameter, a bad setting, or a
//! failed integration (the DAE's breakdown is a result, not an error).

mod folds;
mod run;
mod sampled;

pub use folds::{folds, Fold};
pub use run::{
    dae_run, dae_start, ode_from_dae_start, ode_state_at_min_v, Breakdown, DaeComparison, DaeRun,
    StepRecord,
};
pub use sampled::{sample_all, sample_run, Grid, RunEnd, Samples, SlipDetector};
