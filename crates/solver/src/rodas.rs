//! Rodas4: a 6-stage, order-4, L-stable, stiffly accurate Rosenbrock method with an embedded
//! order-3 error estimate and an order-3 dense output.
//!
//! Coefficients: Hairer & Wanner, *Solving ODEs II*, Sect. VI.4, Table 4.? "RODAS" (the
//! `METH = 1` set of Hairer's `rodas.f`, `ROCOE`), in the transformed variables of
//! Sect. IV.7, Eq. (7.25): with `W = M/(hγ) − J`,
//!
//! ```text
//! W k_i = f(y0 + Σ_{j<i} a_ij k_j) + (1/h) M Σ_{j<i} c_ij k_j,     i = 1..6
//! y1    = y0 + Σ_{j≤4} a_5j k_j + k_5 + k_6                           (stiffly accurate)
//! err   = k_6                                                         (embedded order 3)
//! y(t0 + θh) = (1−θ) y0 + θ (y1 + (1−θ)(d1 + θ d2)),  d1 = Σ h2j k_j, d2 = Σ h3j k_j.
//! ```
//!
//! The problem is autonomous, so the `γ_i h² f_t` terms vanish. The coefficients are kept
//! digit for digit as published, trailing zeros included.

/// Number of stages.
pub(crate) const S: usize = 6;

pub(crate) const GAMMA: f64 = 0.25;

/// `ALPHA[i][j]`: stage point `X_i = y0 + Σ_j ALPHA[i][j] k_j`. Row 5 is row 4 plus `k_4`,
/// and the solution adds `k_5` to row 5 (the method is stiffly accurate).
#[allow(clippy::excessive_precision)]
pub(crate) const ALPHA: [[f64; S]; S] = {
    let a51 = 1.221224509226641;
    let a52 = 6.019134481288629;
    let a53 = 12.53708332932087;
    let a54 = -0.6878860361058950;
    [
        [0.0; S],
        [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
        [
            3.314825187068521,
            2.896124015972201,
            0.9986419139977817,
            0.0,
            0.0,
            0.0,
        ],
        [a51, a52, a53, a54, 0.0, 0.0],
        [a51, a52, a53, a54, 1.0, 0.0],
    ]
};

/// Solution weights: `y1 = y0 + Σ B[j] k_j`.
pub(crate) const B: [f64; S] = [ALPHA[5][0], ALPHA[5][1], ALPHA[5][2], ALPHA[5][3], 1.0, 1.0];

/// `C[i][j]`, the coefficients of `(1/h) M k_j` in stage `i`.
#[allow(clippy::excessive_precision)]
pub(crate) const C: [[f64; S]; S] = [
    [0.0; S],
    [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
    [
        -0.1073529058151375,
        -9.594562251023355,
        -20.47028614809616,
        0.0,
        0.0,
        0.0,
    ],
    [
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.70890893206160,
        0.0,
        0.0,
    ],
    [
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
        0.0,
    ],
];

/// Dense-output coefficients (Hairer's `rodas.f`, `METH = 1`).
#[allow(clippy::excessive_precision)]
pub(crate) const H: [[f64; 5]; 2] = [
    [
        10.12623508344586,
        -7.487995877610167,
        -34.80091861555747,
        -7.992771707568823,
        1.025137723295662,
    ],
    [
        -0.6762803392801253,
        6.087714651680015,
        16.43084320892478,
        24.76722511418386,
        -6.594389125716872,
    ],
];

/// Classical order of the method (for the starting step).
pub(crate) const ORDER: i32 = 4;

#[cfg(test)]
mod tests {
    use super::*;

    /// Order conditions that any consistent Rosenbrock method satisfies, written in the
    /// original variables (Hairer & Wanner II, Sect. IV.7, Table 7.1): with
    /// `Γ = (γ_ij)` and `b = m Γ`... checked here in their simplest form: the
    /// transformed solution weights reproduce `Σ b_i = 1` for the untransformed method.
    #[test]
    fn first_order_condition_holds() {
        // In the transformed variables, y1 = y0 + Σ m_i k_i with k_i ≈ hγ f for f constant
        // and J = 0: each stage then gives k_i = hγ (1 + Σ_j c_ij k_j/(h)) ... the exact
        // step of y' = 1 requires Σ_i m_i u_i = h where u solves u_i = hγ(1 + Σ c_ij u_j / h).
        let mut u = [0.0; S];
        for i in 0..S {
            let mut s = 1.0;
            for j in 0..i {
                s += C[i][j] * u[j];
            }
            u[i] = GAMMA * s;
        }
        let y1: f64 = (0..S).map(|i| B[i] * u[i]).sum();
        assert!((y1 - 1.0).abs() < 1e-12, "y1 = {y1}");
        // The embedded solution (without the last stage) is consistent too.
        let e = u[S - 1];
        assert!(
            e.abs() < 1e-12,
            "error estimate of y' = 1 should vanish, got {e}"
        );
    }

    #[test]
    fn dense_output_hits_ends_and_is_consistent() {
        // y' = 1, y(0) = 0, h = 1: the dense output must give y(θ) = θ.
        let mut u = [0.0; S];
        for i in 0..S {
            let mut s = 1.0;
            for j in 0..i {
                s += C[i][j] * u[j];
            }
            u[i] = GAMMA * s;
        }
        let y1: f64 = (0..S).map(|i| B[i] * u[i]).sum();
        let d1: f64 = (0..5).map(|j| H[0][j] * u[j]).sum();
        let d2: f64 = (0..5).map(|j| H[1][j] * u[j]).sum();
        for th in [0.1, 0.25, 0.5, 0.9] {
            let y = th * (y1 + (1.0 - th) * (d1 + th * d2));
            assert!((y - th).abs() < 1e-12, "θ = {th}: {y}");
        }
    }
}
