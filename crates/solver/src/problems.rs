//! A catalogue of standard test problems, shared by the tests and the benches.
//!
//! Every problem implements [`Problem`] with its exact Jacobian and the exact derivative of the
//! Jacobian ([`JacobianDerivative`]), so each one can also drive the tangent
//! (variational) integration used for Lyapunov exponents. Each problem carries its standard
//! initial value (`Y0` / `initial()`), its standard time span, and, where one exists, a reference
//! solution (published, or closed form through `exact`).
//!
//! Sources:
//! - E. Hairer and G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
//!   Differential-Algebraic Problems*, 2nd ed., Springer 1996 (cited as "Hairer & Wanner II").
//! - F. Mazzia and C. Magherini, *Test Set for IVP Solvers*, release 2.4, University of Bari,
//!   2008 (cited as "Mazzia & Magherini, Test Set"). Its reference values were computed with
//!   RADAU5 / RADAU in extended precision (`rtol = atol = h0 = 1.1e-18`).
//!
//! The linear problems (`LinearStiff`, `DampedRotation`, `LinearDae`) are built here so that
//! their solutions are known in closed form.

use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

/// `Err(OutOfDomain)` unless every component of `v` is finite.
fn finite<const N: usize>(v: &[f64; N]) -> Result<(), OutOfDomain> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}

/// `out = m v` for a row-major `N×N` matrix.
fn mat_vec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = (0..N).map(|j| m[i][j] * v[j]).sum();
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Robertson
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Van der Pol
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// HIRES
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Linear problems with closed-form solutions
// ---------------------------------------------------------------------------------------------

/// A stiff linear constant-coefficient problem `y' = A y`, `A = S D S⁻¹`, with real eigenvalues
/// `D = diag(λ)` (default `λ = (-1, -10, -1000, -1e4)`), and the exact solution
/// `y(t) = S exp(D t) S⁻¹ y0`.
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

impl Problem<4> for LinearStiff {
    fn rhs_inplace(&self, y: &[f64; 4], dy: &mut [f64; 4]) -> Result<(), OutOfDomain> {
        *dy = mat_vec(&self.a, y);
        finite(dy)
    }

    fn jacobian_inplace(&self, _y: &[f64; 4], jac: &mut [[f64; 4]; 4]) -> Result<(), OutOfDomain> {
        *jac = self.a;
        Ok(())
    }
}

impl JacobianDerivative<4> for LinearStiff {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 4],
        dj: &mut [[[f64; 4]; 4]; 4],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 4]; 4]; 4];
        Ok(())
    }
}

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
/// Exact solution `y(t) = S e^{αt} R(ωt) S⁻¹ y0`, `R(θ) = [[cos θ, sin θ], [-sin θ, cos θ]]`.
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

impl Problem<2> for DampedRotation {
    fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
        *dy = mat_vec(&self.matrix(), y);
        finite(dy)
    }

    fn jacobian_inplace(&self, _y: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<(), OutOfDomain> {
        *jac = self.matrix();
        Ok(())
    }
}

impl JacobianDerivative<2> for DampedRotation {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 2],
        dj: &mut [[[f64; 2]; 2]; 2],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 2]; 2]; 2];
        Ok(())
    }
}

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
/// `y3(0) = (y1(0) + y2(0))/2`; the default is `y(0) = (1, 0, 1/2)`.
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
    /// The mass matrix `diag(1, 1, 0)`.
    pub const M: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]];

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

impl Problem<3> for LinearDae {
    fn rhs_inplace(&self, y: &[f64; 3], dy: &mut [f64; 3]) -> Result<(), OutOfDomain> {
        dy[0] = y[1];
        dy[1] = y[1] - 2.0 * y[2];
        dy[2] = y[0] + y[1] - 2.0 * y[2];
        finite(dy)
    }

