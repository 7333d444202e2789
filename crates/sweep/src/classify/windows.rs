//! Stationarity in time: statistics of the trajectory over windows long against its slowest
//! time scale, and a trend test over consecutive windows.
//!
//! A transient that drifts on a scale of 100 s (an oscillation whose amplitude grows by a few
//! percent per window, say) leaves the mean of a section coordinate over a few dozen
//! crossings unchanged; its envelope is what moves. So each window records the envelope as
//! well as the level of `α` and `F` (min, max, time-weighted mean and standard deviation), the
//! crossing rate and the mean `F` at the crossings, over the whole window and over each of its
//! two halves. Over the last `M` windows each statistic `s_w` is fitted by a straight line in
//! the window index: the attractor counts as reached when, for every statistic, the fitted
//! drift over the `M` windows `|b| (M − 1)` is either below `drift_rel` times the signal's
//! amplitude or not significant against the statistic's own sampling noise, measured by the
//! difference of its two halves in each window (Student's `t` at 2 % two-sided with `M` degrees
//! of freedom). A deterministic drift is caught at a per-mille of the amplitude however it
//! accelerates (a line's residuals would take the acceleration for noise), and a chaotic
//! attractor's window-to-window noise is not taken for a trend.

use serde::{Deserialize, Serialize};

use super::student_t::critical_value;
use crate::record::{Fingerprint, Trend};

/// The statistics a window records, by name.
pub const STAT_NAMES: [&str; NSTAT] = [
    "alpha_min",
    "alpha_max",
    "alpha_mean",
    "alpha_sd",
    "force_min",
    "force_max",
    "force_mean",
    "force_sd",
    "crossing_rate",
    "section_force_mean",
];
const NSTAT: usize = 10;

/// One window's statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindowStats {
    pub t_start: f64,
    pub t_end: f64,
    pub crossings: usize,
    /// In the order of [`STAT_NAMES`].
    pub values: [f64; NSTAT],
    /// The same over the window's two halves in time: their difference measures the
    /// statistics' sampling noise without the trend across windows.
    pub halves: [[f64; NSTAT]; 2],
}

#[derive(Debug, Clone, Default)]
struct Acc {
    alpha: (f64, f64),
    force: (f64, f64),
    /// ∫α, ∫α², ∫F, ∫F² dt (trapezoid between step ends).
    integrals: [f64; 4],
    duration: f64,
    crossings: usize,
    section_force: f64,
}

impl Acc {
    fn new() -> Self {
        Acc {
            alpha: (f64::INFINITY, f64::NEG_INFINITY),
            force: (f64::INFINITY, f64::NEG_INFINITY),
            ..Acc::default()
        }
    }

    fn step(&mut self, h: f64, a0: f64, a1: f64, f0: f64, f1: f64) {
        self.alpha = (self.alpha.0.min(a1), self.alpha.1.max(a1));
        self.force = (self.force.0.min(f1), self.force.1.max(f1));
        self.integrals[0] += 0.5 * h * (a0 + a1);
        self.integrals[1] += 0.5 * h * (a0 * a0 + a1 * a1);
        self.integrals[2] += 0.5 * h * (f0 + f1);
        self.integrals[3] += 0.5 * h * (f0 * f0 + f1 * f1);
        self.duration += h;
    }

    fn merged(&self, o: &Acc) -> Acc {
        let mut m = Acc {
            alpha: (self.alpha.0.min(o.alpha.0), self.alpha.1.max(o.alpha.1)),
            force: (self.force.0.min(o.force.0), self.force.1.max(o.force.1)),
            duration: self.duration + o.duration,
            crossings: self.crossings + o.crossings,
            section_force: self.section_force + o.section_force,
            ..Acc::default()
        };
        for i in 0..4 {
            m.integrals[i] = self.integrals[i] + o.integrals[i];
        }
        m
    }

    /// The statistics over `duration`, in the order of [`STAT_NAMES`]. A half without a
    /// crossing takes the whole window's section mean.
    fn values(&self, section_fallback: f64) -> [f64; NSTAT] {
        let d = self.duration.max(f64::MIN_POSITIVE);
        let (ma, mf) = (self.integrals[0] / d, self.integrals[2] / d);
        let sd = |sq: f64, m: f64| (sq / d - m * m).max(0.0).sqrt();
        [
            self.alpha.0,
            self.alpha.1,
            ma,
            sd(self.integrals[1], ma),
            self.force.0,
            self.force.1,
            mf,
            sd(self.integrals[3], mf),
            self.crossings as f64 / d,
            if self.crossings > 0 {
                self.section_force / self.crossings as f64
            } else {
                section_fallback
            },
        ]
    }
}

