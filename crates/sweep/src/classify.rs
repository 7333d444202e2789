//! Classification of one (I, m, V) point from combined evidence.
//!
//! 1. **Linear stability.** Where the fixed point is stable (outside the Hopf window), a run
//!    from the perturbed fixed point must come back to it; then the class is `fixed_point` and
//!    the exponents are the real parts of the Jacobian's eigenvalues there.
//! 2. **Poincaré section** `v = V` crossed upward (slip onset): one crossing per stick-slip
//!    cycle, however many small oscillations of `v` a stick phase carries. The section point
//!    is `(α, ω, u)` at the crossing.
//! 3. **Transient.** The attractor counts as reached when the section statistics are
//!    stationary: the means of `u` over the last two windows of `window_crossings` crossings
//!    agree within `z` standard errors (or a period is found, which implies it).
//! 4. **Period.** The smallest `p ≤ max_long_period` with `|x_n − x_{n−p}| ≤ section_tol`
//!    (scaled) over the last `max(p, 8)` section points. Then Floquet exponents over `p`
//!    crossings, exact and cheap, confirm a stable cycle: `periodic` for `p ≤ max_period`,
//!    `long_periodic` above.
//! 5. **Lyapunov exponents** (QR, `k` tangents inside the error control), in blocks of
//!    `block_s` that start and end at section crossings, with the section still watched.
//!    After `lyap_min_s`, with `σ_j` the standard error from `n_batches` batch means of the
//!    blocks and `z` the confidence:
//!    - `chaotic`: `λ1 − zσ1 ≥ marginal_max`;
//!    - `marginally_chaotic`: `λ1 − zσ1 > zero_tol` and `λ1 + zσ1 < marginal_max`;
//!    - `quasi_periodic`: `|λ1| + zσ1 < zero_tol` and `|λ2| + zσ2 < zero_tol`;
//!    - `long_periodic` (no period resolved): `|λ1| + zσ1 < zero_tol` and `λ2 + zσ2 < −zero_tol`.
//!
//!    Otherwise the run goes on until `lyap_max_s`, then `undecided` with the numbers.
//!
//! Every decision depends on simulated quantities only, so a point's result is the same on
//! any machine and thread count; the wall-time budget is a safety net whose hit is reported
//! as `undecided` with the reason.

use std::collections::VecDeque;
use std::time::Instant;

use peel_lyapunov::{floquet, Tracker};
use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Config, Rodas, Stats, StepOutcome};
use serde::{Deserialize, Serialize};

use crate::{Class, ClassifyError, PointResult};

/// Every threshold the classifier uses; recorded with each verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClassifierSettings {
    /// State tolerances of the integrator.
    pub rtol: f64,
    pub atol: f64,
    /// Tolerance of the tangent columns (relative and absolute; they are normalised at each QR).
    pub tangent_tol: f64,
    /// Start: the fixed point with `v` raised by this fraction.
    pub perturb: f64,
    /// Time allowed to come back to a stable fixed point (s).
    pub fixed_point_t: f64,
    /// Scaled distance to the fixed point that counts as "back".
    pub fixed_point_tol: f64,
    /// Shortest transient (s).
    pub t_transient_min: f64,
    /// Longest transient (s): after it the Lyapunov phase starts even if not stationary.
    pub t_transient_max: f64,
    /// Crossings per stationarity window.
    pub window_crossings: usize,
    /// Scaled distance under which two section points are the same.
    pub section_tol: f64,
    /// Longest period (in crossings) still called `periodic`.
    pub max_period: usize,
    /// Longest period (in crossings) looked for; longer cycles are `long_periodic` by exponents.
    pub max_long_period: usize,
    /// Number of Lyapunov exponents computed (2 suffices to tell a torus).
    pub k: usize,
    /// Tangent transient before exponents are counted (s).
    pub tangent_transient: f64,
    /// Block length for the standard errors (s).
    pub block_s: f64,
    /// Batches of blocks for the standard errors (batch means).
    pub n_batches: usize,
    /// Shortest and longest measured Lyapunov time (s).
    pub lyap_min_s: f64,
    pub lyap_max_s: f64,
    /// Confidence, in standard errors.
    pub z: f64,
    /// Exponents within this of 0 (1/s) count as zero.
    pub zero_tol: f64,
    /// A positive λ1 below this (1/s) is marginal chaos; above, chaos.
    pub marginal_max: f64,
    /// Safety net on wall time per point (s).
    pub wall_budget_s: f64,
}

