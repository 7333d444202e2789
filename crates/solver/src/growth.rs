//! The largest real part of a small matrix's eigenvalues, for the tangent step-size cap
//! ([`crate::RodasConfig::tangent_growth_cap`]).
//!
//! Two answers, a cheap bound and the value:
//! - [`growth_bound`]: Gershgorin's discs of the *balanced* matrix `D⁻¹ A D` (`D` diagonal,
//!   powers of two, chosen so rows and columns have comparable norms: Parlett & Reinsch,
//!   Numer. Math. 13, 293 (1969)) bound every eigenvalue's real part by
//!   `max_i (b_ii + Σ_{j≠i} |b_ij|)` (and the same with columns; the smaller bound holds).
//!   Balancing makes the bound meaningful for Jacobians whose entries carry mixed units.
//! - [`max_real_part`]: the eigenvalues of the balanced matrix by the Francis double-shift QR
//!   iteration on its Hessenberg form (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//!   Algs. 7.4.2 and 7.5.1–7.5.2, eigenvalues only, with deflation).
//!
//! Both work on fixed-size arrays and allocate nothing. (A characteristic polynomial with a
//! Routh–Hurwitz test would be cheaper but loses every digit when the eigenvalues span seven
//! decades, as the tape's do in a slip.)

const EPS: f64 = f64::EPSILON;

