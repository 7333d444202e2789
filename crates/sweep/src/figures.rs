//! Figures: trajectories sampled for plotting, the panels of the paper's figures (the peel
//! force `f(v, V)`, `v`–`F` phase plots with `f(v, V)` drawn over them, `v(t)`, running
//! Lyapunov exponents, the singular DAE model and where it breaks down), and a small layout
//! layer that draws any of them to SVG and PNG with plotters and the font embedded for the
//! phase diagram ([`crate::diagram`]).
//!
//! Nothing here is specific to the paper's parameter points: every builder takes the
//! [`Params`] or the data it draws, so `peel plot` works on any point and any sweep.
//!
//! # Map
//! - Data: [`Sampling`] → [`sample`] / [`ode_trajectory`] → [`Trajectory`] (decimated for
//!   plotting, with slip times, the section's return map and recurrence, and ranges from
//!   the full-rate samples); [`ode_state_at_min_v`], [`dae_start`], [`dae_run`] →
//!   [`DaeRun`] with its [`Breakdown`], [`ode_from_dae_start`] → [`DaeComparison`];
//!   [`folds`], [`force_curve`]; [`running_estimates`] (exponents against run length).
//! - Panels: [`Plot`] of [`Series`]; builders [`force_plot`], [`phase_plot`], [`time_plot`],
//!   [`return_map_plot`], [`history_plot`] (with [`error_bars`]), [`dae_step_plot`],
//!   [`dae_slope_plot`].
//! - Layout: [`Figure`] (rows of plots, each row split evenly), [`Figure::save`] →
//!   `<stem>.svg` and `<stem>.png`.
//!
//! Units on every axis: `v [m/s]`, `F [N]` and `f(v, V) [N]`, `t [s]`, `λ [1/s]`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use peel_lyapunov::HistoryPoint;
use peel_model::{ModelError, Params, PeelForce, Problem, TapeDae, TapeModel};
use peel_solver::{Config, Rodas, SolverError, Stats, StepOutcome};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::diagram::{register_font, tick_label, FONT};
use crate::SweepError;