    fn jacobian_inplace(&self, _y: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> Result<(), OutOfDomain> {
        *jac = [[0.0, 1.0, 0.0], [0.0, 1.0, -2.0], [1.0, 1.0, -2.0]];
        Ok(())
    }

    fn mass_matrix(&self) -> Option<[[f64; 3]; 3]> {
        Some(Self::M)
    }
}

impl JacobianDerivative<3> for LinearDae {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 3],
        dj: &mut [[[f64; 3]; 3]; 3],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 3]; 3]; 3];
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Chaotic flows (for the Lyapunov code)
// ---------------------------------------------------------------------------------------------

/// The Lorenz system
///
/// ```text
/// y1' = σ (y2 - y1)
/// y2' = y1 (ρ - y3) - y2
/// y3' = y1 y2 - β y3
/// ```
///
/// with the classical `σ = 10`, `ρ = 28`, `β = 8/3` by default.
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

impl Default for Lorenz {
    fn default() -> Self {
        Self {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
}

impl Lorenz {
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

/// The Rössler system
///
/// ```text
/// y1' = -y2 - y3
/// y2' =  y1 + a y2
/// y3' =  b + y3 (y1 - c)
/// ```
///
/// with `a = b = 0.2`, `c = 5.7` by default.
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

impl Default for Rossler {
    fn default() -> Self {
        Self {
            a: 0.2,
            b: 0.2,
            c: 5.7,
        }
    }
}

impl Rossler {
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

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    const REL_TOL: f64 = 1e-6;

    /// Central-difference step for component `j` of `y`.
    fn step(yj: f64, scale: f64) -> f64 {
        1e-5 * yj.abs().max(scale)
    }

    /// `|a - b| <= tol · max(|a|, |b|, floor)`.
    fn close(a: f64, b: f64, floor: f64) -> bool {
        (a - b).abs() <= REL_TOL * a.abs().max(b.abs()).max(floor)
    }

    /// Checks the Jacobian and its derivative against central finite differences of the right
    /// side and of the Jacobian at `y`. `scale` is the typical size of a component (the smallest
    /// step used); the comparison floor of each row is its largest entry.
    fn check_derivatives<P: JacobianDerivative<N>, const N: usize>(
        name: &str,
        p: &P,
        y: &[f64; N],
        scale: f64,
    ) {
        let mut jac = [[f64::NAN; N]; N];
        p.jacobian_inplace(y, &mut jac).unwrap();
        let mut dj = [[[f64::NAN; N]; N]; N];
        p.jacobian_derivative_inplace(y, &mut dj).unwrap();

        // Jacobian: column j from (f(y + h e_j) - f(y - h e_j)) / 2h.
        let mut fd = [[0.0; N]; N];
        for j in 0..N {
            let h = step(y[j], scale);
            let (mut yp, mut ym) = (*y, *y);
            yp[j] += h;
            ym[j] -= h;
            let (mut fp, mut fm) = ([0.0; N], [0.0; N]);
            p.rhs_inplace(&yp, &mut fp).unwrap();
            p.rhs_inplace(&ym, &mut fm).unwrap();
            for i in 0..N {
                fd[i][j] = (fp[i] - fm[i]) / (yp[j] - ym[j]);
            }
        }
        for i in 0..N {
            let floor = jac[i].iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
            for j in 0..N {
                assert!(
                    close(jac[i][j], fd[i][j], floor),
                    "{name}: J[{i}][{j}] = {} but finite differences give {} at y = {y:?}",
                    jac[i][j],
                    fd[i][j]
                );
            }
        }

        // Jacobian derivative: dj[k] from (J(y + h e_k) - J(y - h e_k)) / 2h.
        for k in 0..N {
            let h = step(y[k], scale);
            let (mut yp, mut ym) = (*y, *y);
            yp[k] += h;
            ym[k] -= h;
            let (mut jp, mut jm) = ([[0.0; N]; N], [[0.0; N]; N]);
            p.jacobian_inplace(&yp, &mut jp).unwrap();
            p.jacobian_inplace(&ym, &mut jm).unwrap();
            for i in 0..N {
                let floor = (0..N)
                    .flat_map(|kk| dj[kk][i].iter())
                    .fold(1e-300_f64, |m, x| m.max(x.abs()));
                for j in 0..N {
                    let d = (jp[i][j] - jm[i][j]) / (yp[k] - ym[k]);
                    assert!(
                        close(dj[k][i][j], d, floor),
                        "{name}: dJ[{k}][{i}][{j}] = {} but finite differences give {d} at y = {y:?}",
                        dj[k][i][j]
                    );
                    // Symmetry of second derivatives: ∂²f_i/∂y_j∂y_k = ∂²f_i/∂y_k∂y_j.
                    assert_eq!(dj[k][i][j], dj[j][i][k], "{name}: dJ not symmetric");
                }
            }
        }
    }

    /// Named as the brief asked: every problem's Jacobian and Jacobian derivative agree with
    /// central finite differences at a couple of points (relative tolerance 1e-6).
    #[test]
    fn all_tests_compile() {
        let rob = Robertson::default();
        check_derivatives("Robertson y0", &rob, &rob.initial(), 1e-3);
        check_derivatives("Robertson ref", &rob, &Robertson::Y_REF_T40, 1e-6);
        check_derivatives("Robertson mid", &rob, &[0.9, 3e-5, 0.1], 1e-6);

        let vdp = VanDerPol::default();
        check_derivatives("VanDerPol y0", &vdp, &vdp.initial(), 1e-2);
        check_derivatives("VanDerPol ref", &vdp, &VanDerPol::Y_REF_T2, 1e-2);
        let vdp = VanDerPol::new(0.1);
        check_derivatives("VanDerPol eps=0.1", &vdp, &[-1.3, 0.7], 1e-2);

        let vdm = VanDerPolMu::default();
        check_derivatives("VanDerPolMu y0", &vdm, &[2.0, 0.1], 1e-2);
        let vdm = VanDerPolMu::new(1000.0);
        check_derivatives(
            "VanDerPolMu 1000",
            &vdm,
            &VanDerPolMu::Y_REF_MU1000_T2000,
            1e-4,
        );

        let hires = Hires;
        check_derivatives(
            "HIRES y0",
            &hires,
            &[1.0, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 0.0057],
            1e-4,
        );
        check_derivatives("HIRES ref", &hires, &Hires::Y_REF, 1e-5);

        let lin = LinearStiff::default();
        check_derivatives("LinearStiff y0", &lin, &lin.initial(), 1e-2);
        check_derivatives("LinearStiff t=1", &lin, &lin.exact(1.0), 1e-2);

        let rot = DampedRotation::default();
        check_derivatives("DampedRotation y0", &rot, &rot.initial(), 1e-2);
        check_derivatives("DampedRotation t=3", &rot, &rot.exact(3.0), 1e-2);

        let dae = LinearDae;
        check_derivatives("LinearDae y0", &dae, &dae.initial(), 1e-2);
        check_derivatives("LinearDae t=2", &dae, &dae.exact(2.0), 1e-2);

        let lor = Lorenz::default();
        check_derivatives("Lorenz y0", &lor, &lor.initial(), 1e-2);
        check_derivatives("Lorenz", &lor, &[-7.1, 3.3, 24.0], 1e-2);
        let lor = Lorenz {
            sigma: 16.0,
            rho: 45.92,
            beta: 4.0,
        };
        check_derivatives("Lorenz other", &lor, &[2.0, -5.0, 30.0], 1e-2);

        let ros = Rossler::default();
        check_derivatives("Rossler y0", &ros, &ros.initial(), 1e-2);
        check_derivatives("Rossler", &ros, &[-4.0, 6.5, 0.03], 1e-2);
    }

    /// A problem whose Jacobian derivative is deliberately wrong (a sign flipped), to show that
    /// the finite-difference check above has teeth.
    struct WrongDerivative;
    impl Problem<2> for WrongDerivative {
        fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
            *dy = [y[0] * y[1], y[1]];
            Ok(())
        }
        fn jacobian_inplace(
            &self,
            y: &[f64; 2],
            jac: &mut [[f64; 2]; 2],
        ) -> Result<(), OutOfDomain> {
            *jac = [[y[1], y[0]], [0.0, 1.0]];
            Ok(())
        }
    }
    impl JacobianDerivative<2> for WrongDerivative {
        fn jacobian_derivative_inplace(
            &self,
            _y: &[f64; 2],
            dj: &mut [[[f64; 2]; 2]; 2],
        ) -> Result<(), OutOfDomain> {
            *dj = [[[0.0; 2]; 2]; 2];
            dj[0][0][1] = 1.0;
            dj[1][0][0] = -1.0; // should be +1
            Ok(())
        }
    }

    #[test]
    #[should_panic(expected = "dJ")]
    fn derivative_check_catches_a_wrong_jacobian_derivative() {
        check_derivatives("wrong", &WrongDerivative, &[0.3, 0.7], 1e-2);
    }

    /// `(e(t + h) - e(t - h)) / 2h`.
    fn time_derivative<const N: usize>(e: impl Fn(f64) -> [f64; N], t: f64) -> [f64; N] {
        let h = 1e-5;
        let (p, m) = (e(t + h), e(t - h));
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (p[i] - m[i]) / (2.0 * h);
        }
        d
    }

    /// The closed-form solutions satisfy `M y' = f(y)`, and start from `Y0`.
    #[test]
    fn exact_solutions_solve_their_equations() {
        let lin = LinearStiff::default();
        assert_eq!(lin.exact(0.0), LinearStiff::Y0);
        // A is S D S⁻¹ exactly; S S⁻¹ = I exactly.
        for i in 0..4 {
            for j in 0..4 {
                let sij: f64 = (0..4)
                    .map(|k| LinearStiff::S[i][k] * LinearStiff::S_INV[k][j])
                    .sum();
                assert_eq!(sij, if i == j { 1.0 } else { 0.0 });
            }
        }
        assert_eq!(lin.matrix()[0], [-5000.5, -4999.5, -4000.5, 4000.5]);
        assert_eq!(lin.matrix()[3], [-4.5, 4.5, 985.5, -995.5]);
        // Away from t = 0 the fastest modes have died out, so a plain FD in t is accurate.
        for t in [0.01, 0.3, 1.7] {
            let d = time_derivative(|t| lin.exact(t), t);
            let mut f = [0.0; 4];
            lin.rhs_inplace(&lin.exact(t), &mut f).unwrap();
            for i in 0..4 {
                assert!(
                    (d[i] - f[i]).abs() <= 1e-6 * f[i].abs().max(1.0),
                    "LinearStiff t={t}"
                );
            }
        }

        let rot = DampedRotation::default();
        assert_eq!(rot.exact(0.0), DampedRotation::Y0);
        assert_eq!(rot.matrix(), [[-2.1, 4.0], [-2.0, 1.9]]);
        for t in [0.0, 0.9, 5.5] {
            let d = time_derivative(|t| rot.exact(t), t);
            let mut f = [0.0; 2];
            rot.rhs_inplace(&rot.exact(t), &mut f).unwrap();
            for i in 0..2 {
                assert!((d[i] - f[i]).abs() <= 1e-8, "DampedRotation t={t}");
            }
        }

        let dae = LinearDae;
        assert_eq!(dae.exact(0.0), LinearDae::Y0);
        for t in [0.0, 1.1, 7.3] {
            let y = dae.exact(t);
            let d = time_derivative(|t| dae.exact(t), t);
            let mut f = [0.0; 3];
            dae.rhs_inplace(&y, &mut f).unwrap();
            let md = mat_vec(&LinearDae::M, &d);
            for i in 0..3 {
                assert!((md[i] - f[i]).abs() <= 1e-8, "LinearDae t={t}");
            }
            assert!(f[2].abs() <= 1e-15, "LinearDae constraint at t={t}");
        }
    }

    #[test]
    fn invariants_and_reference_data_are_consistent() {
        // Robertson's y1 + y2 + y3 = 1 and HIRES' y7 + y8 = 0.0057 are linear invariants; the
        // reference values respect them (a check on the transcription of the digits).
        let s: f64 = Robertson::Y_REF_T40.iter().sum();
        assert!((s - 1.0).abs() < 1e-12, "Robertson t=40 sum {s}");
        let s: f64 = Robertson::Y_REF_T_END.iter().sum();
        assert!((s - 1.0).abs() < 1e-12, "Robertson t=1e11 sum {s}");
        let s = Hires::Y_REF[6] + Hires::Y_REF[7];
        assert!((s - 0.0057).abs() < 1e-15, "HIRES y7 + y8 = {s}");
        // The scaled and unscaled van der Pol references are the same point.
        assert_eq!(VanDerPol::Y_REF_T2[0], VanDerPolMu::Y_REF_MU1000_T2000[0]);
        assert!(
            (VanDerPol::Y_REF_T2[1] - 1000.0 * VanDerPolMu::Y_REF_MU1000_T2000[1]).abs() < 1e-15
        );
        // On the slow manifold of VDPOL, y2 ≈ y1 / (1 - y1²) up to O(ε).
        let [y1, y2] = VanDerPol::Y_REF_T2;
        assert!((y2 - y1 / (1.0 - y1 * y1)).abs() < 1e-4);
        let [y1, y2] = VanDerPol::Y_REF_T2_HAIRER;
        assert!((y2 - y1 / (1.0 - y1 * y1)).abs() < 1e-4);
        // The Lorenz exponents sum to the trace of the Jacobian.
        let l = Lorenz::default();
        let s: f64 = Lorenz::LYAPUNOV_CLASSICAL.iter().sum();
        assert!((s + l.sigma + 1.0 + l.beta).abs() < 1e-3);
    }

    /// The closed-form traces agree with the trace of the Jacobian.
    #[test]
    fn jacobian_traces_match_the_jacobian() {
        fn trace_of_jacobian<P: Problem<N>, const N: usize>(p: &P, y: &[f64; N]) -> f64 {
            let mut j = [[0.0; N]; N];
            p.jacobian_inplace(y, &mut j).unwrap();
            (0..N).map(|i| j[i][i]).sum()
        }
        fn check<P: Problem<N>, const N: usize>(name: &str, p: &P, y: &[f64; N]) {
            let (a, b) = (p.jacobian_trace(y).unwrap(), trace_of_jacobian(p, y));
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{name}: {a} vs {b}"
            );
        }
        check("VanDerPol", &VanDerPol::default(), &[1.7, -0.9]);
        check("VanDerPolMu", &VanDerPolMu::new(3.0), &[-0.4, 2.0]);
        check("Lorenz", &Lorenz::default(), &[-7.1, 3.3, 24.0]);
        check("Rossler", &Rossler::default(), &[-4.0, 6.5, 0.03]);
    }

    #[test]
    fn rhs_reports_non_finite_values() {
        let mut dy = [0.0; 3];
        assert_eq!(
            Lorenz::default().rhs_inplace(&[f64::NAN, 0.0, 0.0], &mut dy),
            Err(OutOfDomain)
        );
        assert_eq!(
            Robertson::default().rhs_inplace(&[1.0, f64::INFINITY, 0.0], &mut dy),
            Err(OutOfDomain)
        );
        assert!(Robertson::default()
            .rhs_inplace(&Robertson::Y0, &mut dy)
            .is_ok());
    }
}
