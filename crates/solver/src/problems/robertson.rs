//! Robertson's chemical reaction (ROBER).

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// Robertson's chemical reaction (ROBER), a classical stiff problem:
///
/// ```text
/// y1' = -k1 y1 + k3 y2 y3
/// y2' =  k1 y1 - k3 y2 y3 - k2 y2²
/// y3' =  k2 y2²
/// ```
///
/// with `k1 = 0.04`, `k2 = 3e7`, `k3 = 1e4`, `y(0) = (1, 0, 0)`.
///
/// Source: Hairer & Wanner II, Sect. IV.1 (eq. (1.4)) and Sect. IV.10 (problem ROBER);
/// Mazzia & Magherini, Test Set, release 2.4, problem ROBER (`t ∈ [0, 1e11]`).
/// The sum `y1 + y2 + y3` is a linear invariant (= 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robertson {
    /// Rate constant of `y1 → y2` (0.04).
    pub k1: f64,
    /// Rate constant of `2 y2 → y2 + y3` (3e7).
    pub k2: f64,
    /// Rate constant of `y2 + y3 → y1 + y3` (1e4).
    pub k3: f64,
}

impl Default for Robertson {
    fn default() -> Self {
        Self {
            k1: 0.04,
            k2: 3e7,
            k3: 1e4,
        }
    }
}

impl Robertson {
    /// Initial value `y(0) = (1, 0, 0)`.
    pub const Y0: [f64; 3] = [1.0, 0.0, 0.0];
    /// End time of the short run (Hairer & Wanner II, Sect. IV.1 / IV.10 tables).
    pub const T_40: f64 = 40.0;
    /// Reference solution at `t = 40`. Published to 10 digits in Hairer & Wanner II, Sect. IV.1
    /// (`0.7158270687, 0.9185534764e-5, 0.2841637457`); the further digits here were computed
    /// for this catalogue with SciPy's `Radau` at `rtol = 1e-13`, `atol = (1e-20, 1e-24, 1e-20)`
    /// and the exact Jacobian (`tests/data/independent_references.py`), which agrees with the
    /// `rtol = 1e-12` run to `1e-15` relative. Values quoted elsewhere
    /// (`0.7158270687193166, 0.9185534764557259e-5, 0.2841637457458988`) differ from these by
    /// at most `2.4e-13` relative.
    pub const Y_REF_T40: [f64; 3] = [0.7158270687194058, 0.9185534764557781e-5, 0.28416374574583];
    /// End time of the Test Set run.
    pub const T_END: f64 = 1e11;
    /// Reference solution at `t = 1e11` (Mazzia & Magherini, Test Set, release 2.4, ROBER,
    /// computed with RADAU in extended precision).
    pub const Y_REF_T_END: [f64; 3] = [
        0.2083340149701255e-7,
        0.8333360770334713e-13,
        0.999999979166505, // Test Set: 0.9999999791665050
    ];

    /// The initial value `y(0) = (1, 0, 0)`.
    pub fn initial(&self) -> [f64; 3] {
        Self::Y0
    }
}

impl Problem<3> for Robertson {
    fn rhs_inplace(&self, y: &[f64; 3], dy: &mut [f64; 3]) -> Result<(), OutOfDomain> {
        let (k1, k2, k3) = (self.k1, self.k2, self.k3);
        let r1 = k1 * y[0];
        let r2 = k2 * y[1] * y[1];
        let r3 = k3 * y[1] * y[2];
        dy[0] = -r1 + r3;
        dy[1] = r1 - r3 - r2;
        dy[2] = r2;
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> Result<(), OutOfDomain> {
        let (k1, k2, k3) = (self.k1, self.k2, self.k3);
        *jac = [
            [-k1, k3 * y[2], k3 * y[1]],
            [k1, -k3 * y[2] - 2.0 * k2 * y[1], -k3 * y[1]],
            [0.0, 2.0 * k2 * y[1], 0.0],
        ];
        Ok(())
    }
}

impl JacobianDerivative<3> for Robertson {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 3],
        dj: &mut [[[f64; 3]; 3]; 3],
    ) -> Result<(), OutOfDomain> {
        let (k2, k3) = (self.k2, self.k3);
        *dj = [[[0.0; 3]; 3]; 3];
        // ∂/∂y2 (k = 1)
        dj[1][0][2] = k3;
        dj[1][1][1] = -2.0 * k2;
        dj[1][1][2] = -k3;
        dj[1][2][1] = 2.0 * k2;
        // ∂/∂y3 (k = 2)
        dj[2][0][1] = k3;
        dj[2][1][1] = -k3;
        Ok(())
    }
}
