//! A damped rotation in a non-normal basis, with a closed-form solution.

use super::Linear;

/// A non-stiff oscillatory linear problem: a damped rotation `y' = A y` with complex eigenvalues
/// `α ± iω` (default `-0.1 ± 2i`), in a non-normal basis:
///
/// ```text
/// A = S B S⁻¹,  B = [ α  ω ],  S = [ 1  1 ],  S⁻¹ = [ 1  -1 ],
///                   [-ω  α ]       [ 0  1 ]         [ 0   1 ]
/// A = [ α - ω   2ω   ]        (default [ -2.1  4.0 ])
///     [  -ω   α + ω ]                  [ -2.0  1.9 ]
/// ```
///
/// Exact solution `y(t) = S e^{αt} R(ωt) S⁻¹ y0`, `R(θ) = [[cos θ, sin θ], [-sin θ, cos θ]]`;
/// the problem itself is [`DampedRotation::problem`].
///
/// Source: constructed for this catalogue (the linear test equation `y' = λ y` with complex
/// `λ`, Hairer & Wanner II, Sect. IV.2, written as a real system).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedRotation {
    /// Real part of the eigenvalues (default -0.1).
    pub alpha: f64,
    /// Imaginary part of the eigenvalues (default 2).
    pub omega: f64,
}

impl Default for DampedRotation {
    fn default() -> Self {
        Self {
            alpha: -0.1,
            omega: 2.0,
        }
    }
}

impl DampedRotation {
    /// Default initial value.
    pub const Y0: [f64; 2] = [1.0, 0.5];
    /// A standard end time (a little over three periods for `ω = 2`).
    pub const T_END: f64 = 10.0;

    /// The problem `y' = A y`.
    pub fn problem(&self) -> Linear<2> {
        Linear::new(self.matrix())
    }

    /// The matrix `A`.
    pub fn matrix(&self) -> [[f64; 2]; 2] {
        let (a, w) = (self.alpha, self.omega);
        [[a - w, 2.0 * w], [-w, a + w]]
    }

    /// The default initial value.
    pub fn initial(&self) -> [f64; 2] {
        Self::Y0
    }

    /// The exact solution at `t` from [`DampedRotation::Y0`] at `t = 0`.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        self.exact_from(t, &Self::Y0)
    }

    /// The exact solution at `t` from `y0` at `t = 0`.
    pub fn exact_from(&self, t: f64, y0: &[f64; 2]) -> [f64; 2] {
        // z = S⁻¹ y0
        let z = [y0[0] - y0[1], y0[1]];
        let (s, c) = (self.omega * t).sin_cos();
        let g = (self.alpha * t).exp();
        let w = [g * (c * z[0] + s * z[1]), g * (-s * z[0] + c * z[1])];
        // y = S w
        [w[0] + w[1], w[1]]
    }
}