/// Errors of the figure computations.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("integration failed: {0}")]
    Solver(#[from] SolverError),
    #[error(transparent)]
    Lyapunov(#[from] peel_lyapunov::LyapunovError),
    /// A setting out of range (the user's to fix).
    #[error("invalid {field}: {reason}")]
    Invalid { field: &'static str, reason: String },
    #[error(transparent)]
    Draw(#[from] SweepError),
}

// ---------------------------------------------------------------------------------------
// Sampling
// ---------------------------------------------------------------------------------------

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
        let bad = |field, reason: String| Err(FigureError::Invalid { field, reason });
        if !(transient.is_finite() && transient >= 0.0) {
            return bad(
                "transient",
                format!("must be finite and >= 0, got {transient}"),
            );
        }
        if !(t_end.is_finite() && t_end > transient) {
            return bad(
                "t_end",
                format!("must be finite and above the transient ({transient}), got {t_end}"),
            );
        }
        let dt = dt.unwrap_or_else(|| Self::auto_dt(t_end - transient));
        if !(dt.is_finite() && dt > 0.0) {
            return bad("dt", format!("must be finite and > 0, got {dt}"));
        }
        if max_points < 16 {
            return bad("max_points", format!("must be >= 16, got {max_points}"));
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
}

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
    /// `(t, v)` over the last [`Sampling::window`] seconds, decimated only to `max_points / 4`.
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
    cfg: &Config,
    y0: [f64; 4],
    sampling: &Sampling,
    mut on_step: impl FnMut(&Rodas<'_, P, 4>),
) -> (Trajectory, Option<SolverError>) {
    let start = Instant::now();
    let mut tr = Trajectory {
        dt: sampling.dt,
        v_range: (f64::INFINITY, f64::NEG_INFINITY),
        force_range: (f64::INFINITY, f64::NEG_INFINITY),
        ..Trajectory::default()
    };
    let mut solver = match Rodas::new(problem, cfg.clone(), 0.0, y0) {
        Ok(s) => s,
        Err(e) => return (tr, Some(e)),
    };
    if let Err(e) = solver.set_stop_time(sampling.t_end) {
        return (tr, Some(e));
    }
    let n_total = ((sampling.t_end - sampling.transient) / sampling.dt).floor() as u64 + 1;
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
    let mut i: u64 = 0;
    let mut prev: Option<(f64, f64, f64)> = None;
    let mut y = [0.0; 4];
    let error = loop {
        let out = match solver.step() {
            Ok(o) => o,
            Err(e) => break Some(e),
        };
        on_step(&solver);
        while i < n_total {
            // By multiplication, so that no rounding error accumulates.
            let t = sampling.transient + i as f64 * sampling.dt;
            if t > solver.t() {
                break;
            }
            solver.dense_output_into(t, &mut y);
            let (v, f) = (y[3], stiffness * y[2]);
            if let Some((tp, vp, fp)) = prev {
                if vp < velocity && v >= velocity {
                    let th = (velocity - vp) / (v - vp);
                    tr.slips.push(tp + (t - tp) * th);
                    tr.slip_force.push(fp + (f - fp) * th);
                }
            }
            prev = Some((t, v, f));
            tr.v_range = (tr.v_range.0.min(v), tr.v_range.1.max(v));
            tr.force_range = (tr.force_range.0.min(f), tr.force_range.1.max(f));
            dec.push(&mut tr, (t, v, f));
            if t >= window_from {
                win_dec.push(&mut win, (t, v, f));
            }
            i += 1;
        }
        if out == StepOutcome::ReachedStop {
            break None;
        }
    };
    dec.flush(&mut tr);
    win_dec.flush(&mut win);
    tr.window = win.t.into_iter().zip(win.v).collect();
    tr.samples = i;
    tr.t_reached = solver.t();
    tr.stats = *solver.stats();
    tr.wall_s = start.elapsed().as_secs_f64();
    (tr, error)
}

/// The usual start on the attractor: the fixed point with `v` raised by `perturb` (relative).
pub fn perturbed_start(model: &TapeModel, perturb: f64) -> [f64; 4] {
    let mut y = model.fixed_point();
    y[3] *= 1.0 + perturb;
    y
}

/// The ODE (4)–(6), (8) at `params` from [`perturbed_start`], sampled.
pub fn ode_trajectory(
    params: Params,
    cfg: &Config,
    perturb: f64,
    sampling: &Sampling,
) -> Result<Trajectory, FigureError> {
    let model = TapeModel::new(params)?;
    let y0 = perturbed_start(&model, perturb);
    let (tr, err) = sample(
        &model,
        params.constants.k,
        params.velocity,
        cfg,
        y0,
        sampling,
        |_| {},
    );
    match err {
        None => Ok(tr),
        Some(e) => Err(e.into()),
    }
}

/// The state of the ODE at `params`, started from [`perturbed_start`], at the accepted step
/// of least `v` in `[t0, t1]`: the start of a stick phase, where the state is closest to the
/// singular model's constraint manifold. Returns `(t, state)`.
pub fn ode_state_at_min_v(
    params: Params,
    cfg: &Config,
    perturb: f64,
    t0: f64,
    t1: f64,
) -> Result<(f64, [f64; 4]), FigureError> {
    if !(t0.is_finite() && t0 >= 0.0 && t1 > t0 && t1.is_finite()) {
        return Err(FigureError::Invalid {
            field: "time window",
            reason: format!("need 0 <= t0 < t1, got [{t0}, {t1}]"),
        });
    }
    let model = TapeModel::new(params)?;
    let mut s = Rodas::new(&model, cfg.clone(), 0.0, perturbed_start(&model, perturb))?;
    if t0 > 0.0 {
        s.integrate_to(t0)?;
    }
    s.set_stop_time(t1)?;
    let mut best = (s.t(), *s.y());
    while s.step()? == StepOutcome::Stepped {
        if s.y()[3] < best.1[3] {
            best = (s.t(), *s.y());
        }
    }
    Ok(best)
}

// ---------------------------------------------------------------------------------------
// The peel force and the singular (DAE) model
// ---------------------------------------------------------------------------------------

/// A fold of `f(·, V)`: where `∂f/∂v = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// `v` (m/s).
    pub v: f64,
    /// `f(v, V)` (N).
    pub force: f64,
    /// A local maximum (the end of the lower stable branch) or minimum (of the upper one).
    pub maximum: bool,
}

/// The folds of `f(·, V)` for `v` in `(1e-6, 100)` m/s, ascending: for `V = 1` the maximum
/// 280.8 N at 0.673 m/s and the minimum 198.3 N at 8.24 m/s; none above `V ≈ 5.57` (the
/// falling branch outlives the Hopf window, which ends at 4.98, where the branch stops
/// containing `v = V`).
pub fn folds(velocity: f64) -> Result<Vec<Fold>, FigureError> {
    let force = PeelForce::new(velocity)?;
    let slope = |v: f64| force.dv(v).unwrap_or(f64::NAN);
    let n = 4000;
    let at = |i: usize| 1e-6 * 1e8f64.powf(i as f64 / n as f64);
    let mut out = Vec::new();
    let (mut a, mut sa) = (at(0), slope(at(0)));
    for i in 1..=n {
        let b = at(i);
        let sb = slope(b);
        if sa.is_finite() && sb.is_finite() && (sa > 0.0) != (sb > 0.0) {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if (slope(mid) > 0.0) == (sa > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let v = 0.5 * (lo + hi);
            out.push(Fold {
                v,
                force: force.value(v).unwrap_or(f64::NAN),
                maximum: sa > 0.0,
            });
        }
        (a, sa) = (b, sb);
    }
    Ok(out)
}

/// `n` points `(v, f(v, V))` for `v` in `[lo, hi]` (`lo > 0`), denser towards `lo`, where `f`
/// rises steeply.
pub fn force_curve(
    velocity: f64,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Vec<(f64, f64)>, FigureError> {
    let force = PeelForce::new(velocity)?;
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(FigureError::Invalid {
            field: "v range",
            reason: format!("need 0 < lo < hi, got [{lo}, {hi}]"),
        });
    }
    let n = n.max(2);
    Ok((0..n)
        .filter_map(|i| {
            let s = i as f64 / (n - 1) as f64;
            let v = lo + (hi - lo) * s * s;
            force.value(v).ok().map(|f| (v, f))
        })
        .collect())
}

/// A consistent initial state of the DAE ([`TapeDae`]): `α`, `ω`, `u` as given and `v`
/// solving the constraint `f(v, V) = k u (1 - cos θ)` on the stable branch of `f` that holds
/// `v_guess` (the lower one when `v_guess` is on the falling branch).
pub fn dae_start(
    dae: &TapeDae,
    alpha: f64,
    omega: f64,
    u: f64,
    v_guess: f64,
) -> Result<[f64; 4], FigureError> {
    let p = dae.params();
    let target = p.constants.k * u * (1.0 - dae.geometry(alpha).cos_theta);
    let fl = folds(p.velocity)?;
    let (lo, hi) = match (
        fl.iter().find(|f| f.maximum),
        fl.iter().find(|f| !f.maximum),
    ) {
        (Some(_), Some(min)) if v_guess >= min.v => (min.v, 1e3),
        (Some(max), _) => (1e-12, max.v),
        _ => (1e-12, 1e3),
    };
    let force = dae.force();
    let g = |v: f64| force.value(v).map(|f| f - target).unwrap_or(f64::NAN);
    let (mut a, mut b) = (lo, hi);
    if !(g(a) <= 0.0 && g(b) >= 0.0) {
        return Err(FigureError::Invalid {
            field: "DAE start",
            reason: format!(
                "the constraint f(v, V) = {target:.4} N has no root on the branch v in [{lo:.4e}, {hi:.4e}]"
            ),
        });
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Ok([alpha, omega, u, 0.5 * (a + b)])
}

/// One accepted step of the DAE run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRecord {
    /// End of the step (s).
    pub t: f64,
    /// Its size (s).
    pub h: f64,
    /// `v` at its end (m/s).
    pub v: f64,
    /// `∂f/∂v` there (N s/m): the derivative of the constraint in the algebraic variable.
    pub dfdv: f64,
}

/// Where and how the DAE integration stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakdown {
    pub error: String,
    /// Time of the last accepted step (s).
    pub t: f64,
    /// The step size that was refused, when the error names one (s).
    pub h_refused: Option<f64>,
    /// The largest accepted step of the run (s), for scale.
    pub h_max: f64,
    /// The last accepted step (s).
    pub h_last: f64,
    /// State there.
    pub v: f64,
    pub force: f64,
    /// `∂f/∂v` there (N s/m); 0 at a fold.
    pub dfdv: f64,
    /// `∂f/∂v` at the start, for scale.
    pub dfdv_start: f64,
    /// Constraint residual `f - k u (1 - cos θ)` there (N).
    pub residual: f64,
    /// The fold of `f` nearest to `v`.
    pub nearest_fold: Option<Fold>,
}

/// A run of the singular model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DaeRun {
    pub start: [f64; 4],
    pub trajectory: Trajectory,
    /// Every accepted step.
    pub steps: Vec<StepRecord>,
    pub folds: Vec<Fold>,
    /// `None` if the run reached `t_end`.
    pub breakdown: Option<Breakdown>,
}

/// Integrates the DAE ([`TapeDae`], mass matrix `diag(1, 1, 1, 0)`) with Rodas from the
/// consistent state `start` and records every step, so that a breakdown at a fold of `f`
/// (where `∂g/∂v = ∂f/∂v = 0` and the DAE stops being of index 1) shows as the step size
/// collapsing while `∂f/∂v → 0`.
pub fn dae_run(
    params: Params,
    cfg: &Config,
    start: [f64; 4],
    sampling: &Sampling,
) -> Result<DaeRun, FigureError> {
    let dae = TapeDae::new(params)?;
    let force = *dae.force();
    let mut steps = Vec::new();
    let mut last_y = start;
    let (trajectory, err) = sample(
        &dae,
        params.constants.k,
        params.velocity,
        cfg,
        start,
        sampling,
        |s| {
            let v = s.y()[3];
            last_y = *s.y();
            steps.push(StepRecord {
                t: s.t(),
                h: s.t() - s.t_prev(),
                v,
                dfdv: force.dv(v).unwrap_or(f64::NAN),
            });
        },
    );
    let fl = folds(params.velocity)?;
    let breakdown = err.map(|e| {
        let h_refused = match &e {
            SolverError::StepSizeTooSmall { h, .. } | SolverError::SingularMatrix { h, .. } => {
                Some(*h)
            }
            _ => None,
        };
        let v = last_y[3];
        Breakdown {
            error: e.to_string(),
            t: steps.last().map_or(0.0, |s| s.t),
            h_refused,
            h_max: steps.iter().map(|s| s.h).fold(0.0, f64::max),
            h_last: steps.last().map_or(0.0, |s| s.h),
            v,
            force: params.constants.k * last_y[2],
            dfdv: force.dv(v).unwrap_or(f64::NAN),
            dfdv_start: force.dv(start[3]).unwrap_or(f64::NAN),
            residual: dae.constraint(&last_y).unwrap_or(f64::NAN),
            nearest_fold: fl
                .iter()
                .copied()
                .min_by(|a, b| (a.v - v).abs().total_cmp(&(b.v - v).abs())),
        }
    });
    Ok(DaeRun {
        start,
        trajectory,
        steps,
        folds: fl,
        breakdown,
    })
}

/// The ODE started from the DAE's consistent state, against the DAE: how close the ODE
/// follows the singular model on the stick branch as `m → 0`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DaeComparison {
    pub mass: f64,
    /// Compared over `[0, t_compared]`: up to the DAE's breakdown or the ODE's first slip,
    /// whichever comes first (s).
    pub t_compared: f64,
    /// Largest `|F_ODE(t) − F_DAE(t)|` there (N).
    pub max_force_dev: f64,
    /// Largest `|v_ODE(t) − v_DAE(t)|` there (m/s).
    pub max_v_dev: f64,
    /// First upward crossing of `v = V` by the ODE: its slip (s).
    pub t_slip: Option<f64>,
    /// The DAE's breakdown (s), for comparison with `t_slip`.
    pub t_breakdown: Option<f64>,
}

