//! Classification of one (I, m, V) point as a pipeline of named stages, each recording its
//! evidence ([`Evidence`], the `evidence` object of a points.jsonl line, with the chain of
//! it in words):
//!
//! 1. **stability** (`stability`): where the fixed point is stable, does the perturbed start
//!    come back, judged against the eigenvalues' decay rate → `fixed_point`.
//! 2. **transient** (`transient`, `windows`): until the window statistics (envelopes and
//!    levels of `α`, `F` and the section) pass a trend test over several windows long against
//!    the slowest time scale.
//! 3. **section and period** (`section`): the Poincaré section `v = V` upward; a period of
//!    `p ≤ max_long_period` crossings goes to
//! 4. **Floquet** (`periodic`): the trivial multiplier at 1 within its error, the others below
//!    `1 − error`, Abel's identity → `periodic` (`p ≤ max_period`) or `long_periodic`.
//! 5. **exponents** (`exponents`): QR with the exact zero, a sequential test at a few horizons
//!    with honest error bars (`verdict`) → `chaotic`, `marginally_chaotic`, `quasi_periodic`,
//!    `long_periodic`; the attractor watched all along (a change restarts the measurement).
//! 6. **second indicators**: the 0–1 test on the section series and the power spectrum of `F`
//!    must not contradict the exponents.
//! 7. **tolerance re-check**: a non-periodic verdict is measured again with every tolerance
//!    divided by `recheck_factor`; a different class there makes the point `undecided`.
//!
//! Every decision depends on simulated quantities only, so a point's result is the same on
//! any machine and thread count; the wall-time budget is a safety net whose hit is reported
//! as `undecided` with the reason.

pub mod attractors;
mod evidence;
mod exponents;
mod multistart;
mod periodic;
mod section;
mod settings;
mod stability;
mod starts;
mod student_t;
mod transient;
mod verdict;
mod windows;

use std::time::Instant;

use peel_lyapunov::Floquet;
use peel_model::{Params, Stability, TapeModel};
use peel_solver::{RodasConfig, Stats};

pub use attractors::{Fingerprint, Placed, Survey};
pub use evidence::{
    Evidence, ExponentEvidence, Indication, IndicatorEvidence, Look, PeriodEvidence,
    RecheckEvidence, StabilityEvidence, TransientEvidence,
};
pub use settings::ClassifierSettings;
pub use starts::StartKind;

pub use student_t::critical_value;
pub use verdict::exponents_class;
pub use windows::{Trend, WindowStats, STAT_NAMES};

use crate::{Class, ClassifyError, ExponentKind, PointResult};
use exponents::{Measured, Watch};
use section::Section;
use transient::Reached;
use verdict::{contradictions, spectrum_indication, zero_one_indication};

/// What the stages share: the model and settings, the work done, the evidence, the budget.
pub(crate) struct Ctx<'m> {
    model: &'m TapeModel,
    s: &'m ClassifierSettings,
    cfg: RodasConfig,
    started: Instant,
    stats: Stats,
    ev: Evidence,
    steps: u64,
}

impl Ctx<'_> {
    /// Count a step; past the wall budget, stop (checked every 4096 steps).
    fn tick_budget(&mut self) -> Result<(), ClassifyError> {
        self.steps += 1;
        if self.steps.is_multiple_of(4096)
            && self.started.elapsed().as_secs_f64() > self.s.wall_budget_s
        {
            return Err(ClassifyError::WallBudget {
                budget_s: self.s.wall_budget_s,
            });
        }
        Ok(())
    }
}

/// Classify one point from the settings' starts. Never panics on a bad integration: the
/// error is recorded.
pub fn classify(params: &Params, settings: &ClassifierSettings) -> PointResult {
    classify_seeded(params, settings, None)
}

/// Classify one point with `seed` (a continuation's neighbour's final state), if given, as
/// the first start, before the settings' starts.
pub fn classify_seeded(
    params: &Params,
    settings: &ClassifierSettings,
    seed: Option<[f64; 4]>,
) -> PointResult {
    let started = Instant::now();
    let mut r = PointResult::empty(params, settings);
    let mut stats = Stats::default();
    let mut evidence = Evidence::default();
    if let Err(e) = run(
        params,
        settings,
        seed,
        &mut r,
        started,
        &mut stats,
        &mut evidence,
    ) {
        let e = e.at_rest(params.velocity);
        r.class = if matches!(e, ClassifyError::WallBudget { .. }) {
            Class::Undecided
        } else {
            Class::Failed
        };
        evidence.say(format!("Stopped: {e}."));
        r.error = Some(e.into());
    }
    r.stats = stats;
    r.evidence = evidence;
    r.wall_s = started.elapsed().as_secs_f64();
    r
}

