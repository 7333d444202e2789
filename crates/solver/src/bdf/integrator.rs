//! The NDF/BDF integrator's state and set-up: [`Bdf`] (the fixed-size difference array a
//! step works in), the constructors, the stop time and the accessors.

use super::differences::{Coeffs, ROWS};
use super::tangent_state::Tangents;
use crate::linalg::Lu;
use crate::{BdfConfig, Common, Formula, OutOfDomain, Problem, SolverError, Stats, StepOutcome};

/// The NDF/BDF integrator over a [`Problem`] (module docs), set by a [`BdfConfig`].
pub struct Bdf<'a, P: Problem<N>, const N: usize> {
    pub(super) problem: &'a P,
    pub(super) cfg: BdfConfig,
    pub(super) rtol: [f64; N],
    pub(super) atol: [f64; N],
    pub(super) coeffs: Coeffs,
    pub(super) newton_tol: f64,
    pub(super) t: f64,
    /// Start of the last accepted step and the state there.
    pub(super) t_prev: f64,
    pub(super) y_prev: [f64; N],
    /// Backward differences at `t`: row `j` is `∇^j y_n` for the step `h`.
    pub(super) d: [[f64; N]; ROWS],
    pub(super) order: usize,
    pub(super) h: f64,
    /// Steps taken since the last change of step size or order.
    pub(super) n_equal: usize,
    pub(super) jac: [[f64; N]; N],
    /// The LU of `I − (h/α_k) J` for the current `h`, order and `J`, when it is current.
    pub(super) lu: Lu<N>,
    pub(super) lu_current: bool,
    pub(super) stats: Stats,
    /// Steps end on this time at the latest ([`Bdf::set_stop_time`]).
    pub(super) stop: f64,
    /// Tangent columns, when attached (`tangents.rs`).
    pub(super) tan: Option<Box<Tangents<N>>>,
}