/// Runs the ODE at `params` from `run.start` with `sampling` (which must be the DAE run's,
/// extended in time if wanted, and undecimated: `max_points` at least twice the samples) and
/// compares it with the DAE sample by sample.
pub fn ode_from_dae_start(
    params: Params,
    cfg: &Config,
    run: &DaeRun,
    sampling: &Sampling,
) -> Result<(Trajectory, DaeComparison), FigureError> {
    let model = TapeModel::new(params)?;
    let (tr, err) = sample(
        &model,
        params.constants.k,
        params.velocity,
        cfg,
        run.start,
        sampling,
        |_| {},
    );
    if let Some(e) = err {
        return Err(e.into());
    }
    let d = &run.trajectory;
    let t_slip = tr.slips.first().copied();
    let t_breakdown = run.breakdown.as_ref().map(|b| b.t);
    let limit = t_slip
        .unwrap_or(f64::INFINITY)
        .min(t_breakdown.unwrap_or(f64::INFINITY))
        .min(d.t_reached);
    let (mut df, mut dv, mut t_compared) = (0.0f64, 0.0f64, 0.0);
    for i in 0..d.len().min(tr.len()) {
        // Same sampling, so the same times, unless one of them was decimated.
        if d.t[i] != tr.t[i] {
            return Err(FigureError::Invalid {
                field: "sampling",
                reason: "the DAE and ODE samples differ (decimated?): raise max_points".into(),
            });
        }
        if d.t[i] > limit {
            break;
        }
        df = df.max((tr.force[i] - d.force[i]).abs());
        dv = dv.max((tr.v[i] - d.v[i]).abs());
        t_compared = d.t[i];
    }
    Ok((
        tr,
        DaeComparison {
            mass: params.mass,
            t_compared,
            max_force_dev: df,
            max_v_dev: dv,
            t_slip,
            t_breakdown,
        },
    ))
}

