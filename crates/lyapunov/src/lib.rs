//! # peel-lyapunov: Lyapunov spectra by QR of the tangent flow, and Floquet exponents
//!
//! Along a trajectory of `y' = f(y)` the tangent columns `Y = (δ_1 … δ_k)` obey the
//! variational equation `Y' = J(y) Y`. Every `τ` (down to every step) they are
//! re-orthonormalised, `Y = Q R` (Householder), and
//!
//! ```text
//! λ_j = lim_{T→∞} (1/T) Σ_intervals log |R_jj|          (Benettin et al. 1980;
//!                                                        Eckmann & Ruelle 1985, Sect. V.B)
//! ```
//!
//! gives the `k` leading exponents. Checks that hold for the full spectrum (`k = N`):
//! `Σ_j λ_j = ⟨trace J⟩` (Liouville), computed independently here by Gauss quadrature of
//! `trace J` on the dense output; one exponent is 0 on any bounded non-stationary orbit.
//!
//! Where the problem is stiff the tangent columns must be inside the solver's error control
//! ([`peel_solver::Config::tangent_error_control`], on by default): with `|hλ| ≫ 1` an
//! L-stable method damps fast directions, unstable ones included, that the state's error
//! estimate never sees.
//!
//! For a periodic orbit the Floquet exponents `log|μ_i|/T`, with `μ_i` the eigenvalues of
//! the monodromy matrix `Y(T)`, `Y(0) = I`, are exact and far cheaper ([`floquet`]).
//!
//! ## Map
//! - [`Tracker`]: incremental: state + tangents, QR, running sums, block means; used by the
//!   classifier to stop as soon as the evidence suffices.
//! - [`spectrum`]: a whole run (transient, tangent transient, measurement) → [`Spectrum`].
//! - [`floquet`](crate::floquet()) → [`Floquet`]; [`kaplan_yorke`]; [`qr::qr_in_place`].

pub mod qr;

use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Config, JacobianDerivative, Problem, Rodas, SolverError, Stats, StepOutcome};
use serde::{Deserialize, Serialize};

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum LyapunovError {
    #[error(transparent)]
    Solver(#[from] SolverError),
    #[error("invalid Lyapunov setting `{field}`: {reason}")]
    InvalidSettings { field: &'static str, reason: String },
    #[error("no crossing of the Poincaré section within {t_max} s (after t = {t})")]
    NoCrossing { t: f64, t_max: f64 },
}

/// Settings of a spectrum run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Number of exponents (1 ≤ k ≤ N).
    pub k: usize,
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
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            k: 1,
            transient: 100.0,
            tangent_transient: 10.0,
            t_measure: 1000.0,
            tau: 0.0,
            n_blocks: 20,
            history_dt: 0.0,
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
        if self.n_blocks < 2 {
            return bad("n_blocks", format!("must be >= 2, got {}", self.n_blocks));
        }
        Ok(())
    }
}

/// One running estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HistoryPoint {
    pub t: f64,
    pub exponents: Vec<f64>,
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

/// The result of a spectrum run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Descending.
    pub exponents: Vec<f64>,
    /// Standard error of each exponent from block means.
    pub stderr: Vec<f64>,
    /// Time average of trace(J) over the measured window.
    pub trace_mean: f64,
    /// `|Σλ − ⟨tr J⟩| / |⟨tr J⟩|` when the full spectrum was computed.
    pub liouville_mismatch: Option<f64>,
    pub kaplan_yorke: f64,
    pub t_measured: f64,
    pub stats: Stats,
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub history: Vec<HistoryPoint>,
    /// State at the end of the run.
    pub final_state: Vec<f64>,
    pub final_t: f64,
}

/// The Kaplan–Yorke (Lyapunov) dimension `j + Σ_{i≤j} λ_i / |λ_{j+1}|`, `j` the largest
/// index with a non-negative partial sum (Kaplan & Yorke 1979). `exps` descending.
pub fn kaplan_yorke(exps: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (j, &l) in exps.iter().enumerate() {
        if sum + l < 0.0 {
            return if l == 0.0 {
                j as f64
            } else {
                j as f64 + sum / l.abs()
            };
        }
        sum += l;
    }
    exps.len() as f64
}

/// Two-point Gauss–Legendre nodes on [0, 1] (order 4, above the dense output's order 3).
const GAUSS: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

