//! A stiff linear problem with real eigenvalues over four decades and a closed-form solution.

use crate::linalg::mat_vec;

use super::Linear;

/// A stiff linear constant-coefficient problem `y' = A y`, `A = S D S⁻¹`, with real eigenvalues
/// `D = diag(λ)` (default `λ = (-1, -10, -1000, -1e4)`), and the exact solution
/// `y(t) = S exp(D t) S⁻¹ y0`; the problem itself is [`LinearStiff::problem`].
///
/// `S = H B` with the Householder reflection `H = I - ½ 𝟙𝟙ᵀ` (`H⁻¹ = H`) and the upper
/// bidiagonal `B = I + superdiag(1)` (`B⁻¹` upper triangular with entries `(-1)^{j-i}`), so `S`
/// and `S⁻¹` have entries in `½ℤ`, are exact in binary floating point, and `A` is non-normal.
/// For the default `λ`:
///
/// ```text
/// A = ½ [ -10001  -9999  -8001   8001 ]
///       [  -9999 -10001  -9999   9999 ]
///       [     -9      9    -29      9 ]
///       [     -9      9   1971  -1991 ]
/// ```
///
/// Source: constructed for this catalogue (the standard eigen-decomposition argument, e.g.
/// Hairer & Wanner II, Sect. IV.2, on linear stiff problems); `y(0) = (1, 2, 3, 4)` excites every
/// mode (`S⁻¹ y0 = (-2, -2, -1, -1)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearStiff {
    lambda: [f64; 4],
    a: [[f64; 4]; 4],
}

impl Default for LinearStiff {
    fn default() -> Self {
        Self::new(Self::LAMBDA)
    }
}

impl LinearStiff {
    /// Default eigenvalues.
    pub const LAMBDA: [f64; 4] = [-1.0, -10.0, -1000.0, -1e4];
    /// Default initial value.
    pub const Y0: [f64; 4] = [1.0, 2.0, 3.0, 4.0];
    /// A standard end time.
    pub const T_END: f64 = 2.0;
    /// The eigenvector matrix `S` (its columns are the eigenvectors).
    pub const S: [[f64; 4]; 4] = [
        [0.5, 0.0, -1.0, -1.0],
        [-0.5, 0.0, 0.0, -1.0],
        [-0.5, -1.0, 0.0, 0.0],
        [-0.5, -1.0, -1.0, 0.0],
    ];
    /// `S⁻¹`, exact.
    pub const S_INV: [[f64; 4]; 4] = [
        [1.0, -1.0, 1.0, -1.0],
        [-0.5, 0.5, -1.5, 0.5],
        [0.0, 0.0, 1.0, -1.0],
        [-0.5, -0.5, -0.5, 0.5],
    ];

    /// `A = S diag(lambda) S⁻¹`.
    pub fn new(lambda: [f64; 4]) -> Self {
        let mut a = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] = (0..4)
                    .map(|k| Self::S[i][k] * lambda[k] * Self::S_INV[k][j])
                    .sum();
            }
        }
        Self { lambda, a }
    }

    /// The problem `y' = A y`.
    pub fn problem(&self) -> Linear<4> {
        Linear::new(self.a)
    }

    /// The eigenvalues.
    pub fn lambda(&self) -> [f64; 4] {
        self.lambda
    }

    /// The matrix `A`.
    pub fn matrix(&self) -> [[f64; 4]; 4] {
        self.a
    }

    /// The default initial value.
    pub fn initial(&self) -> [f64; 4] {
        Self::Y0
    }

    /// The exact solution at `t` from [`LinearStiff::Y0`] at `t = 0`.
    pub fn exact(&self, t: f64) -> [f64; 4] {
        self.exact_from(t, &Self::Y0)
    }

    /// The exact solution at `t` from `y0` at `t = 0`: `S exp(D t) S⁻¹ y0`.
    pub fn exact_from(&self, t: f64, y0: &[f64; 4]) -> [f64; 4] {
        let mut c = mat_vec(&Self::S_INV, y0);
        for k in 0..4 {
            c[k] *= (self.lambda[k] * t).exp();
        }
        mat_vec(&Self::S, &c)
    }
}