// ---------------------------------------------------------------------------------------
// Plots
// ---------------------------------------------------------------------------------------

/// An axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Joined by straight lines of this width (pixels).
    Line(u32),
    /// Dashed line of this width.
    Dashed(u32),
    /// Filled dots of this radius.
    Dots(u32),
    /// Crosses of this half-size.
    Crosses(u32),
}

/// One data series of a [`Plot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// In the legend; empty: not in the legend.
    pub label: String,
    pub colour: [u8; 3],
    pub style: Style,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        colour: [u8; 3],
        style: Style,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            colour,
            style,
            points,
        }
    }
}

/// Colours: trajectories black as in the paper, `f(v, V)` red, then distinct hues.
pub const BLACK_: [u8; 3] = [0, 0, 0];
pub const RED_: [u8; 3] = [200, 30, 30];
pub const PALETTE: [[u8; 3]; 5] = [
    [20, 80, 200],
    [230, 120, 0],
    [0, 140, 70],
    [130, 50, 170],
    [120, 120, 120],
];

/// One panel: axes with units, series, and lines of notes in its upper-left corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_scale: Scale,
    pub y_scale: Scale,
    /// Fixed ranges; `None`: fitted to the data.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub notes: Vec<String>,
    /// Where the legend goes (the notes go top left).
    pub legend: Corner,
}

/// A corner of the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    UpperRight,
    LowerRight,
}

impl Plot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            notes: Vec::new(),
            legend: Corner::UpperRight,
        }
    }

    fn labels(&self) -> impl Iterator<Item = &str> {
        self.series
            .iter()
            .map(|s| s.label.as_str())
            .filter(|l| !l.is_empty())
    }

    /// The axis ranges: the fixed ones, else the data's, padded, with `band` pixels of room
    /// above the data (for the notes and legend) when the plotting area is `height` pixels
    /// tall.
    fn ranges(&self, height: u32, band: u32) -> ((f64, f64), (f64, f64)) {
        let usable = |s: Scale, v: f64| v.is_finite() && (s == Scale::Linear || v > 0.0);
        let fit = |scale: Scale, fixed: Option<(f64, f64)>, pick: &dyn Fn(&(f64, f64)) -> f64| {
            if let Some(r) = fixed {
                return r;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for s in &self.series {
                for p in &s.points {
                    let v = pick(p);
                    if usable(scale, v) {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
            }
            pad_range(scale, lo, hi)
        };
        let x = fit(self.x_scale, self.x_range, &|p| p.0);
        let mut y = fit(self.y_scale, self.y_range, &|p| p.1);
        if self.y_range.is_none() && band > 0 && height > 0 {
            // The data keep the lower (1 - room) of the height.
            let room = (band as f64 / height as f64).min(0.6);
            let grow = room / (1.0 - room);
            y = match self.y_scale {
                Scale::Linear => (y.0, y.1 + (y.1 - y.0) * grow),
                Scale::Log => {
                    let (a, b) = (y.0.log10(), y.1.log10());
                    (y.0, 10f64.powf(b + (b - a) * grow))
                }
            };
        }
        (x, y)
    }
}

fn pad_range(scale: Scale, lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return match scale {
            Scale::Linear => (0.0, 1.0),
            Scale::Log => (0.1, 10.0),
        };
    }
    match scale {
        Scale::Linear => {
            // Data constant to 1e-4 of their magnitude (a periodic orbit's section points,
            // equal up to rounding) get ±5 %, so they show as one point, not as noise.
            let mag = lo.abs().max(hi.abs());
            if hi - lo <= 1e-4 * mag || hi <= lo {
                let mid = 0.5 * (lo + hi);
                let d = if mag > 0.0 { 0.05 * mag } else { 0.05 };
                (mid - d, mid + d)
            } else {
                let d = 0.04 * (hi - lo);
                (lo - d, hi + d)
            }
        }
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let d = if b - a <= 0.0 { 0.3 } else { 0.05 * (b - a) };
            (10f64.powf(a - d), 10f64.powf(b + d))
        }
    }
}

