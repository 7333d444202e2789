//! Fixed-size dense LU with partial pivoting.
//!
//! At the sizes of this project (n = 4 for the tape model) faer's low-level LU costs 4.4–5.4
//! times this hand-written 4×4 LU per factorisation (`benches/step/`, BENCHMARKS.md
//! Sect. 2), so the per-step linear algebra is fixed-size code on the stack.

/// `A = P L U` stored in place (Golub & Van Loan, Alg. 3.4.1), with the reciprocals of
/// U's diagonal: a Rodas4 step makes six (state) or more (tangents) solves with one
/// factorisation, and in the back substitution each division sits on the dependent chain
/// (a `perf annotate` put about half of `solve`'s samples right after its four `divsd`;
/// BENCHMARKS.md). Multiplying by `1/u_kk`, computed once in `factor`, takes them off.
#[derive(Debug, Clone, Copy)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    inv_diag: [f64; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    pub const fn zeroed() -> Self {
        Lu {
            lu: [[0.0; N]; N],
            inv_diag: [0.0; N],
            perm: [0; N],
        }
    }

    /// Factor `a`; `false` when a pivot is zero or not finite.
    #[inline]
    pub fn factor(&mut self, a: &[[f64; N]; N]) -> bool {
        self.lu = *a;
        for i in 0..N {
            self.perm[i] = i;
        }
        for k in 0..N {
            let mut p = k;
            let mut max = self.lu[k][k].abs();
            for i in k + 1..N {
                let v = self.lu[i][k].abs();
                if v > max {
                    max = v;
                    p = i;
                }
            }
            if max == 0.0 || !max.is_finite() {
                return false;
            }
            if p != k {
                self.lu.swap(p, k);
                self.perm.swap(p, k);
            }
            let inv = 1.0 / self.lu[k][k];
            self.inv_diag[k] = inv;
            for i in k + 1..N {
                let l = self.lu[i][k] * inv;
                self.lu[i][k] = l;
                if l != 0.0 {
                    for j in k + 1..N {
                        self.lu[i][j] -= l * self.lu[k][j];
                    }
                }
            }
        }
        true
    }

    /// Solve `A x = b`, `b` overwritten by `x`.
    #[inline]
    pub fn solve(&self, b: &mut [f64; N]) {
        let mut x = [0.0; N];
        for i in 0..N {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s * self.inv_diag[i];
        }
        *b = x;
    }
}

/// `a x` for a row-major `N×N` matrix.
#[inline]
pub(crate) fn mat_vec<const N: usize>(a: &[[f64; N]; N], x: &[f64; N]) -> [f64; N] {
    let mut r = [0.0; N];
    for i in 0..N {
        let mut s = 0.0;
        for j in 0..N {
            s += a[i][j] * x[j];
        }
        r[i] = s;
    }
    r
}

/// `out += M v`, `M` the identity when `None`.
#[inline]
pub(crate) fn add_mass_times<const N: usize>(
    mass: &Option<[[f64; N]; N]>,
    v: &[f64; N],
    out: &mut [f64; N],
) {
    match mass {
        None => {
            for n in 0..N {
                out[n] += v[n];
            }
        }
        Some(m) => {
            let mv = mat_vec(m, v);
            for n in 0..N {
                out[n] += mv[n];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system() {
        // A needs a row swap at the first pivot; x = (1, 2, 3).
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [4.0, -1.0, 2.0]];
        let x = [1.0, 2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                b[i] += a[i][j] * x[j];
            }
        }
        let mut lu = Lu::<3>::zeroed();
        assert!(lu.factor(&a));
        lu.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn reports_singular() {
        let a = [[1.0, 2.0], [2.0, 4.0]];
        let mut lu = Lu::<2>::zeroed();
        assert!(!lu.factor(&a));
    }
}
