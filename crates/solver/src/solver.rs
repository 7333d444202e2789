//! The adaptive Rodas integrator, with optional tangent columns.

use crate::linalg::Lu;
use crate::rodas::{ALPHA, B, C, GAMMA, H, ORDER, S};
use crate::{Config, Controller, JacobianDerivative, OutOfDomain, Problem, SolverError, Stats};

/// What a call to [`Rodas::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// One step was accepted; the stop time is still ahead.
    Stepped,
    /// The accepted step ended exactly on the stop time.
    ReachedStop,
}

/// `<P as JacobianDerivative<N>>::jacobian_derivative_inplace`, kept by [`Rodas::set_tangents`]
/// so that the step loop needs only `P: Problem<N>`.
type DerivativeFn<P, const N: usize> =
    fn(&P, &[f64; N], &mut [[[f64; N]; N]; N]) -> Result<(), OutOfDomain>;

/// Tangent columns integrated with the state: `M Y' = J(y) Y` (the variational equation).
struct Tangents<P, const N: usize> {
    derivative: DerivativeFn<P, N>,
    k: usize,
    /// Columns `Y[c]`, each an `N`-vector.
    y: [[f64; N]; N],
    /// Stage increments `kY[i][c]`.
    stages: [[[f64; N]; N]; S],
    /// `G[m][c] = (∂J/∂y_m) Y[c]`: with it the coupling block of the variational Jacobian,
    /// `(∂(J Y)/∂y) kx`, costs `Σ_m kx_m G[m][c]` per stage.
    g: [[[f64; N]; N]; N],
    dj: [[[f64; N]; N]; N],
}

/// Rodas4 applied to `M y' = f(y)`, optionally with `k` tangent columns.
///
/// Everything lives in fixed-size arrays inside the struct: a step allocates nothing.
pub struct Rodas<'a, P: Problem<N>, const N: usize> {
    problem: &'a P,
    cfg: Config,
    rtol: [f64; N],
    atol: [f64; N],
    mass: Option<[[f64; N]; N]>,
    t: f64,
    y: [f64; N],
    /// `f(y)`, kept from the acceptance test of the previous step (it is stage 1's value).
    fy: [f64; N],
    jac: [[f64; N]; N],
    jac_current: bool,
    /// Proposed next step size.
    h: f64,
    /// The previous accepted step's error (clamped below) and size, for the controllers.
    err_prev: f64,
    h_prev_acc: Option<f64>,
    stop: Option<f64>,
    stats: Stats,
    // Dense output of the last accepted step.
    t_prev: f64,
    y_prev: [f64; N],
    d1: [f64; N],
    d2: [f64; N],
    // Workspace.
    k: [[f64; N]; S],
    lu: Lu<N>,
    tan: Option<Box<Tangents<P, N>>>,
}

