//! The Rodas integrator's state and set-up: [`Rodas`] (the fixed-size arrays a step works
//! in), `new`, the stop time and the accessors.

use super::tangent_state::Tangents;
use crate::linalg::Lu;
use crate::tableau::SMAX;
use crate::{OutOfDomain, Problem, RodasConfig, SolverError, Stats, StepOutcome};

/// A Rodas method ([`crate::Method`], Rodas4 by default) applied to `M y' = f(y)`, optionally
/// with `k` tangent columns.
///
/// Everything lives in fixed-size arrays inside the struct: a step allocates nothing.
pub struct Rodas<'a, P: Problem<N>, const N: usize> {
    pub(super) problem: &'a P,
    pub(super) cfg: RodasConfig,
    pub(super) rtol: [f64; N],
    pub(super) atol: [f64; N],
    pub(super) mass: Option<[[f64; N]; N]>,
    pub(super) t: f64,
    pub(super) y: [f64; N],
    /// `f(y)`, kept from the acceptance test of the previous step (it is stage 1's value).
    pub(super) fy: [f64; N],
    pub(super) jac: [[f64; N]; N],
    pub(super) jac_current: bool,
    /// Proposed next step size.
    pub(super) h: f64,
    /// The tangent growth cap's limit on this step (`INFINITY` when it does not bind).
    pub(super) h_cap: f64,
    /// The previous accepted step's error (clamped below) and size, for the controllers.
    pub(super) err_prev: f64,
    pub(super) h_prev_acc: Option<f64>,
    pub(super) stop: Option<f64>,
    pub(super) stats: Stats,
    // Dense output of the last accepted step.
    pub(super) t_prev: f64,
    pub(super) y_prev: [f64; N],
    /// `d1, d2, d3` of the dense output.
    pub(super) d: [[f64; N]; 3],
    // Workspace.
    pub(super) k: [[f64; N]; SMAX],
    pub(super) lu: Lu<N>,
    pub(super) tan: Option<Box<Tangents<P, N>>>,
}

impl<'a, P: Problem<N>, const N: usize> Rodas<'a, P, N> {
    /// Set up the integration of `problem` from `(t0, y0)`.
    pub fn new(
        problem: &'a P,
        cfg: RodasConfig,
        t0: f64,
        y0: [f64; N],
    ) -> Result<Self, SolverError> {
        cfg.validate()?;
        let (rtol, atol) = cfg.common.checked_start(t0, &y0)?;
        let mut fy = [0.0; N];
        problem
            .rhs_inplace(&y0, &mut fy)
            .map_err(|OutOfDomain| SolverError::OutOfDomain {
                t: t0,
                y: y0.to_vec(),
            })?;
        let mut s = Rodas {
            problem,
            rtol,
            atol,
            mass: problem.mass_matrix(),
            t: t0,
            y: y0,
            fy,
            jac: [[0.0; N]; N],
            jac_current: false,
            h: 0.0,
            err_prev: 1.0,
            h_prev_acc: None,
            h_cap: f64::INFINITY,
            stop: None,
            stats: Stats {
                n_rhs: 1,
                ..Stats::default()
            },
            t_prev: t0,
            y_prev: y0,
            d: [[0.0; N]; 3],
            k: [[0.0; N]; SMAX],
            lu: Lu::zeroed(),
            tan: None,
            cfg,
        };
        s.h = match (s.cfg.fixed_step, s.cfg.common.h0) {
            (Some(h), _) | (None, Some(h)) => h,
            (None, None) => s.starting_step()?,
        };
        Ok(s)
    }

    /// Do not step past `t_stop`; the step that reaches it lands on it exactly.
    pub fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SolverError> {
        if !(t_stop.is_finite() && t_stop >= self.t) {
            return Err(SolverError::InvalidTime {
                reason: format!("stop time {t_stop} is not after t = {}", self.t),
            });
        }
        self.stop = Some(t_stop);
        Ok(())
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }
    /// `f(y)` at the current state.
    pub fn dy(&self) -> &[f64; N] {
        &self.fy
    }
    /// Start of the last accepted step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    pub fn y_prev(&self) -> &[f64; N] {
        &self.y_prev
    }
    /// The step size the next step will try.
    pub fn h(&self) -> f64 {
        self.h
    }
    pub fn stats(&self) -> &Stats {
        &self.stats
    }
    pub fn config(&self) -> &RodasConfig {
        &self.cfg
    }
    pub fn problem(&self) -> &'a P {
        self.problem
    }

    /// Integrate to exactly `t_end` and return the state there.
    pub fn integrate_to(&mut self, t_end: f64) -> Result<[f64; N], SolverError> {
        self.set_stop_time(t_end)?;
        while self.t < t_end {
            if self.step()? == StepOutcome::ReachedStop {
                break;
            }
        }
        Ok(self.y)
    }

    /// The error for a state outside the problem's domain at the current time.
    pub(super) fn out_of_domain(&self) -> SolverError {
        SolverError::OutOfDomain {
            t: self.t,
            y: self.y.to_vec(),
        }
    }
}

impl<P: Problem<N>, const N: usize> std::fmt::Debug for Rodas<'_, P, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rodas")
            .field("t", &self.t)
            .field("y", &self.y)
            .field("h", &self.h)
            .field("tangents", &self.tangents().len())
            .field("stats", &self.stats)
            .finish()
    }
}
