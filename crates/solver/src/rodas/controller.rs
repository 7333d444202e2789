//! The step size: the first one, the proposal after an accepted step (Hairer's predictive
//! controller or PI, [`Controller`]), and the cut after a rejected one.

use super::integrator::Rodas;
use crate::tableau::{Method, Rodas4, Rodas5p, Scheme};
use crate::{Controller, OutOfDomain, Problem, SolverError};

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
    /// Hairer's starting step (Hairer, Nørsett & Wanner I, Sect. II.4, p. 169).
    pub(super) fn starting_step(&mut self) -> Result<f64, SolverError> {
        let norm = |v: &[f64; N], y: &[f64; N], this: &Self| -> f64 {
            let mut s = 0.0;
            for i in 0..N {
                let sc = this.atol[i] + this.rtol[i] * y[i].abs();
                s += (v[i] / sc).powi(2);
            }
            (s / N as f64).sqrt()
        };
        if self.mass.is_some() {
            // With a (possibly singular) mass matrix f is not y': start small, the
            // controller grows it.
            return Ok(1e-6_f64.min(self.cfg.common.h_max));
        }
        let d0 = norm(&self.y, &self.y, self);
        let d1 = norm(&self.fy, &self.y, self);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        if let Some(ts) = self.stop {
            h0 = h0.min((ts - self.t).abs().max(f64::MIN_POSITIVE));
        }
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = self.y[i] + h0 * self.fy[i];
        }
        let mut f1 = [0.0; N];
        self.stats.n_rhs += 1;
        let d2 = match self.problem.rhs_inplace(&y1, &mut f1) {
            Ok(()) => {
                let mut diff = [0.0; N];
                for i in 0..N {
                    diff[i] = f1[i] - self.fy[i];
                }
                norm(&diff, &self.y, self) / h0
            }
            Err(OutOfDomain) => return Ok((h0 * 0.01).min(self.cfg.common.h_max)),
        };
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (self.cfg.method.order() as f64 + 1.0))
        };
        Ok((100.0 * h0).min(h1).min(self.cfg.common.h_max))
    }

    /// Set the next step size after an accepted step of size `h` with error `err`. After
    /// rejections in the same step it may not grow; after a step shortened to hit the stop
    /// time (`last`) the longer of the old and the new proposal is kept.
    pub(super) fn propose_after_accept(&mut self, h: f64, err: f64, rejected: bool, last: bool) {
        let fac = self.controller_factor(h, err);
        let fac = if rejected { fac.min(1.0) } else { fac };
        let h_new = h * fac;
        self.h = if last { h_new.max(self.h) } else { h_new };
    }

    /// `1/q` for the method's error estimate `O(h^q)`: the exponent of every proposal.
    fn inv_err_exponent(&self) -> f64 {
        match self.cfg.method {
            Method::Rodas4 => const { 1.0 / Rodas4::TAB.err_exponent as f64 },
            Method::Rodas5p => const { 1.0 / Rodas5p::TAB.err_exponent as f64 },
        }
    }

    /// `h_new / h` after an attempt rejected with error `err > 1` (a quarter if not finite).
    pub(super) fn shrink_after_error(&self, err: f64) -> f64 {
        if err.is_finite() {
            (self.cfg.safety * err.powf(-self.inv_err_exponent())).clamp(self.cfg.fac_min, 1.0)
        } else {
            0.25
        }
    }

    /// `h_new / h` after an accepted step of size `h` with error `err` (and record them).
    fn controller_factor(&mut self, h: f64, err: f64) -> f64 {
        let c = &self.cfg;
        let fac = match c.controller {
            Controller::Pi { beta1, beta2 } => {
                let err_c = err.max(1e-10);
                let f = c.safety * err_c.powf(-beta1) * self.err_prev.powf(beta2);
                self.err_prev = err_c;
                f
            }
            Controller::Predictive => {
                // rodas.f: the standard proposal, and after the first accepted step the
                // predictive one of Gustafsson (Hairer & Wanner II, Sect. IV.8), whichever is
                // smaller; err_{n-1} is floored at 1e-2 as there.
                let q = self.inv_err_exponent();
                let err_c = err.max(1e-10);
                let standard = c.safety * err_c.powf(-q);
                let f = match self.h_prev_acc {
                    Some(h_acc) => {
                        let gus =
                            c.safety * (h / h_acc) * (self.err_prev / (err_c * err_c)).powf(q);
                        standard.min(gus.clamp(c.fac_min, c.fac_max))
                    }
                    None => standard,
                };
                self.err_prev = err.max(1e-2);
                f
            }
        };
        self.h_prev_acc = Some(h);
        fac.clamp(c.fac_min, c.fac_max)
    }
}