impl Default for ClassifierSettings {
    fn default() -> Self {
        ClassifierSettings {
            rtol: 1e-8,
            atol: 1e-10,
            tangent_tol: 1e-6,
            perturb: 0.01,
            fixed_point_t: 50.0,
            fixed_point_tol: 1e-6,
            t_transient_min: 50.0,
            t_transient_max: 1000.0,
            window_crossings: 40,
            section_tol: 1e-5,
            max_period: 8,
            max_long_period: 200,
            k: 2,
            tangent_transient: 10.0,
            block_s: 20.0,
            n_batches: 5,
            lyap_min_s: 200.0,
            lyap_max_s: 2000.0,
            z: 3.0,
            zero_tol: 0.01,
            marginal_max: 0.1,
            wall_budget_s: 3600.0,
        }
    }
}

impl ClassifierSettings {
    fn solver_config(&self) -> Config {
        Config::default()
            .with_rtol(self.rtol)
            .with_atol(self.atol)
            .with_tangent_tol(self.tangent_tol, self.tangent_tol)
    }
}

/// Section points `(α, ω, u)` with the bookkeeping for stationarity and period detection.
struct Section {
    pts: VecDeque<[f64; 3]>,
    cap: usize,
    count: usize,
    first_t: Option<f64>,
    last_t: f64,
    /// Crossing times of the buffered points, for the period.
    times: VecDeque<f64>,
}

impl Section {
    fn new(cap: usize) -> Self {
        Section {
            pts: VecDeque::with_capacity(cap),
            cap,
            count: 0,
            first_t: None,
            last_t: 0.0,
            times: VecDeque::with_capacity(cap),
        }
    }

    fn push(&mut self, t: f64, y: &[f64; 4]) {
        if self.pts.len() == self.cap {
            self.pts.pop_front();
            self.times.pop_front();
        }
        self.pts.push_back([y[0], y[1], y[2]]);
        self.times.push_back(t);
        self.count += 1;
        self.first_t.get_or_insert(t);
        self.last_t = t;
    }

    /// Scale per component: the magnitude of the section points plus floors, so that a
    /// relative tolerance means the same on every point of the plane.
    fn scales(&self) -> [f64; 3] {
        let mut s: [f64; 3] = [1e-3, 1e-3, 1e-6];
        for p in &self.pts {
            for i in 0..3 {
                s[i] = s[i].max(p[i].abs());
            }
        }
        s
    }

    /// Smallest period `p ≤ max_p` confirmed over the last `max(p, 8)` points.
    fn period(&self, max_p: usize, tol: f64) -> Option<usize> {
        let n = self.pts.len();
        let sc = self.scales();
        (1..=max_p).find(|&p| {
            let confirm = p.max(8);
            if n < p + confirm {
                return false;
            }
            (n - confirm..n).all(|i| {
                let (a, b) = (&self.pts[i], &self.pts[i - p]);
                (0..3).all(|c| (a[c] - b[c]).abs() <= tol * sc[c])
            })
        })
    }

    /// Distinct points of one period.
    fn distinct(&self, p: usize, tol: f64) -> usize {
        let n = self.pts.len();
        let sc = self.scales();
        let mut reps: Vec<[f64; 3]> = Vec::new();
        for i in n - p..n {
            let x = self.pts[i];
            if !reps
                .iter()
                .any(|r| (0..3).all(|c| (r[c] - x[c]).abs() <= tol * sc[c]))
            {
                reps.push(x);
            }
        }
        reps.len()
    }

    /// The means of `u` over the last two windows agree within `z` standard errors.
    fn stationary(&self, w: usize, z: f64) -> bool {
        let n = self.pts.len();
        if n < 2 * w {
            return false;
        }
        let stats = |r: std::ops::Range<usize>| {
            let m = r.len() as f64;
            let mean = r.clone().map(|i| self.pts[i][2]).sum::<f64>() / m;
            let var = r.map(|i| (self.pts[i][2] - mean).powi(2)).sum::<f64>() / (m - 1.0);
            (mean, var)
        };
        let (m1, v1) = stats(n - 2 * w..n - w);
        let (m2, v2) = stats(n - w..n);
        let se = ((v1 + v2) / w as f64).sqrt();
        (m1 - m2).abs() <= z * se + 1e-9 * m2.abs()
    }
}

struct Ctx {
    started: Instant,
    stats: Stats,
}