/// `0.25`, `-3`, `1.5e-5`: linear tick labels without float noise.
fn linear_label(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// The symbol of a series in the legend.
enum LegendMark {
    Line(ShapeStyle),
    Dash(ShapeStyle),
    Dot(u32, RGBColor),
    Cross(u32, ShapeStyle),
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Where the notes and the legend go: the band above the data holds the notes (top left)
/// and the legend (top right), side by side when they fit, else the legend below the notes.
#[derive(Debug, Clone, Copy)]
struct Band {
    /// Height of the band (pixels).
    height: u32,
    /// Top of the legend when stacked below the notes (pixels from the plotting area's top).
    legend_top: Option<i32>,
    /// Width of the legend box (pixels).
    legend_w: i32,
}

const LINE_H: u32 = 17;

fn band_of<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
    plot_w: u32,
) -> Result<Band, DrawingAreaErrorKind<DB::ErrorType>> {
    let font: TextStyle = (FONT, 13).into_font().into();
    let mut notes_w = 0;
    for n in &plot.notes {
        notes_w = notes_w.max(area.estimate_text_size(n, &font)?.0);
    }
    let (mut labels_w, mut n_labels) = (0, 0u32);
    for l in plot.labels() {
        labels_w = labels_w.max(area.estimate_text_size(l, &font)?.0);
        n_labels += 1;
    }
    // plotters' legend box: 30 px for the symbol and 10 px margins.
    let legend_w = labels_w + 50;
    let notes_h = if plot.notes.is_empty() {
        0
    } else {
        plot.notes.len() as u32 * LINE_H + 10
    };
    let legend_h = match plot.legend {
        Corner::UpperRight if n_labels > 0 => n_labels * LINE_H + 26,
        _ => 0,
    };
    let stacked = notes_h > 0 && legend_h > 0 && notes_w + legend_w + 30 > plot_w;
    Ok(Band {
        height: if stacked {
            notes_h + legend_h
        } else {
            notes_h.max(legend_h)
        },
        legend_top: stacked.then_some(notes_h as i32),
        legend_w: legend_w as i32,
    })
}

fn draw_plot<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot) -> DrawResult<DB> {
    // The plotting area: the panel less the caption, the axis labels and the margins.
    let (w, h) = area.dim_in_pixel();
    let band = band_of(area, plot, w.saturating_sub(90))?;
    let ((x0, x1), (y0, y1)) = plot.ranges(h.saturating_sub(100), band.height);
    let mut b = ChartBuilder::on(area);
    b.caption(&plot.title, (FONT, 17))
        .margin(8)
        .margin_right(16)
        .x_label_area_size(44)
        .y_label_area_size(64);
    match (plot.x_scale, plot.y_scale) {
        (Scale::Linear, Scale::Linear) => {
            fill(area, band, b.build_cartesian_2d(x0..x1, y0..y1)?, plot)
        }
        (Scale::Linear, Scale::Log) => fill(
            area,
            band,
            b.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?,
            plot,
        ),
        (Scale::Log, Scale::Linear) => fill(
            area,
            band,
            b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?,
            plot,
        ),
        (Scale::Log, Scale::Log) => fill(
            area,
            band,
            b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?,
            plot,
        ),
    }
}

