//! Tangent columns integrated with the state: `M Y' = J(y) Y`, the variational equation, as
//! part of one Rosenbrock step of the augmented system (its Jacobian is block lower
//! triangular, so the state's LU of `W` serves every column).

use super::Rodas;
use crate::linalg::{add_mass_times, mat_vec, Lu};
use crate::tableau::{Scheme, SMAX};
use crate::{JacobianDerivative, OutOfDomain, Problem, RodasConfig, SolverError, Stats};

/// `<P as JacobianDerivative<N>>::jacobian_derivative_inplace`, kept by [`Rodas::set_tangents`]
/// so that the step loop needs only `P: Problem<N>`.
type DerivativeFn<P, const N: usize> =
    fn(&P, &[f64; N], &mut [[[f64; N]; N]; N]) -> Result<(), OutOfDomain>;

/// The tangent columns and their stage workspace.
pub(super) struct Tangents<P, const N: usize> {
    derivative: DerivativeFn<P, N>,
    k: usize,
    /// Columns `Y[c]`, each an `N`-vector.
    y: [[f64; N]; N],
    /// Stage increments `kY[i][c]`.
    stages: [[[f64; N]; N]; SMAX],
    /// `G[m][c] = (∂J/∂y_m) Y[c]`: with it the coupling block of the variational Jacobian,
    /// `(∂(J Y)/∂y) kx`, costs `Σ_m kx_m G[m][c]` per stage.
    g: [[[f64; N]; N]; N],
    dj: [[[f64; N]; N]; N],
}

impl<P: JacobianDerivative<N>, const N: usize> Rodas<'_, P, N> {
    /// Attach `cols.len()` tangent columns `Y(t0) = cols`, integrated with the state from now on.
    ///
    /// Only for problems that provide the Jacobian's derivative; for any other it does not
    /// compile:
    ///
    /// ```compile_fail
    /// use peel_solver::{RodasConfig, OutOfDomain, Problem, Rodas};
    /// struct Decay;
    /// impl Problem<1> for Decay {
    ///     fn rhs_inplace(&self, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), OutOfDomain> {
    ///         dy[0] = -y[0];
    ///         Ok(())
    ///     }
    ///     fn jacobian_inplace(&self, _: &[f64; 1], j: &mut [[f64; 1]; 1]) -> Result<(), OutOfDomain> {
    ///         j[0][0] = -1.0;
    ///         Ok(())
    ///     }
    /// }
    /// let mut s = Rodas::new(&Decay, RodasConfig::default(), 0.0, [1.0]).unwrap();
    /// s.set_tangents(&[[1.0]]).unwrap(); // Decay: JacobianDerivative<1> is not satisfied
    /// ```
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
            stages: [[[0.0; N]; N]; SMAX],
            g: [[[0.0; N]; N]; N],
            dj: [[[0.0; N]; N]; N],
        });
        t.y[..cols.len()].copy_from_slice(cols);
        self.tan = Some(t);
        Ok(())
    }
}

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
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

    /// With tangents: the Jacobian's derivative at the step's start and `G` from it.
    pub(super) fn refresh_tangent_coupling(&mut self) -> Result<(), OutOfDomain> {
        let Some(tan) = self.tan.as_deref_mut() else {
            return Ok(());
        };
        self.stats.n_jac_derivative += 1;
        (tan.derivative)(self.problem, &self.y, &mut tan.dj)?;
        for m in 0..N {
            for c in 0..tan.k {
                tan.g[m][c] = mat_vec(&tan.dj[m], &tan.y[c]);
            }
        }
        Ok(())
    }

    /// With tangents: their stage `i`, after the state's, at the stage point `x` (the
    /// Jacobian there is `J(y0)` for the first stage, evaluated anew for the others).
    pub(super) fn tangent_stage<M: Scheme>(
        &mut self,
        i: usize,
        x: &[f64; N],
        inv_h: f64,
    ) -> Result<(), OutOfDomain> {
        let Some(tan) = self.tan.as_deref_mut() else {
            return Ok(());
        };
        let mut jx = self.jac;
        if i > 0 {
            self.stats.n_jac += 1;
            self.problem.jacobian_inplace(x, &mut jx)?;
        }
        tan.stage::<M>(
            i,
            &jx,
            &self.k[i],
            inv_h,
            &self.mass,
            &self.lu,
            &mut self.stats,
        );
        Ok(())
    }
}

impl<P, const N: usize> Tangents<P, N> {
    /// Variational stage: `W kY_i = J(X_i) Ỹ_i + (1/h) M Σ c_ij kY_j + (∂(JY)/∂y) k_i`, with
    /// `Ỹ_i = Y + Σ a_ij kY_j` and the state's stage increment `kx = k_i`.
    #[allow(clippy::too_many_arguments)]
    fn stage<M: Scheme>(
        &mut self,
        i: usize,
        jx: &[[f64; N]; N],
        kx: &[f64; N],
        inv_h: f64,
        mass: &Option<[[f64; N]; N]>,
        lu: &Lu<N>,
        stats: &mut Stats,
    ) {
        for c in 0..self.k {
            let mut yt = self.y[c];
            let mut ck = [0.0; N];
            for j in 0..i {
                let a = M::TAB.alpha[i][j];
                let cc = M::TAB.c[i][j] * inv_h;
                for n in 0..N {
                    yt[n] += a * self.stages[j][c][n];
                    ck[n] += cc * self.stages[j][c][n];
                }
            }
            let mut r = mat_vec(jx, &yt);
            add_mass_times(mass, &ck, &mut r);
            for m in 0..N {
                let s = kx[m];
                if s != 0.0 {
                    for n in 0..N {
                        r[n] += s * self.g[m][c][n];
                    }
                }
            }
            stats.n_solve += 1;
            lu.solve(&mut r);
            self.stages[i][c] = r;
        }
    }

    /// Column `c`, component `n` of the new tangents: `Y + Σ b_j kY_j`.
    #[inline]
    fn solution<M: Scheme>(&self, c: usize, n: usize) -> f64 {
        let mut s = self.y[c][n];
        for j in 0..M::TAB.stages {
            s += M::TAB.b[j] * self.stages[j][c][n];
        }
        s
    }

    /// The accepted step's new columns.
    pub(super) fn advance<M: Scheme>(&mut self) {
        for c in 0..self.k {
            for n in 0..N {
                self.y[c][n] = self.solution::<M>(c, n);
            }
        }
    }

    /// The scaled RMS norm of the tangents' error estimate `kY_s`, with the tangent tolerances.
    pub(super) fn error<M: Scheme>(&self, cfg: &RodasConfig) -> f64 {
        let mut s = 0.0;
        for c in 0..self.k {
            for n in 0..N {
                let y0 = self.y[c][n];
                let y1 = self.solution::<M>(c, n);
                let sc = cfg.common.tangent_atol + cfg.common.tangent_rtol * y0.abs().max(y1.abs());
                s += (self.stages[M::TAB.stages - 1][c][n] / sc).powi(2);
            }
        }
        (s / (self.k * N) as f64).sqrt()
    }
}
