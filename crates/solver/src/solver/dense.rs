//! The continuous solution inside the last accepted step (Rodas4's order-3 dense output).

use super::Rodas;
use crate::rodas::H;
use crate::Problem;

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
    /// The continuous solution at `t` in the last accepted step `[t_prev, t]` (order 3,
    /// Hairer & Wanner II Sect. VI.4). Outside it the polynomial extrapolates.
    #[inline]
    pub fn dense_output(&self, t: f64) -> [f64; N] {
        let mut out = [0.0; N];
        self.dense_output_into(t, &mut out);
        out
    }

    #[inline]
    pub fn dense_output_into(&self, t: f64, out: &mut [f64; N]) {
        let h = self.t - self.t_prev;
        if h == 0.0 {
            *out = self.y;
            return;
        }
        let th = (t - self.t_prev) / h;
        let th1 = 1.0 - th;
        for i in 0..N {
            out[i] = th1 * self.y_prev[i] + th * (self.y[i] + th1 * (self.d1[i] + th * self.d2[i]));
        }
    }

    /// `d1 = Σ h2j k_j`, `d2 = Σ h3j k_j` from the stages of the step being accepted.
    pub(super) fn store_dense_coefficients(&mut self) {
        for i in 0..N {
            let mut a = 0.0;
            let mut b = 0.0;
            for j in 0..5 {
                a += H[0][j] * self.k[j][i];
                b += H[1][j] * self.k[j][i];
            }
            self.d1[i] = a;
            self.d2[i] = b;
        }
    }
}
