//! The continuous solution inside the last accepted step (the method's dense output: order 3
//! for Rodas4, 4 for Rodas5P).

use super::integrator::Rodas;
use crate::tableau::Scheme;
use crate::Problem;

impl<P: Problem<N>, const N: usize> Rodas<'_, P, N> {
    /// The continuous solution at `t` in the last accepted step `[t_prev, t]`,
    /// `(1−θ) y0 + θ (y1 + (1−θ)(d1 + θ (d2 + θ d3)))` (Hairer & Wanner II Sect. VI.4 for
    /// Rodas4, whose `d3` is zero; Steinebach 2023 for Rodas5P). Outside it the polynomial
    /// extrapolates.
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
            let d = self.d[0][i] + th * (self.d[1][i] + th * self.d[2][i]);
            out[i] = th1 * self.y_prev[i] + th * (self.y[i] + th1 * d);
        }
    }

    /// `d_r = Σ_j h_rj k_j` from the stages of the step being accepted (rows past
    /// `dense_rows` stay zero).
    pub(super) fn store_dense_coefficients<M: Scheme>(&mut self) {
        for r in 0..M::TAB.dense_rows {
            let h = &M::TAB.dense[r];
            for i in 0..N {
                let mut s = 0.0;
                for j in 0..M::TAB.stages {
                    s += h[j] * self.k[j][i];
                }
                self.d[r][i] = s;
            }
        }
    }
}
