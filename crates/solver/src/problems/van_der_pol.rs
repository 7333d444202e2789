//! Van der Pol's equation (VDPOL), in the Test Set's scaled form and unscaled.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// Van der Pol's equation in the scaled, singularly perturbed form (VDPOL):
///
/// ```text
/// y1' = y2
/// y2' = ((1 - y1²) y2 - y1) / ε
/// ```
///
/// with `ε = 1e-6` by default.
///
/// Source: Hairer & Wanner II, Sect. IV.10, problem VDPOL (the van der Pol equation (10.3))
/// with Hairer's initial value `y(0) = (2, -0.66)` ([`VanDerPol::Y0`]), `t ∈ [0, 2]`; and
/// Mazzia & Magherini, Test Set, release 2.4, problem VDPOL: the unscaled equation
/// `x'' = μ (1 - x²) x' - x`, `μ = 1000`, `x(0) = 2`, `x'(0) = 0`, `s ∈ [0, 2000]`, which is this
/// form under `t = s/μ`, `y1 = x`, `y2 = μ dx/ds`, `ε = 1/μ²`. The Test Set reference at
/// `s = 2000` therefore gives [`VanDerPol::Y_REF_T2`], the solution at `t = 2` from
/// [`VanDerPol::Y0_TEST_SET`] `= (2, 0)` (NOT from `(2, -0.66)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VanDerPol {
    /// The stiffness parameter `ε` (default `1e-6`).
    pub eps: f64,
}

impl Default for VanDerPol {
    fn default() -> Self {
        Self { eps: 1e-6 }
    }
}

impl VanDerPol {
    /// Hairer's initial value `y(0) = (2, -0.66)` (close to the slow manifold).
    pub const Y0: [f64; 2] = [2.0, -0.66];
    /// The Test Set's initial value `y(0) = (2, 0)` (an initial layer of width `O(ε)` follows).
    pub const Y0_TEST_SET: [f64; 2] = [2.0, 0.0];
    /// End of the standard time span `[0, 2]`.
    pub const T_END: f64 = 2.0;
    /// Reference solution at `t = 2` for `ε = 1e-6`, `y(0) = (2, 0)`: the Test Set (release
    /// 2.4, VDPOL) values `x(2000) = 0.1706167732170469e1`, `x'(2000) = -0.8928097010248125e-3`,
    /// scaled by `y2 = μ x'` (`μ = 1000`).
    pub const Y_REF_T2: [f64; 2] = [1.706167732170469, -0.8928097010248125];
    /// Reference solution at `t = 2` for `ε = 1e-6` from Hairer's `y(0) = (2, -0.66)`: computed
    /// for this catalogue with SciPy's `Radau` and the exact Jacobian at `rtol = 1e-11, 1e-12,
    /// 1e-13` (`atol = rtol/100`), which agree to `3e-15` relative
    /// (`tests/data/independent_references.py`). It differs from [`VanDerPol::Y_REF_T2`] by
    /// `1.7e-7` relative: the two initial values give different solutions.
    pub const Y_REF_T2_HAIRER: [f64; 2] = [1.706167437543183, -0.892810016551113];

    /// A problem with the given `ε`.
    pub fn new(eps: f64) -> Self {
        Self { eps }
    }

    /// Hairer's initial value `y(0) = (2, -0.66)`.
    pub fn initial(&self) -> [f64; 2] {
        Self::Y0
    }
}

impl Problem<2> for VanDerPol {
    fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<(), OutOfDomain> {
        let e = self.eps;
        *jac = [
            [0.0, 1.0],
            [(-2.0 * y[0] * y[1] - 1.0) / e, (1.0 - y[0] * y[0]) / e],
        ];
        Ok(())
    }

    fn jacobian_trace(&self, y: &[f64; 2]) -> Result<f64, OutOfDomain> {
        Ok((1.0 - y[0] * y[0]) / self.eps)
    }
}

impl JacobianDerivative<2> for VanDerPol {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 2],
        dj: &mut [[[f64; 2]; 2]; 2],
    ) -> Result<(), OutOfDomain> {
        let e = self.eps;
        *dj = [[[0.0; 2]; 2]; 2];
        dj[0][1][0] = -2.0 * y[1] / e;
        dj[0][1][1] = -2.0 * y[0] / e;
        dj[1][1][0] = -2.0 * y[0] / e;
        Ok(())
    }
}

/// Van der Pol's oscillator in the unscaled (Liénard-free) form
///
/// ```text
/// y1' = y2
/// y2' = μ (1 - y1²) y2 - y1
/// ```
///
/// with `y(0) = (2, 0)`. It has an attracting limit cycle for every `μ > 0`, so its largest
/// Lyapunov exponent is 0 and the other is negative (their sum is the time average of
/// `μ (1 - y1²)` over the cycle): the limit-cycle test of the Lyapunov code. For `μ = 1000` it is
/// the Test Set's VDPOL (`s ∈ [0, 2000]`, reference [`VanDerPolMu::Y_REF_MU1000_T2000`]).
///
/// Source: Hairer & Wanner II, Sect. IV.1 (eq. (1.5')) and Sect. IV.10; Mazzia & Magherini,
/// Test Set, release 2.4, problem VDPOL.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VanDerPolMu {
    /// The damping parameter `μ` (default 1).
    pub mu: f64,
}

impl Default for VanDerPolMu {
    fn default() -> Self {
        Self { mu: 1.0 }
    }
}

impl VanDerPolMu {
    /// Initial value `y(0) = (2, 0)`.
    pub const Y0: [f64; 2] = [2.0, 0.0];
    /// End of the Test Set's time span for `μ = 1000`.
    pub const T_END_MU1000: f64 = 2000.0;
    /// Reference solution at `t = 2000` for `μ = 1000` (Mazzia & Magherini, Test Set, release
    /// 2.4, VDPOL, computed with RADAU in extended precision).
    pub const Y_REF_MU1000_T2000: [f64; 2] = [0.1706167732170469e1, -0.8928097010248125e-3];

    /// A problem with the given `μ`.
    pub fn new(mu: f64) -> Self {
        Self { mu }
    }

    /// The initial value `y(0) = (2, 0)`.
    pub fn initial(&self) -> [f64; 2] {
        Self::Y0
    }
}

impl Problem<2> for VanDerPolMu {
    fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
        dy[0] = y[1];
        dy[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<(), OutOfDomain> {
        let mu = self.mu;
        *jac = [
            [0.0, 1.0],
            [-2.0 * mu * y[0] * y[1] - 1.0, mu * (1.0 - y[0] * y[0])],
        ];
        Ok(())
    }

    fn jacobian_trace(&self, y: &[f64; 2]) -> Result<f64, OutOfDomain> {
        Ok(self.mu * (1.0 - y[0] * y[0]))
    }
}

impl JacobianDerivative<2> for VanDerPolMu {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 2],
        dj: &mut [[[f64; 2]; 2]; 2],
    ) -> Result<(), OutOfDomain> {
        let mu = self.mu;
        *dj = [[[0.0; 2]; 2]; 2];
        dj[0][1][0] = -2.0 * mu * y[1];
        dj[0][1][1] = -2.0 * mu * y[0];
        dj[1][1][0] = -2.0 * mu * y[0];
        Ok(())
    }
}
