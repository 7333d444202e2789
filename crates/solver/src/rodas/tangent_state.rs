//! The tangent columns' storage and their stage arithmetic ([`Tangents`]), apart from the
//! integrator's methods that attach and read them (`tangents`).

use crate::linalg::{add_mass_times, mat_vec, Lu};
use crate::tableau::{Scheme, SMAX};
use crate::{OutOfDomain, RodasConfig, Stats};

/// `<P as JacobianDerivative<N>>::jacobian_derivative_inplace`, kept by [`Rodas::set_tangents`]
/// so that the step loop needs only `P: Problem<N>`.
pub(super) type DerivativeFn<P, const N: usize> =
    fn(&P, &[f64; N], &mut [[[f64; N]; N]; N]) -> Result<(), OutOfDomain>;

/// The tangent columns and their stage workspace.
pub(super) struct Tangents<P, const N: usize> {
    pub(super) derivative: DerivativeFn<P, N>,
    pub(super) k: usize,
    /// Columns `Y[c]`, each an `N`-vector.
    pub(super) y: [[f64; N]; N],
    /// Stage increments `kY[i][c]`.
    pub(super) stages: [[[f64; N]; N]; SMAX],
    /// `G[m][c] = (∂J/∂y_m) Y[c]`: with it the coupling block of the variational Jacobian,
    /// `(∂(J Y)/∂y) kx`, costs `Σ_m kx_m G[m][c]` per stage.
    pub(super) g: [[[f64; N]; N]; N],
    pub(super) dj: [[[f64; N]; N]; N],
}

impl<P, const N: usize> Tangents<P, N> {
    /// Variational stage: `W kY_i = J(X_i) Ỹ_i + (1/h) M Σ c_ij kY_j + (∂(JY)/∂y) k_i`, with
    /// `Ỹ_i = Y + Σ a_ij kY_j` and the state's stage increment `kx = k_i`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn stage<M: Scheme>(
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
    pub(super) fn solution<M: Scheme>(&self, c: usize, n: usize) -> f64 {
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