impl<'a, P: Problem<N>, const N: usize> Rodas<'a, P, N> {
    /// Set up the integration of `problem` from `(t0, y0)`.
    pub fn new(problem: &'a P, cfg: Config, t0: f64, y0: [f64; N]) -> Result<Self, SolverError> {
        cfg.validate()?;
        let rtol = cfg.rtol.resolve::<N>("rtol")?;
        let atol = cfg.atol.resolve::<N>("atol")?;
        if rtol.iter().any(|&r| r <= 0.0) {
            return Err(SolverError::InvalidConfig {
                field: "rtol",
                reason: "every component must be > 0".into(),
            });
        }
        if !t0.is_finite() {
            return Err(SolverError::InvalidTime {
                reason: format!("t0 = {t0} is not finite"),
            });
        }
        if let Some((index, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SolverError::InvalidInitialState { index, value });
        }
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
            stop: None,
            stats: Stats {
                n_rhs: 1,
                ..Stats::default()
            },
            t_prev: t0,
            y_prev: y0,
            d1: [0.0; N],
            d2: [0.0; N],
            k: [[0.0; N]; S],
            lu: Lu::zeroed(),
            tan: None,
            cfg,
        };
        s.h = match (s.cfg.fixed_step, s.cfg.h0) {
            (Some(h), _) | (None, Some(h)) => h,
            (None, None) => s.starting_step()?,
        };
        Ok(s)
    }

    /// The tangent columns (empty without tangents).
    pub fn tangents(&self) -> &[[f64; N]] {
        match &self.tan {
            Some(t) => &t.y[..t.k],
            None => &[],
        }
    }

    /// Mutable tangent columns, for re-orthonormalisation between steps (a one-step method
    /// may restart from any state at a step boundary).
    pub fn tangents_mut(&mut self) -> &mut [[f64; N]] {
        match &mut self.tan {
            Some(t) => &mut t.y[..t.k],
            None => &mut [],
        }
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
    pub fn config(&self) -> &Config {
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

    /// The continuous solution at `t` in the last accepted step `[t_prev, t]` (order 3,
    /// Hairer & Wanner II Sect. VI.4). Outside it the polynomial extrapolates.
    #[inline]
    pub fn dense_output(&self, t: f64) -> [f64; N] {
        let mut out = [0.0; N];
        self.dense_output_into(t, &mut out);
        out
    }

    #[inline]
    pub fn dense_output_into(&self, t: f64, out: &mut [f64; N]) {
        let h = self.t - self.t_prev;
        if h == 0.0 {
            *out = self.y;
            return;
        }
        let th = (t - self.t_prev) / h;
        let th1 = 1.0 - th;
        for i in 0..N {
            out[i] = th1 * self.y_prev[i] + th * (self.y[i] + th1 * (self.d1[i] + th * self.d2[i]));
        }
    }

    /// Hairer's starting step (Hairer, Nørsett & Wanner I, Sect. II.4, p. 169).
    fn starting_step(&mut self) -> Result<f64, SolverError> {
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
            return Ok(1e-6_f64.min(self.cfg.h_max));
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
            Err(OutOfDomain) => return Ok((h0 * 0.01).min(self.cfg.h_max)),
        };
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (ORDER as f64 + 1.0))
        };
        Ok((100.0 * h0).min(h1).min(self.cfg.h_max))
    }

    /// Take one accepted step (retrying rejected attempts with smaller steps).
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if let Some(ts) = self.stop {
            if self.t >= ts {
                return Ok(StepOutcome::ReachedStop);
            }
        }
        if !self.jac_current {
            self.stats.n_jac += 1;
            self.problem
                .jacobian_inplace(&self.y, &mut self.jac)
                .map_err(|OutOfDomain| SolverError::OutOfDomain {
                    t: self.t,
                    y: self.y.to_vec(),
                })?;
            if let Some(tan) = self.tan.as_deref_mut() {
                self.stats.n_jac_derivative += 1;
                (tan.derivative)(self.problem, &self.y, &mut tan.dj).map_err(|OutOfDomain| {
                    SolverError::OutOfDomain {
                        t: self.t,
                        y: self.y.to_vec(),
                    }
                })?;
                for m in 0..N {
                    for c in 0..tan.k {
                        tan.g[m][c] = mat_vec(&tan.dj[m], &tan.y[c]);
                    }
                }
            }
            self.jac_current = true;
        }
        let mut reject_streak = 0u32;
        loop {
            if self.stats.n_steps >= self.cfg.max_steps {
                return Err(SolverError::TooManySteps {
                    t: self.t,
                    max_steps: self.cfg.max_steps,
                });
            }
            let mut h = self.h.min(self.cfg.h_max);
            let mut last = false;
            if let Some(ts) = self.stop {
                // Land on the stop time; stretch a little rather than leave a sliver.
                if self.t + 1.01 * h >= ts {
                    h = ts - self.t;
                    last = true;
                }
            }
            let h_min = self.cfg.h_min_rel * self.t.abs().max(1.0);
            if h < h_min && !last {
                return Err(SolverError::StepSizeTooSmall { t: self.t, h });
            }
            self.stats.n_steps += 1;
            let attempt = self.attempt(h);
            let fixed = self.cfg.fixed_step.is_some();
            match attempt {
                Attempt::Done { err, y1, f1 } if fixed || err <= 1.0 => {
                    self.accept(h, y1, f1);
                    if !fixed {
                        let fac = self.controller_factor(h, err);
                        let fac = if reject_streak > 0 { fac.min(1.0) } else { fac };
                        let h_new = h * fac;
                        // After a step shortened to hit the stop time, keep the longer proposal.
                        self.h = if last { h_new.max(self.h) } else { h_new };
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
                    let fac = if err.is_finite() {
                        (self.cfg.safety * err.powf(-1.0 / ORDER as f64))
                            .clamp(self.cfg.fac_min, 1.0)
                    } else {
                        0.25
                    };
                    self.h = h * fac;
                }
                Attempt::Domain | Attempt::Singular => {
                    if fixed {
                        return Err(match attempt {
                            Attempt::Singular => SolverError::SingularMatrix { t: self.t, h },
                            _ => SolverError::OutOfDomain {
                                t: self.t,
                                y: self.y.to_vec(),
                            },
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
                let err_c = err.max(1e-10);
                let standard = c.safety * err_c.powf(-0.25);
                let f = match self.h_prev_acc {
                    Some(h_acc) => {
                        let gus =
                            c.safety * (h / h_acc) * (self.err_prev / (err_c * err_c)).powf(0.25);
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

    fn accept(&mut self, h: f64, y1: [f64; N], f1: [f64; N]) {
        self.stats.n_accepted += 1;
        self.t_prev = self.t;
        self.y_prev = self.y;
        for i in 0..N {
            let mut a = 0.0;
            let mut b = 0.0;
            for j in 0..5 {
                a += H[0][j] * self.k[j][i];
                b += H[1][j] * self.k[j][i];
            }
            self.d1[i] = a;
            self.d2[i] = b;
        }
        self.y = y1;
        self.fy = f1;
        self.t = match self.stop {
            Some(ts) if self.t + h >= ts => ts,
            _ => self.t + h,
        };
        if let Some(tan) = self.tan.as_deref_mut() {
            for c in 0..tan.k {
                for i in 0..N {
                    let mut s = tan.y[c][i];
                    for j in 0..S {
                        s += B[j] * tan.stages[j][c][i];
                    }
                    tan.y[c][i] = s;
                }
            }
        }
        self.jac_current = false;
    }

    /// One attempt with step `h` from the current state. Fills `self.k` (and tangent stages).
    fn attempt(&mut self, h: f64) -> Attempt<N> {
        // W = M/(hγ) − J.
        let inv_hg = 1.0 / (h * GAMMA);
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
        if !self.lu.factor(&w) {
            return Attempt::Singular;
        }
        let inv_h = 1.0 / h;
        let mut fx = [0.0; N];
        let mut jx = [[0.0; N]; N];
        for i in 0..S {
            // Stage point.
            let mut x = self.y;
            for j in 0..i {
                let a = ALPHA[i][j];
                if a != 0.0 {
                    for n in 0..N {
                        x[n] += a * self.k[j][n];
                    }
                }
            }
            if i == 0 {
                fx = self.fy;
            } else {
                self.stats.n_rhs += 1;
                if self.problem.rhs_inplace(&x, &mut fx).is_err() {
                    return Attempt::Domain;
                }
            }
            // rhs = f(X_i) + (1/h) M Σ c_ij k_j.
            let mut ck = [0.0; N];
            for j in 0..i {
                let c = C[i][j] * inv_h;
                for n in 0..N {
                    ck[n] += c * self.k[j][n];
                }
            }
            let mut r = fx;
            add_mass_times(&self.mass, &ck, &mut r);
            self.stats.n_solve += 1;
            self.lu.solve(&mut r);
            self.k[i] = r;

            if let Some(tan) = self.tan.as_deref_mut() {
                // Variational stage: W kY_i = J(X_i) Ỹ_i + (1/h) M Σ c_ij kY_j + (∂(JY)/∂y) k_i.
                if i == 0 {
                    jx = self.jac;
                } else {
                    self.stats.n_jac += 1;
                    if self.problem.jacobian_inplace(&x, &mut jx).is_err() {
                        return Attempt::Domain;
                    }
                }
                let kx = self.k[i];
                for c in 0..tan.k {
                    let mut yt = tan.y[c];
                    let mut ck = [0.0; N];
                    for j in 0..i {
                        let a = ALPHA[i][j];
                        let cc = C[i][j] * inv_h;
                        for n in 0..N {
                            yt[n] += a * tan.stages[j][c][n];
                            ck[n] += cc * tan.stages[j][c][n];
                        }
                    }
                    let mut r = mat_vec(&jx, &yt);
                    add_mass_times(&self.mass, &ck, &mut r);
                    for m in 0..N {
                        let s = kx[m];
                        if s != 0.0 {
                            for n in 0..N {
                                r[n] += s * tan.g[m][c][n];
                            }
                        }
                    }
                    self.stats.n_solve += 1;
                    self.lu.solve(&mut r);
                    tan.stages[i][c] = r;
                }
            }
        }
        let mut y1 = self.y;
        for j in 0..S {
            for n in 0..N {
                y1[n] += B[j] * self.k[j][n];
            }
        }
        // f(y1): needed as the next step's first stage, and it tells whether y1 is in the domain.
        let mut f1 = [0.0; N];
        self.stats.n_rhs += 1;
        if self.problem.rhs_inplace(&y1, &mut f1).is_err() {
            return Attempt::Domain;
        }
        let e = &self.k[S - 1];
        let mut s = 0.0;
        for n in 0..N {
            let sc = self.atol[n] + self.rtol[n] * self.y[n].abs().max(y1[n].abs());
            s += (e[n] / sc).powi(2);
        }
        let mut err = (s / N as f64).sqrt();
        if let (Some(tan), true) = (self.tan.as_deref(), self.cfg.tangent_error_control) {
            let mut s = 0.0;
            for c in 0..tan.k {
                for n in 0..N {
                    let y0 = tan.y[c][n];
                    let mut y1 = y0;
                    for j in 0..S {
                        y1 += B[j] * tan.stages[j][c][n];
                    }
                    let sc = self.cfg.tangent_atol + self.cfg.tangent_rtol * y0.abs().max(y1.abs());
                    s += (tan.stages[S - 1][c][n] / sc).powi(2);
                }
            }
            err = err.max((s / (tan.k * N) as f64).sqrt());
        }
        if !err.is_finite() {
            err = f64::INFINITY;
        }
        Attempt::Done { err, y1, f1 }
    }
}

impl<P: JacobianDerivative<N>, const N: usize> Rodas<'_, P, N> {
    /// Attach `cols.len()` tangent columns `Y(t0) = cols`, integrated with the state from now on.
    pub fn set_tangents(&mut self, cols: &[[f64; N]]) -> Result<(), SolverError> {
        if cols.is_empty() || cols.len() > N {
            return Err(SolverError::TooManyTangents {
                requested: cols.len(),
                dim: N,
            });
        }
        let mut t = Box::new(Tangents {
            derivative: <P as JacobianDerivative<N>>::jacobian_derivative_inplace,
            k: cols.len(),
            y: [[0.0; N]; N],
            stages: [[[0.0; N]; N]; S],
            g: [[[0.0; N]; N]; N],
            dj: [[[0.0; N]; N]; N],
        });
        t.y[..cols.len()].copy_from_slice(cols);
        self.tan = Some(t);
        Ok(())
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

enum Attempt<const N: usize> {
    Done {
        err: f64,
        y1: [f64; N],
        f1: [f64; N],
    },
    Domain,
    Singular,
}

#[inline]
fn mat_vec<const N: usize>(a: &[[f64; N]; N], x: &[f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    for i in 0..N {
        let mut s = 0.0;
        for j in 0..N {
            s += a[i][j] * x[j];
        }
        r[i] = s;
    }
    r
}

#[inline]
fn add_mass_times<const N: usize>(mass: &Option<[[f64; N]; N]>, v: &[f64; N], out: &mut [f64; N]) {
    match mass {
        None => {
            for n in 0..N {
                out[n] += v[n];
            }
        }
        Some(m) => {
            let mv = mat_vec(m, v);
            for n in 0..N {
                out[n] += mv[n];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y' = A y` with `A = [[-1, 2], [-2, -1]]` (eigenvalues −1 ± 2i): exact solution
    /// `e^{-t} R(2t) y0`, rotating clockwise.
    struct Spiral;
    impl Problem<2> for Spiral {
        fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
            dy[0] = -y[0] + 2.0 * y[1];
            dy[1] = -2.0 * y[0] - y[1];
            Ok(())
        }
        fn jacobian_inplace(
            &self,
            _y: &[f64; 2],
            j: &mut [[f64; 2]; 2],
        ) -> Result<(), OutOfDomain> {
            *j = [[-1.0, 2.0], [-2.0, -1.0]];
            Ok(())
        }
    }
    impl JacobianDerivative<2> for Spiral {
        fn jacobian_derivative_inplace(
            &self,
            _y: &[f64; 2],
            dj: &mut [[[f64; 2]; 2]; 2],
        ) -> Result<(), OutOfDomain> {
            *dj = [[[0.0; 2]; 2]; 2];
            Ok(())
        }
    }
    fn spiral_exact(t: f64, y0: [f64; 2]) -> [f64; 2] {
        let (s, c) = (2.0 * t).sin_cos();
        let e = (-t).exp();
        [e * (c * y0[0] + s * y0[1]), e * (-s * y0[0] + c * y0[1])]
    }

    #[test]
    fn fixed_step_error_falls_at_order_four() {
        let y0 = [1.0, 0.5];
        let exact = spiral_exact(2.0, y0);
        let err = |h: f64| {
            let mut s = Rodas::new(&Spiral, Config::default().with_fixed_step(h), 0.0, y0).unwrap();
            let y = s.integrate_to(2.0).unwrap();
            ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt()
        };
        let (e1, e2, e3) = (err(0.04), err(0.02), err(0.01));
        let p1 = (e1 / e2).log2();
        let p2 = (e2 / e3).log2();
        assert!(
            (3.7..4.4).contains(&p1) && (3.7..4.4).contains(&p2),
            "orders {p1} {p2} (errors {e1:e} {e2:e} {e3:e})"
        );
    }

    #[test]
    fn tangents_of_a_linear_problem_are_the_flow_matrix() {
        // For y' = A y, Y(t) = exp(A t) exactly; each tangent column must equal the state
        // solution started from the unit vector, to the tolerance.
        let cfg = Config::default()
            .with_rtol(1e-10)
            .with_atol(1e-12)
            .with_tangent_tol(1e-10, 1e-12);
        let mut s = Rodas::new(&Spiral, cfg, 0.0, [1.0, 0.5]).unwrap();
        s.set_tangents(&[[1.0, 0.0], [0.0, 1.0]]).unwrap();
        s.integrate_to(1.5).unwrap();
        for (c, e) in [[1.0, 0.0], [0.0, 1.0]].iter().enumerate() {
            let ex = spiral_exact(1.5, *e);
            for i in 0..2 {
                assert!(
                    (s.tangents()[c][i] - ex[i]).abs() < 1e-8,
                    "col {c}: {:?} vs {ex:?}",
                    s.tangents()[c]
                );
            }
        }
    }

    #[test]
    fn dense_output_matches_step_ends_and_interior() {
        let y0 = [1.0, 0.5];
        let mut s = Rodas::new(
            &Spiral,
            Config::default().with_rtol(1e-9).with_atol(1e-12),
            0.0,
            y0,
        )
        .unwrap();
        s.set_stop_time(3.0).unwrap();
        let mut worst: f64 = 0.0;
        while s.step().unwrap() == StepOutcome::Stepped {
            assert_eq!(s.dense_output(s.t()), *s.y());
            assert_eq!(s.dense_output(s.t_prev()), *s.y_prev());
            for th in [0.25, 0.5, 0.75] {
                let t = s.t_prev() + th * (s.t() - s.t_prev());
                let y = s.dense_output(t);
                let ex = spiral_exact(t, y0);
                worst = worst.max((y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()));
            }
        }
        assert!(worst < 1e-7, "dense output error {worst:e}");
    }

    #[test]
    fn stops_exactly_and_counts_work() {
        let mut s = Rodas::new(&Spiral, Config::default(), 0.0, [1.0, 0.0]).unwrap();
        s.integrate_to(1.0).unwrap();
        assert_eq!(s.t(), 1.0);
        let st = s.stats();
        assert_eq!(st.n_steps, st.n_accepted + st.n_rejected);
        assert_eq!(st.n_lu, st.n_steps);
        assert!(st.n_accepted > 5);
    }

    #[test]
    fn rejects_bad_configuration() {
        let e =
            Rodas::new(&Spiral, Config::default().with_rtol(-1.0), 0.0, [1.0, 0.0]).unwrap_err();
        assert!(
            matches!(e, SolverError::InvalidConfig { field: "rtol", .. }),
            "{e}"
        );
        let e = Rodas::new(
            &Spiral,
            Config::default().with_atol_vec(vec![1.0]),
            0.0,
            [1.0, 0.0],
        )
        .unwrap_err();
        assert!(
            matches!(e, SolverError::InvalidConfig { field: "atol", .. }),
            "{e}"
        );
        let e = Rodas::new(&Spiral, Config::default(), 0.0, [f64::NAN, 0.0]).unwrap_err();
        assert!(
            matches!(e, SolverError::InvalidInitialState { index: 0, .. }),
            "{e}"
        );
    }
}