fn run(
    params: &Params,
    s: &ClassifierSettings,
    seed: Option<[f64; 4]>,
    r: &mut PointResult,
    started: Instant,
    stats: &mut Stats,
    evidence: &mut Evidence,
) -> Result<(), ClassifyError> {
    if let Some(message) = s.invalid() {
        return Err(ClassifyError::Settings { message });
    }
    let model = TapeModel::new(*params)?;
    let st = model.stability()?;
    let mut ctx = Ctx {
        model: &model,
        s,
        cfg: s.solver_config(),
        started,
        stats: Stats::default(),
        ev: Evidence::default(),
        steps: 0,
    };
    let result = multistart::run(&mut ctx, &st, seed, r);
    *stats = ctx.stats;
    *evidence = std::mem::take(&mut ctx.ev);
    result
}

/// The period of the fixed point's slowest oscillation (its eigenvalue with the smallest
/// nonzero imaginary part), if it has one.
fn slowest_period(st: &Stability) -> Option<f64> {
    st.eigenvalues
        .iter()
        .map(|e| e.im.abs())
        .filter(|&w| w > 0.0)
        .fold(None, |m: Option<f64>, w| Some(m.map_or(w, |m| m.min(w))))
        .map(|w| 2.0 * std::f64::consts::PI / w)
}

/// Where a start's run settled: at the fixed point, or on an attractor whose transient is over.
enum Settled {
    FixedPoint { t: f64 },
    Reached(Box<Reached>),
}

/// Stages 1–2 from `y0`. Stage 1 (the return to a stable fixed point, judged against its
/// eigenvalues) applies to the perturbed fixed point only; every other start goes straight
/// to the transient, which still notices an arrival at the fixed point.
fn settle(
    ctx: &mut Ctx<'_>,
    st: &Stability,
    kind: StartKind,
    y0: [f64; 4],
) -> Result<Settled, ClassifyError> {
    let s = ctx.s;
    let (t, y) = if st.stable && kind == StartKind::FixedPoint {
        match stability::run(ctx, st, y0)? {
            stability::Outcome::FixedPoint { t } => return Ok(Settled::FixedPoint { t }),
            stability::Outcome::Elsewhere { t, y } => (t, y),
        }
    } else {
        ctx.ev.say(if st.stable {
            format!(
                "The fixed point is stable (max Re λ = {:.4} 1/s); start `{}` at v = {:.4e} m/s, F = {:.2} N.",
                st.max_real_part(),
                kind.as_str(),
                y0[3],
                ctx.model.pull_force(y0[2])
            )
        } else {
            format!(
                "The fixed point is unstable (max Re λ = {:.4} 1/s); start `{}` at v = {:.4e} m/s, F = {:.2} N.",
                st.max_real_part(),
                kind.as_str(),
                y0[3],
                ctx.model.pull_force(y0[2])
            )
        });
        (0.0, y0)
    };
    let fp = st.fixed_point;
    let (atol, tol) = (s.atol, s.fixed_point_tol);
    let back = move |y: &[f64; 4]| stability::distance(y, &fp, atol) < tol;
    let watch_fp: Option<transient::AtFixedPoint<'_>> = st.stable.then_some(&back);
    let reached = transient::run(ctx, t, y, slowest_period(st), watch_fp)?;
    Ok(match reached.at_fixed_point {
        Some(t) => Settled::FixedPoint { t },
        None => Settled::Reached(Box::new(reached)),
    })
}

/// Stages 3–7 where the run settled.
fn decide(
    ctx: &mut Ctx<'_>,
    st: &Stability,
    settled: &Settled,
    r: &mut PointResult,
) -> Result<(), ClassifyError> {
    let s = ctx.s;
    let reached = match settled {
        Settled::FixedPoint { t } => {
            fixed_point(r, st, *t);
            return Ok(());
        }
        Settled::Reached(reached) => reached,
    };
    r.t_transient = reached.t;
    r.section_points = Some(reached.section.count);
    if reached.stationary_from.is_some() {
        if let Some(p) = reached.section.period(s.max_long_period, s.section_tol) {
            let (class, fl) = periodic::run(ctx, &reached.section, p, reached.t, reached.y)?;
            if let Some(c) = class {
                cycle(r, c, &fl, &reached.section, p, s.section_tol);
                return Ok(());
            }
            return measure(ctx, reached, r, false);
        }
    }
    measure(ctx, reached, r, true)
}

