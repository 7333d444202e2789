//! The methods' properties, checked from their coefficients alone: the order conditions tree by
//! tree (for the solution, the embedded solution and the dense output), the structure the
//! integrator relies on, and L-stability.
//!
//! The transformed coefficients of (7.25) are taken back to the original form of Hairer &
//! Wanner II, Sect. IV.7, Eq. (7.4), `k_i = h f(y0 + Σ α_ij k_j) + h J Σ_{j≤i} γ_ij k_j`,
//! `y1 = y0 + Σ b_j k_j`, by `Γ = (diag(1/γ) − C)⁻¹`, `α = A Γ`, `b = m Γ`. In that form the
//! order conditions are those of Sect. IV.7 with `β_ij = α_ij + γ_ij` (the diagonal `γ`
//! included): `Σ_j b_j Φ_j(t) = 1/γ(t)` for every rooted tree `t` up to the
//! order, with `Φ_j(τ) = 1`, `Φ_j([t1]) = Σ_{k≤j} β_jk Φ_k(t1)` (a single subtree: `f'` and
//! `J` both act) and `Φ_j([t1,…,tm]) = Π_i Σ_{k<j} α_jk Φ_k(t_i)` for `m ≥ 2` (only `f` has
//! higher derivatives). Written with the strictly lower `β'` they become the `γ`-polynomial
//! right sides of Table 7.1; the forms are equal (e.g. `Σ b_j β'_j = 1/2 − γ` ⇔
//! `Σ b_j (β'_j + γ) = 1/2`). A continuous extension `y0 + Σ b_j(θ) k_j` has order `p` when
//! `Σ b_j(θ) Φ_j(t) = θ^|t| / γ(t)` for `|t| ≤ p`.

use super::{Method, Tableau, SMAX};

type Mat = [[f64; SMAX]; SMAX];
type Vector = [f64; SMAX];

/// The inverse of the leading `s × s` block of a lower triangular matrix.
fn inv_lower(l: &Mat, s: usize) -> Mat {
    let mut x = [[0.0; SMAX]; SMAX];
    for c in 0..s {
        for i in c..s {
            let rhs = if i == c { 1.0 } else { 0.0 };
            let sum: f64 = (c..i).map(|k| l[i][k] * x[k][c]).sum();
            x[i][c] = (rhs - sum) / l[i][i];
        }
    }
    x
}

