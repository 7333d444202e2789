//! One attempt at a step of size `h`: the stages, the solution and the error estimate, for the
//! configured method (generic over it, so its coefficients are constants in the loops).

use super::integrator::Rodas;
use crate::linalg::add_mass_times;
use crate::tableau::{Method, Rodas4, Rodas5p, Scheme};
use crate::Problem;

/// How an attempt ended.
pub(super) enum Attempt<const N: usize> {
    /// All stages computed: the error norm (infinite if not finite), the new state and `f` there.
    Done {
        err: f64,
        y1: [f64; N],
        f1: [f64; N],
    },
    /// A stage point or the new state left the problem's domain.
    Domain,
    /// `W` could not be factored.
    Singular,
}

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
    /// One attempt with step `h` from the current state. Fills `self.k` (and tangent stages).
    pub(super) fn attempt(&mut self, h: f64) -> Attempt<N> {
        match self.cfg.method {
            Method::Rodas4 => self.attempt_with::<Rodas4>(h),
            Method::Rodas5p => self.attempt_with::<Rodas5p>(h),
        }
    }

    fn attempt_with<M: Scheme>(&mut self, h: f64) -> Attempt<N> {
        if !self.factor_iteration_matrix(h, M::TAB.gamma) {
            return Attempt::Singular;
        }
        let inv_h = 1.0 / h;
        for i in 0..M::TAB.stages {
            let Some(x) = self.state_stage::<M>(i, inv_h) else {
                return Attempt::Domain;
            };
            if self.tangent_stage::<M>(i, &x, inv_h).is_err() {
                return Attempt::Domain;
            }
        }
        let mut y1 = self.y;
        for j in 0..M::TAB.stages {
            let b = M::TAB.b[j];
            for n in 0..N {
                y1[n] += b * self.k[j][n];
            }
        }
        // f(y1): needed as the next step's first stage, and it tells whether y1 is in the domain.
        let mut f1 = [0.0; N];
        self.stats.n_rhs += 1;
        if self.problem.rhs_inplace(&y1, &mut f1).is_err() {
            return Attempt::Domain;
        }
        let mut err = self.state_error(&y1, M::TAB.stages);
        if self.cfg.common.tangent_error_control {
            if let Some(tan) = self.tan.as_deref() {
                err = err.max(tan.error::<M>(&self.cfg));
            }
        }
        if !err.is_finite() {
            err = f64::INFINITY;
        }
        Attempt::Done { err, y1, f1 }
    }

    /// LU of `W = M/(hγ) − J`; `false` if singular.
    fn factor_iteration_matrix(&mut self, h: f64, gamma: f64) -> bool {
        let inv_hg = 1.0 / (h * gamma);
        let mut w = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                let m = match &self.mass {
                    Some(m) => m[i][j],
                    None => (i == j) as u8 as f64,
                };
                w[i][j] = m * inv_hg - self.jac[i][j];
            }
        }
        self.stats.n_lu += 1;
        self.lu.factor(&w)
    }

    /// Stage `i`: `W k_i = f(X_i) + (1/h) M Σ_j c_ij k_j` at `X_i = y0 + Σ_j a_ij k_j`. Returns
    /// the stage point, or `None` if `f` has no value there.
    fn state_stage<M: Scheme>(&mut self, i: usize, inv_h: f64) -> Option<[f64; N]> {
        let mut x = self.y;
        for j in 0..i {
            let a = M::TAB.alpha[i][j];
            if a != 0.0 {
                for n in 0..N {
                    x[n] += a * self.k[j][n];
                }
            }
        }
        let mut fx = self.fy;
        if i > 0 {
            self.stats.n_rhs += 1;
            if self.problem.rhs_inplace(&x, &mut fx).is_err() {
                return None;
            }
        }
        let mut ck = [0.0; N];
        for j in 0..i {
            let c = M::TAB.c[i][j] * inv_h;
            for n in 0..N {
                ck[n] += c * self.k[j][n];
            }
        }
        let mut r = fx;
        add_mass_times(&self.mass, &ck, &mut r);
        self.stats.n_solve += 1;
        self.lu.solve(&mut r);
        self.k[i] = r;
        Some(x)
    }

    /// Hairer's scaled RMS norm of the embedded error estimate `k_s` (the last stage's
    /// increment) of the state.
    fn state_error(&self, y1: &[f64; N], stages: usize) -> f64 {
        let e = &self.k[stages - 1];
        let mut s = 0.0;
        for n in 0..N {
            let sc = self.atol[n] + self.rtol[n] * self.y[n].abs().max(y1[n].abs());
            s += (e[n] / sc).powi(2);
        }
        (s / N as f64).sqrt()
    }
}