/// Stages 5–7 from where the transient ended.
fn measure(
    ctx: &mut Ctx<'_>,
    reached: &Reached,
    r: &mut PointResult,
    periods: bool,
) -> Result<(), ClassifyError> {
    let model = ctx.model;
    let watch = Watch {
        indicators: true,
        periods,
    };
    let mut s = ctx.s.clone();
    let mut m = exponents::run(ctx, model, reached, &s, &ctx.cfg.clone(), watch)?;
    for _ in 0..ctx.s.max_escalations {
        if !m.defect_exceeded || ctx.s.recheck_factor <= 1.0 {
            break;
        }
        s = s.tightened();
        ctx.ev.say(format!(
            "{}; measured again at rtol {:.0e}, tangent tolerance {:.0e}.",
            m.why_not.as_deref().unwrap_or("the defect is too large"),
            s.rtol,
            s.tangent_tol
        ));
        m = exponents::run(ctx, model, reached, &s, &s.solver_config(), watch)?;
    }
    r.measured_rtol = Some(s.rtol);
    if let Some(tr) = ctx.ev.transient.as_mut() {
        tr.restarts = m.restarts.clone();
    }
    if let Some((p, t, y)) = m.period {
        let (class, fl) = periodic::run(ctx, &m.section, p, t, y)?;
        if let Some(c) = class {
            cycle(r, c, &fl, &m.section, p, s.section_tol);
            return Ok(());
        }
        // Rejected: measure the exponents without watching for periods.
        return measure(ctx, reached, r, false);
    }
    record_exponents(ctx, r, &m);
    let indications = record_indicators(ctx, &m);
    let Some(class) = m.class else {
        ctx.ev.say(format!(
            "Exponents: undecided ({}).",
            m.why_not.as_deref().unwrap_or("no decision")
        ));
        ctx.ev.say(describe_indicators(ctx, &m, &[]));
        r.class = Class::Undecided;
        return Ok(());
    };
    ctx.ev.say(describe_look(&m, class));
    let against = contradictions(class, &indications);
    ctx.ev.say(describe_indicators(ctx, &m, &against));
    r.class = match against.is_empty() {
        false => Class::Undecided,
        true if s.recheck_factor > 0.0 => recheck(ctx, reached, &s, class)?,
        true => class,
    };
    Ok(())
}

fn describe_look(m: &Measured, class: Class) -> String {
    let l = m.evidence.looks.last();
    format!(
        "Exponents (the zero exact): λ = {} at {:.0} s of measurement (z = {:.2} for {} looks, \
         {} batches): {class}.",
        l.map_or(String::new(), |l| l
            .exponents
            .iter()
            .zip(&l.bounds)
            .map(|(e, b)| format!("{e:.4} ± {b:.4}"))
            .collect::<Vec<_>>()
            .join(", ")),
        l.map_or(0.0, |l| l.t),
        m.evidence.z,
        m.evidence.looks_planned,
        m.evidence.n_batches
    )
}

/// Stage 6: the second indicators' evidence, recorded whatever the exponents said.
fn record_indicators(ctx: &mut Ctx<'_>, m: &Measured) -> Vec<(&'static str, Indication)> {
    let s = ctx.s;
    let mut ind = vec![];
    if let Some(z) = &m.zero_one {
        let i = zero_one_indication(z, s);
        ind.push(("the 0–1 test", i));
        ctx.ev.zero_one = Some(IndicatorEvidence {
            value: z.clone(),
            indicates: i,
        });
    }
    if let Some(p) = &m.psd {
        let i = spectrum_indication(p, s);
        ind.push(("the spectrum of F", i));
        ctx.ev.spectrum = Some(IndicatorEvidence {
            value: p.clone(),
            indicates: i,
        });
    }
    ind
}

