//! A certified stable cycle that the trajectory is still far from, followed until its
//! distance has shrunk as the cycle's leading multiplier predicts.
//!
//! Near a Neimark–Sacker point the cycle's leading multiplier pair `μ = r e^{±iθ}` lies just
//! inside the unit circle (on the V = 4 plane `1 − r` is 1e-6 … 1e-5 per period of 2.5 ms,
//! Floquet exponents `σ = ln r / T` of −5e-4 … −3e-3 1/s), and the trajectory spirals onto it
//! over thousands of seconds. The approach test of `certify` sees only the last two periods
//! and rejects it ("not approaching"), the window statistics drift, and the point used to end
//! `undecided`. In the linear regime the deviation on the section obeys
//! `δ_{n+1} = DP δ_n`, so its size over a whole turn of the spiral shrinks by `r` per period:
//!
//! ```text
//! ln( d(t) / d(t₀) ) = σ (t − t₀),        σ = ln|μ₁| / T,
//! ```
//!
//! with `d` the largest scaled distance of the section points to the cycle over the last turn
//! (`p · 2π/θ` crossings, capped by the section's buffer; two periods for a real `μ₁`), in
//! the units fixed at `t₀`. The cycle is accepted once the predicted shrink reaches
//! `spiral_shrink` and the observed logarithm lies within `spiral_rel` of the predicted one.
//!
//! How it could be wrong: a small torus around a cycle that is itself stable (a subcritical
//! Neimark–Sacker point, with the trajectory outside the unstable torus) would not shrink as
//! predicted and is rejected, not accepted; a shrink that matches by coincidence over one
//! e-fold is the remaining risk, smaller the larger `spiral_shrink`.

use super::certify::Certified;
use super::section::Section;
use crate::record::{PeriodEvidence, SpiralEvidence};

/// The cycle being followed.
#[derive(Debug, Clone)]
pub(super) struct Spiral {
    pub certified: Certified,
    /// The record the cycle's certificate wrote, to restore on acceptance.
    pub evidence: PeriodEvidence,
    points: Vec<[f64; 4]>,
    scale: [f64; 3],
    /// Crossings over which the distance is measured.
    turn: usize,
    /// Floquet exponent of the leading multiplier (1/s), negative.
    sigma: f64,
    t0: f64,
    d0: f64,
}

/// What the distance says so far.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Judgement {
    Wait,
    Accept(SpiralEvidence),
    Reject(String),
}

impl Spiral {
    /// Starts following `certified`'s cycle at time `t0`; `None` if the cycle is not
    /// contracting (nothing to predict).
    pub fn new(
        certified: Certified,
        evidence: PeriodEvidence,
        (points, multiplier, period): (Vec<[f64; 4]>, (f64, f64), f64),
        section: &Section,
        t0: f64,
    ) -> Option<Spiral> {
        let r = multiplier.0.hypot(multiplier.1);
        if !(r > 0.0 && r < 1.0 && period > 0.0) {
            return None;
        }
        let p = points.len().max(1);
        let theta = multiplier.1.abs().atan2(multiplier.0);
        let turns = if theta > 0.0 {
            (2.0 * std::f64::consts::PI / theta).ceil()
        } else {
            2.0
        };
        let turn = ((turns * p as f64) as usize).clamp(2 * p, section.len().max(2 * p));
        let scale = section.scales();
        let d0 = section.largest_distance(&points, turn, &scale);
        Some(Spiral {
            certified,
            evidence,
            points,
            scale,
            turn,
            sigma: r.ln() / period,
            t0,
            d0,
        })
    }

    /// When the predicted shrink reaches `shrink` (s).
    pub fn due(&self, shrink: f64) -> f64 {
        self.t0 + shrink.ln() / -self.sigma
    }

    /// The judgement at time `t` from the section's latest points.
    pub fn judge(&self, section: &Section, t: f64, shrink: f64, rel: f64) -> Judgement {
        let d = section.largest_distance(&self.points, self.turn, &self.scale);
        judge(
            (self.t0, self.d0),
            (t, d),
            self.sigma,
            (shrink, rel),
            self.turn,
        )
    }
}