/// Windows of the trajectory, fed step by step and crossing by crossing.
#[derive(Debug, Clone)]
pub struct Windows {
    len: f64,
    min_crossings: usize,
    /// `F = k u`.
    k: f64,
    t0: f64,
    /// The window's first half (up to `t0 + len/2`) and the rest.
    halves: [Acc; 2],
    pub done: Vec<WindowStats>,
}

impl Windows {
    /// Windows of at least `len` seconds and `min_crossings` crossings, starting at `t0`.
    pub fn new(len: f64, min_crossings: usize, k: f64, t0: f64) -> Self {
        Windows {
            len,
            min_crossings,
            k,
            t0,
            halves: [Acc::new(), Acc::new()],
            done: Vec::new(),
        }
    }

    fn half(&self, t: f64) -> usize {
        usize::from(t > self.t0 + 0.5 * self.len)
    }

    /// An accepted step from `(t0, y0)` to `(t1, y1)`, state `(α, ω, u, v)`.
    pub fn step(&mut self, t0: f64, y0: &[f64; 4], t1: f64, y1: &[f64; 4]) {
        let i = self.half(t1);
        let k = self.k;
        self.halves[i].step(t1 - t0, y0[0], y1[0], k * y0[2], k * y1[2]);
    }

    /// A crossing of the section at `t` with state `y`; closes the window (returning `true`)
    /// when it is long enough and has enough crossings, so windows end at the section.
    pub fn crossing(&mut self, t: f64, y: &[f64; 4]) -> bool {
        let i = self.half(t);
        self.halves[i].crossings += 1;
        self.halves[i].section_force += self.k * y[2];
        let whole = self.halves[0].merged(&self.halves[1]);
        if t - self.t0 < self.len || whole.crossings < self.min_crossings {
            return false;
        }
        let values = whole.values(f64::NAN);
        self.done.push(WindowStats {
            t_start: self.t0,
            t_end: t,
            crossings: whole.crossings,
            values,
            halves: [
                self.halves[0].values(values[9]),
                self.halves[1].values(values[9]),
            ],
        });
        self.t0 = t;
        self.halves = [Acc::new(), Acc::new()];
        true
    }

    /// The trend test over the windows `from..` (at least 3), `None` with fewer.
    pub fn trend(&self, from: usize, drift_rel: f64) -> Option<Trend> {
        trend(self.done.get(from..)?, drift_rel)
    }

    /// The trend test over the last `m` windows.
    pub fn trend_last(&self, m: usize, drift_rel: f64) -> Option<Trend> {
        self.trend(self.done.len().checked_sub(m)?, drift_rel)
    }
}

/// Least-squares slope of `y` against `0, 1, …`, and `Σ (i − ī)²`.
fn slope(y: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let xm = (n - 1.0) / 2.0;
    let ym = y.iter().sum::<f64>() / n;
    let sxx: f64 = (0..y.len()).map(|i| (i as f64 - xm).powi(2)).sum();
    let b = (0..y.len())
        .map(|i| (i as f64 - xm) * (y[i] - ym))
        .sum::<f64>()
        / sxx;
    (b, sxx)
}

/// The trend test of the module docs over `w` (at least 3 windows). The noise of a window's
/// statistic is estimated from its two halves, `σ_w = rms(h₁ − h₂) / 2` over the windows (for a
/// mean over independent halves this is its standard error), which a drift across windows
/// does not inflate the way residuals about a fitted line would (an accelerating drift has
/// curvature the line leaves in its residuals).
/// The scale each statistic is judged on: the amplitude of `α` for its four, that of `F`
/// for its four and the section force, the crossing rate itself.
fn scales(w: &[WindowStats]) -> [f64; NSTAT] {
    let m = w.len().max(1) as f64;
    let mean = |i: usize| w.iter().map(|x| x.values[i]).sum::<f64>() / m;
    let (alpha_amp, force_amp) = (mean(1) - mean(0), mean(5) - mean(4));
    std::array::from_fn(|i| {
        match i {
            0..=3 => alpha_amp,
            4..=7 | 9 => force_amp,
            _ => mean(i),
        }
        .abs()
        .max(1e-12)
    })
}

/// The attractor's fingerprint from stationary windows: each statistic's mean over them
/// with its standard error, on the scales of the trend test.
pub(super) fn fingerprint(w: &[WindowStats]) -> Fingerprint {
    let values: Vec<Vec<f64>> = w.iter().map(|x| x.values.to_vec()).collect();
    Fingerprint::from_windows(&values, scales(w).to_vec())
}