/// State + tangent integration with QR re-orthonormalisation and running sums.
pub struct Tracker<'a, P: Problem<N>, const N: usize> {
    solver: Rodas<'a, P, N>,
    k: usize,
    tau: f64,
    t_last_qr: f64,
    measuring: bool,
    t_measure_start: f64,
    /// Σ log|R_jj| since measuring started.
    log_sum: [f64; N],
    /// ∫ trace J dt since measuring started, up to the last QR (so it covers the same window).
    trace_at_qr: f64,
    trace_running: f64,
    block_len: f64,
    block_start: f64,
    block_log: [f64; N],
    blocks: Vec<[f64; N]>,
    /// Σ log|R_jj|, measured time and ∫ trace J at the last block boundary.
    log_at_block: [f64; N],
    t_at_block: f64,
    trace_at_block: f64,
}

impl<P: Problem<N>, const N: usize> std::fmt::Debug for Tracker<'_, P, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tracker")
            .field("solver", &self.solver)
            .field("k", &self.k)
            .field("measuring", &self.measuring)
            .finish()
    }
}

/// Deterministic, well-spread initial tangent directions: QR of a fixed matrix with
/// irrational entries, so no column starts in an invariant subspace of a symmetric problem.
pub fn initial_tangents<const N: usize>(k: usize) -> Vec<[f64; N]> {
    let mut cols = vec![[0.0; N]; k];
    for (c, col) in cols.iter_mut().enumerate() {
        for (i, x) in col.iter_mut().enumerate() {
            let s = ((i * 7 + c * 13 + 1) as f64 * 0.618_033_988_749_895).fract();
            *x = s - 0.5 + if i == c { 1.0 } else { 0.0 };
        }
    }
    let mut r = vec![0.0; k];
    qr::qr_in_place(&mut cols, &mut r);
    cols
}

impl<'a, P: JacobianDerivative<N>, const N: usize> Tracker<'a, P, N> {
    /// Start from the solver's current state with `k` tangent columns; `block_len` is the
    /// duration of one block for the standard errors.
    pub fn new(
        mut solver: Rodas<'a, P, N>,
        k: usize,
        tau: f64,
        block_len: f64,
    ) -> Result<Self, LyapunovError> {
        if k == 0 || k > N {
            return Err(LyapunovError::InvalidSettings {
                field: "k",
                reason: format!("must be in 1..={N}, got {k}"),
            });
        }
        // INFINITY: blocks only end on `close_block` (e.g. at Poincaré-section crossings).
        if block_len.is_nan() || block_len <= 0.0 {
            return Err(LyapunovError::InvalidSettings {
                field: "block_len",
                reason: format!("must be > 0 (or infinite), got {block_len}"),
            });
        }
        solver.set_tangents(&initial_tangents::<N>(k))?;
        let t = solver.t();
        Ok(Tracker {
            solver,
            k,
            tau,
            t_last_qr: t,
            measuring: false,
            t_measure_start: t,
            log_sum: [0.0; N],
            trace_at_qr: 0.0,
            trace_running: 0.0,
            block_len,
            block_start: t,
            block_log: [0.0; N],
            blocks: Vec::new(),
            log_at_block: [0.0; N],
            t_at_block: 0.0,
            trace_at_block: 0.0,
        })
    }
}