fn mat_mul(a: &Mat, b: &Mat, s: usize) -> Mat {
    let mut c = [[0.0; SMAX]; SMAX];
    for i in 0..s {
        for j in 0..s {
            c[i][j] = (0..s).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn row_times(v: &Vector, a: &Mat, s: usize) -> Vector {
    let mut out = [0.0; SMAX];
    for (j, o) in out.iter_mut().enumerate().take(s) {
        *o = (0..s).map(|i| v[i] * a[i][j]).sum();
    }
    out
}

fn dot(a: &Vector, b: &Vector, s: usize) -> f64 {
    (0..s).map(|j| a[j] * b[j]).sum()
}

/// The original coefficients `(α, Γ)` of a method.
fn original(tab: &Tableau) -> (Mat, Mat) {
    let s = tab.stages;
    let mut gamma_inv = [[0.0; SMAX]; SMAX];
    for i in 0..s {
        for j in 0..s {
            let d = if i == j { 1.0 / tab.gamma } else { 0.0 };
            gamma_inv[i][j] = d - tab.c[i][j];
        }
    }
    let gamma = inv_lower(&gamma_inv, s);
    (mat_mul(&tab.alpha, &gamma, s), gamma)
}

/// Transformed weights `m` (as in `y0 + Σ m_j k_j`, transformed `k`) into original ones.
fn original_weights(tab: &Tableau, m: &Vector) -> Vector {
    let (_, gamma) = original(tab);
    row_times(m, &gamma, tab.stages)
}

/// A rooted tree: the indices of its subtrees in the list of [`trees`].
struct Tree {
    children: Vec<usize>,
    order: usize,
    density: f64,
}

/// Every rooted tree of order `1..=max`, each once, subtrees before the trees holding them.
fn trees(max: usize) -> Vec<Tree> {
    let mut all: Vec<Tree> = vec![Tree {
        children: vec![],
        order: 1,
        density: 1.0,
    }];
    for n in 2..=max {
        let mut found = Vec::new();
        // Multisets of earlier trees (non-decreasing indices) whose orders sum to n − 1.
        fn extend(
            all: &[Tree],
            start: usize,
            left: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if left == 0 {
                out.push(cur.clone());
                return;
            }
            for i in start..all.len() {
                if all[i].order <= left {
                    cur.push(i);
                    extend(all, i, left - all[i].order, cur, out);
                    cur.pop();
                }
            }
        }
        extend(&all, 0, n - 1, &mut Vec::new(), &mut found);
        for children in found {
            let density = n as f64 * children.iter().map(|&c| all[c].density).product::<f64>();
            all.push(Tree {
                children,
                order: n,
                density,
            });
        }
    }
    all
}

/// `Φ_j(t)` for every tree of the list and stage `j`.
fn elementary_weights(alpha: &Mat, gamma: &Mat, s: usize, trees: &[Tree]) -> Vec<Vector> {
    let mut phi: Vec<Vector> = Vec::with_capacity(trees.len());
    for t in trees {
        let mut p = [0.0; SMAX];
        for (j, pj) in p.iter_mut().enumerate().take(s) {
            *pj = match t.children.as_slice() {
                [] => 1.0,
                [c] => (0..=j)
                    .map(|k| (alpha[j][k] + gamma[j][k]) * phi[*c][k])
                    .sum(),
                cs => cs
                    .iter()
                    .map(|&c| (0..j).map(|k| alpha[j][k] * phi[c][k]).sum::<f64>())
                    .product(),
            };
        }
        phi.push(p);
    }
    phi
}

/// The largest `|Σ w_j Φ_j(t) − θ^|t|/γ(t)|` over the trees of each order `1..=max`.
fn defects(tab: &Tableau, w: &Vector, theta: f64, max: usize) -> Vec<f64> {
    let (alpha, gamma) = original(tab);
    let ts = trees(max);
    let phi = elementary_weights(&alpha, &gamma, tab.stages, &ts);
    let mut worst = vec![0.0_f64; max];
    for (t, p) in ts.iter().zip(&phi) {
        let d = (dot(w, p, tab.stages) - theta.powi(t.order as i32) / t.density).abs();
        worst[t.order - 1] = worst[t.order - 1].max(d);
    }
    worst
}

/// The transformed weights of the dense output at `θ`:
/// `θ b_j + θ(1−θ)(h_1j + θ h_2j + θ² h_3j)`.
fn dense_weights(tab: &Tableau, theta: f64) -> Vector {
    let mut w = [0.0; SMAX];
    for (j, wj) in w.iter_mut().enumerate().take(tab.stages) {
        let d = tab.dense[0][j] + theta * (tab.dense[1][j] + theta * tab.dense[2][j]);
        *wj = theta * tab.b[j] + theta * (1.0 - theta) * d;
    }
    w
}

/// The embedded solution's transformed weights: the solution's without the last increment.
fn embedded(tab: &Tableau) -> Vector {
    let mut m = tab.b;
    m[tab.stages - 1] = 0.0;
    m
}

/// The order of a set of weights: the last order up to which every tree's defect is below 1e-12.
fn order_of(defects: &[f64]) -> usize {
    defects.iter().take_while(|&&d| d < 1e-12).count()
}

#[test]
fn there_are_1_1_2_4_9_20_rooted_trees_of_orders_1_to_6() {
    let ts = trees(6);
    let counts: Vec<usize> = (1..=6)
        .map(|n| ts.iter().filter(|t| t.order == n).count())
        .collect();
    assert_eq!(counts, [1, 1, 2, 4, 9, 20]);
    // γ of the tall tree of order 4 is 24, of the bushy one 4.
    let d4: Vec<f64> = ts
        .iter()
        .filter(|t| t.order == 4)
        .map(|t| t.density)
        .collect();
    assert!(d4.contains(&24.0) && d4.contains(&4.0), "{d4:?}");
}

/// The structure every stage loop assumes: `α` strictly lower triangular, `Γ` lower
/// triangular with `γ` on its diagonal, rows past the stages empty; stiffly accurate (the
/// solution is the last stage point plus `k_s`, the embedded solution the last stage point).
#[test]
fn both_methods_have_the_shape_the_integrator_assumes() {
    for m in Method::ALL {
        let tab = m.tableau();
        let s = tab.stages;
        let (alpha, gamma) = original(tab);
        for i in 0..SMAX {
            for j in 0..SMAX {
                if i < s && j < s && i == j {
                    assert!((gamma[i][i] - tab.gamma).abs() < 1e-15, "{m:?}: γ_{i}{i}");
                }
                if j >= i {
                    assert_eq!(tab.alpha[i][j], 0.0, "{m:?}: a_{i}{j}");
                    assert_eq!(tab.c[i][j], 0.0, "{m:?}: c_{i}{j}");
                    assert_eq!(alpha[i][j], 0.0, "{m:?}: α_{i}{j}");
                }
                if j > i {
                    assert_eq!(gamma[i][j], 0.0, "{m:?}: Γ_{i}{j}");
                }
            }
        }
        for j in 0..s - 1 {
            assert_eq!(tab.b[j], tab.alpha[s - 1][j], "{m:?}: b_{j} = a_s{j}");
        }
        assert_eq!(tab.b[s - 1], 1.0, "{m:?}");
        assert!(tab.b[s..].iter().all(|&x| x == 0.0));
    }
}

/// Rodas4 has order 4 with an embedded order 3; Rodas5P order 5 with an embedded order 4
/// (Steinebach 2023): every tree up to that order holds to 1e-12, and some tree of the next
/// order fails by more than 1e-6, so neither is higher than claimed.
#[test]
fn order_conditions_hold_tree_by_tree() {
    for (m, p, p_hat) in [(Method::Rodas4, 4, 3), (Method::Rodas5p, 5, 4)] {
        let tab = m.tableau();
        let b = original_weights(tab, &tab.b);
        let d = defects(tab, &b, 1.0, p + 1);
        assert_eq!(order_of(&d), p, "{m:?}: defects by order {d:?}");
        assert!(d[p] > 1e-6, "{m:?}: order {} too?", p + 1);
        assert_eq!(tab.order as usize, p);

        let b_hat = original_weights(tab, &embedded(tab));
        let d = defects(tab, &b_hat, 1.0, p_hat + 1);
        assert_eq!(order_of(&d), p_hat, "{m:?} embedded: {d:?}");
        assert!(d[p_hat] > 1e-6);
        assert_eq!(tab.err_exponent as usize, p_hat + 1);
    }
}

/// The dense outputs: order 3 for Rodas4 (Hairer & Wanner II, Sect. VI.4) and 4 for Rodas5P
/// at every θ tried, and at θ = 1 they are the solution itself (`θ(1−θ)` kills the
/// correction), at θ = 0 the start.
#[test]
fn dense_outputs_have_their_order_at_every_theta() {
    for (m, p) in [(Method::Rodas4, 3), (Method::Rodas5p, 4)] {
        let tab = m.tableau();
        for theta in [0.1, 0.25, 0.5, 0.7, 0.9] {
            let w = original_weights(tab, &dense_weights(tab, theta));
            let d = defects(tab, &w, theta, p + 1);
            assert!(order_of(&d) >= p, "{m:?} at θ = {theta}: {d:?}");
        }
        assert_eq!(dense_weights(tab, 1.0), tab.b, "{m:?}");
        assert!(
            tab.dense[tab.dense_rows..]
                .iter()
                .flatten()
                .all(|&x| x == 0.0),
            "{m:?}"
        );
        assert_eq!(dense_weights(tab, 0.0), [0.0; SMAX], "{m:?}");
    }
}

/// On `y' = λ y` a step is `R(z) = 1 + Σ_k z^k bᵀ B^(k−1) 𝟙` (`B = α + Γ`), so a linear
/// problem sees only `bᵀ B^(k−1) 𝟙 = 1/k!` (the tall trees): through `k = 4` for Rodas4, and
/// through `k = 6` for Rodas5P, one order above its order 5 (what its fixed-step runs on
/// the linear rotation show), but not `k = 7`.
#[test]
fn stability_functions_follow_the_exponential_to_their_linear_order() {
    for (m, p) in [(Method::Rodas4, 4), (Method::Rodas5p, 6)] {
        let tab = m.tableau();
        let s = tab.stages;
        let (alpha, gamma) = original(tab);
        let b = original_weights(tab, &tab.b);
        let mut v = [0.0; SMAX];
        v[..s].fill(1.0);
        let mut factorial = 1.0;
        for k in 1..=p + 1 {
            factorial *= k as f64;
            let d = (dot(&b, &v, s) - 1.0 / factorial).abs();
            if k <= p {
                assert!(d < 1e-12, "{m:?}: z^{k} coefficient off by {d:e}");
            } else {
                assert!(d > 1e-6, "{m:?}: z^{k} too?");
            }
            let mut next = [0.0; SMAX];
            for i in 0..s {
                next[i] = (0..=i).map(|j| (alpha[i][j] + gamma[i][j]) * v[j]).sum();
            }
            v = next;
        }
    }
}

/// L-stability: for `y' = λ y` the stability function is `R(z) = 1 + z bᵀ (I − z B)⁻¹ 𝟙` with
/// `B = α + Γ` (Hairer & Wanner II, Sect. IV.7), so `R(∞) = 1 − bᵀ B⁻¹ 𝟙` must vanish, for the
/// solution and (both methods are stiffly accurate) the embedded solution; and the transformed
/// step itself, as the integrator computes it, damps `hλ = −1e12` to `O(1e-10)`.
#[test]
fn both_methods_are_l_stable() {
    for m in Method::ALL {
        let tab = m.tableau();
        let s = tab.stages;
        let (alpha, gamma) = original(tab);
        let mut beta = [[0.0; SMAX]; SMAX];
        for i in 0..s {
            for j in 0..=i {
                beta[i][j] = alpha[i][j] + gamma[i][j];
            }
        }
        let x = inv_lower(&beta, s);
        let mut ones = [0.0; SMAX];
        ones[..s].fill(1.0);
        for (what, w) in [("solution", tab.b), ("embedded", embedded(tab))] {
            let r_inf = 1.0 - dot(&row_times(&original_weights(tab, &w), &x, s), &ones, s);
            assert!(r_inf.abs() < 1e-12, "{m:?} {what}: R(∞) = {r_inf}");
        }

        // One transformed step (h = 1, y0 = 1): (1/γ − z) u_i = z (1 + Σ a_ij u_j) + Σ c_ij u_j.
        let z = -1e12;
        let mut u = [0.0; SMAX];
        for i in 0..s {
            let xi: f64 = 1.0 + (0..i).map(|j| tab.alpha[i][j] * u[j]).sum::<f64>();
            let c: f64 = (0..i).map(|j| tab.c[i][j] * u[j]).sum();
            u[i] = (z * xi + c) / (1.0 / tab.gamma - z);
        }
        let r = 1.0 + dot(&tab.b, &u, s);
        assert!(r.abs() < 1e-10, "{m:?}: R({z:e}) = {r:e}");
    }
}
