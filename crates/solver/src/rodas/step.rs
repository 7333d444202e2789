//! The step loop: retry an attempt with smaller steps until one is accepted, then take it.

use super::attempt::Attempt;
use super::integrator::Rodas;
use crate::growth::{growth_bound, max_real_part};
use crate::tableau::{Method, Rodas4, Rodas5p};
use crate::{Problem, SolverError, StepOutcome};

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
    /// Take one accepted step (retrying rejected attempts with smaller steps).
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if let Some(ts) = self.stop {
            if self.t >= ts {
                return Ok(StepOutcome::ReachedStop);
            }
        }
        if !self.jac_current {
            self.update_jacobian()?;
        }
        let mut reject_streak = 0u32;
        loop {
            if self.stats.n_steps >= self.cfg.common.max_steps {
                return Err(SolverError::TooManySteps {
                    t: self.t,
                    max_steps: self.cfg.common.max_steps,
                });
            }
            let (h, last) = self.next_step_size();
            let h_min = self.cfg.common.h_min_rel * self.t.abs().max(1.0);
            if h < h_min && !last {
                return Err(SolverError::StepSizeTooSmall {
                    t: self.t,
                    h,
                    y: self.y.to_vec(),
                });
            }
            self.stats.n_steps += 1;
            let attempt = self.attempt(h);
            let fixed = self.cfg.fixed_step.is_some();
            match attempt {
                Attempt::Done { err, y1, f1 } if fixed || err <= 1.0 => {
                    self.accept(h, y1, f1);
                    if !fixed {
                        self.propose_after_accept(h, err, reject_streak > 0, last);
                    }
                    return Ok(if last {
                        StepOutcome::ReachedStop
                    } else {
                        StepOutcome::Stepped
                    });
                }
                Attempt::Done { err, .. } => {
                    self.stats.n_rejected += 1;
                    reject_streak += 1;
                    self.h = h * self.shrink_after_error(err);
                }
                Attempt::Domain | Attempt::Singular => {
                    if fixed {
                        return Err(match attempt {
                            Attempt::Singular => SolverError::SingularMatrix { t: self.t, h },
                            _ => self.out_of_domain(),
                        });
                    }
                    if matches!(attempt, Attempt::Domain) {
                        self.stats.n_domain_rejections += 1;
                    }
                    self.stats.n_rejected += 1;
                    reject_streak += 1;
                    self.h = h * 0.25;
                }
            }
        }
    }

    /// The Jacobian at the step's start, shared by all its attempts (and, with tangents, the
    /// coupling block of the variational Jacobian).
    fn update_jacobian(&mut self) -> Result<(), SolverError> {
        self.stats.n_jac += 1;
        if self
            .problem
            .jacobian_inplace(&self.y, &mut self.jac)
            .is_err()
        {
            return Err(self.out_of_domain());
        }
        if self.refresh_tangent_coupling().is_err() {
            return Err(self.out_of_domain());
        }
        self.h_cap = self.growth_cap();
        self.jac_current = true;
        Ok(())
    }

    /// The largest step the tangent growth cap allows from here (`INFINITY` without tangents
    /// or cap). The cheap bound settles most steps; the eigenvalues only the rest.
    fn growth_cap(&mut self) -> f64 {
        let (Some(c), true, None) = (
            self.cfg.tangent_growth_cap,
            self.tan.is_some(),
            self.cfg.fixed_step,
        ) else {
            return f64::INFINITY;
        };
        let h = self.h.min(self.cfg.common.h_max);
        if growth_bound(&self.jac) * h <= c {
            return f64::INFINITY;
        }
        let rho = max_real_part(&self.jac);
        if rho * h <= c {
            return f64::INFINITY;
        }
        self.stats.n_growth_capped += 1;
        c / rho
    }

    /// The size of the next attempt, and whether it lands on the stop time.
    fn next_step_size(&self) -> (f64, bool) {
        let h = self.h.min(self.cfg.common.h_max).min(self.h_cap);
        if let Some(ts) = self.stop {
            // Land on the stop time; stretch a little rather than leave a sliver.
            if self.t + 1.01 * h >= ts {
                return (ts - self.t, true);
            }
        }
        (h, false)
    }

    fn accept(&mut self, h: f64, y1: [f64; N], f1: [f64; N]) {
        self.stats.n_accepted += 1;
        self.t_prev = self.t;
        self.y_prev = self.y;
        match self.cfg.method {
            Method::Rodas4 => self.store_dense_coefficients::<Rodas4>(),
            Method::Rodas5p => self.store_dense_coefficients::<Rodas5p>(),
        }
        self.y = y1;
        self.fy = f1;
        self.t = match self.stop {
            Some(ts) if self.t + h >= ts => ts,
            _ => self.t + h,
        };
        if let Some(tan) = self.tan.as_deref_mut() {
            match self.cfg.method {
                Method::Rodas4 => tan.advance::<Rodas4>(),
                Method::Rodas5p => tan.advance::<Rodas5p>(),
            }
        }
        self.jac_current = false;
    }
}
