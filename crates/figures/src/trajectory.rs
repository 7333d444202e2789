//! A [`Trajectory`] sampled for plotting, and what is read off it: the `v`–`F` and `v(t)`
//! points, the slips' return map and recurrence, the slip intervals, and the summary that
//! goes into a figure's JSON file.

use peel_model::Params;
use peel_solver::{RodasConfig, Stats};
use serde::Serialize;
use serde_json::json;

/// A trajectory sampled for plotting: `t` (s), `v` (m/s), `F = k u` (N), decimated by
/// keeping, in each bucket of consecutive samples, the samples of least and greatest `v` in
/// time order (so spikes survive). The summaries come from all samples.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Trajectory {
    pub t: Vec<f64>,
    pub v: Vec<f64>,
    pub force: Vec<f64>,
    /// Sampling interval of the dense output (s).
    pub dt: f64,
    /// Samples taken before decimation.
    pub samples: u64,
    /// Times of the upward crossings of `v = V` (slip onsets; s), interpolated: the
    /// classifier's Poincaré section.
    pub slips: Vec<f64>,
    /// `F` at each slip (N), interpolated.
    pub slip_force: Vec<f64>,
    /// `(t, v)` over the last `Sampling::window` seconds, decimated only to `max_points / 4`.
    pub window: Vec<(f64, f64)>,
    /// `(min, max)` of `v` over all samples.
    pub v_range: (f64, f64),
    /// `(min, max)` of `F` over all samples.
    pub force_range: (f64, f64),
    /// Where the integration stopped: `t_end` unless it failed.
    pub t_reached: f64,
    pub stats: Stats,
    pub wall_s: f64,
}

impl Trajectory {
    /// Points kept.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// `(v, F)` pairs.
    pub fn phase_points(&self) -> Vec<(f64, f64)> {
        self.v
            .iter()
            .copied()
            .zip(self.force.iter().copied())
            .collect()
    }

    /// `(t, v)` pairs with `t` in `window` (all when `None`): from the full-rate
    /// [`Trajectory::window`] when it covers the window, else from the decimated samples.
    pub fn time_points(&self, window: Option<(f64, f64)>) -> Vec<(f64, f64)> {
        let (a, b) = window.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        if let Some(first) = self.window.first() {
            if a >= first.0 - 0.5 * self.dt {
                return self
                    .window
                    .iter()
                    .copied()
                    .filter(|(t, _)| *t >= a && *t <= b)
                    .collect();
            }
        }
        self.t
            .iter()
            .zip(&self.v)
            .filter(|(t, _)| **t >= a && **t <= b)
            .map(|(t, v)| (*t, *v))
            .collect()
    }

    /// The return map of the section: `(F_n, F_{n+1})` at successive slips, the last `max`
    /// of them. Finitely many points for a periodic orbit, a closed curve for a torus, a
    /// scatter with structure for chaos.
    pub fn return_map(&self, max: usize) -> Vec<(f64, f64)> {
        let pts: Vec<(f64, f64)> = self.slip_force.windows(2).map(|w| (w[0], w[1])).collect();
        pts[pts.len().saturating_sub(max)..].to_vec()
    }

    /// The best recurrence of the section: over the last `tail` slips, the `p <= max_period`
    /// with the least `max_n |F_n − F_{n−p}|` (N), as `(p, deviation)`; when that is at the
    /// accuracy of the section points (1e-5 of `max |F|`), the shortest such `p`. A periodic orbit of
    /// `p` slips gives a deviation at the integration's accuracy; a torus or chaos does not.
    pub fn recurrence(&self, max_period: usize, tail: usize) -> Option<(usize, f64)> {
        let f = &self.slip_force;
        let n = f.len();
        if tail == 0 {
            return None;
        }
        let devs: Vec<(usize, f64)> = (1..=max_period)
            .filter(|&p| n >= p + tail)
            .map(|p| {
                let dev = (n - tail..n)
                    .map(|i| (f[i] - f[i - p]).abs())
                    .fold(0.0, f64::max);
                (p, dev)
            })
            .collect();
        let best = devs.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1))?;
        // A period's multiples recur as well: when the best is at the accuracy of the
        // interpolated section points (1e-5 of |F|), report the shortest that is too.
        let floor = 1e-5 * f.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if best.1 <= floor {
            devs.into_iter().find(|d| d.1 <= floor)
        } else {
            Some(best)
        }
    }

    /// Mean and standard deviation of the intervals between slips (needs 3 slips).
    pub fn slip_interval(&self) -> Option<(f64, f64)> {
        if self.slips.len() < 3 {
            return None;
        }
        let d: Vec<f64> = self.slips.windows(2).map(|w| w[1] - w[0]).collect();
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        Some((mean, var.sqrt()))
    }

    /// The numbers of the trajectory for the JSON file beside a figure: the run's settings,
    /// ranges, slip statistics, the section's recurrence and the solver's statistics.
    pub fn summary(
        &self,
        p: &Params,
        transient: f64,
        t_end: f64,
        cfg: &RodasConfig,
    ) -> serde_json::Value {
        let interval = self.slip_interval();
        // Over the last 100 slips (or half of them), periods up to 200 slips (the
        // classifier's max_long_period) or as many as the rest allows.
        let n = self.slips.len();
        let tail = 100.min(n / 2);
        let recurrence = self.recurrence(200.min(n - tail), tail);
        json!({
            "inertia": p.inertia, "mass": p.mass, "velocity": p.velocity,
            "transient": transient, "t_end": t_end, "dt": self.dt,
            "rtol": cfg.common.rtol, "atol": cfg.common.atol,
            "samples": self.samples, "points_kept": self.len(),
            "v_range": [self.v_range.0, self.v_range.1], "force_range": [self.force_range.0, self.force_range.1],
            "slips": self.slips.len(),
            "slip_interval_mean": interval.map(|i| i.0), "slip_interval_sd": interval.map(|i| i.1),
            "section_recurrence": recurrence.map(|(p, d)| json!({"period_slips": p, "max_force_dev": d})),
            "slip_force_range": [
                self.slip_force.iter().copied().fold(f64::INFINITY, f64::min),
                self.slip_force.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ],
            "stats": self.stats, "wall_s": self.wall_s,
        })
    }
}
