//! The Bautin (generalised Hopf) normal form: a stable focus beside a stable limit cycle,
//! separated by an unstable one, with every radius in closed form.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// The truncated normal form of the Bautin bifurcation with the first Lyapunov coefficient
/// positive and the second negative (Kuznetsov, *Elements of Applied Bifurcation Theory*,
/// 3rd ed., Springer 2004, Sect. 8.3, Eq. (8.20) in polar form):
///
/// ```text
/// ṙ = r g(r²),   g(s) = μ + s − s²,   θ̇ = ω
/// x' = x g − ω y,   y' = y g + ω x          (r² = x² + y²)
/// ```
///
/// Cycles are the roots of `g`: `s± = (1 ± √(1 + 4μ)) / 2`. For `−1/4 < μ < 0` the origin is
/// a stable focus (eigenvalues `μ ± iω`), the cycle at `r− = √s−` is unstable and the one at
/// `r+ = √s+` stable: a start with `r < r−` goes to the focus, any other to the outer cycle.
/// At `μ = −1/4` the two cycles meet in a fold; at `μ = 0` the unstable cycle shrinks onto
/// the focus (a subcritical Hopf bifurcation). So a continuation in `μ` upwards from the
/// focus jumps to the cycle at `μ = 0` and one downwards from the cycle falls to the focus at
/// `μ = −1/4`: hysteresis over `[−1/4, 0]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bautin {
    pub mu: f64,
    pub omega: f64,
}

impl Bautin {
    pub fn new(mu: f64, omega: f64) -> Self {
        Self { mu, omega }
    }

    /// The radii of the cycles `(r−, r+)` where they exist (`None` for a root `s ≤ 0`).
    pub fn cycle_radii(&self) -> (Option<f64>, Option<f64>) {
        let d = 1.0 + 4.0 * self.mu;
        if d < 0.0 {
            return (None, None);
        }
        let root = |s: f64| (s > 0.0).then(|| s.sqrt());
        (root((1.0 - d.sqrt()) / 2.0), root((1.0 + d.sqrt()) / 2.0))
    }

    /// The fold of the cycles and the Hopf point: the interval of `μ` where the focus and the
    /// outer cycle coexist.
    pub const BISTABLE: (f64, f64) = (-0.25, 0.0);

    fn g(&self, s: f64) -> f64 {
        self.mu + s - s * s
    }
}

impl Problem<2> for Bautin {
    fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
        let g = self.g(y[0] * y[0] + y[1] * y[1]);
        dy[0] = y[0] * g - self.omega * y[1];
        dy[1] = y[1] * g + self.omega * y[0];
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<(), OutOfDomain> {
        let s = y[0] * y[0] + y[1] * y[1];
        let (g, dg) = (self.g(s), 1.0 - 2.0 * s);
        // ∂(x g)/∂x = g + x g'(s) 2x, and so on.
        *jac = [
            [
                g + 2.0 * y[0] * y[0] * dg,
                2.0 * y[0] * y[1] * dg - self.omega,
            ],
            [
                2.0 * y[0] * y[1] * dg + self.omega,
                g + 2.0 * y[1] * y[1] * dg,
            ],
        ];
        Ok(())
    }

    fn jacobian_trace(&self, y: &[f64; 2]) -> Result<f64, OutOfDomain> {
        let s = y[0] * y[0] + y[1] * y[1];
        Ok(2.0 * self.g(s) + 2.0 * s * (1.0 - 2.0 * s))
    }
}

impl JacobianDerivative<2> for Bautin {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 2],
        dj: &mut [[[f64; 2]; 2]; 2],
    ) -> Result<(), OutOfDomain> {
        // J_ij = g δ_ij + 2 y_i y_j g' + ω ε_ij with g' = 1 − 2s, g'' = −2, ∂s/∂y_k = 2 y_k;
        // ∂J_ij/∂y_k = 2 y_k g' δ_ij + 2 (δ_ik y_j + y_i δ_jk) g' − 8 y_i y_j y_k.
        let s = y[0] * y[0] + y[1] * y[1];
        let dg = 1.0 - 2.0 * s;
        let d = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
        for (k, djk) in dj.iter_mut().enumerate() {
            for i in 0..2 {
                for j in 0..2 {
                    djk[i][j] = 2.0 * y[k] * dg * d(i, j)
                        + 2.0 * (d(i, k) * y[j] + y[i] * d(j, k)) * dg
                        - 8.0 * y[i] * y[j] * y[k];
                }
            }
        }
        Ok(())
    }
}