fn fill<'a, DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    band: Band,
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    plot: &Plot,
) -> DrawResult<DB>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let fmt = |scale: Scale| -> fn(&f64) -> String {
        match scale {
            Scale::Linear => |v| linear_label(*v),
            Scale::Log => |v| tick_label(*v),
        }
    };
    let (xf, yf) = (fmt(plot.x_scale), fmt(plot.y_scale));
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.08))
        .draw()?;
    let mut legend = false;
    for s in &plot.series {
        let col = rgb(s.colour);
        let pts = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let (anno, mark) = match s.style {
            Style::Line(w) => {
                let st = ShapeStyle::from(&col).stroke_width(w);
                let a = chart.draw_series(LineSeries::new(pts, st))?;
                (a, LegendMark::Line(st))
            }
            Style::Dashed(w) => {
                let st = ShapeStyle::from(&col).stroke_width(w);
                let a = chart.draw_series(DashedLineSeries::new(pts, 7, 5, st))?;
                (a, LegendMark::Dash(st))
            }
            Style::Dots(r) => {
                let a = chart.draw_series(pts.map(|p| Circle::new(p, r, col.filled())))?;
                (a, LegendMark::Dot(r, col))
            }
            Style::Crosses(r) => {
                let st = ShapeStyle::from(&col).stroke_width(2);
                let a = chart.draw_series(pts.map(|p| Cross::new(p, r, st)))?;
                (a, LegendMark::Cross(r, st))
            }
        };
        if !s.label.is_empty() {
            let anno = anno.label(s.label.as_str());
            match mark {
                LegendMark::Line(st) => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], st))
                }
                LegendMark::Dash(st) => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 7, y)], st))
                }
                LegendMark::Dot(r, col) => {
                    anno.legend(move |(x, y)| Circle::new((x + 9, y), r, col.filled()))
                }
                LegendMark::Cross(r, st) => {
                    anno.legend(move |(x, y)| Cross::new((x + 9, y), r, st))
                }
            };
            legend = true;
        }
    }
    if legend {
        let (plot_w, _) = chart.plotting_area().dim_in_pixel();
        chart
            .configure_series_labels()
            .position(match (plot.legend, band.legend_top) {
                (Corner::UpperRight, Some(top)) => {
                    SeriesLabelPosition::Coordinate(plot_w as i32 - band.legend_w - 5, top)
                }
                (Corner::UpperRight, None) => SeriesLabelPosition::UpperRight,
                (Corner::LowerRight, _) => SeriesLabelPosition::LowerRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()?;
    }
    if !plot.notes.is_empty() {
        let (ax, ay) = area.get_base_pixel();
        let (px, py) = chart.plotting_area().get_base_pixel();
        let (x, y) = (px - ax + 8, py - ay + 6);
        for (j, line) in plot.notes.iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (x, y + (LINE_H as usize * j) as i32),
                (FONT, 13).into_font().color(&BLACK),
            ))?;
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Figures
// ---------------------------------------------------------------------------------------

/// A figure: a title and rows of plots, each row split evenly across its plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    /// Pixels.
    pub width: u32,
    /// Pixels per row.
    pub row_height: u32,
    pub rows: Vec<Vec<Plot>>,
}

/// The files [`Figure::save`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
}

const TITLE_H: u32 = 40;

impl Figure {
    pub fn new(title: impl Into<String>, rows: Vec<Vec<Plot>>) -> Self {
        let cols = rows.iter().map(Vec::len).max().unwrap_or(1).max(1) as u32;
        Self {
            title: title.into(),
            width: (cols * 560).clamp(760, 1200),
            row_height: 380,
            rows,
        }
    }

    /// Pixel size.
    pub fn size(&self) -> (u32, u32) {
        (
            self.width,
            TITLE_H + self.row_height * self.rows.len().max(1) as u32,
        )
    }

    fn render<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 21))?;
        let n = self.rows.len().max(1);
        let rows = body.split_evenly((n, 1));
        for (row, area) in self.rows.iter().zip(rows.iter()) {
            if row.is_empty() {
                continue;
            }
            let cells = area.split_evenly((1, row.len()));
            for (plot, cell) in row.iter().zip(cells.iter()) {
                draw_plot(cell, plot)?;
            }
        }
        root.present()
    }

    /// Draws the figure to `dir/<stem>.svg` and `dir/<stem>.png` (creating `dir`).
    pub fn save(&self, dir: &Path, stem: &str) -> Result<FigureFiles, SweepError> {
        std::fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
        let svg = dir.join(format!("{stem}.svg"));
        let png = dir.join(format!("{stem}.png"));
        register_font().map_err(|message| SweepError::Diagram {
            path: svg.clone(),
            message,
        })?;
        let size = self.size();
        self.render(SVGBackend::new(&svg, size).into_drawing_area())
            .map_err(|e| SweepError::Diagram {
                path: svg.clone(),
                message: e.to_string(),
            })?;
        self.render(BitMapBackend::new(&png, size).into_drawing_area())
            .map_err(|e| SweepError::Diagram {
                path: png.clone(),
                message: e.to_string(),
            })?;
        Ok(FigureFiles { svg, png })
    }
}

// ---------------------------------------------------------------------------------------
// Panel builders
// ---------------------------------------------------------------------------------------

/// A short number: `1e-4`, `0.1`, `4`.
pub fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 0.05 || x.abs() >= 1e4) {
        format!("{x:e}")
    } else {
        format!("{}", (x * 1e6).round() / 1e6)
    }
}

/// `I = 1e-2 kg m², m = 0.1 kg, V = 1 m/s`.
pub fn point_label(p: &Params) -> String {
    format!(
        "I = {} kg m², m = {} kg, V = {} m/s",
        num(p.inertia),
        num(p.mass),
        num(p.velocity)
    )
}

