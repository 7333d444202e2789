//! Stage 4, a cycle: the section recurs with period `p`; the Floquet analysis over `p`
//! crossings decides whether it is a stable cycle as computed.
//!
//! Accepted when the trivial multiplier's eigenvector lies along the flow (`|cos| ≥ 0.99`),
//! its Floquet error `ε = |μ_trivial − 1|` is at most `floquet_error_max`, every other
//! multiplier is below `1 − ε` in modulus, and Abel's identity holds (see
//! `peel_lyapunov::Floquet`). The amplitude is known not to drift: the windows passed the
//! trend test before this stage runs. `periodic` for `p ≤ max_period`, else `long_periodic`.

use peel_lyapunov::{floquet, Floquet};
use peel_solver::events::Direction;

use super::ctx::Ctx;
use super::section::Section;
use crate::record::PeriodEvidence;
use crate::{Class, ClassifyError};

/// The reason a computed cycle is not accepted, if any.
fn rejection(fl: &Floquet, max_error: f64) -> Option<String> {
    if fl.trivial_alignment < 0.99 {
        Some(format!(
            "no multiplier's eigenvector lies along the flow (best |cos| {:.3})",
            fl.trivial_alignment
        ))
    } else if fl.floquet_error > max_error {
        Some(format!(
            "the trivial multiplier is {:.3e} from 1 (Floquet error above {max_error})",
            fl.floquet_error
        ))
    } else if !fl.is_stable_cycle() {
        Some(format!(
            "a non-trivial multiplier of modulus {:.6} is not below 1 − ε = {:.6}",
            fl.max_nontrivial_modulus(),
            1.0 - fl.floquet_error
        ))
    } else if !fl.liouville.consistent {
        Some("the multipliers contradict Abel's identity (Liouville)".into())
    } else {
        None
    }
}

/// The Floquet analysis of the cycle of `p` crossings from `(t, y)` (just after a crossing):
/// the class if accepted, with the analysis either way.
pub(super) fn run(
    ctx: &mut Ctx<'_>,
    section: &Section,
    p: usize,
    t: f64,
    y: [f64; 4],
) -> Result<(Option<Class>, Floquet), ClassifyError> {
    let s = ctx.s;
    let period_est = section.span_of_last(p);
    let v = ctx.model.params().velocity;
    let fl = floquet(
        ctx.model,
        &ctx.cfg,
        t,
        y,
        move |x: &[f64; 4]| x[3] - v,
        Direction::Rising,
        p,
        4.0 * period_est + 1.0,
    )?;
    ctx.stats += fl.stats;
    let why_not = rejection(&fl, s.floquet_error_max);
    let class = why_not.is_none().then_some(if p <= s.max_period {
        Class::Periodic
    } else {
        Class::LongPeriodic
    });
    let distinct = section.distinct(p, s.section_tol);
    match &why_not {
        None => ctx.ev.say(format!(
            "The section repeats every {p} crossings ({distinct} distinct points, T = {:.7} s); \
             Floquet: trivial multiplier {:.2e} from 1, the others at most {:.4} in modulus: \
             a stable cycle.",
            fl.period,
            fl.floquet_error,
            fl.max_nontrivial_modulus()
        )),
        Some(r) => ctx.ev.say(format!(
            "The section repeats every {p} crossings, but the cycle is not accepted: {r}."
        )),
    }
    ctx.ev.period = Some(PeriodEvidence {
        crossings: p,
        distinct,
        period: fl.period,
        floquet_error: fl.floquet_error,
        trivial_alignment: fl.trivial_alignment,
        flow_mismatch: fl.flow_mismatch,
        max_nontrivial_modulus: fl.max_nontrivial_modulus(),
        resolution: fl.resolution,
        resolved: fl.resolved.clone(),
        liouville: fl.liouville.clone(),
        accepted: why_not.is_none(),
        rejected_because: why_not,
    });
    Ok((class, fl))
}