/// The indicators in words, with those that contradict the exponents.
fn describe_indicators(ctx: &Ctx<'_>, m: &Measured, against: &[&str]) -> String {
    let word = |i: Indication| format!("{i:?}").to_lowercase();
    format!(
        "Second indicators: 0–1 test K = {} ({}), broadband fraction of F {} ({}){}.",
        m.zero_one.as_ref().map_or("—".into(), |z| format!(
            "{:.3} (IQR {:.3}, {} points{})",
            z.k,
            z.k_iqr,
            z.n,
            z.period.map_or(String::new(), |p| format!(
                "; the series repeats every {p} crossings, against the test's window of {}",
                z.n / 10
            ))
        )),
        ctx.ev
            .zero_one
            .as_ref()
            .map_or("—".into(), |z| word(z.indicates)),
        m.psd
            .as_ref()
            .map_or("—".into(), |p| format!("{:.2e}", p.broadband_fraction)),
        ctx.ev
            .spectrum
            .as_ref()
            .map_or("—".into(), |p| word(p.indicates)),
        if against.is_empty() {
            String::new()
        } else {
            format!(
                "; {} contradict{} the exponents: undecided",
                against.join(" and "),
                if against.len() == 1 { "s" } else { "" }
            )
        }
    )
}

/// Stage 7: the same measurement at tighter tolerances; the class if it agrees.
fn recheck(
    ctx: &mut Ctx<'_>,
    reached: &Reached,
    measured_with: &ClassifierSettings,
    class: Class,
) -> Result<Class, ClassifyError> {
    let tight = measured_with.tightened();
    let cfg = tight.solver_config();
    let model = ctx.model;
    let watch = Watch {
        indicators: false,
        periods: false,
    };
    let m = exponents::run(ctx, model, reached, &tight, &cfg, watch)?;
    let agrees = m.class == Some(class);
    ctx.ev.say(format!(
        "Re-check at rtol {:.0e}, tangent tolerance {:.0e}: {}{}.",
        tight.rtol,
        tight.tangent_tol,
        m.class.map_or("undecided".into(), |c| c.to_string()),
        if agrees {
            ", the same class"
        } else {
            ": a different class, so undecided"
        }
    ));
    ctx.ev.recheck = Some(RecheckEvidence {
        rtol: tight.rtol,
        tangent_tol: tight.tangent_tol,
        class: m.class,
        look: m.evidence.looks.last().cloned(),
        agrees,
    });
    Ok(if agrees { class } else { Class::Undecided })
}

/// The exponents of the last look, the exact zero in its place, into the result.
fn record_exponents(ctx: &mut Ctx<'_>, r: &mut PointResult, m: &Measured) {
    if let Some(l) = m.evidence.looks.last() {
        let se: Vec<f64> = l
            .stderr_section
            .iter()
            .zip(&l.stderr_time)
            .map(|(a, b)| b.map_or(*a, |b| a.max(b)))
            .collect();
        let at = l.exponents.iter().take_while(|&&e| e > 0.0).count();
        let mut ex = l.exponents.clone();
        let mut err = se;
        let mut kinds = vec![ExponentKind::Measured; ex.len()];
        ex.insert(at, 0.0);
        err.insert(at, 0.0);
        kinds.insert(at, ExponentKind::ExactZero);
        r.exponents = ex;
        r.stderr = err;
        r.exponent_kinds = kinds;
        r.t_measured = l.t;
    }
    if let Some(sp) = &m.spectrum {
        r.liouville_mismatch = sp.liouville_mismatch;
        r.flow_tangent_defect = sp.flow_defect;
    }
    ctx.ev.exponents = Some(m.evidence.clone());
}

fn fixed_point(r: &mut PointResult, st: &Stability, t: f64) {
    let mut re: Vec<f64> = st.eigenvalues.iter().map(|e| e.re).collect();
    re.sort_by(|a, b| b.total_cmp(a));
    r.class = Class::FixedPoint;
    r.stderr = vec![0.0; re.len()];
    r.exponent_kinds = vec![ExponentKind::Eigenvalue; re.len()];
    r.exponents = re;
    r.t_transient = t;
}

fn cycle(r: &mut PointResult, class: Class, fl: &Floquet, section: &Section, p: usize, tol: f64) {
    r.class = class;
    r.period = Some(fl.period);
    r.section_points = Some(section.distinct(p, tol).max(1));
    r.t_measured = fl.period;
    r.stderr = vec![0.0; fl.exponents.len()];
    r.exponent_kinds = (0..fl.exponents.len())
        .map(|i| {
            if i == fl.trivial {
                ExponentKind::ExactZero
            } else if fl.resolved[i] {
                ExponentKind::Floquet
            } else {
                ExponentKind::UpperBound
            }
        })
        .collect();
    r.exponents = fl.exponents.clone();
    r.liouville_mismatch = fl.liouville.mismatch;
}
