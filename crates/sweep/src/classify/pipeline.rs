//! One start's run through the stages: [`settle`] (stages 1–2, until the run rests at the
//! fixed point or its transient is over) and [`decide`] (stages 3–7 where it settled), with
//! what each verdict writes into the point's record.

use peel_model::Stability;

use super::certify::{self, Certified, Seeding};
use super::ctx::Ctx;
use super::exponents::{self, Measured, Watch};
use super::stability;
use super::transient::{self, Reached};
use super::verdict::{
    birkhoff_indication, contradictions, spectrum_indication, zero_one_indication,
};
use crate::record::{
    ClassifierSettings, ExponentKind, Indication, IndicatorEvidence, PointResult, RecheckEvidence,
    StartKind,
};
use crate::{Class, ClassifyError};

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
pub(super) enum Settled {
    FixedPoint { t: f64 },
    Reached(Box<Reached>),
}

/// Stages 1–2 from `y0`. Stage 1 (the return to a stable fixed point, judged against its
/// eigenvalues) applies to the perturbed fixed point only; every other start goes straight
/// to the transient, which still notices an arrival at the fixed point.
pub(super) fn settle(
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
pub(super) fn decide(
    ctx: &mut Ctx<'_>,
    st: &Stability,
    settled: &Settled,
    r: &mut PointResult,
) -> Result<(), ClassifyError> {
    let reached = match settled {
        Settled::FixedPoint { t } => {
            fixed_point(r, st, *t);
            return Ok(());
        }
        Settled::Reached(reached) => reached,
    };
    r.t_transient = reached.t;
    r.section_points = Some(reached.section.count);
    if let Some(c) = &reached.certified {
        cycle(r, c);
        return Ok(());
    }
    if let Some(c) = certify::run(ctx, &reached.section, reached.t)? {
        cycle(r, &c);
        return Ok(());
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
    if let Some((_, t, _)) = m.period {
        if let Some(c) = certify::run(ctx, &m.section, t)? {
            cycle(r, &c);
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
    if class == Class::LongPeriodic && against == ["the 0–1 test"] {
        let t = reached.t + m.evidence.looks.last().map_or(0.0, |l| l.t);
        if let Some(c) = certify::run_seeded(ctx, &m.section, t, Seeding::Scattered)? {
            ctx.ev.say(describe_indicators(ctx, &m, &[]));
            ctx.ev.say(
                "The 0–1 test's K reads the section's scatter about this stable cycle, not \
                 chaos: its points repeat in the median only (a slow passage whose exit the \
                 integrator's error sets, docs/long-cycle.md)."
                    .to_string(),
            );
            cycle(r, &c);
            return Ok(());
        }
    }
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
         {} batches){}: {class}.",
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
        m.evidence.n_batches,
        match (
            m.evidence.torus_certificate,
            l.and_then(|l| l.birkhoff_digits)
        ) {
            (true, Some(d)) => format!(
                ", with the Birkhoff averages of {} section points per half converged to {d:.1} \
                 digits (the torus certificate)",
                l.and_then(|l| l.birkhoff_n).unwrap_or(0)
            ),
            _ => String::new(),
        }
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
    if let Some(b) = &m.birkhoff {
        let la = m
            .evidence
            .looks
            .last()
            .and_then(|l| l.exponents.first().copied());
        let i = birkhoff_indication(b, la, s);
        ind.push(("the Birkhoff averages", i));
        ctx.ev.birkhoff = Some(IndicatorEvidence {
            value: b.clone(),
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
        "Second indicators: 0–1 test K = {} ({}), broadband fraction of F {} ({}), Birkhoff \
         digits {} ({}){}.",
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
        m.birkhoff.as_ref().map_or("—".into(), |b| format!(
            "{:.1} at N = {}, {:.1} at N/2{}",
            b.min_digits,
            b.n,
            b.min_digits_half,
            b.rotation
                .zip(b.rotation_digits)
                .map_or(String::new(), |(r, d)| format!(
                    "; rotation number {r:.12} to {d:.1} digits"
                ))
        )),
        ctx.ev
            .birkhoff
            .as_ref()
            .map_or("—".into(), |b| word(b.indicates)),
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

fn cycle(r: &mut PointResult, c: &Certified) {
    r.class = c.class;
    r.period = Some(c.period);
    r.section_points = Some(c.distinct.max(1));
    r.t_measured = c.period;
    r.stderr = vec![0.0; c.exponents.len()];
    r.exponent_kinds = c
        .exponents
        .iter()
        .enumerate()
        .map(|(i, &(_, resolved))| match (i, resolved) {
            (0, _) => ExponentKind::ExactZero,
            (_, true) => ExponentKind::Floquet,
            (_, false) => ExponentKind::UpperBound,
        })
        .collect();
    r.exponents = c.exponents.iter().map(|e| e.0).collect();
    r.liouville_mismatch = c.liouville_mismatch;
}
