//! A whole spectrum run ([`spectrum`]: transient, tangent transient, measurement) and its
//! [`Settings`]; the result is a [`Spectrum`].

use crate::{HistoryPoint, LyapunovError, Spectrum, Tracker, ZeroMode};
pub use peel_solver::Integrator;
use peel_solver::{
    JacobianDerivative, RodasConfig, SolverError, Stats, StepOutcome, TangentFlow, Task,
};
use serde::{Deserialize, Serialize};

/// Settings of a spectrum run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Number of exponents (1 ≤ k ≤ N), the largest; with the exact zero one of them may be
    /// the zero, and `k + 1` columns are integrated (at most `N`).
    pub k: usize,
    /// How the flow's zero exponent is obtained.
    pub zero: ZeroMode,
    /// State-only transient (s), discarded.
    pub transient: f64,
    /// Tangent transient (s): tangents are integrated and re-orthonormalised but not counted,
    /// so they align with the Oseledets directions first.
    pub tangent_transient: f64,
    /// Measured time (s).
    pub t_measure: f64,
    /// Re-orthonormalisation interval (s); 0 means after every step.
    pub tau: f64,
    /// Blocks for the standard errors (block means of the exponents).
    pub n_blocks: usize,
    /// Running estimates recorded every this many seconds (0: none).
    pub history_dt: f64,
    /// With `k = N`: integrate `N − 1` columns and take the smallest exponent from the trace
    /// of `J` ([`crate::Tracker::last_from_trace`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub last_from_trace: bool,
    /// Which integrator carries the state and the columns.
    #[serde(default, skip_serializing_if = "Integrator::is_default")]
    pub integrator: Integrator,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            k: 1,
            zero: ZeroMode::Exact,
            transient: 100.0,
            tangent_transient: 10.0,
            t_measure: 1000.0,
            tau: 0.0,
            n_blocks: 20,
            history_dt: 0.0,
            last_from_trace: false,
            integrator: Integrator::Rosenbrock,
        }
    }
}

impl Settings {
    fn validate(&self, n: usize) -> Result<(), LyapunovError> {
        let bad = |field, reason: String| Err(LyapunovError::InvalidSettings { field, reason });
        if self.k == 0 || self.k > n {
            return bad("k", format!("must be in 1..={n}, got {}", self.k));
        }
        for (name, v) in [
            ("transient", self.transient),
            ("tangent_transient", self.tangent_transient),
            ("tau", self.tau),
            ("history_dt", self.history_dt),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, format!("must be finite and >= 0, got {v}"));
            }
        }
        if !(self.t_measure.is_finite() && self.t_measure > 0.0) {
            return bad(
                "t_measure",
                format!("must be finite and > 0, got {}", self.t_measure),
            );
        }
        if self.zero == ZeroMode::Exact && n < 2 {
            return bad("zero", "an exact zero needs at least 2 dimensions".into());
        }
        if self.last_from_trace && self.k != n {
            return bad(
                "last_from_trace",
                format!("needs the whole spectrum, k = {n}, got k = {}", self.k),
            );
        }
        if self.last_from_trace && self.zero == ZeroMode::Exact && n < 3 {
            return bad(
                "last_from_trace",
                "with the exact zero needs at least 3 dimensions".into(),
            );
        }
        if self.n_blocks < 2 {
            return bad("n_blocks", format!("must be >= 2, got {}", self.n_blocks));
        }
        Ok(())
    }
}

/// Progress of a run, for observers.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Time since the start of the run (transients included).
    pub t: f64,
    pub t_total: f64,
    /// Running exponents (empty during transients).
    pub running: &'a [f64],
}

/// A whole spectrum run from `(t0, y0)`: transient, tangent transient, measurement.
pub fn spectrum<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    t0: f64,
    y0: [f64; N],
    settings: &Settings,
    observer: Option<&mut dyn FnMut(Progress<'_>)>,
) -> Result<Spectrum, LyapunovError> {
    settings.validate(N)?;
    let run = Run {
        t0,
        y0,
        settings,
        observer,
    };
    settings.integrator.configure(cfg).run(problem, run)
}

/// [`spectrum`] past its checks, for whichever integrator the settings chose.
struct Run<'s, 'o, const N: usize> {
    t0: f64,
    y0: [f64; N],
    settings: &'s Settings,
    observer: Option<&'o mut dyn FnMut(Progress<'_>)>,
}

