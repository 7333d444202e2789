//! Tangent columns integrated with the state: `M Y' = J(y) Y`, the variational equation, as
//! part of one Rosenbrock step of the augmented system (its Jacobian is block lower
//! triangular, so the state's LU of `W` serves every column).

use super::integrator::Rodas;
use super::tangent_state::Tangents;
use crate::linalg::mat_vec;
use crate::tableau::{Scheme, SMAX};
use crate::{JacobianDerivative, OutOfDomain, Problem, SolverError};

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