/// Fig. 1(b): `f(v, V)` for each `V` over `v` in `(0, v_max]`, the first solid, the others
/// dashed, with the folds marked and listed.
pub fn force_plot(title: &str, velocities: &[f64], v_max: f64) -> Result<Plot, FigureError> {
    let mut p = Plot::new(title, "v [m/s]", "f(v, V) [N]");
    p.x_range = Some((0.0, v_max));
    p.legend = Corner::LowerRight;
    let mut fold_pts = Vec::new();
    for (j, &vel) in velocities.iter().enumerate() {
        let curve = force_curve(vel, v_max * 1e-6, v_max, 1200)?;
        let (colour, style) = if j == 0 {
            (BLACK_, Style::Line(2))
        } else {
            (PALETTE[(j - 1) % PALETTE.len()], Style::Dashed(2))
        };
        p.series.push(Series::new(
            format!("V = {} m/s", num(vel)),
            colour,
            style,
            curve,
        ));
        let fl = folds(vel)?;
        if fl.is_empty() {
            p.notes
                .push(format!("V = {}: no fold (f rises monotonically)", num(vel)));
        }
        for f in fl.iter().filter(|f| f.v <= v_max) {
            fold_pts.push((f.v, f.force));
            p.notes.push(format!(
                "V = {}: local {} {:.1} N at v = {:.3} m/s",
                num(vel),
                if f.maximum { "max" } else { "min" },
                f.force,
                f.v
            ));
        }
    }
    if !fold_pts.is_empty() {
        p.series.push(Series::new(
            "folds (∂f/∂v = 0)",
            RED_,
            Style::Dots(4),
            fold_pts,
        ));
    }
    Ok(p)
}

/// The `v`–`F` phase plot of `traj` with `f(v, V)` drawn over it.
pub fn phase_plot(
    title: &str,
    label: &str,
    traj: &Trajectory,
    velocity: f64,
) -> Result<Plot, FigureError> {
    let mut p = Plot::new(title, "v [m/s]", "F [N]");
    p.series.push(Series::new(
        label,
        BLACK_,
        Style::Line(1),
        traj.phase_points(),
    ));
    // Over the trajectory, as in the paper.
    let (lo, hi) = traj.v_range;
    if lo.is_finite() && hi > lo {
        let curve = force_curve(velocity, lo.max(hi * 1e-6).max(1e-9), hi, 800)?;
        p.series.push(Series::new(
            format!("f(v, {})", num(velocity)),
            RED_,
            Style::Line(2),
            curve,
        ));
    }
    Ok(p)
}

/// `v(t)` of `traj`, over `window` (all when `None`).
pub fn time_plot(title: &str, traj: &Trajectory, window: Option<(f64, f64)>) -> Plot {
    let mut p = Plot::new(title, "t [s]", "v [m/s]");
    p.series.push(Series::new(
        "",
        BLACK_,
        Style::Line(1),
        traj.time_points(window),
    ));
    p
}

/// Running exponents against the measured time, with `reference` (value, label) drawn as a
/// dashed line, and the final value ± its standard error as a note.
pub fn history_plot(
    title: &str,
    history: &[HistoryPoint],
    final_exponents: &[f64],
    stderr: &[f64],
    reference: Option<(f64, &str)>,
) -> Plot {
    let mut p = Plot::new(title, "t [s]", "λ [1/s]");
    let k = history.first().map(|h| h.exponents.len()).unwrap_or(0);
    for j in 0..k {
        let pts: Vec<(f64, f64)> = history.iter().map(|h| (h.t, h.exponents[j])).collect();
        let colour = if j == 0 {
            BLACK_
        } else {
            PALETTE[(j - 1) % PALETTE.len()]
        };
        p.series.push(Series::new(
            format!("λ{}", j + 1),
            colour,
            Style::Line(if j == 0 { 2 } else { 1 }),
            pts,
        ));
    }
    if let (Some((value, label)), Some(first), Some(last)) =
        (reference, history.first(), history.last())
    {
        p.series.push(Series::new(
            label,
            RED_,
            Style::Dashed(1),
            vec![(first.t, value), (last.t, value)],
        ));
    }
    for (j, (l, e)) in final_exponents.iter().zip(stderr).enumerate() {
        p.notes
            .push(format!("λ{} = {:.4} ± {:.4} 1/s", j + 1, l, e));
    }
    p
}

/// The return map of the slips (section `v = V`, upward): `F_{n+1}` against `F_n`.
pub fn return_map_plot(title: &str, traj: &Trajectory, max: usize) -> Plot {
    let mut p = Plot::new(title, "F at slip n [N]", "F at slip n+1 [N]");
    let pts = traj.return_map(max);
    p.notes.push(format!("{} slips", traj.slips.len()));
    p.series.push(Series::new("", BLACK_, Style::Dots(1), pts));
    p
}

/// The estimate of the exponents from the first `t` seconds of a run, with block errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunningEstimate {
    /// Measured time used (s).
    pub t: f64,
    pub exponents: Vec<f64>,
    /// Standard errors from `blocks` block means over `[0, t]`.
    pub stderr: Vec<f64>,
    pub blocks: usize,
}