/// `D⁻¹ a D` with `D` a diagonal of powers of two that balances row and column norms
/// (Parlett–Reinsch, without permutations): exact in floating point, eigenvalues unchanged.
pub fn balance<const N: usize>(a: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut b = *a;
    for _sweep in 0..50 {
        let mut changed = false;
        for i in 0..N {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..N {
                if j != i {
                    c += b[j][i].abs();
                    r += b[i][j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                f *= 2.0;
                cc *= 2.0;
                rr /= 2.0;
            }
            while cc >= rr * 2.0 {
                f /= 2.0;
                cc /= 2.0;
                rr *= 2.0;
            }
            if cc + rr < 0.95 * total {
                changed = true;
                for j in 0..N {
                    b[j][i] *= f;
                    b[i][j] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    b
}

/// An upper bound on `max Re λ(a)` (Gershgorin on the balanced matrix, rows and columns).
pub fn growth_bound<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    let b = balance(a);
    let (mut by_rows, mut by_cols) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..N {
        let (mut r, mut c) = (0.0, 0.0);
        for j in 0..N {
            if j != i {
                r += b[i][j].abs();
                c += b[j][i].abs();
            }
        }
        by_rows = by_rows.max(b[i][i] + r);
        by_cols = by_cols.max(b[i][i] + c);
    }
    by_rows.min(by_cols)
}

/// A Householder reflector `I − β v vᵀ` mapping `x` onto a multiple of `e_1`.
fn householder<const M: usize>(x: [f64; M]) -> ([f64; M], f64) {
    let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm == 0.0 {
        return (x, 0.0);
    }
    let mut v = x;
    v[0] += if x[0] >= 0.0 { norm } else { -norm };
    let vv: f64 = v.iter().map(|a| a * a).sum();
    (v, if vv > 0.0 { 2.0 / vv } else { 0.0 })
}

/// Reduce to upper Hessenberg form by Householder similarity transforms (G&VL Alg. 7.4.2).
fn hessenberg<const N: usize>(h: &mut [[f64; N]; N]) {
    for k in 0..N.saturating_sub(2) {
        let mut x = [0.0; N];
        let m = N - k - 1;
        for i in 0..m {
            x[i] = h[k + 1 + i][k];
        }
        let norm = x[..m].iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let mut v = x;
        v[0] += if x[0] >= 0.0 { norm } else { -norm };
        let vv: f64 = v[..m].iter().map(|a| a * a).sum();
        let beta = 2.0 / vv;
        // H ← P H P with P = I − β v vᵀ acting on rows/columns k+1…N−1.
        for j in 0..N {
            let s: f64 = (0..m).map(|i| v[i] * h[k + 1 + i][j]).sum::<f64>() * beta;
            for i in 0..m {
                h[k + 1 + i][j] -= s * v[i];
            }
        }
        for row in h.iter_mut() {
            let s: f64 = (0..m).map(|i| v[i] * row[k + 1 + i]).sum::<f64>() * beta;
            for i in 0..m {
                row[k + 1 + i] -= s * v[i];
            }
        }
    }
}

/// Apply a 3- (or 2-) reflector from the left to rows `r0..r0+M` over columns `cols`, and from
/// the right to columns `r0..r0+M` over rows `rows`.
fn reflect<const N: usize, const M: usize>(
    h: &mut [[f64; N]; N],
    (v, beta): ([f64; M], f64),
    r0: usize,
    cols: std::ops::RangeInclusive<usize>,
    rows: std::ops::RangeInclusive<usize>,
) {
    if beta == 0.0 {
        return;
    }
    for j in cols {
        let s: f64 = (0..M).map(|i| v[i] * h[r0 + i][j]).sum::<f64>() * beta;
        for i in 0..M {
            h[r0 + i][j] -= s * v[i];
        }
    }
    for r in rows {
        let s: f64 = (0..M).map(|i| v[i] * h[r][r0 + i]).sum::<f64>() * beta;
        for i in 0..M {
            h[r][r0 + i] -= s * v[i];
        }
    }
}

/// Real parts of the two eigenvalues of `[[a, b], [c, d]]`.
fn real_parts_2x2(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
    let p = 0.5 * (a + d);
    let q = 0.25 * (a - d) * (a - d) + b * c;
    if q >= 0.0 {
        let r = q.sqrt();
        (p + r, p - r)
    } else {
        (p, p)
    }
}

/// One Francis double-shift QR step on the active window `l..=hi` (G&VL Alg. 7.5.1); `exceptional`
/// replaces the shifts by ad hoc ones to break a cycle.
fn francis_step<const N: usize>(h: &mut [[f64; N]; N], l: usize, hi: usize, exceptional: bool) {
    let (s, t) = if exceptional {
        let w = h[hi][hi - 1].abs()
            + if hi >= 2 {
                h[hi - 1][hi - 2].abs()
            } else {
                0.0
            };
        (1.5 * w + h[hi][hi], w * w)
    } else {
        (
            h[hi - 1][hi - 1] + h[hi][hi],
            h[hi - 1][hi - 1] * h[hi][hi] - h[hi - 1][hi] * h[hi][hi - 1],
        )
    };
    let mut x = h[l][l] * h[l][l] + h[l][l + 1] * h[l + 1][l] - s * h[l][l] + t;
    let mut y = h[l + 1][l] * (h[l][l] + h[l + 1][l + 1] - s);
    let mut z = if l + 2 <= hi {
        h[l + 1][l] * h[l + 2][l + 1]
    } else {
        0.0
    };
    for k in l..hi - 1 {
        let q = if k > l { k - 1 } else { l };
        let last_row = (k + 3).min(hi);
        reflect(h, householder([x, y, z]), k, q..=hi, l..=last_row);
        x = h[k + 1][k];
        y = h[k + 2][k];
        if k + 3 <= hi {
            z = h[k + 3][k];
        }
    }
    let q = if hi >= 2 { hi - 2 } else { l };
    reflect(h, householder([x, y]), hi - 1, q.max(l)..=hi, l..=hi);
}

/// The real parts of the eigenvalues of `a` (in no particular order); `None` if the QR
/// iteration does not converge (never seen; the caller then falls back on [`growth_bound`]).
pub fn eigenvalue_real_parts<const N: usize>(a: &[[f64; N]; N]) -> Option<[f64; N]> {
    let mut h = balance(a);
    hessenberg(&mut h);
    let mut re = [0.0; N];
    if N == 0 {
        return Some(re);
    }
    let mut hi = N - 1;
    let mut iter = 0;
    loop {
        if hi == 0 {
            re[0] = h[0][0];
            return Some(re);
        }
        // The lowest small subdiagonal entry splits the matrix (G&VL Sect. 7.5.1).
        let mut l = hi;
        while l > 0 {
            let scale = h[l - 1][l - 1].abs() + h[l][l].abs();
            if h[l][l - 1].abs() <= EPS * scale.max(f64::MIN_POSITIVE) {
                h[l][l - 1] = 0.0;
                break;
            }
            l -= 1;
        }
        if l == hi {
            re[hi] = h[hi][hi];
            hi -= 1;
            iter = 0;
        } else if l + 1 == hi {
            let (a1, a2) =
                real_parts_2x2(h[hi - 1][hi - 1], h[hi - 1][hi], h[hi][hi - 1], h[hi][hi]);
            re[hi - 1] = a1;
            re[hi] = a2;
            if hi < 2 {
                return Some(re);
            }
            hi -= 2;
            iter = 0;
        } else {
            iter += 1;
            if iter > 100 {
                return None;
            }
            francis_step(&mut h, l, hi, iter % 11 == 10);
        }
    }
}

/// `max Re λ(a)`; the [`growth_bound`] if the QR iteration fails.
pub fn max_real_part<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    match eigenvalue_real_parts(a) {
        Some(re) => re.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        None => growth_bound(a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Q D Q⁻¹` for a block-diagonal `D` (a `re ± i·im` rotation-scaling block and two real
    /// eigenvalues) and a fixed non-orthogonal `Q`, so the eigenvalues are known exactly.
    fn with_eigenvalues(re: f64, im: f64, reals: [f64; 2]) -> [[f64; 4]; 4] {
        let d = [
            [re, im, 0.0, 0.0],
            [-im, re, 0.0, 0.0],
            [0.0, 0.0, reals[0], 0.0],
            [0.0, 0.0, 0.0, reals[1]],
        ];
        // Q = I + E with E strictly lower triangular, so Q⁻¹ = I − E + E² − E³.
        let e = [
            [0.0, 0.0, 0.0, 0.0],
            [0.7, 0.0, 0.0, 0.0],
            [-0.2, 1.3, 0.0, 0.0],
            [0.5, 0.1, -0.9, 0.0],
        ];
        let mul = |x: &[[f64; 4]; 4], y: &[[f64; 4]; 4]| {
            let mut z = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    z[i][j] = (0..4).map(|l| x[i][l] * y[l][j]).sum();
                }
            }
            z
        };
        let mut q = e;
        let e2 = mul(&e, &e);
        let e3 = mul(&e2, &e);
        let mut qi = [[0.0; 4]; 4];
        for i in 0..4 {
            q[i][i] = 1.0;
            for j in 0..4 {
                qi[i][j] = if i == j { 1.0 } else { 0.0 } - e[i][j] + e2[i][j] - e3[i][j];
            }
        }
        mul(&mul(&q, &d), &qi)
    }

    fn sorted(mut v: [f64; 4]) -> [f64; 4] {
        v.sort_by(|a, b| b.total_cmp(a));
        v
    }

    #[test]
    fn real_parts_over_seven_decades() {
        // The tape in a slip: −2 ± 30i, +5e4 and −1e6; then an unstable pair +300 ± 4000i;
        // then all stable with a stiff −1e7.
        let cases: [(f64, f64, [f64; 2], [f64; 4]); 3] = [
            (-2.0, 30.0, [5e4, -1e6], [5e4, -2.0, -2.0, -1e6]),
            (300.0, 4000.0, [-10.0, -5e5], [300.0, 300.0, -10.0, -5e5]),
            (-1.0, 2.0, [-3.0, -1e7], [-1.0, -1.0, -3.0, -1e7]),
        ];
        for (re, im, reals, want) in cases {
            let a = with_eigenvalues(re, im, reals);
            let got = sorted(eigenvalue_real_parts(&a).unwrap());
            for j in 0..4 {
                // Relative to the spread: the smallest eigenvalues carry the largest's rounding.
                let spread = want.iter().map(|w| w.abs()).fold(0.0, f64::max);
                assert!(
                    (got[j] - want[j]).abs() <= 1e-10 * spread,
                    "{got:?} vs {want:?}"
                );
            }
            assert!((max_real_part(&a) - want[0]).abs() <= 1e-9 * want[0].abs().max(1e-2));
            let bound = growth_bound(&a);
            assert!(
                bound >= want[0] - 1e-9 * want[0].abs(),
                "bound {bound} below {}",
                want[0]
            );
        }
    }

    #[test]
    fn agrees_with_faer_on_random_matrices() {
        // A deterministic pseudo-random sequence (no rand dependency).
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..200i32 {
            let mut a = [[0.0; 6]; 6];
            // Entries spanning decades by row and column, as in a Jacobian with mixed units.
            let scale: Vec<f64> = (0..6)
                .map(|i: i32| 10f64.powi((i * 7 + case) % 7 - 3))
                .collect();
            for i in 0..6 {
                for j in 0..6 {
                    a[i][j] = next() * scale[i] / scale[j].sqrt();
                }
            }
            let m = faer::Mat::<f64>::from_fn(6, 6, |i, j| a[i][j]);
            let want = m
                .eigenvalues()
                .unwrap()
                .iter()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max);
            let got = max_real_part(&a);
            let norm = a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(
                (got - want).abs() <= 1e-10 * norm,
                "case {case}: {got} vs {want}"
            );
            assert!(growth_bound(&a) >= want - 1e-10 * norm);
        }
    }

    #[test]
    fn balancing_keeps_the_eigenvalues_and_evens_the_norms() {
        let a = [[1.0, 1e6], [1e-6, 2.0]];
        let b = balance(&a);
        assert!(b[0][1].abs() < 10.0 && b[1][0].abs() > 0.1, "{b:?}");
        assert_eq!(b[0][0], 1.0);
        assert!((b[0][1] * b[1][0] - 1.0).abs() < 1e-15);
        assert_eq!(
            real_parts_2x2(1.0, 2.0, 3.0, 4.0).0 + real_parts_2x2(1.0, 2.0, 3.0, 4.0).1,
            5.0
        );
    }
}
