//! HIRES, the Test Set's high irradiance response problem.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// HIRES, "High Irradiance RESponse" of photomorphogenesis (Schäfer 1975), 8 stiff linear-plus-
/// one-bilinear-term equations:
///
/// ```text
/// y1' = -1.71 y1 + 0.43 y2 + 8.32 y3 + 0.0007
/// y2' =  1.71 y1 - 8.75 y2
/// y3' = -10.03 y3 + 0.43 y4 + 0.035 y5
/// y4' =  8.32 y2 + 1.71 y3 - 1.12 y4
/// y5' = -1.745 y5 + 0.43 y6 + 0.43 y7
/// y6' = -280 y6 y8 + 0.69 y4 + 1.71 y5 - 0.43 y6 + 0.69 y7
/// y7' =  280 y6 y8 - 1.81 y7
/// y8' = -280 y6 y8 + 1.81 y7
/// ```
///
/// `y(0) = (1, 0, 0, 0, 0, 0, 0, 0.0057)`, `t ∈ [0, 321.8122]`.
///
/// Source: Mazzia & Magherini, Test Set for IVP Solvers, release 2.4, problem HIRES; also
/// Hairer & Wanner II, Sect. IV.10, problem HIRES. `y7 + y8` is a linear invariant (= 0.0057).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hires;

impl Hires {
    /// Initial value.
    pub const Y0: [f64; 8] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057];
    /// End of the time span `[0, 321.8122]`.
    pub const T_END: f64 = 321.8122;
    /// Reference solution at `t = 321.8122`: Mazzia & Magherini, Test Set, release 2.4, HIRES
    /// (routine `solut`, "computed using true double precision RADAU5 on Cray C90,
    /// uround = 1.01d-19, rtol = atol = h0 = 1.1d-18").
    pub const Y_REF: [f64; 8] = [
        0.7371312573325668e-3,
        0.1442485726316185e-3,
        0.5888729740967575e-4,
        0.1175651343283149e-2,
        0.2386356198831331e-2,
        0.6238968252742796e-2,
        0.2849998395185769e-2,
        0.2850001604814231e-2,
    ];

    /// The initial value.
    pub fn initial(&self) -> [f64; 8] {
        Self::Y0
    }
}

impl Problem<8> for Hires {
    fn rhs_inplace(&self, y: &[f64; 8], dy: &mut [f64; 8]) -> Result<(), OutOfDomain> {
        let r = 280.0 * y[5] * y[7];
        dy[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
        dy[1] = 1.71 * y[0] - 8.75 * y[1];
        dy[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
        dy[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
        dy[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6];
        dy[5] = -r + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
        dy[6] = r - 1.81 * y[6];
        dy[7] = -r + 1.81 * y[6];
        finite(dy)
    }

    fn jacobian_inplace(&self, y: &[f64; 8], jac: &mut [[f64; 8]; 8]) -> Result<(), OutOfDomain> {
        *jac = [[0.0; 8]; 8];
        jac[0][0] = -1.71;
        jac[0][1] = 0.43;
        jac[0][2] = 8.32;
        jac[1][0] = 1.71;
        jac[1][1] = -8.75;
        jac[2][2] = -10.03;
        jac[2][3] = 0.43;
        jac[2][4] = 0.035;
        jac[3][1] = 8.32;
        jac[3][2] = 1.71;
        jac[3][3] = -1.12;
        jac[4][4] = -1.745;
        jac[4][5] = 0.43;
        jac[4][6] = 0.43;
        jac[5][3] = 0.69;
        jac[5][4] = 1.71;
        jac[5][5] = -280.0 * y[7] - 0.43;
        jac[5][6] = 0.69;
        jac[5][7] = -280.0 * y[5];
        jac[6][5] = 280.0 * y[7];
        jac[6][6] = -1.81;
        jac[6][7] = 280.0 * y[5];
        jac[7][5] = -280.0 * y[7];
        jac[7][6] = 1.81;
        jac[7][7] = -280.0 * y[5];
        Ok(())
    }
}

impl JacobianDerivative<8> for Hires {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 8],
        dj: &mut [[[f64; 8]; 8]; 8],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 8]; 8]; 8];
        // The only nonlinear term is ±280 y6 y8 in rows 6, 7, 8 (indices 5, 6, 7).
        for (row, s) in [(5, -280.0), (6, 280.0), (7, -280.0)] {
            dj[7][row][5] = s; // ∂/∂y8 of ∂f/∂y6
            dj[5][row][7] = s; // ∂/∂y6 of ∂f/∂y8
        }
        Ok(())
    }
}
