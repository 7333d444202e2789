//! The classifier's bookkeeping per step, for `examples/overhead.rs`: stage 2 (the
//! transient: window sums, the section's event check, the budget tick) run over a fixed span
//! takes exactly the steps of the bare integrator over the same span (the bookkeeping reads
//! the steps and never changes them), so the two CPU times per step differ by the
//! bookkeeping alone.

use std::time::Instant;

use peel_model::TapeModel;
use peel_solver::{SolverError, Stats, StepOutcome, TangentFlow, Task};

use super::ctx::Ctx;
use super::transient;
use crate::record::{ClassifierSettings, Evidence};
use crate::ClassifyError;

/// Stage 2 from `y0` for `span` s, never ending early (no trend test passes, no early
/// certificate, no budget): the integrator's statistics.
#[doc(hidden)]
pub fn transient_span(
    model: &TapeModel,
    s: &ClassifierSettings,
    y0: [f64; 4],
    span: f64,
) -> Result<Stats, ClassifyError> {
    let mut s = s.clone();
    s.t_transient_max = span;
    s.stationary_windows = usize::MAX / 2;
    s.certify_early = false;
    s.wall_budget_s = f64::INFINITY;
    let mut ctx = Ctx {
        model,
        s: &s,
        cfg: s.solver_config(),
        started: Instant::now(),
        stats: Stats::default(),
        ev: Evidence::default(),
        steps: 0,
    };
    transient::run(&mut ctx, 0.0, y0, None, None)?;
    Ok(ctx.stats)
}

/// The integrator the settings choose, from `y0` for `span` s with nothing else done: its
/// statistics.
#[doc(hidden)]
pub fn bare_span(
    model: &TapeModel,
    s: &ClassifierSettings,
    y0: [f64; 4],
    span: f64,
) -> Result<Stats, ClassifyError> {
    struct Bare {
        y0: [f64; 4],
        span: f64,
    }
    impl Task<4> for Bare {
        type Output = Result<Stats, SolverError>;
        fn run<S: TangentFlow<4>>(
            self,
            make: impl Fn(f64, [f64; 4]) -> Result<S, SolverError>,
        ) -> Self::Output {
            let mut solver = make(0.0, self.y0)?;
            solver.set_stop_time(self.span)?;
            while solver.step()? == StepOutcome::Stepped {}
            Ok(*solver.stats())
        }
    }
    let cfg = s.solver_config();
    Ok(s.integrator.configure(&cfg).run(model, Bare { y0, span })?)
}