pub fn trend(w: &[WindowStats], drift_rel: f64) -> Option<Trend> {
    let m = w.len();
    if m < 3 {
        return None;
    }
    let scales = scales(w);
    let t_crit = critical_value(0.02, m as f64);
    let mut worst = Trend {
        stationary: true,
        worst: String::new(),
        drift: 0.0,
        allowed: 0.0,
    };
    let mut worst_ratio = f64::NEG_INFINITY;
    let mut stationary = true;
    for (i, name) in STAT_NAMES.iter().enumerate() {
        let scale = scales[i];
        let y: Vec<f64> = w.iter().map(|x| x.values[i]).collect();
        let (b, sxx) = slope(&y);
        let noise = (w
            .iter()
            .map(|x| (x.halves[0][i] - x.halves[1][i]).powi(2))
            .sum::<f64>()
            / m as f64)
            .sqrt()
            / 2.0;
        let span = (m - 1) as f64;
        let drift = b.abs() * span;
        let allowed = (drift_rel * scale).max(t_crit * noise / sxx.sqrt() * span);
        let ratio = drift / allowed;
        if drift.is_nan() || drift > allowed {
            stationary = false;
        }
        if ratio > worst_ratio || !ratio.is_finite() {
            worst_ratio = ratio;
            worst = Trend {
                stationary: true,
                worst: name.to_string(),
                drift,
                allowed,
            };
        }
    }
    worst.stationary = stationary;
    Some(worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Windows of a signal with given α and F envelopes.
    fn windows(
        amp: impl Fn(usize) -> f64,
        jitter: impl Fn(usize) -> f64,
        half_noise: impl Fn(usize) -> f64,
    ) -> Vec<WindowStats> {
        (0..6)
            .map(|w| {
                let a = amp(w);
                let j = jitter(w);
                let values = [
                    -a + j,
                    a + j,
                    j,
                    a / 2f64.sqrt(),
                    300.0 - 100.0 * a + j,
                    300.0 + 100.0 * a + j,
                    300.0 + j,
                    70.0 * a,
                    20.0 + j,
                    300.0 + j,
                ];
                // Halves that differ by the within-window drift and by `half_noise`.
                let d = (amp(w + 1) - a) / 2.0;
                let hn = half_noise(w);
                let shift = |s: f64| values.map(|v| v + s);
                WindowStats {
                    t_start: 20.0 * w as f64,
                    t_end: 20.0 * (w + 1) as f64,
                    crossings: 400,
                    values,
                    halves: [shift(-d / 2.0 - hn), shift(d / 2.0 + hn)],
                }
            })
            .collect()
    }

    #[test]
    fn a_growing_envelope_is_a_transient() {
        // The amplitude grows 6 % per window (the (1e-2, 1e-4, 4) spiral, roughly).
        // Exponential growth: a straight line through it leaves large residuals, the halves
        // do not.
        let w = windows(|w| 0.03 * 1.3f64.powi(w as i32), |_| 0.0, |_| 0.0);
        let t = trend(&w[1..], 2e-3).unwrap();
        assert!(!t.stationary, "{t:?}");
        // A constant envelope with rounding-level wobble is stationary.
        let w = windows(|_| 0.5, |w| 1e-9 * (w as f64 * 1.7).sin(), |_| 0.0);
        assert!(trend(&w, 2e-3).unwrap().stationary);
    }

    #[test]
    fn chaotic_noise_is_not_a_trend_but_a_drift_under_it_is() {
        // Window-to-window scatter of a few percent of the amplitude, no trend: stationary.
        // The halves of a window scatter about as much as windows do (by √2 more: half the
        // data each).
        let noise = |w: usize| 0.05 * [0.3, -0.9, 0.7, -0.1, -0.5, 0.6][w];
        let half = |w: usize| 0.05 * [0.5, -0.6, 0.8, -0.7, 0.4, -0.5][w];
        let w = windows(|_| 0.5, noise, half);
        assert!(trend(&w, 2e-3).unwrap().stationary, "{:?}", trend(&w, 2e-3));
        // A drift 10x the scatter on top: a trend.
        let w = windows(|_| 0.5, |w| noise(w) + 0.1 * w as f64, half);
        assert!(!trend(&w, 2e-3).unwrap().stationary);
    }

    #[test]
    fn windows_close_at_crossings_once_long_and_full_enough() {
        let mut ws = Windows::new(1.0, 3, 1000.0, 0.0);
        let y = |t: f64| [0.1 * t.sin(), 0.0, 0.3 + 0.01 * t.cos(), 1.0];
        let mut t = 0.0;
        let mut closed = vec![];
        for i in 0..40 {
            let t1 = t + 0.1;
            ws.step(t, &y(t), t1, &y(t1));
            t = t1;
            if i % 5 == 4 && ws.crossing(t, &y(t)) {
                closed.push(t);
            }
        }
        // Crossings every 0.5 s: the first window needs 3 of them and 1 s, so it closes at 1.5 s.
        assert!((closed[0] - 1.5).abs() < 1e-9, "{closed:?}");
        assert_eq!(ws.done[0].crossings, 3);
        assert!((ws.done[0].values[8] - 2.0).abs() < 1e-9);
    }
}
