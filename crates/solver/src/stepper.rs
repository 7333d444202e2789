//! [`Stepper`]: what every caller that steps an integrator needs of it, so that the transient
//! of a run, the event location and the Lyapunov estimator are written once for the one-step
//! Rosenbrock methods ([`crate::Rodas`]) and the multistep NDF/BDF ([`crate::Bdf`]).

use crate::events::StepView;
use crate::outcome::StepOutcome;
use crate::{Bdf, Problem, Rodas, SolverError, Stats};

/// An adaptive integrator of the state, one accepted step at a time. The time `t`, the state
/// `y` and the last accepted step with its dense output come from [`StepView`].
pub trait Stepper<const N: usize>: StepView<N> {
    type Problem: Problem<N>;
    fn problem(&self) -> &Self::Problem;
    /// The step size the next step will try.
    fn h(&self) -> f64;
    fn stats(&self) -> &Stats;
    /// Do not step past `t_stop`; the step that reaches it lands on it exactly.
    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SolverError>;
    /// One accepted step (rejected attempts retried with smaller steps), not past the stop
    /// time.
    fn step(&mut self) -> Result<StepOutcome, SolverError>;
}

impl<P: Problem<N>, const N: usize> Stepper<N> for Rodas<'_, P, N> {
    type Problem = P;
    fn problem(&self) -> &P {
        Rodas::problem(self)
    }
    fn h(&self) -> f64 {
        Rodas::h(self)
    }
    fn stats(&self) -> &Stats {
        Rodas::stats(self)
    }
    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SolverError> {
        Rodas::set_stop_time(self, t_stop)
    }
    fn step(&mut self) -> Result<StepOutcome, SolverError> {
        Rodas::step(self)
    }
}

impl<P: Problem<N>, const N: usize> Stepper<N> for Bdf<'_, P, N> {
    type Problem = P;
    fn problem(&self) -> &P {
        Bdf::problem(self)
    }
    fn h(&self) -> f64 {
        Bdf::h(self)
    }
    fn stats(&self) -> &Stats {
        Bdf::stats(self)
    }
    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SolverError> {
        Bdf::set_stop_time(self, t_stop)
    }
    fn step(&mut self) -> Result<StepOutcome, SolverError> {
        Bdf::step(self)
    }
}
