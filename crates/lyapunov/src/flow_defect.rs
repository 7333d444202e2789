//! The flow-direction defect: how far the computed tangent map is from mapping the flow
//! direction onto the flow direction.
//!
//! For the exact flow `Φ_t` of `y' = f(y)`, `DΦ_t(y) f(y) = f(Φ_t(y))`: the vector field is a
//! solution of the variational equation, whatever the dynamics. So the tangent map that the
//! integrator computes can be checked against a quantity it does not compute: carried over one
//! QR interval `[t_n, t_{n+1}]` from the unit vector `f̂_n = f(y_n)/|f(y_n)|`, the tangent should
//! come out as `f(y_{n+1})/|f(y_n)|`. Per interval
//!
//! ```text
//! d_n = ln|DΦ f̂_n| − ln(|f(y_{n+1})| / |f(y_n)|)          (log length defect)
//! e_n = |DΦ f̂_n − f(y_{n+1})/|f(y_n)|| / (|f(y_{n+1})| / |f(y_n)|)   (relative vector error)
//! ```
//!
//! `Σ d_n / T` is the bias a measured flow exponent would carry from these intervals (1/s),
//! comparable with the exponents themselves; `e_n` includes the angle. Both shrink with the
//! tangent tolerance where the integration is right. They measure the *local* accuracy of the
//! tangent map: they do not see how errors are later amplified along the orbit, which is why
//! the spectrum puts the exact flow direction in the first column instead of measuring its
//! exponent ([`crate::ZeroMode::Exact`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The flow-direction defect of a run (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FlowDefect {
    /// `Σ d_n / T` (1/s), signed: negative where the tangent map contracts the flow direction.
    pub rate: f64,
    /// The largest `e_n`.
    pub max_relative: f64,
    /// The root mean square of `e_n`.
    pub rms_relative: f64,
    /// `ln(|f(y_end)| / |f(y_start)|) / T` (1/s): goes to 0 on a bounded orbit away from
    /// equilibria, and is negative while the orbit falls into a stable equilibrium, where an
    /// exact zero exponent is no longer right.
    pub flow_norm_rate: f64,
    /// QR intervals counted.
    pub intervals: u64,
}

/// Running sums for [`FlowDefect`].
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct DefectSums {
    pub log: f64,
    pub max_rel: f64,
    pub sum_rel2: f64,
    pub n: u64,
}

impl DefectSums {
    /// One interval: `carried` is the tangent carried from `f̂_n`, `f_new` the field at the
    /// interval's end, `norm_prev = |f(y_n)|`.
    pub fn add<const N: usize>(
        &mut self,
        carried: &[f64; N],
        f_new: &[f64; N],
        norm_prev: f64,
    ) -> f64 {
        let nf = norm(f_new);
        let growth = nf / norm_prev;
        let mut diff2 = 0.0;
        for i in 0..N {
            diff2 += (carried[i] - f_new[i] / norm_prev).powi(2);
        }
        let rel = diff2.sqrt() / growth;
        let d = norm(carried).ln() - growth.ln();
        self.log += d;
        self.max_rel = self.max_rel.max(rel);
        self.sum_rel2 += rel * rel;
        self.n += 1;
        d
    }

    pub fn result(&self, t: f64, flow_norm_log: f64) -> FlowDefect {
        FlowDefect {
            rate: self.log / t,
            max_relative: self.max_rel,
            rms_relative: if self.n > 0 {
                (self.sum_rel2 / self.n as f64).sqrt()
            } else {
                0.0
            },
            flow_norm_rate: flow_norm_log / t,
            intervals: self.n,
        }
    }
}

pub(crate) fn norm<const N: usize>(x: &[f64; N]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_transport_has_no_defect_and_errors_are_relative() {
        let mut s = DefectSums::default();
        // |f| doubles over the interval and the carried vector is exactly f_new/|f_prev|.
        let d = s.add(&[0.0, 2.0], &[0.0, 4.0], 2.0);
        assert_eq!(d, 0.0);
        assert_eq!(s.max_rel, 0.0);
        // Carried vector 10 % short and along f: d = ln 0.9, relative error 0.1.
        let d = s.add(&[0.9, 0.0], &[2.0, 0.0], 2.0);
        assert!((d - 0.9f64.ln()).abs() < 1e-15);
        assert!((s.max_rel - 0.1).abs() < 1e-15);
        let r = s.result(2.0, 0.0);
        assert!((r.rate - 0.9f64.ln() / 2.0).abs() < 1e-15);
        assert!((r.rms_relative - (0.01f64 / 2.0).sqrt()).abs() < 1e-15);
        assert_eq!(r.intervals, 2);
    }
}
