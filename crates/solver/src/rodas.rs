//! Rodas4: a 6-stage, order-4, L-stable, stiffly accurate Rosenbrock method with an embedded
//! order-3 error estimate and an order-3 dense output.
//!
//! Coefficients: Hairer & Wanner, *Solving ODEs II*, Sect. VI.4, method RODAS (the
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

    type Mat = [[f64; S]; S];

    fn mat_mul(a: &Mat, b: &Mat) -> Mat {
        let mut c = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..S {
                c[i][j] = (0..S).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    }

    fn row_times(v: &[f64; S], a: &Mat) -> [f64; S] {
        std::array::from_fn(|j| (0..S).map(|i| v[i] * a[i][j]).sum())
    }

    /// The inverse of a lower triangular matrix, by forward substitution column by column.
    fn inv_lower(l: &Mat) -> Mat {
        let mut x = [[0.0; S]; S];
        for c in 0..S {
            for i in c..S {
                let rhs = if i == c { 1.0 } else { 0.0 };
                let s: f64 = (c..i).map(|k| l[i][k] * x[k][c]).sum();
                x[i][c] = (rhs - s) / l[i][i];
            }
        }
        x
    }

    /// The method in its original variables (Hairer & Wanner II, Sect. IV.7, (7.4)):
    /// `k_i = h f(y0 + Σ α_ij k_j) + h J Σ γ_ij k_j`, `y1 = y0 + Σ b_j k_j`, recovered from the
    /// transformed coefficients of (7.25) by inverting `C = diag(1/γ) − Γ⁻¹`, `A = (α_ij) Γ⁻¹`,
    /// `m = b Γ⁻¹`: `Γ = (diag(1/γ) − C)⁻¹`, `α = A Γ`, `b = m Γ`. Returns `(α, Γ, b, b̂)` with
    /// `b̂` the embedded weights (the transformed ones are `m` less the last stage, whose
    /// increment is the error estimate).
    fn original_coefficients() -> (Mat, Mat, [f64; S], [f64; S]) {
        let mut gamma_inv = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..S {
                let d = if i == j { 1.0 / GAMMA } else { 0.0 };
                gamma_inv[i][j] = d - C[i][j];
            }
        }
        let gamma = inv_lower(&gamma_inv);
        let alpha = mat_mul(&ALPHA, &gamma);
        let mut m_hat = B;
        m_hat[S - 1] = 0.0;
        (
            alpha,
            gamma,
            row_times(&B, &gamma),
            row_times(&m_hat, &gamma),
        )
    }

    /// `Σ_j w_j Φ_j` for `Φ_j = Σ_{k<j} x_jk ψ_k`.
    fn weighted(x: &Mat, psi: &[f64; S]) -> [f64; S] {
        std::array::from_fn(|j| (0..j).map(|k| x[j][k] * psi[k]).sum())
    }

    fn dot(w: &[f64; S], v: &[f64; S]) -> f64 {
        (0..S).map(|j| w[j] * v[j]).sum()
    }

    /// The left sides of the order conditions of Table 7.1 (Hairer & Wanner II, Sect. IV.7) for
    /// weights `w`, with `β_ij = α_ij + γ_ij` over `j < i`, `α_j = Σ_k α_jk`, `β'_j = Σ_k β_jk`,
    /// and their right sides, polynomials in `γ`: two conditions up to order 2, four up to
    /// order 3, eight up to order 4.
    fn order_conditions(alpha: &Mat, gamma: &Mat, w: &[f64; S]) -> [(f64, f64); 8] {
        let mut beta = [[0.0; S]; S];
        for j in 0..S {
            for k in 0..j {
                beta[j][k] = alpha[j][k] + gamma[j][k];
            }
        }
        let one = [1.0; S];
        let a = weighted(alpha, &one); // α_j
        let b = weighted(&beta, &one); // β'_j
        let a2: [f64; S] = std::array::from_fn(|j| a[j] * a[j]);
        let a3: [f64; S] = std::array::from_fn(|j| a[j] * a[j] * a[j]);
        let ab = weighted(alpha, &b); // Σ_k α_jk β'_k
        let a_ab: [f64; S] = std::array::from_fn(|j| a[j] * ab[j]);
        let g = GAMMA;
        [
            (dot(w, &one), 1.0),
            (dot(w, &b), 0.5 - g),
            (dot(w, &a2), 1.0 / 3.0),
            (dot(w, &weighted(&beta, &b)), 1.0 / 6.0 - g + g * g),
            (dot(w, &a3), 0.25),
            (dot(w, &a_ab), 1.0 / 8.0 - g / 3.0),
            (dot(w, &weighted(&beta, &a2)), 1.0 / 12.0 - g / 3.0),
            (
                dot(w, &weighted(&beta, &weighted(&beta, &b))),
                1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g * g * g,
            ),
        ]
    }

    /// The structure the order conditions below assume: `α` strictly lower triangular, `Γ`
    /// lower triangular with `γ` on its diagonal (which `C`'s zero diagonal and `ALPHA`'s shape
    /// must give).
    #[test]
    fn recovered_alpha_and_gamma_are_triangular_with_gamma_on_the_diagonal() {
        let (alpha, gamma, _, _) = original_coefficients();
        for i in 0..S {
            assert!(
                (gamma[i][i] - GAMMA).abs() < 1e-15,
                "γ_{i}{i} = {}",
                gamma[i][i]
            );
            for j in i..S {
                assert_eq!(alpha[i][j], 0.0, "α is strictly lower triangular");
                if j > i {
                    assert_eq!(gamma[i][j], 0.0, "Γ is lower triangular");
                }
            }
        }
    }

    /// Rodas4 has order 4: the eight conditions of Table 7.1 (Hairer & Wanner II, Sect. IV.7)
    /// hold for `b`; its embedded method has order 3: the first four hold for `b̂`, and the
    /// fifth (`Σ b̂_j α_j³ = 1/4`) does not, so the error estimate is of order 3, not less.
    #[test]
    fn order_conditions_hold_to_order_four_and_three_for_the_embedded_method() {
        let (alpha, gamma, b, b_hat) = original_coefficients();
        for (n, (lhs, rhs)) in order_conditions(&alpha, &gamma, &b).into_iter().enumerate() {
            assert!(
                (lhs - rhs).abs() < 1e-14,
                "condition {}: {lhs} against {rhs}",
                n + 1
            );
        }
        let embedded = order_conditions(&alpha, &gamma, &b_hat);
        for (n, (lhs, rhs)) in embedded[..4].iter().enumerate() {
            assert!(
                (lhs - rhs).abs() < 1e-14,
                "embedded, condition {}: {lhs} against {rhs}",
                n + 1
            );
        }
        let (lhs, rhs) = embedded[4];
        assert!((lhs - rhs).abs() > 1e-6, "embedded method of order 4?");
    }

    /// L-stability: for `y' = λ y` the stability function is
    /// `R(z) = 1 + z bᵀ (I − z B)⁻¹ 𝟙` with `B = (α_ij + γ_ij)` (diagonal included), so
    /// `R(∞) = 1 − bᵀ B⁻¹ 𝟙` (Hairer & Wanner II, Sect. IV.7) must vanish; and the transformed
    /// step itself, as `step()` computes it, damps `y' = λ y` with `hλ = −1e12` to `O(1e-12)`.
    #[test]
    fn the_method_is_l_stable() {
        let (alpha, gamma, b, _) = original_coefficients();
        let mut beta = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..=i {
                beta[i][j] = alpha[i][j] + gamma[i][j];
            }
        }
        let x = inv_lower(&beta);
        let r_inf = 1.0 - dot(&row_times(&b, &x), &[1.0; S]);
        assert!(r_inf.abs() < 1e-13, "R(∞) = {r_inf}");

        // One transformed step (h = 1, y0 = 1): (1/γ − z) u_i = z (1 + Σ a_ij u_j) + Σ c_ij u_j.
        let z = -1e12;
        let mut u = [0.0; S];
        for i in 0..S {
            let x: f64 = 1.0 + (0..i).map(|j| ALPHA[i][j] * u[j]).sum::<f64>();
            let c: f64 = (0..i).map(|j| C[i][j] * u[j]).sum();
            u[i] = (z * x + c) / (1.0 / GAMMA - z);
        }
        let r = 1.0 + dot(&B, &u);
        assert!(r.abs() < 1e-10, "R({z:e}) = {r:e}");
    }

    /// `y' = 1`, `y(0) = 0`, `h = 1` (`J = 0`, so `k_i = hγ (1 + Σ_j c_ij k_j / h)`): the dense
    /// output, exact for polynomials of degree up to its order, must give `y(θ) = θ`, the step's
    /// ends included.
    #[test]
    fn dense_output_hits_ends_and_is_consistent() {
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
        for th in [0.0, 0.1, 0.25, 0.5, 0.9, 1.0] {
            let y = th * (y1 + (1.0 - th) * (d1 + th * d2));
            assert!((y - th).abs() < 1e-12, "θ = {th}: {y}");
        }
    }
}
