//! Trajectories sampled for plotting: every `dt` from the dense output, decimated to a
//! number of points a figure can hold while keeping the spikes of `v`.

use std::time::Instant;

use peel_model::dae_study::{sample_run, Grid, SlipDetector};
use peel_model::{Params, Problem, TapeModel};
use peel_solver::{Rodas, RodasConfig, SolverError};
use serde::Serialize;

use crate::{FigureError, Trajectory};

/// How a trajectory is sampled for a plot: every `dt` from the dense output over
/// `[transient, t_end]`, then decimated to at most `max_points` points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sampling {
    /// Discarded before sampling starts (s).
    pub transient: f64,
    /// End of the run (s).
    pub t_end: f64,
    /// Sampling interval of the dense output (s).
    pub dt: f64,
    /// Most points kept per series.
    pub max_points: usize,
    /// Also keep the last `window` seconds of `v(t)` at the full rate (up to `max_points / 4`),
    /// for a `v(t)` panel of that window: [`Trajectory::window`].
    pub window: Option<f64>,
}

impl Sampling {
    /// Default for `max_points`: plenty for a figure, small enough for a light SVG.
    pub const MAX_POINTS: usize = 40_000;

    /// Checks the values; `dt = None` takes [`Sampling::auto_dt`].
    pub fn new(
        transient: f64,
        t_end: f64,
        dt: Option<f64>,
        max_points: usize,
    ) -> Result<Self, FigureError> {
        let dt = dt.unwrap_or_else(|| Self::auto_dt(t_end - transient));
        Grid::new(transient, t_end, dt)?;
        if max_points < 16 {
            return Err(FigureError::Invalid {
                field: "max_points",
                reason: format!("must be >= 16, got {max_points}"),
            });
        }
        Ok(Self {
            transient,
            t_end,
            dt,
            max_points,
            window: None,
        })
    }

    /// With a full-rate window of the last `window` seconds (positive, finite).
    pub fn with_window(mut self, window: Option<f64>) -> Result<Self, FigureError> {
        if let Some(w) = window {
            if !(w.is_finite() && w > 0.0) {
                return Err(FigureError::Invalid {
                    field: "window",
                    reason: format!("must be finite and > 0, got {w}"),
                });
            }
        }
        self.window = window;
        Ok(self)
    }

    /// A million samples over the span, at most 1 ms apart: fine enough for the fast slips,
    /// which the decimation keeps (it keeps each bucket's extremes of `v`).
    pub fn auto_dt(span: f64) -> f64 {
        (span / 1e6).min(1e-3)
    }

    /// The sample times.
    pub fn grid(&self) -> Grid {
        Grid {
            from: self.transient,
            t_end: self.t_end,
            dt: self.dt,
        }
    }
}

/// Keeps the extremes of `v` of each bucket of `bucket` consecutive samples.
struct Decimator {
    bucket: u64,
    n: u64,
    lo: (f64, f64, f64),
    hi: (f64, f64, f64),
}

impl Decimator {
    fn new(bucket: u64) -> Self {
        Self {
            bucket: bucket.max(1),
            n: 0,
            lo: (0.0, f64::INFINITY, 0.0),
            hi: (0.0, f64::NEG_INFINITY, 0.0),
        }
    }

    fn push(&mut self, out: &mut Trajectory, s: (f64, f64, f64)) {
        if self.bucket == 1 {
            emit(out, s);
            return;
        }
        if s.1 < self.lo.1 {
            self.lo = s;
        }
        if s.1 > self.hi.1 {
            self.hi = s;
        }
        self.n += 1;
        if self.n == self.bucket {
            self.flush(out);
        }
    }

    fn flush(&mut self, out: &mut Trajectory) {
        if self.n > 0 {
            let (a, b) = if self.lo.0 <= self.hi.0 {
                (self.lo, self.hi)
            } else {
                (self.hi, self.lo)
            };
            emit(out, a);
            if b.0 != a.0 {
                emit(out, b);
            }
        }
        *self = Self::new(self.bucket);
    }
}

