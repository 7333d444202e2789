//! Householder QR of a few tangent columns, on the stack.
//!
//! Householder keeps orthogonality to machine precision where modified Gram–Schmidt loses
//! digits on nearly parallel columns, in proportion to their condition number (Golub & Van
//! Loan, *Matrix Computations*, Sect. 5.2), and re-orthonormalisation may run every step, so
//! it is fixed-size code rather than a faer call (whose fixed overhead is several times a
//! whole 4×4 QR).

/// Factor the `N × k` matrix whose columns are `cols` (k = `cols.len()` ≤ N) as `Q R`;
/// on return `cols` holds the first `k` columns of `Q` and `r_diag[j] = |R_jj|`.
/// Golub & Van Loan, *Matrix Computations*, Alg. 5.2.1, with Q formed by backward accumulation.
pub fn qr_in_place<const N: usize>(cols: &mut [[f64; N]], r_diag: &mut [f64]) {
    let k = cols.len();
    debug_assert!(k <= N && r_diag.len() >= k);
    let mut vs = [[0.0; N]; N];
    let mut betas = [0.0; N];
    for j in 0..k {
        let mut norm2 = 0.0;
        for i in j..N {
            norm2 += cols[j][i] * cols[j][i];
        }
        let norm = norm2.sqrt();
        let x0 = cols[j][j];
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        r_diag[j] = norm;
        let mut v = [0.0; N];
        v[j..].copy_from_slice(&cols[j][j..]);
        v[j] -= alpha;
        let vnorm2 = norm2 - x0 * x0 + (x0 - alpha) * (x0 - alpha);
        let beta = if vnorm2 > 0.0 { 2.0 / vnorm2 } else { 0.0 };
        // Apply H_j = I - beta v vᵀ to the remaining columns.
        for c in j..k {
            let mut s = 0.0;
            for i in j..N {
                s += v[i] * cols[c][i];
            }
            s *= beta;
            for i in j..N {
                cols[c][i] -= s * v[i];
            }
        }
        vs[j] = v;
        betas[j] = beta;
    }
    // Q e_c for c < k: apply H_{k-1} … H_0 from the right end.
    for c in 0..k {
        let mut q = [0.0; N];
        q[c] = 1.0;
        for j in (0..k).rev() {
            let v = &vs[j];
            let mut s = 0.0;
            for i in j..N {
                s += v[i] * q[i];
            }
            s *= betas[j];
            for i in j..N {
                q[i] -= s * v[i];
            }
        }
        cols[c] = q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_matrix_and_is_orthonormal() {
        let a: [[f64; 4]; 3] = [
            [1.0, 2.0, 0.5, -1.0],
            [0.3, -0.7, 2.0, 0.1],
            [1.0, 1.0, 1.0, 1.00001],
        ];
        let mut q = a;
        let mut r = [0.0; 3];
        qr_in_place(&mut q, &mut r);
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..4).map(|n| q[i][n] * q[j][n]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-14, "QᵀQ[{i}][{j}] = {d}");
            }
        }
        // |R_jj| are the distances of column j from the span of the previous ones; column 0's is its norm.
        let n0: f64 = a[0].iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((r[0] - n0).abs() < 1e-14);
        // Volume: Π |R_jj| = sqrt(det(AᵀA)).
        let g = |i: usize, j: usize| (0..4).map(|n| a[i][n] * a[j][n]).sum::<f64>();
        let det = g(0, 0) * (g(1, 1) * g(2, 2) - g(1, 2) * g(2, 1))
            - g(0, 1) * (g(1, 0) * g(2, 2) - g(1, 2) * g(2, 0))
            + g(0, 2) * (g(1, 0) * g(2, 1) - g(1, 1) * g(2, 0));
        assert!((r[0] * r[1] * r[2] - det.sqrt()).abs() < 1e-12 * det.sqrt());
    }
}