impl<'a, P: Problem<N>, const N: usize> Tracker<'a, P, N> {
    pub fn solver(&self) -> &Rodas<'a, P, N> {
        &self.solver
    }

    pub fn set_stop_time(&mut self, t: f64) -> Result<(), LyapunovError> {
        Ok(self.solver.set_stop_time(t)?)
    }

    /// Re-orthonormalise now and start counting from here.
    pub fn start_measuring(&mut self) {
        self.qr_now();
        self.measuring = true;
        self.t_measure_start = self.solver.t();
        self.log_sum = [0.0; N];
        self.trace_at_qr = 0.0;
        self.trace_running = 0.0;
        self.block_start = self.solver.t();
        self.block_log = [0.0; N];
        self.blocks.clear();
        self.log_at_block = [0.0; N];
        self.t_at_block = 0.0;
        self.trace_at_block = 0.0;
    }

    pub fn is_measuring(&self) -> bool {
        self.measuring
    }

    /// Measured time up to the last QR.
    pub fn t_measured(&self) -> f64 {
        if self.measuring {
            self.t_last_qr - self.t_measure_start
        } else {
            0.0
        }
    }

    /// One solver step, the trace quadrature on it, and a QR when due.
    pub fn step(&mut self) -> Result<StepOutcome, LyapunovError> {
        let out = self.solver.step()?;
        if self.measuring {
            let (a, b) = (self.solver.t_prev(), self.solver.t());
            let h = b - a;
            let mut y = [0.0; N];
            let mut s = 0.0;
            for g in GAUSS {
                self.solver.dense_output_into(a + g * h, &mut y);
                // The dense output can leave the domain where the step itself did not; the
                // step's ends are in it, so fall back on them.
                let tr = match self.solver.problem().jacobian_trace(&y) {
                    Ok(tr) => tr,
                    Err(_) => {
                        let y_end = if g < 0.5 {
                            *self.solver.y_prev()
                        } else {
                            *self.solver.y()
                        };
                        self.solver.problem().jacobian_trace(&y_end).map_err(|_| {
                            SolverError::OutOfDomain {
                                t: b,
                                y: y_end.to_vec(),
                            }
                        })?
                    }
                };
                s += 0.5 * h * tr;
            }
            self.trace_running += s;
        }
        if self.solver.t() - self.t_last_qr >= self.tau || out == StepOutcome::ReachedStop {
            self.qr_now();
        }
        Ok(out)
    }

    fn qr_now(&mut self) {
        let mut r = [0.0; N];
        let k = self.k;
        qr::qr_in_place(self.solver.tangents_mut(), &mut r[..k]);
        let t = self.solver.t();
        self.t_last_qr = t;
        if self.measuring {
            for j in 0..k {
                let l = r[j].ln();
                self.log_sum[j] += l;
                self.block_log[j] += l;
            }
            self.trace_at_qr = self.trace_running;
            if t - self.block_start >= self.block_len {
                self.push_block();
            }
        }
    }

    fn push_block(&mut self) {
        let t = self.solver.t();
        let d = t - self.block_start;
        if d <= 0.0 {
            return;
        }
        let mut m = [0.0; N];
        for j in 0..self.k {
            m[j] = self.block_log[j] / d;
        }
        self.blocks.push(m);
        self.block_start = t;
        self.block_log = [0.0; N];
        self.log_at_block = self.log_sum;
        self.t_at_block = t - self.t_measure_start;
        self.trace_at_block = self.trace_running;
    }

    /// End the current block here (after a QR). With blocks ending at the same phase of a
    /// Poincaré section, the bounded oscillation of the tangent norms along a regular orbit
    /// no longer shows up as noise in the block means: the standard errors then measure the
    /// dynamics, not where the blocks happened to end.
    pub fn close_block(&mut self) {
        if !self.measuring {
            return;
        }
        self.qr_now();
        self.push_block();
    }

    /// The spectrum over the completed blocks only (their ends chosen by `close_block`),
    /// with standard errors from `n_batches` batches of blocks (see [`Tracker::stderr_batched`]).
    pub fn estimate_at_blocks(&self, n_batches: usize) -> Spectrum {
        let mut s = self.estimate();
        if self.t_at_block <= 0.0 {
            return s;
        }
        let mut pairs: Vec<(f64, f64)> = (0..self.k)
            .map(|j| {
                (
                    self.log_at_block[j] / self.t_at_block,
                    self.stderr_batched(j, n_batches),
                )
            })
            .collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        s.exponents = pairs.iter().map(|p| p.0).collect();
        s.stderr = pairs.iter().map(|p| p.1).collect();
        s.trace_mean = self.trace_at_block / self.t_at_block;
        s.t_measured = self.t_at_block;
        s.kaplan_yorke = kaplan_yorke(&s.exponents);
        s.liouville_mismatch = (self.k == N).then(|| {
            let sum: f64 = s.exponents.iter().sum();
            (sum - s.trace_mean).abs() / s.trace_mean.abs().max(f64::MIN_POSITIVE)
        });
        s
    }

    /// Running exponents (in QR order, which is descending once the tangents have aligned).
    pub fn running(&self, out: &mut [f64]) {
        let t = self.t_measured();
        for j in 0..self.k {
            out[j] = if t > 0.0 {
                self.log_sum[j] / t
            } else {
                f64::NAN
            };
        }
    }

    /// Number of completed blocks.
    pub fn n_blocks(&self) -> usize {
        self.blocks.len()
    }

    /// Standard error of exponent `j` from the completed blocks (NaN with fewer than 2).
    pub fn stderr(&self, j: usize) -> f64 {
        let nb = self.blocks.len();
        if nb < 2 {
            return f64::NAN;
        }
        let mean = self.blocks.iter().map(|b| b[j]).sum::<f64>() / nb as f64;
        let var = self
            .blocks
            .iter()
            .map(|b| (b[j] - mean).powi(2))
            .sum::<f64>()
            / (nb - 1) as f64;
        (var / nb as f64).sqrt()
    }

    /// Standard error of exponent `j` from `n_batches` batches of consecutive blocks
    /// (batch means; Flyvbjerg & Petersen 1989). Where the log growth of a tangent norm is a
    /// bounded oscillation (the zero exponent of a regular orbit), neighbouring blocks are
    /// anti-correlated and the block-level error is too large by about √(blocks per batch);
    /// batches remove most of that, and for independent blocks they give the same answer
    /// with fewer degrees of freedom. NaN with fewer than `2 · n_batches` blocks.
    pub fn stderr_batched(&self, j: usize, n_batches: usize) -> f64 {
        let nb = self.blocks.len();
        if n_batches < 2 || nb < 2 * n_batches {
            return f64::NAN;
        }
        let per = nb / n_batches;
        let skip = nb - per * n_batches;
        let means: Vec<f64> = (0..n_batches)
            .map(|b| {
                let r = skip + b * per..skip + (b + 1) * per;
                self.blocks[r].iter().map(|m| m[j]).sum::<f64>() / per as f64
            })
            .collect();
        let mean = means.iter().sum::<f64>() / n_batches as f64;
        let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (n_batches - 1) as f64;
        (var / n_batches as f64).sqrt()
    }

    /// Time average of trace J over the measured window.
    pub fn trace_mean(&self) -> f64 {
        let t = self.t_measured();
        if t > 0.0 {
            self.trace_at_qr / t
        } else {
            f64::NAN
        }
    }

    /// The spectrum so far.
    pub fn estimate(&self) -> Spectrum {
        let mut ex = vec![0.0; self.k];
        self.running(&mut ex);
        let mut pairs: Vec<(f64, f64)> = (0..self.k).map(|j| (ex[j], self.stderr(j))).collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let exponents: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        let stderr: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        let trace_mean = self.trace_mean();
        let liouville_mismatch = (self.k == N).then(|| {
            let sum: f64 = exponents.iter().sum();
            (sum - trace_mean).abs() / trace_mean.abs().max(f64::MIN_POSITIVE)
        });
        Spectrum {
            kaplan_yorke: kaplan_yorke(&exponents),
            exponents,
            stderr,
            trace_mean,
            liouville_mismatch,
            t_measured: self.t_measured(),
            stats: *self.solver.stats(),
            history: Vec::new(),
            final_state: self.solver.y().to_vec(),
            final_t: self.solver.t(),
        }
    }
}