impl<P: Problem<N>, const N: usize> std::fmt::Debug for Bdf<'_, P, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bdf")
            .field("t", &self.t)
            .field("y", &self.d[0])
            .field("order", &self.order)
            .field("h", &self.h)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl<'a, P: Problem<N>, const N: usize> Bdf<'a, P, N> {
    /// The integrator `cfg` asks for (its formulas, its highest order) from `y0` at `t0`.
    pub fn new(problem: &'a P, cfg: BdfConfig, t0: f64, y0: [f64; N]) -> Result<Self, SolverError> {
        cfg.validate()?;
        let (rtol, atol) = cfg.common.checked_start(t0, &y0)?;
        if problem.mass_matrix().is_some() {
            return Err(SolverError::InvalidConfig {
                field: "mass_matrix",
                reason: "the BDF integrator handles y' = f(y) only".into(),
            });
        }
        let out = |_: OutOfDomain| SolverError::OutOfDomain {
            t: t0,
            y: y0.to_vec(),
        };
        let mut f0 = [0.0; N];
        problem.rhs_inplace(&y0, &mut f0).map_err(out)?;
        let mut jac = [[0.0; N]; N];
        problem.jacobian_inplace(&y0, &mut jac).map_err(out)?;
        // The Newton iteration stops when its remaining error is a fixed fraction κ = 0.03 of
        // what the error test allows (Hairer & Wanner II, Sect. IV.8, Eq. (8.10) with κ
        // between 1e-1 and 1e-2), not below what roundoff permits. RADAU5 and scipy's BDF
        // take min(0.03, √rtol), two to four decades stricter at rtol 1e-8 … 1e-12 in a norm
        // already scaled by the tolerance: on the tape that cost a third right-hand side per
        // step for no gain in accuracy (3.1 against 2.3 per step; BENCHMARKS.md, section 6).
        let r_min = rtol.iter().copied().fold(f64::INFINITY, f64::min);
        let newton_tol = (10.0 * f64::EPSILON / r_min).max(0.03);
        let mut s = Bdf {
            problem,
            rtol,
            atol,
            coeffs: Coeffs::new(cfg.formula == Formula::Ndf),
            newton_tol,
            t: t0,
            t_prev: t0,
            y_prev: y0,
            d: [[0.0; N]; ROWS],
            order: 1,
            h: 0.0,
            n_equal: 0,
            jac,
            lu: Lu::zeroed(),
            lu_current: false,
            stats: Stats {
                n_rhs: 1,
                n_jac: 1,
                ..Stats::default()
            },
            cfg,
            stop: f64::INFINITY,
            tan: None,
        };
        s.h = match s.cfg.common.h0 {
            Some(h) => h,
            None => s.starting_step(&y0, &f0),
        }
        .min(s.cfg.common.h_max);
        s.d[0] = y0;
        for i in 0..N {
            s.d[1][i] = s.h * f0[i];
        }
        Ok(s)
    }

    /// The NDFs (orders 1–5) with the settings `common`.
    pub fn ndf(problem: &'a P, common: Common, t0: f64, y0: [f64; N]) -> Result<Self, SolverError> {
        Self::new(problem, BdfConfig::ndf(common), t0, y0)
    }

    /// The plain BDFs (`κ = 0`, orders 1–5) with the settings `common`.
    // Named for the formulas it builds, as `Bdf::ndf` is; the type is named for the family.
    #[allow(clippy::self_named_constructors)]
    pub fn bdf(problem: &'a P, common: Common, t0: f64, y0: [f64; N]) -> Result<Self, SolverError> {
        Self::new(problem, BdfConfig::bdf(common), t0, y0)
    }

    /// Hairer, Nørsett & Wanner I, Sect. II.4 (the starting step of order 1).
    fn starting_step(&mut self, y0: &[f64; N], f0: &[f64; N]) -> f64 {
        let d0 = self.norm(y0, y0);
        let d1 = self.norm(f0, y0);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y0[i] + h0 * f0[i];
        }
        let mut f1 = [0.0; N];
        self.stats.n_rhs += 1;
        if self.problem.rhs_inplace(&y1, &mut f1).is_err() {
            return h0 * 0.01;
        }
        let mut diff = [0.0; N];
        for i in 0..N {
            diff[i] = f1[i] - f0[i];
        }
        let d2 = self.norm(&diff, y0) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).sqrt()
        };
        (100.0 * h0).min(h1)
    }

    /// The RMS norm of `v` scaled by `atol + rtol |y|`.
    pub(super) fn norm(&self, v: &[f64; N], y: &[f64; N]) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.atol[i] + self.rtol[i] * y[i].abs();
            s += (v[i] / sc).powi(2);
        }
        (s / N as f64).sqrt()
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &[f64; N] {
        &self.d[0]
    }
    /// Start of the last accepted step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    pub fn y_prev(&self) -> &[f64; N] {
        &self.y_prev
    }
    /// The order the next step will use.
    pub fn order(&self) -> usize {
        self.order
    }
    /// The step size the next step will try.
    pub fn h(&self) -> f64 {
        self.h
    }
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// Do not step past `t_stop` in [`Bdf::advance`]; the step that reaches it lands on it.
    pub fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SolverError> {
        if !(t_stop.is_finite() && t_stop >= self.t) {
            return Err(SolverError::InvalidTime {
                reason: format!("stop time {t_stop} is not after t = {}", self.t),
            });
        }
        self.stop = t_stop;
        Ok(())
    }

    /// One accepted step towards the stop time ([`Bdf::set_stop_time`]), as
    /// [`crate::Rodas::step`] does.
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if self.t < self.stop {
            self.step_until(self.stop)?;
        }
        Ok(if self.t >= self.stop {
            StepOutcome::ReachedStop
        } else {
            StepOutcome::Stepped
        })
    }

    pub fn config(&self) -> &BdfConfig {
        &self.cfg
    }
    pub fn problem(&self) -> &'a P {
        self.problem
    }

    /// Integrate to exactly `t_end` and return the state there.
    pub fn integrate_to(&mut self, t_end: f64) -> Result<[f64; N], SolverError> {
        if !(t_end.is_finite() && t_end >= self.t) {
            return Err(SolverError::InvalidTime {
                reason: format!("stop time {t_end} is not after t = {}", self.t),
            });
        }
        while self.t < t_end {
            self.step_until(t_end)?;
        }
        Ok(self.d[0])
    }

    /// The interpolating polynomial of the last step at `t` in `[t − h_last, t]` (and a
    /// little beyond): `y_n + Σ_{j=1..k} ∇^j y_n Π_{i<j} (t − t_n + i h)/((i + 1) h)`, the
    /// backward-difference form of the polynomial through the last `k + 1` points.
    pub fn dense_output(&self, t: f64) -> [f64; N] {
        let mut y = self.d[0];
        let mut p = 1.0;
        for j in 1..=self.order {
            let i = (j - 1) as f64;
            p *= (t - self.t + i * self.h) / ((i + 1.0) * self.h);
            for c in 0..N {
                y[c] += self.d[j][c] * p;
            }
        }
        y
    }
}
