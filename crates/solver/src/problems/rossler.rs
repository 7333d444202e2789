//! The Rössler system.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// The Rössler system
///
/// ```text
/// y1' = -y2 - y3
/// y2' =  y1 + a y2
/// y3' =  b + y3 (y1 - c)
/// ```
///
/// with the classical `a = b = 0.2`, `c = 5.7` as [`Rossler::CLASSICAL`].
///
/// Source: O. E. Rössler, "An equation for continuous chaos", Phys. Lett. A 57 (1976) 397-398.
/// Lyapunov spectrum for these parameters about `(0.0714, 0, -5.3943)` (J. C. Sprott, *Chaos and
/// Time-Series Analysis*, Oxford 2003, Appendix A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rossler {
    /// Parameter `a` (0.2).
    pub a: f64,
    /// Parameter `b` (0.2).
    pub b: f64,
    /// Parameter `c` (5.7).
    pub c: f64,
}

impl Rossler {
    /// The classical parameters `a = b = 0.2`, `c = 5.7`, for which the spectrum is published.
    pub const CLASSICAL: Self = Self {
        a: 0.2,
        b: 0.2,
        c: 5.7,
    };
    /// A standard initial value.
    pub const Y0: [f64; 3] = [1.0, 1.0, 1.0];
    /// Approximate Lyapunov spectrum for `a = b = 0.2`, `c = 5.7` (Sprott 2003).
    pub const LYAPUNOV_CLASSICAL: [f64; 3] = [0.0714, 0.0, -5.3943];

    /// The initial value [`Rossler::Y0`].
    pub fn initial(&self) -> [f64; 3] {
        Self::Y0
    }
}

impl Problem<3> for Rossler {
    fn rhs_inplace(&self, y: &[f64; 3], dy: &mut [f64; 3]) -> Result<(), OutOfDomain> {
        dy[0] = -y[1] - y[2];
        dy[1] = y[0] + self.a * y[1];
        dy[2] = self.b + y[2] * (y[0] - self.c);
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> Result<(), OutOfDomain> {
        *jac = [
            [0.0, -1.0, -1.0],
            [1.0, self.a, 0.0],
            [y[2], 0.0, y[0] - self.c],
        ];
        Ok(())
    }

    fn jacobian_trace(&self, y: &[f64; 3]) -> Result<f64, OutOfDomain> {
        Ok(self.a + y[0] - self.c)
    }
}

impl JacobianDerivative<3> for Rossler {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 3],
        dj: &mut [[[f64; 3]; 3]; 3],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 3]; 3]; 3];
        dj[0][2][2] = 1.0; // ∂/∂y1 of ∂f3/∂y3 = y1 - c
        dj[2][2][0] = 1.0; // ∂/∂y3 of ∂f3/∂y1 = y3
        Ok(())
    }
}