/// A whole spectrum run from `(t0, y0)`: transient, tangent transient, measurement.
pub fn spectrum<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &Config,
    t0: f64,
    y0: [f64; N],
    settings: &Settings,
    mut observer: Option<&mut dyn FnMut(Progress<'_>)>,
) -> Result<Spectrum, LyapunovError> {
    settings.validate(N)?;
    let t_total = settings.transient + settings.tangent_transient + settings.t_measure;
    let mut solver = Rodas::new(problem, cfg.clone(), t0, y0)?;
    let mut transient_stats = Stats::default();
    if settings.transient > 0.0 {
        solver.integrate_to(t0 + settings.transient)?;
        transient_stats = *solver.stats();
        // A fresh solver for the tangent phase, so its counters tell the tangent run's cost.
        solver = Rodas::new(problem, cfg.clone(), solver.t(), *solver.y())?;
    }
    let block_len = settings.t_measure / settings.n_blocks as f64;
    let mut tr = Tracker::new(solver, settings.k, settings.tau, block_len * (1.0 - 1e-9))?;
    let t_meas0 = t0 + settings.transient + settings.tangent_transient;
    if settings.tangent_transient > 0.0 {
        tr.set_stop_time(t_meas0)?;
        while tr.step()? == StepOutcome::Stepped {}
    }
    tr.start_measuring();
    let t_end = t_meas0 + settings.t_measure;
    tr.set_stop_time(t_end)?;
    let mut history = Vec::new();
    let mut next_hist = tr.solver().t() + settings.history_dt;
    let report_dt = t_total / 200.0;
    let mut next_report = tr.solver().t();
    let mut running = vec![0.0; settings.k];
    loop {
        let out = tr.step()?;
        let t = tr.solver().t();
        if settings.history_dt > 0.0 && t >= next_hist {
            tr.running(&mut running);
            history.push(HistoryPoint {
                t: tr.t_measured(),
                exponents: running.clone(),
            });
            next_hist += settings.history_dt;
        }
        if let Some(obs) = observer.as_deref_mut() {
            if t >= next_report || out == StepOutcome::ReachedStop {
                tr.running(&mut running);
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
    let mut s = tr.estimate();
    s.stats += transient_stats;
    s.history = history;
    Ok(s)
}

/// Floquet multipliers and exponents of a periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Floquet {
    pub period: f64,
    /// Eigenvalues of the monodromy matrix as `(re, im)`, by descending modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// `log|μ_i| / T`, descending.
    pub exponents: Vec<f64>,
    /// `|y(T) − y(0)|_∞ / max(1, |y(0)|_∞)`: how closely the orbit closes.
    pub closure: f64,
    pub stats: Stats,
}

/// Floquet analysis of the periodic orbit through the attractor reached from `y0`.
///
/// From `(t0, y0)` (already on the attractor) the state runs to a crossing of the section
/// `g(y) = 0` in `direction`, then on over `crossings` further crossings, which fixes the
/// period `T`. The monodromy matrix is then `Y(T)` from `Y(0) = I`, integrated with the
/// tangent columns inside the error control, its eigenvalues the multipliers (faer).
pub fn floquet<P: JacobianDerivative<N>, G: Fn(&[f64; N]) -> f64 + Copy, const N: usize>(
    problem: &P,
    cfg: &Config,
    t0: f64,
    y0: [f64; N],
    g: G,
    direction: Direction,
    crossings: usize,
    t_max: f64,
) -> Result<Floquet, LyapunovError> {
    if crossings == 0 {
        return Err(LyapunovError::InvalidSettings {
            field: "crossings",
            reason: "must be >= 1".into(),
        });
    }
    let mut s = Rodas::new(problem, cfg.clone(), t0, y0)?;
    s.set_stop_time(t0 + t_max)?;
    let mut ev = EventDetector::new(g, direction);
    ev.prime(&s);
    let mut found = Vec::with_capacity(crossings + 1);
    while found.len() < crossings + 1 {
        let out = s.step()?;
        if let Some(c) = ev.check(&s) {
            found.push(c);
        }
        if out == StepOutcome::ReachedStop && found.len() < crossings + 1 {
            return Err(LyapunovError::NoCrossing { t: t0, t_max });
        }
    }
    let start = found[0];
    let period = found[crossings].t - start.t;
    let mut stats = *s.stats();
    let mut m = Rodas::new(problem, cfg.clone(), start.t, start.y)?;
    let mut id = vec![[0.0; N]; N];
    for (i, c) in id.iter_mut().enumerate() {
        c[i] = 1.0;
    }
    m.set_tangents(&id)?;
    let y_t = m.integrate_to(start.t + period)?;
    stats += *m.stats();
    let scale = start.y.iter().fold(1.0f64, |a, x| a.max(x.abs()));
    let closure = y_t
        .iter()
        .zip(start.y.iter())
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
        / scale;
    let cols = m.tangents();
    // Monodromy matrix: column c is the tangent started from e_c.
    let mono = faer::Mat::<f64>::from_fn(N, N, |i, j| cols[j][i]);
    let ev = mono
        .eigenvalues()
        .map_err(|e| LyapunovError::InvalidSettings {
            field: "monodromy",
            reason: format!("eigenvalues failed: {e:?}"),
        })?;
    let mut mult: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
    mult.sort_by(|a, b| {
        b.0.hypot(b.1)
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    });
    let exponents = mult
        .iter()
        .map(|&(re, im)| re.hypot(im).ln() / period)
        .collect();
    Ok(Floquet {
        period,
        multipliers: mult,
        exponents,
        closure,
        stats,
    })
}