/// The decision from the distances `d0` at `t0` and `d` at `t` (module docs).
fn judge(
    (t0, d0): (f64, f64),
    (t, d): (f64, f64),
    sigma: f64,
    (shrink, rel): (f64, f64),
    turn: usize,
) -> Judgement {
    let observed = (d / d0).ln();
    let predicted = sigma * (t - t0);
    if !observed.is_finite() || observed > std::f64::consts::LN_2 {
        return Judgement::Reject(format!(
            "its distance grew from {d0:.1e} at t = {t0:.1} s to {d:.1e} at t = {t:.1} s"
        ));
    }
    if predicted > -shrink.ln() {
        return Judgement::Wait;
    }
    let ev = SpiralEvidence {
        t0,
        d0,
        t,
        d,
        rate: sigma,
        observed_log: observed,
        predicted_log: predicted,
        turn,
    };
    if (observed - predicted).abs() <= rel * predicted.abs() {
        Judgement::Accept(ev)
    } else {
        Judgement::Reject(format!(
            "its distance fell from {d0:.1e} at t = {t0:.1} s to {d:.1e} at t = {t:.1} s \
             (ln ratio {observed:.2}), where the leading multiplier predicts {predicted:.2}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIGMA: f64 = -1.28e-3;

    /// The decay the multiplier predicts, measured: accepted once the predicted shrink is
    /// reached, not before. The rate is the leading multiplier 0.99999677 per 2.5253 ms of
    /// the cycle at (4.22e-2, 1.33e-4, 4) (results/overnight-v4), where the recorded
    /// distances fell from 0.19 to 1.7e-2 between t = 23 s and 2000 s (predicted 0.080,
    /// observed 0.089).
    #[test]
    fn a_spiral_shrinking_as_predicted_is_accepted_once_the_shrink_is_due() {
        let d = |t: f64| 0.19 * (SIGMA * (t - 23.3)).exp();
        let early = judge((23.3, 0.19), (300.0, d(300.0)), SIGMA, (2.0, 0.25), 200);
        assert_eq!(early, Judgement::Wait);
        let recorded = judge((23.3, 0.19), (2000.0, 1.7e-2), SIGMA, (2.0, 0.25), 200);
        let Judgement::Accept(ev) = recorded else {
            panic!("{recorded:?}")
        };
        assert!((ev.predicted_log - SIGMA * (2000.0 - 23.3)).abs() < 1e-12);
        assert!((ev.observed_log - (1.7e-2f64 / 0.19).ln()).abs() < 1e-12);
    }

    /// A trajectory that settles on a small torus about the cycle keeps its distance: the
    /// prediction is not met and the cycle is rejected with both logarithms in the reason.
    #[test]
    fn a_distance_that_stays_put_or_grows_is_rejected() {
        let plateau = judge((100.0, 4e-3), (700.0, 3.8e-3), SIGMA, (2.0, 0.25), 120);
        assert!(
            matches!(&plateau, Judgement::Reject(w) if w.contains("predicts -0.77")),
            "{plateau:?}"
        );
        let grows = judge((100.0, 4e-3), (150.0, 1e-2), SIGMA, (2.0, 0.25), 120);
        assert!(
            matches!(&grows, Judgement::Reject(w) if w.contains("grew")),
            "{grows:?}"
        );
    }

    /// Half the predicted decay is outside a 25 % band; 1.2 times it inside.
    #[test]
    fn the_band_is_relative_to_the_predicted_logarithm() {
        let at = |factor: f64| {
            let t = 1000.0;
            let d = 0.1 * (factor * SIGMA * t).exp();
            judge((0.0, 0.1), (t, d), SIGMA, (2.0, 0.25), 50)
        };
        assert!(matches!(at(1.2), Judgement::Accept(_)));
        assert!(matches!(at(0.8), Judgement::Accept(_)));
        assert!(matches!(at(0.5), Judgement::Reject(_)));
        assert!(matches!(at(1.5), Judgement::Reject(_)));
    }
}
