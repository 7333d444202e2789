//! Runs sampled on a uniform time grid from the dense output, and the slips found in the
//! samples.

use peel_solver::{Problem, Rodas, RodasConfig, SolverError, Stats, StepOutcome};
use serde::Serialize;

use crate::StudyError;

/// Sample times `from + i·dt`, `i = 0, 1, …`, up to `t_end`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// The first sample (s); what comes before is a transient.
    pub from: f64,
    /// End of the run (s).
    pub t_end: f64,
    /// Sampling interval (s).
    pub dt: f64,
}

impl Grid {
    /// Checks `0 <= from < t_end` and `dt > 0`, all finite.
    pub fn new(from: f64, t_end: f64, dt: f64) -> Result<Self, StudyError> {
        let bad = |field, reason: String| Err(StudyError::Invalid { field, reason });
        if !(from.is_finite() && from >= 0.0) {
            return bad("transient", format!("must be finite and >= 0, got {from}"));
        }
        if !(t_end.is_finite() && t_end > from) {
            return bad(
                "t_end",
                format!("must be finite and above the transient ({from}), got {t_end}"),
            );
        }
        if !(dt.is_finite() && dt > 0.0) {
            return bad("dt", format!("must be finite and > 0, got {dt}"));
        }
        Ok(Self { from, t_end, dt })
    }

    /// The number of sample times.
    pub fn count(&self) -> u64 {
        ((self.t_end - self.from) / self.dt).floor() as u64 + 1
    }

    /// Sample time `i`, by multiplication, so that no rounding error accumulates.
    pub fn at(&self, i: u64) -> f64 {
        self.from + i as f64 * self.dt
    }
}

/// How a sampled run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEnd {
    /// Samples taken.
    pub samples: u64,
    /// Where the integration stopped: `t_end` unless it failed.
    pub t_reached: f64,
    pub stats: Stats,
    /// Why it stopped early.
    pub error: Option<SolverError>,
}

impl RunEnd {
    fn failed(error: SolverError) -> Self {
        Self {
            samples: 0,
            t_reached: 0.0,
            stats: Stats::default(),
            error: Some(error),
        }
    }
}

/// Integrates `problem` from `(0, y0)` to `grid.t_end` with Rodas and hands every grid time
/// and the dense output's state there to `on_sample`, as the steps pass it; `on_step` sees
/// the solver after every accepted step, before the samples it covers.
pub fn sample_run<P: Problem<4>>(
    problem: &P,
    cfg: &RodasConfig,
    y0: [f64; 4],
    grid: &Grid,
    mut on_step: impl FnMut(&Rodas<'_, P, 4>),
    mut on_sample: impl FnMut(f64, &[f64; 4]),
) -> RunEnd {
    let mut solver = match Rodas::new(problem, cfg.clone(), 0.0, y0) {
        Ok(s) => s,
        Err(e) => return RunEnd::failed(e),
    };
    if let Err(e) = solver.set_stop_time(grid.t_end) {
        return RunEnd::failed(e);
    }
    let n = grid.count();
    let mut i: u64 = 0;
    let mut y = [0.0; 4];
    let error = loop {
        let out = match solver.step() {
            Ok(o) => o,
            Err(e) => break Some(e),
        };
        on_step(&solver);
        while i < n {
            let t = grid.at(i);
            if t > solver.t() {
                break;
            }
            solver.dense_output_into(t, &mut y);
            on_sample(t, &y);
            i += 1;
        }
        if out == StepOutcome::ReachedStop {
            break None;
        }
    };
    RunEnd {
        samples: i,
        t_reached: solver.t(),
        stats: *solver.stats(),
        error,
    }
}

/// Finds the upward crossings of `v = V` (slip onsets: the classifier's Poincaré section)
/// in a stream of samples `(t, v, F)`, linearly interpolated between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipDetector {
    velocity: f64,
    prev: Option<(f64, f64, f64)>,
}

impl SlipDetector {
    pub fn new(velocity: f64) -> Self {
        Self {
            velocity,
            prev: None,
        }
    }

    /// The next sample; `(t, F)` at the crossing when `v` has crossed `V` upwards since the
    /// last one.
    pub fn push(&mut self, (t, v, f): (f64, f64, f64)) -> Option<(f64, f64)> {
        let velocity = self.velocity;
        let slip = self.prev.and_then(|(tp, vp, fp)| {
            (vp < velocity && v >= velocity).then(|| {
                let th = (velocity - vp) / (v - vp);
                (tp + (t - tp) * th, fp + (f - fp) * th)
            })
        });
        self.prev = Some((t, v, f));
        slip
    }
}

/// Every sample of a run: `t` (s), `v` (m/s), `F = k u` (N), and the slip times.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Samples {
    pub t: Vec<f64>,
    pub v: Vec<f64>,
    pub force: Vec<f64>,
    /// Times of the upward crossings of `v = V` (s).
    pub slips: Vec<f64>,
    /// Where the integration stopped: `t_end` unless it failed.
    pub t_reached: f64,
    pub stats: Stats,
}

impl Samples {
    /// Samples kept.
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

    /// `(t, F)` pairs.
    pub fn force_points(&self) -> Vec<(f64, f64)> {
        self.t
            .iter()
            .copied()
            .zip(self.force.iter().copied())
            .collect()
    }
}

/// [`sample_run`] keeping every sample as `(t, v, F = k u)`, `k` the `stiffness`, with the
/// slips through `v = velocity`. On failure the samples up to it come back with the error.
pub fn sample_all<P: Problem<4>>(
    problem: &P,
    stiffness: f64,
    velocity: f64,
    cfg: &RodasConfig,
    y0: [f64; 4],
    grid: &Grid,
    on_step: impl FnMut(&Rodas<'_, P, 4>),
) -> (Samples, Option<SolverError>) {
    let mut s = Samples::default();
    let mut slips = SlipDetector::new(velocity);
    let end = sample_run(problem, cfg, y0, grid, on_step, |t, y| {
        let (v, f) = (y[3], stiffness * y[2]);
        if let Some((ts, _)) = slips.push((t, v, f)) {
            s.slips.push(ts);
        }
        s.t.push(t);
        s.v.push(v);
        s.force.push(f);
    });
    s.t_reached = end.t_reached;
    s.stats = end.stats;
    (s, end.error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_counts_its_times() {
        let g = Grid::new(0.5, 1.0, 0.1).unwrap();
        assert_eq!(g.count(), 6);
        assert_eq!(g.at(5), 0.5 + 5.0 * 0.1);
        assert!(Grid::new(1.0, 1.0, 0.1).is_err());
        assert!(Grid::new(0.0, 1.0, 0.0).is_err());
        assert!(Grid::new(-1.0, 1.0, 0.1).is_err());
    }

    #[test]
    fn slips_are_upward_crossings_interpolated() {
        let mut d = SlipDetector::new(1.0);
        assert_eq!(d.push((0.0, 0.5, 10.0)), None);
        assert_eq!(d.push((1.0, 1.5, 20.0)), Some((0.5, 15.0)));
        assert_eq!(d.push((2.0, 0.5, 10.0)), None, "downward");
        assert_eq!(d.push((3.0, 1.0, 30.0)), Some((3.0, 30.0)));
    }
}
