//! A linear index-1 DAE with a closed-form solution.

use super::Linear;

/// A linear index-1 DAE with a singular mass matrix `M = diag(1, 1, 0)`: a harmonic oscillator
/// driven through an algebraic variable,
///
/// ```text
/// y1' = y2
/// y2' = y2 - 2 y3
///  0  = y1 + y2 - 2 y3          (y3 = (y1 + y2)/2, ∂g/∂y3 = -2 ≠ 0: index 1)
/// ```
///
/// Eliminating `y3` gives `y2' = -y1`, so `y1 = a cos t + b sin t`, `y2 = -a sin t + b cos t`,
/// `y3 = (y1 + y2)/2` with `(a, b) = (y1(0), y2(0))`. The initial value must be consistent:
/// `y3(0) = (y1(0) + y2(0))/2`; the default is `y(0) = (1, 0, 1/2)`. The problem itself is
/// [`LinearDae::problem`].
///
/// Source: constructed for this catalogue; semi-explicit index-1 systems `M y' = f(y)` as
/// integrated by Rodas: Hairer & Wanner II, Sect. VI.1 and VI.4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LinearDae;

impl LinearDae {
    /// Default (consistent) initial value.
    pub const Y0: [f64; 3] = [1.0, 0.0, 0.5];
    /// A standard end time (a little over three periods).
    pub const T_END: f64 = 20.0;
    /// The matrix `A` of `M y' = A y`.
    pub const A: [[f64; 3]; 3] = [[0.0, 1.0, 0.0], [0.0, 1.0, -2.0], [1.0, 1.0, -2.0]];
    /// The mass matrix `diag(1, 1, 0)`.
    pub const M: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]];

    /// The problem `M y' = A y`.
    pub fn problem(&self) -> Linear<3> {
        Linear::new(Self::A).with_mass(Self::M)
    }

    /// The default initial value.
    pub fn initial(&self) -> [f64; 3] {
        Self::Y0
    }

    /// The consistent initial value for the differential components `(y1, y2)`.
    pub fn consistent(y1: f64, y2: f64) -> [f64; 3] {
        [y1, y2, 0.5 * (y1 + y2)]
    }

    /// The exact solution at `t` from [`LinearDae::Y0`] at `t = 0`.
    pub fn exact(&self, t: f64) -> [f64; 3] {
        self.exact_from(t, &Self::Y0)
    }

    /// The exact solution at `t` from the differential components of `y0` at `t = 0` (its
    /// algebraic component is ignored: the solution is the consistent one).
    pub fn exact_from(&self, t: f64, y0: &[f64; 3]) -> [f64; 3] {
        let (s, c) = t.sin_cos();
        let y1 = y0[0] * c + y0[1] * s;
        let y2 = -y0[0] * s + y0[1] * c;
        [y1, y2, 0.5 * (y1 + y2)]
    }
}