fn emit(out: &mut Trajectory, (t, v, f): (f64, f64, f64)) {
    out.t.push(t);
    out.v.push(v);
    out.force.push(f);
}

/// Integrates `problem` from `(0, y0)` to `sampling.t_end` and samples `(t, v, F = k u)`
/// (`stiffness` is `k`, `velocity` the `V` whose upward crossings count as slips).
/// `on_step` sees the solver after every accepted step. On failure the trajectory up to the
/// failure comes back with the error.
pub fn sample<P: Problem<4>>(
    problem: &P,
    stiffness: f64,
    velocity: f64,
    cfg: &RodasConfig,
    y0: [f64; 4],
    sampling: &Sampling,
    on_step: impl FnMut(&Rodas<'_, P, 4>),
) -> (Trajectory, Option<SolverError>) {
    let start = Instant::now();
    let mut tr = Trajectory {
        dt: sampling.dt,
        v_range: (f64::INFINITY, f64::NEG_INFINITY),
        force_range: (f64::INFINITY, f64::NEG_INFINITY),
        ..Trajectory::default()
    };
    let grid = sampling.grid();
    let n_total = grid.count();
    let bucket = (2 * n_total).div_ceil(sampling.max_points as u64);
    let mut dec = Decimator::new(bucket);
    let window_from = sampling
        .window
        .map_or(f64::INFINITY, |w| sampling.t_end - w);
    let n_window = sampling.window.map_or(0, |w| {
        (w.min(sampling.t_end - sampling.transient) / sampling.dt) as u64 + 1
    });
    // A quarter of the points for the window: it is one panel among several.
    let mut win_dec = Decimator::new((8 * n_window).div_ceil(sampling.max_points as u64));
    let mut win = Trajectory::default();
    let mut slips = SlipDetector::new(velocity);
    let end = sample_run(problem, cfg, y0, &grid, on_step, |t, y| {
        let (v, f) = (y[3], stiffness * y[2]);
        if let Some((ts, fs)) = slips.push((t, v, f)) {
            tr.slips.push(ts);
            tr.slip_force.push(fs);
        }
        tr.v_range = (tr.v_range.0.min(v), tr.v_range.1.max(v));
        tr.force_range = (tr.force_range.0.min(f), tr.force_range.1.max(f));
        dec.push(&mut tr, (t, v, f));
        if t >= window_from {
            win_dec.push(&mut win, (t, v, f));
        }
    });
    dec.flush(&mut tr);
    win_dec.flush(&mut win);
    tr.window = win.t.into_iter().zip(win.v).collect();
    tr.samples = end.samples;
    tr.t_reached = end.t_reached;
    tr.stats = end.stats;
    tr.wall_s = start.elapsed().as_secs_f64();
    (tr, end.error)
}

/// The ODE (4)–(6), (8) at `params` from [`TapeModel::perturbed_start`], sampled.
pub fn ode_trajectory(
    params: Params,
    cfg: &RodasConfig,
    perturb: f64,
    sampling: &Sampling,
) -> Result<Trajectory, FigureError> {
    let model = TapeModel::new(params)?;
    let (tr, err) = sample(
        &model,
        params.constants.k,
        params.velocity,
        cfg,
        model.perturbed_start(perturb),
        sampling,
        |_| {},
    );
    match err {
        None => Ok(tr),
        Some(e) => Err(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes_in_order() {
        let mut tr = Trajectory::default();
        let mut d = Decimator::new(4);
        for (i, v) in [1.0, 5.0, 0.5, 2.0, 3.0, 3.0, 9.0, 1.0, 7.0]
            .iter()
            .enumerate()
        {
            d.push(&mut tr, (i as f64, *v, 0.0));
        }
        d.flush(&mut tr);
        assert_eq!(tr.t, vec![1.0, 2.0, 6.0, 7.0, 8.0]);
        assert_eq!(tr.v, vec![5.0, 0.5, 9.0, 1.0, 7.0]);
    }
}
