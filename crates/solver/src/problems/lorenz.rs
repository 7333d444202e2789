//! The Lorenz system.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// The Lorenz system
///
/// ```text
/// y1' = σ (y2 - y1)
/// y2' = y1 (ρ - y3) - y2
/// y3' = y1 y2 - β y3
/// ```
///
/// with the classical `σ = 10`, `ρ = 28`, `β = 8/3` as [`Lorenz::CLASSICAL`].
///
/// Source: E. N. Lorenz, "Deterministic nonperiodic flow", J. Atmos. Sci. 20 (1963) 130-141;
/// Hairer, Nørsett & Wanner I, Sect. I.16. Lyapunov spectrum for the classical parameters
/// about `(0.9056, 0, -14.5723)` (J. C. Sprott, *Chaos and Time-Series Analysis*, Oxford 2003,
/// Appendix A); the sum is exactly `-(σ + 1 + β) = -13.6667`, the constant trace of the Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lorenz {
    /// Prandtl number `σ` (10).
    pub sigma: f64,
    /// Rayleigh-number ratio `ρ` (28).
    pub rho: f64,
    /// Geometric factor `β` (8/3).
    pub beta: f64,
}

impl Lorenz {
    /// The classical parameters `σ = 10`, `ρ = 28`, `β = 8/3`, for which the spectrum is published.
    pub const CLASSICAL: Self = Self {
        sigma: 10.0,
        rho: 28.0,
        beta: 8.0 / 3.0,
    };
    /// A standard initial value.
    pub const Y0: [f64; 3] = [1.0, 1.0, 1.0];
    /// Approximate Lyapunov spectrum for the classical parameters (Sprott 2003), to about
    /// ±0.01 for the leading exponent.
    pub const LYAPUNOV_CLASSICAL: [f64; 3] = [0.9056, 0.0, -14.5723];

    /// The initial value [`Lorenz::Y0`].
    pub fn initial(&self) -> [f64; 3] {
        Self::Y0
    }
}

impl Problem<3> for Lorenz {
    fn rhs_inplace(&self, y: &[f64; 3], dy: &mut [f64; 3]) -> Result<(), OutOfDomain> {
        dy[0] = self.sigma * (y[1] - y[0]);
        dy[1] = y[0] * (self.rho - y[2]) - y[1];
        dy[2] = y[0] * y[1] - self.beta * y[2];
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> Result<(), OutOfDomain> {
        *jac = [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - y[2], -1.0, -y[0]],
            [y[1], y[0], -self.beta],
        ];
        Ok(())
    }

    fn jacobian_trace(&self, _y: &[f64; 3]) -> Result<f64, OutOfDomain> {
        Ok(-(self.sigma + 1.0 + self.beta))
    }
}

impl JacobianDerivative<3> for Lorenz {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 3],
        dj: &mut [[[f64; 3]; 3]; 3],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 3]; 3]; 3];
        dj[0][1][2] = -1.0; // ∂/∂y1 of ∂f2/∂y3 = -y1
        dj[0][2][1] = 1.0; // ∂/∂y1 of ∂f3/∂y2 = y1
        dj[1][2][0] = 1.0; // ∂/∂y2 of ∂f3/∂y1 = y2
        dj[2][1][0] = -1.0; // ∂/∂y3 of ∂f2/∂y1 = ρ - y3
        Ok(())
    }
}
