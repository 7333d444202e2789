//! A fast unstable direction that the state never sees: the test of the tangent growth cap.

use super::Linear;

/// `y' = A y` with the lower-triangular
///
/// ```text
/// A = [ λ+   0    0  ]
///     [ 1   −1    0  ]        eigenvalues (λ+, −1, −λ−), default λ+ = λ− = 1e5,
///     [ 0    2   −λ− ]
/// ```
///
/// started at the origin, an equilibrium. The state stays exactly 0, so its error estimate is
/// zero and an adaptive method lets the step grow without bound; the Lyapunov exponents are
/// the eigenvalues, in closed form, and the tangent map over a window of a few milliseconds
/// grows by `e^{λ+ t}` along the first direction. With `h λ+ ≫ 1` an L-stable method's
/// stability function is far from `e^{h λ+}` (Rodas4's is negative for `h λ+ > 4` and tends to
/// 0), so a tangent integration whose steps only the state limits gets `λ+` wrong; a step
/// limit `h λ+ ≤ c` (the solver's tangent growth cap) or tangents inside the error control get
/// it right. The non-zero couplings make the eigenvectors non-orthogonal, so the QR columns mix.
///
/// Source: constructed for this catalogue (the stiff linear model problem of Hairer & Wanner II,
/// Sect. IV.3, with one eigenvalue moved into the right half-plane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastUnstable {
    /// `λ+`, the growth rate (1/s).
    pub growth: f64,
    /// `λ−`, the decay rate of the stiff stable direction (1/s).
    pub decay: f64,
}

impl Default for FastUnstable {
    fn default() -> Self {
        Self {
            growth: 1e5,
            decay: 1e5,
        }
    }
}

impl FastUnstable {
    /// The initial state: the origin.
    pub const Y0: [f64; 3] = [0.0; 3];

    /// The exact Lyapunov exponents, descending.
    pub fn exponents(&self) -> [f64; 3] {
        [self.growth, -1.0, -self.decay]
    }

    pub fn problem(&self) -> Linear<3> {
        Linear::new([
            [self.growth, 0.0, 0.0],
            [1.0, -1.0, 0.0],
            [0.0, 2.0, -self.decay],
        ])
    }
}