impl<const N: usize> Task<N> for Run<'_, '_, N> {
    type Output = Result<Spectrum, LyapunovError>;
    fn run<S: TangentFlow<N>>(
        self,
        make: impl Fn(f64, [f64; N]) -> Result<S, SolverError>,
    ) -> Self::Output {
        run(make, self.t0, self.y0, self.settings, self.observer)
    }
}

/// [`spectrum`] with the integrator that `make` starts from a state.
fn run<S: TangentFlow<N>, const N: usize>(
    make: impl Fn(f64, [f64; N]) -> Result<S, SolverError>,
    t0: f64,
    y0: [f64; N],
    settings: &Settings,
    observer: Option<&mut dyn FnMut(Progress<'_>)>,
) -> Result<Spectrum, LyapunovError> {
    let mut solver = make(t0, y0)?;
    let mut transient_stats = Stats::default();
    if settings.transient > 0.0 {
        solver.set_stop_time(t0 + settings.transient)?;
        while solver.step()? == StepOutcome::Stepped {}
        transient_stats = *solver.stats();
        // A fresh solver for the tangent phase, so its counters tell the tangent run's cost.
        solver = make(solver.t(), *solver.y())?;
    }
    let block_len = settings.t_measure / settings.n_blocks as f64;
    let cols = settings.columns(N);
    let mut tr = Tracker::new(
        solver,
        cols,
        settings.tau,
        settings.zero,
        block_len * (1.0 - 1e-9),
    )?;
    if settings.last_from_trace {
        tr = tr.last_from_trace()?;
    }
    let t_meas0 = t0 + settings.transient + settings.tangent_transient;
    if settings.tangent_transient > 0.0 {
        tr.set_stop_time(t_meas0)?;
        while tr.step()? == StepOutcome::Stepped {}
    }
    tr.start_measuring()?;
    tr.set_stop_time(t_meas0 + settings.t_measure)?;
    let history = measure(&mut tr, settings, t0, observer)?;
    let mut s = truncated(tr.estimate(settings.n_blocks), settings.k);
    s.stats += transient_stats;
    s.history = history;
    Ok(s)
}

impl Settings {
    /// Tangent columns integrated for `k` exponents of an `n`-dimensional problem.
    pub fn columns(&self, n: usize) -> usize {
        if self.last_from_trace {
            return n - 1;
        }
        match self.zero {
            ZeroMode::Exact => (self.k + 1).min(n),
            ZeroMode::Measured => self.k,
        }
    }
}

/// The `k` largest exponents of `s` (an exact-zero run computes one more than asked for, unless
/// it computes all of them).
fn truncated(mut s: Spectrum, k: usize) -> Spectrum {
    if s.exponents.len() > k {
        s.exponents.truncate(k);
        s.stderr.truncate(k);
        s.zero_index = s.zero_index.filter(|&i| i < k);
        s.kaplan_yorke = crate::kaplan_yorke(&s.exponents);
    }
    s
}

/// The measured window, up to the tracker's stop time: the running estimates every
/// `history_dt` and the observer about 200 times over the whole run (from `t0`).
fn measure<S: TangentFlow<N>, const N: usize>(
    tr: &mut Tracker<S, N>,
    settings: &Settings,
    t0: f64,
    mut observer: Option<&mut dyn FnMut(Progress<'_>)>,
) -> Result<Vec<HistoryPoint>, LyapunovError> {
    let t_total = settings.transient + settings.tangent_transient + settings.t_measure;
    let mut history = Vec::new();
    let mut next_hist = tr.solver().t() + settings.history_dt;
    let report_dt = t_total / 200.0;
    let mut next_report = tr.solver().t();
    loop {
        let out = tr.step()?;
        let t = tr.solver().t();
        if settings.history_dt > 0.0 && t >= next_hist {
            let mut exponents = tr.running();
            exponents.truncate(settings.k);
            history.push(HistoryPoint {
                t: tr.t_measured(),
                exponents,
            });
            next_hist += settings.history_dt;
        }
        if let Some(obs) = observer.as_deref_mut() {
            if t >= next_report || out == StepOutcome::ReachedStop {
                let mut running = tr.running();
                running.truncate(settings.k);
                obs(Progress {
                    t: t - t0,
                    t_total,
                    running: &running,
                });
                next_report = t + report_dt;
            }
        }
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    Ok(history)
}