/// The exponents against run length: for each `t` of `lengths` (s of measured time), the
/// estimate from the first `t` seconds of `history` and its standard error from `blocks`
/// equal blocks, whose means come from differences of the running sums `λ(t)·t` (linearly
/// interpolated between history points). Lengths beyond the history are skipped.
pub fn running_estimates(
    history: &[HistoryPoint],
    lengths: &[f64],
    blocks: usize,
) -> Vec<RunningEstimate> {
    let k = history.first().map_or(0, |h| h.exponents.len());
    let t_last = history.last().map_or(0.0, |h| h.t);
    // Cumulative sums S_j(t) = λ_j(t) t, with S(0) = 0.
    let sum_at = |t: f64, j: usize| -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let i = history.partition_point(|h| h.t < t);
        let at = |i: usize| history[i].exponents[j] * history[i].t;
        if i == 0 {
            // Before the first point: interpolate from the origin.
            return at(0) * t / history[0].t;
        }
        if i >= history.len() {
            return at(history.len() - 1);
        }
        let (a, b) = (&history[i - 1], &history[i]);
        let th = (t - a.t) / (b.t - a.t);
        at(i - 1) + th * (at(i) - at(i - 1))
    };
    let blocks = blocks.max(2);
    lengths
        .iter()
        .copied()
        .filter(|&t| t > 0.0 && t <= t_last * (1.0 + 1e-9) && k > 0)
        .map(|t| {
            let mut exponents = Vec::with_capacity(k);
            let mut stderr = Vec::with_capacity(k);
            for j in 0..k {
                let means: Vec<f64> = (0..blocks)
                    .map(|b| {
                        let (a, c) = (
                            t * b as f64 / blocks as f64,
                            t * (b + 1) as f64 / blocks as f64,
                        );
                        (sum_at(c, j) - sum_at(a, j)) / (c - a)
                    })
                    .collect();
                let mean = means.iter().sum::<f64>() / blocks as f64;
                let var =
                    means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
                exponents.push(sum_at(t, j) / t);
                stderr.push((var / blocks as f64).sqrt());
            }
            RunningEstimate {
                t,
                exponents,
                stderr,
                blocks,
            }
        })
        .collect()
}

/// Error bars (±1 standard error) of the running estimates of exponent `j`, as series.
pub fn error_bars(rows: &[RunningEstimate], j: usize, colour: [u8; 3]) -> Vec<Series> {
    let mut out: Vec<Series> = rows
        .iter()
        .map(|r| {
            let (l, e) = (r.exponents[j], r.stderr[j]);
            Series::new("", colour, Style::Line(2), vec![(r.t, l - e), (r.t, l + e)])
        })
        .collect();
    out.push(Series::new(
        if j == 0 {
            "λ1 from [0, t], ± 1 s.e."
        } else {
            ""
        },
        colour,
        Style::Dots(4),
        rows.iter().map(|r| (r.t, r.exponents[j])).collect(),
    ));
    out
}

/// The DAE's accepted step sizes against `t` (log scale), the breakdown marked.
pub fn dae_step_plot(title: &str, run: &DaeRun) -> Plot {
    let mut p = Plot::new(title, "t [s]", "step size h [s]");
    p.y_scale = Scale::Log;
    p.series.push(Series::new(
        "accepted steps",
        BLACK_,
        Style::Line(1),
        run.steps.iter().map(|s| (s.t, s.h)).collect(),
    ));
    if let Some(b) = &run.breakdown {
        if let Some(h) = b.h_refused {
            p.series.push(Series::new(
                "refused (breakdown)",
                RED_,
                Style::Crosses(6),
                vec![(b.t, h)],
            ));
        }
        p.notes.push(format!("breakdown at t = {:.6} s", b.t));
        p.notes.push(format!(
            "h: {:.1e} s (largest) → {:.1e} s",
            b.h_max,
            b.h_refused.unwrap_or(b.h_last)
        ));
    }
    p
}

/// `∂f/∂v` along the DAE run (the constraint's derivative in `v`), the folds' zero marked.
pub fn dae_slope_plot(title: &str, run: &DaeRun) -> Plot {
    let mut p = Plot::new(title, "t [s]", "∂f/∂v [N s/m]");
    let pts: Vec<(f64, f64)> = run.steps.iter().map(|s| (s.t, s.dfdv)).collect();
    if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
        p.series.push(Series::new(
            "",
            RED_,
            Style::Dashed(1),
            vec![(a.0, 0.0), (b.0, 0.0)],
        ));
    }
    p.series
        .push(Series::new("∂f/∂v(v(t), V)", BLACK_, Style::Line(1), pts));
    if let Some(b) = &run.breakdown {
        p.notes.push(format!(
            "at breakdown: v = {:.5} m/s, ∂f/∂v = {:.3e} N s/m",
            b.v, b.dfdv
        ));
        if let Some(f) = b.nearest_fold {
            p.notes.push(format!(
                "fold of f: v = {:.5} m/s, f = {:.2} N",
                f.v, f.force
            ));
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_of_the_paper() {
        let f = folds(1.0).unwrap();
        assert_eq!(f.len(), 2, "{f:?}");
        assert!(f[0].maximum && !f[1].maximum);
        assert!(
            (f[0].v - 0.673).abs() < 1e-3 && (f[0].force - 280.8).abs() < 0.1,
            "{f:?}"
        );
        assert!(
            (f[1].v - 8.24).abs() < 1e-2 && (f[1].force - 198.3).abs() < 0.1,
            "{f:?}"
        );
        assert_eq!(folds(5.5).unwrap().len(), 2);
        assert!(folds(5.6).unwrap().is_empty());
    }

    #[test]
    fn labels() {
        assert_eq!(linear_label(0.30000000000000004), "0.3");
        assert_eq!(linear_label(250.0), "250");
        assert_eq!(linear_label(-1.5), "-1.5");
        assert_eq!(linear_label(1e-17), "0");
        assert_eq!(num(1e-4), "1e-4");
        assert_eq!(num(0.1), "0.1");
        assert_eq!(num(1e-2), "1e-2");
        assert_eq!(num(4.0), "4");
    }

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