/// Classify one point. Never panics on a bad integration: the error is recorded.
pub fn classify(params: &Params, settings: &ClassifierSettings) -> PointResult {
    let mut ctx = Ctx {
        started: Instant::now(),
        stats: Stats::default(),
    };
    let mut r = PointResult {
        inertia: params.inertia,
        mass: params.mass,
        velocity: params.velocity,
        class: Class::Undecided,
        exponents: vec![],
        stderr: vec![],
        period: None,
        section_points: None,
        t_transient: 0.0,
        t_measured: 0.0,
        liouville_mismatch: None,
        stats: Stats::default(),
        wall_s: 0.0,
        settings: settings.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        error: None,
    };
    if let Err(e) = run(params, settings, &mut ctx, &mut r) {
        r.class = Class::Failed;
        r.error = Some(e.into());
    }
    r.stats = ctx.stats;
    r.wall_s = ctx.started.elapsed().as_secs_f64();
    r
}

fn run(
    params: &Params,
    s: &ClassifierSettings,
    ctx: &mut Ctx,
    r: &mut PointResult,
) -> Result<(), ClassifyError> {
    let model = TapeModel::new(*params)?;
    let cfg = s.solver_config();
    let fp = model.fixed_point();
    let mut y0 = fp;
    y0[3] *= 1.0 + s.perturb;
    let st = model.stability()?;

    let mut solver = Rodas::new(&model, cfg.clone(), 0.0, y0)?;
    if st.stable {
        // Does the perturbed state come back? Scaled distance as the solver measures error.
        let dist = |y: &[f64; 4]| {
            (0..4)
                .map(|i| ((y[i] - fp[i]) / (s.atol.max(1e-12) + fp[i].abs().max(1e-3))).abs())
                .fold(0.0f64, f64::max)
        };
        solver.set_stop_time(s.fixed_point_t)?;
        loop {
            let out = solver.step()?;
            if dist(solver.y()) < s.fixed_point_tol {
                ctx.stats += *solver.stats();
                let mut re: Vec<f64> = st.eigenvalues.iter().map(|e| e.re).collect();
                re.sort_by(|a, b| b.total_cmp(a));
                r.class = Class::FixedPoint;
                r.stderr = vec![0.0; re.len()];
                r.exponents = re;
                r.t_transient = solver.t();
                return Ok(());
            }
            if out == StepOutcome::ReachedStop {
                break;
            }
        }
        // Not back: another attractor coexists with the stable fixed point; go on.
    }

    let v_pull = params.velocity;
    let g = move |y: &[f64; 4]| y[3] - v_pull;
    let cap = 2 * s.max_long_period + 8 + 2 * s.window_crossings;
    let mut sec = Section::new(cap);
    let mut ev = EventDetector::new(g, Direction::Rising);
    ev.prime(&solver);
    let t_max = s.t_transient_max;
    solver.set_stop_time(t_max)?;
    let mut n_steps = 0u64;
    // Transient: until stationary (or periodic), at least t_transient_min.
    loop {
        let out = solver.step()?;
        n_steps += 1;
        if n_steps.is_multiple_of(4096) && ctx.started.elapsed().as_secs_f64() > s.wall_budget_s {
            ctx.stats += *solver.stats();
            r.error = Some(
                ClassifyError::WallBudgetInTransient {
                    budget_s: s.wall_budget_s,
                    t: solver.t(),
                }
                .into(),
            );
            r.t_transient = solver.t();
            return Ok(());
        }
        if let Some(c) = ev.check(&solver) {
            sec.push(c.t, &c.y);
            if c.t >= s.t_transient_min {
                if let Some(p) = sec.period(s.max_long_period, s.section_tol) {
                    ctx.stats += *solver.stats();
                    return periodic(&model, &cfg, s, ctx, r, &sec, p, c.t, c.y, g);
                }
                if sec.stationary(s.window_crossings, s.z) {
                    break;
                }
            }
        }
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    r.t_transient = solver.t();
    ctx.stats += *solver.stats();
    if sec.count == 0 {
        return Err(ClassifyError::NoCrossing { t: solver.t() });
    }

    // Lyapunov phase, with the section still watched. Measurement starts, and blocks end,
    // at section crossings (the first after `block_s` has elapsed), so that block means of
    // a regular orbit are taken over whole cycles.
    let t0 = solver.t();
    let fresh = Rodas::new(&model, cfg.clone(), t0, *solver.y())?;
    let mut tr = Tracker::new(fresh, s.k, 0.0, f64::INFINITY)?;
    let t_stop = t0 + s.tangent_transient + s.lyap_max_s;
    tr.set_stop_time(t_stop)?;
    let mut ev = EventDetector::new(g, Direction::Rising);
    ev.prime(tr.solver());
    let mut block_t0 = f64::NAN;
    loop {
        let out = tr.step()?;
        n_steps += 1;
        let t_now = tr.solver().t();
        let mut closed = false;
        if let Some(c) = ev.check(tr.solver()) {
            sec.push(c.t, &c.y);
            if let Some(p) = sec.period(s.max_long_period, s.section_tol) {
                ctx.stats += *tr.solver().stats();
                r.t_transient = c.t;
                return periodic(&model, &cfg, s, ctx, r, &sec, p, c.t, c.y, g);
            }
            if !tr.is_measuring() {
                if t_now >= t0 + s.tangent_transient {
                    tr.start_measuring();
                    block_t0 = t_now;
                }
            } else if t_now - block_t0 >= s.block_s {
                tr.close_block();
                block_t0 = t_now;
                closed = true;
            }
        }
        // Without crossings (should not happen here) blocks still end, on time alone.
        if tr.is_measuring() && t_now - block_t0 >= 10.0 * s.block_s {
            tr.close_block();
            block_t0 = t_now;
            closed = true;
        }
        let wall_hit =
            n_steps.is_multiple_of(4096) && ctx.started.elapsed().as_secs_f64() > s.wall_budget_s;
        let done = out == StepOutcome::ReachedStop;
        if closed || done || wall_hit {
            let est = tr.estimate_at_blocks(s.n_batches);
            let decided = if est.t_measured >= s.lyap_min_s * (1.0 - 1e-9) {
                decide(&est.exponents, &est.stderr, s)
            } else {
                None
            };
            if decided.is_some() || done || wall_hit {
                ctx.stats += est.stats;
                r.exponents = est.exponents;
                r.stderr = est.stderr;
                r.t_measured = est.t_measured;
                r.liouville_mismatch = est.liouville_mismatch;
                r.section_points = Some(sec.count);
                r.class = decided.unwrap_or(Class::Undecided);
                if wall_hit && decided.is_none() {
                    r.error = Some(
                        ClassifyError::WallBudgetMeasuring {
                            budget_s: s.wall_budget_s,
                            t_measured: est.t_measured,
                        }
                        .into(),
                    );
                }
                return Ok(());
            }
        }
    }
}

/// The decision rules of the module docs; `None` while the evidence does not settle.
pub fn decide(ex: &[f64], se: &[f64], s: &ClassifierSettings) -> Option<Class> {
    let (l1, s1) = (ex[0], se[0]);
    if !s1.is_finite() {
        return None;
    }
    if l1 - s.z * s1 >= s.marginal_max {
        return Some(Class::Chaotic);
    }
    if l1 - s.z * s1 > s.zero_tol && l1 + s.z * s1 < s.marginal_max {
        return Some(Class::MarginallyChaotic);
    }
    if l1.abs() + s.z * s1 < s.zero_tol && ex.len() >= 2 && se[1].is_finite() {
        let (l2, s2) = (ex[1], se[1]);
        if l2.abs() + s.z * s2 < s.zero_tol {
            return Some(Class::QuasiPeriodic);
        }
        if l2 + s.z * s2 < -s.zero_tol {
            return Some(Class::LongPeriodic);
        }
    }
    None
}

#[allow(clippy::too_many_arguments)]
fn periodic<G: Fn(&[f64; 4]) -> f64 + Copy>(
    model: &TapeModel,
    cfg: &Config,
    s: &ClassifierSettings,
    ctx: &mut Ctx,
    r: &mut PointResult,
    sec: &Section,
    p: usize,
    t: f64,
    y: [f64; 4],
    g: G,
) -> Result<(), ClassifyError> {
    let n = sec.times.len();
    let period_est = sec.times[n - 1] - sec.times[n - 1 - p];
    let fl = floquet(
        model,
        cfg,
        t,
        y,
        g,
        Direction::Rising,
        p,
        4.0 * period_est + 1.0,
    )?;
    ctx.stats += fl.stats;
    r.t_transient = t;
    r.period = Some(fl.period);
    r.section_points = Some(sec.distinct(p, s.section_tol));
    r.t_measured = fl.period;
    r.stderr = vec![0.0; fl.exponents.len()];
    // The trivial multiplier (flow direction) is ≈ 1; every other must be inside the unit
    // circle for a stable cycle. An unstable "cycle" would mean the section test was fooled.
    let nontrivial_max = {
        let mut e = fl.exponents.clone();
        let i0 = e
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, _)| i)
            .unwrap_or(0);
        e.remove(i0);
        e.into_iter().fold(f64::NEG_INFINITY, f64::max)
    };
    r.exponents = fl.exponents;
    if nontrivial_max >= s.zero_tol {
        r.class = Class::Undecided;
        r.error = Some(
            ClassifyError::UnstableCycle {
                period: p,
                exponent: nontrivial_max,
            }
            .into(),
        );
        return Ok(());
    }
    r.class = if p <= s.max_period {
        Class::Periodic
    } else {
        Class::LongPeriodic
    };
    Ok(())
}
