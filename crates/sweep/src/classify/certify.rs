//! Stage 4, a cycle, solved for: the section's near-repeats seed Newton's method on the
//! Poincaré map (`peel_lyapunov::shoot`, multiple shooting across the crossings), and a cycle
//! is accepted on its certificate, not on a repeat of the trajectory:
//!
//! 1. the residual converged (`shoot_tol`, scaled) at `rtol · shoot_rtol_factor`, every
//!    non-trivial multiplier of the Poincaré map below 1 in modulus;
//! 2. solved again from the converged points at `rtol · shoot_rtol_factor²`: the same number
//!    of crossings, the period within `shoot_period_rel`, the multipliers' moduli within
//!    `δ ≤ floquet_error_max` of the first, and stable by that margin: leading `< 1 − δ`.
//!    The full monodromy's trivial multiplier is recorded, not required near 1: where the
//!    orbit passes close to `v = 0` a segment's tangent run ends off its located crossing
//!    (the passage amplifies the step's errors) and the trivial multiplier measures that,
//!    not the Poincaré multipliers' error (at (1e-2, 1e-4, 4) it is 0.1 from 1 while the
//!    leading multiplier agrees to 3e-5 across tolerances);
//! 3. the trajectory does not recede from it: over its last two periods the median distance
//!    of its section points to the cycle (`approach` says why not the largest) stays within
//!    the seed tolerance and does not grow beyond twice the older one (plus a tenth of the
//!    tolerance, the trajectory's own noise at its tolerance); the leading multiplier
//!    predicts the shrink, recorded beside.
//!
//! Seeds ([`Seeding`]): near-repeats of the section in the largest distance within
//! `shoot_seed_tol`; and, only where the exponents say `long_periodic` and the 0–1 test alone
//! calls it chaos, repeats in the median within `shoot_scatter_tol`. The second is for a
//! cycle with a slow passage through a Hopf bifurcation, whose exit, and so the section
//! points after it, the integrator's error sets (docs/long-cycle.md): the NDF's section
//! there scatters about the cycle by up to 1e-1 while Rodas4's repeats its own errors.
//!
//! How it could be wrong: a cycle of the computed map that the exact flow does not have
//! (ruled out to the extent that two tolerances agree), or a cycle the trajectory passes
//! near without being in its basin (the distance test sees only two periods). Class
//! `periodic` for at most `max_period` crossings, else `long_periodic`.

use peel_lyapunov::{shoot, CoordinateSection, Cycle, ShootingSettings};
use peel_solver::events::Direction;

use super::ctx::Ctx;
use super::section::Section;
use super::spiral::Spiral;
use crate::record::{CycleCertificate, PeriodEvidence};
use crate::{Class, ClassifyError};

/// A certified cycle.
#[derive(Debug, Clone)]
pub(super) struct Certified {
    pub class: Class,
    pub period: f64,
    /// The Floquet exponents from the Poincaré multipliers (`Cycle::exponents`), each with
    /// whether it is resolved, and the Liouville check of the full monodromy.
    pub exponents: Vec<(f64, bool)>,
    pub liouville_mismatch: Option<f64>,
    pub distinct: usize,
}

/// Where Newton's method is seeded from, and how close the trajectory must stay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Seeding {
    /// Near-repeats in the largest distance within `shoot_seed_tol`, shortest lags first.
    Repeats,
    /// Repeats in the median within `shoot_scatter_tol`, shortest lags first, seeded from the
    /// best-closing stretch of the section: only where the exponents say `long_periodic` and
    /// the 0–1 test alone disagrees (docs/long-cycle.md).
    Scattered,
}

/// What one attempt, or one run over the candidates, gave.
pub(super) enum Outcome {
    Certified(Certified),
    /// A certified stable cycle that the trajectory is still far from, to be followed.
    Far(Box<Spiral>),
    Nothing,
}

/// Newton's method from the near-repeats of `section` (at most `shoot_candidates` of them);
/// the first certified cycle, if any. `t` is the trajectory's time.
pub(super) fn run(
    ctx: &mut Ctx<'_>,
    section: &Section,
    t: f64,
) -> Result<Option<Certified>, ClassifyError> {
    run_seeded(ctx, section, t, Seeding::Repeats)
}

pub(super) fn run_seeded(
    ctx: &mut Ctx<'_>,
    section: &Section,
    t: f64,
    seeding: Seeding,
) -> Result<Option<Certified>, ClassifyError> {
    Ok(match run_following(ctx, section, t, seeding)? {
        Outcome::Certified(c) => Some(c),
        Outcome::Far(_) | Outcome::Nothing => None,
    })
}

/// [`run_seeded`], which also returns a stable cycle the trajectory is still far from (the
/// first such), for the caller to follow (`spiral`).
pub(super) fn run_following(
    ctx: &mut Ctx<'_>,
    section: &Section,
    t: f64,
    seeding: Seeding,
) -> Result<Outcome, ClassifyError> {
    let s = ctx.s;
    let (candidates, tol) = match seeding {
        Seeding::Repeats => (
            section.near_repeats(s.max_long_period, s.shoot_seed_tol),
            s.shoot_seed_tol,
        ),
        Seeding::Scattered => (
            section.scattered_repeats(s.max_long_period, s.shoot_scatter_tol),
            s.shoot_scatter_tol,
        ),
    };
    // Each with whether it is a neighbour of a candidate that diverged (which has none).
    let mut queue: std::collections::VecDeque<(usize, f64, bool)> =
        candidates.into_iter().map(|(p, d)| (p, d, false)).collect();
    let mut tried: Vec<usize> = vec![];
    let mut far = None;
    while let Some((lag, d, neighbour)) = queue.pop_front() {
        if tried.len() >= s.shoot_candidates {
            break;
        }
        // A multiple of a lag already tried seeds the same cycle again.
        if tried.iter().any(|&q| lag.is_multiple_of(q)) {
            continue;
        }
        tried.push(lag);
        match attempt(ctx, section, (lag, d, tol), seeding, t)? {
            Attempt::Done(Outcome::Certified(c)) => return Ok(Outcome::Certified(c)),
            Attempt::Done(Outcome::Far(sp)) => far = far.or(Some(sp)),
            Attempt::Done(Outcome::Nothing) => {}
            Attempt::Diverged if !neighbour => {
                // Seeds one crossing off the cycle's count: where an orbit grazes the
                // section, whether a crossing is counted is set by the trajectory's error,
                // and a seed that drops or adds one has no cycle near it. The next lag up
                // and down are tried next, before the other candidates.
                for nb in [lag.saturating_sub(1), lag + 1] {
                    if nb == 0 || nb > s.max_long_period || tried.contains(&nb) {
                        continue;
                    }
                    let dist = match seeding {
                        Seeding::Repeats => section.repeat_distance(nb),
                        Seeding::Scattered => section.scattered_distance(nb, s.max_long_period),
                    };
                    if let Some(dn) = dist {
                        queue.push_front((nb, dn, true));
                    }
                }
            }
            Attempt::Diverged => {}
        }
    }
    Ok(far.map_or(Outcome::Nothing, Outcome::Far))
}

/// The section `v = V` upward and the residual's units: the section points' magnitudes.
fn geometry(ctx: &Ctx<'_>, section: &Section) -> (CoordinateSection, [f64; 4]) {
    let v = ctx.model.params().velocity;
    let [a, w, u] = section.scales();
    (
        CoordinateSection {
            index: 3,
            value: v,
            direction: Direction::Rising,
        },
        [a, w, u, v.abs().max(1.0)],
    )
}

/// Why a solve gave no stable cycle; `diverged` when Newton's residual did not converge.
struct Failed {
    why: String,
    diverged: bool,
}

impl Failed {
    fn diverged(why: String) -> Self {
        Failed {
            why,
            diverged: true,
        }
    }
    fn other(why: String) -> Self {
        Failed {
            why,
            diverged: false,
        }
    }
}

fn solve(
    ctx: &mut Ctx<'_>,
    factor: f64,
    seeds: &[[f64; 4]],
    durations: &[f64],
    sec: &CoordinateSection,
    scale: &[f64; 4],
) -> Result<Cycle<4>, Failed> {
    let s = ctx.s;
    let rtol = s.rtol * factor;
    let cfg = ctx
        .cfg
        .clone()
        .with_rtol(rtol)
        .with_atol(s.atol * factor)
        .with_tangent_tol(rtol, s.atol * factor);
    let settings = ShootingSettings {
        tol: s.shoot_tol,
        ..ShootingSettings::default()
    };
    let c = shoot(ctx.model, &cfg, sec, seeds, durations, scale, &settings)
        .map_err(|e| Failed::other(format!("Newton's method failed at rtol {rtol:.0e}: {e}")))?;
    ctx.stats += c.stats;
    if !c.converged {
        return Err(Failed::diverged(format!(
            "Newton's method did not converge at rtol {rtol:.0e} (residual {:.2e} after {} \
             iterations, wanted {:.0e})",
            c.residuals.last().copied().unwrap_or(f64::NAN),
            c.residuals.len() - 1,
            s.shoot_tol
        )));
    }
    if !c.is_stable(0.0) {
        return Err(Failed::other(format!(
            "the cycle of {} crossings is not stable as computed (leading multiplier {:.6})",
            c.crossings,
            c.leading_modulus(),
        )));
    }
    Ok(c)
}

/// The median distance to the cycle over each of the last two periods, older first, and
/// the largest over both. The median, because a crossing just after a passage close to
/// `v = 0` is ill-conditioned: there the trajectory at its tolerance and the cycle at a
/// tighter one differ by the amplified step errors (2e-2 scaled at (1e-2, 1e-4, 4), where
/// the other 33 crossings agree to 1e-6), a difference of the two integrations, not a sign
/// that the trajectory leaves the cycle.
fn approach(section: &Section, cycle: &Cycle<4>) -> (Vec<f64>, f64) {
    let p = cycle.crossings;
    let d = section.distances_to(&cycle.points, 2 * p);
    let largest = d.iter().copied().fold(0.0, f64::max);
    let median = |x: &[f64]| {
        let mut v = x.to_vec();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::INFINITY)
    };
    let n = d.len();
    if n < 2 * p {
        return (vec![median(&d)], largest);
    }
    (vec![median(&d[..n - p]), median(&d[n - p..])], largest)
}

/// Why the cycle `second`, solved again at the tighter tolerance, does not confirm `first`,
/// if it does not (module docs, item 2).
fn disagreement(
    first: &Cycle<4>,
    second: &Cycle<4>,
    s: &crate::ClassifierSettings,
) -> Option<String> {
    let change = second.multiplier_change(first);
    if second.crossings != first.crossings {
        Some(format!(
            "at the tighter tolerance the cycle has {} crossings, not {}",
            second.crossings, first.crossings
        ))
    } else if (second.period - first.period).abs() > s.shoot_period_rel * first.period {
        Some(format!(
            "the periods at the two tolerances differ by {:.1e} relative",
            (second.period / first.period - 1.0).abs()
        ))
    } else if change > s.floquet_error_max {
        Some(format!(
            "the multipliers at the two tolerances differ by {change:.1e}"
        ))
    } else if !second.is_stable(change) {
        Some(format!(
            "the leading multiplier {:.6} is within their change {change:.1e} of 1",
            second.leading_modulus()
        ))
    } else {
        None
    }
}

/// What one seed gave: an outcome, or Newton's method not converging from it at the first
/// tolerance.
enum Attempt {
    Done(Outcome),
    Diverged,
}

/// One seed `(lag, seed_distance, tol)`: `tol` bounds the trajectory's median distance.
fn attempt(
    ctx: &mut Ctx<'_>,
    section: &Section,
    (lag, seed_distance, tol): (usize, f64, f64),
    seeding: Seeding,
    t: f64,
) -> Result<Attempt, ClassifyError> {
    let s = ctx.s;
    let (sec, scale) = geometry(ctx, section);
    let (seeds, durations) = match seeding {
        Seeding::Repeats => section.last_period(lag, sec.value),
        Seeding::Scattered => section.closest_period(lag, sec.value),
    };
    let first = match solve(ctx, s.shoot_rtol_factor, &seeds, &durations, &sec, &scale) {
        Ok(c) => c,
        Err(Failed { why, diverged }) => {
            ctx.ev.say(format!(
                "At t = {t:.1} s the section nearly repeats every {lag} crossings (scaled \
                 distance {seed_distance:.1e}), but {why}."
            ));
            return Ok(if diverged {
                Attempt::Diverged
            } else {
                Attempt::Done(Outcome::Nothing)
            });
        }
    };
    let f2 = s.shoot_rtol_factor * s.shoot_rtol_factor;
    let confirm = solve(ctx, f2, &first.points, &first.durations, &sec, &scale);
    let why_not = match &confirm {
        Err(f) => Some(f.why.clone()),
        Ok(c) => disagreement(&first, c, s),
    };
    let Ok(second) = confirm else {
        ctx.ev.say(format!(
            "At t = {t:.1} s a cycle of {} crossings was found, but {}.",
            first.crossings,
            why_not.unwrap_or_default()
        ));
        return Ok(Attempt::Done(Outcome::Nothing));
    };
    let (dist, largest) = approach(section, &second);
    let predicted = dist[0] * second.leading_modulus();
    let last = *dist.last().unwrap_or(&f64::INFINITY);
    let growing = dist.len() == 2 && last > 2.0 * dist[0] + 0.1 * tol;
    // Still far but not receding: the slow spiral of a cycle whose leading multiplier is
    // close to the unit circle, followed by the caller (`spiral`) where the stage can.
    let follow = why_not.is_none() && last > tol && !growing && s.spiral_shrink > 1.0;
    let d: Vec<String> = dist.iter().map(|d| format!("{d:.1e}")).collect();
    let why_not = why_not.or_else(|| {
        (last > tol || growing).then(|| {
            format!(
                "the trajectory is {} (median distances {}, largest {largest:.1e})",
                if follow {
                    "still far from it"
                } else {
                    "not approaching it"
                },
                d.join(", ")
            )
        })
    });
    let nd = distinct(&second.points, &scale, 1e3 * s.shoot_tol);
    record(
        ctx,
        (t, lag, seed_distance),
        (&first, &second, nd),
        (&dist, largest),
        predicted,
        &why_not,
    );
    let class = if second.crossings <= s.max_period {
        Class::Periodic
    } else {
        Class::LongPeriodic
    };
    let certified = Certified {
        class,
        distinct: nd,
        period: second.period,
        exponents: second.exponents(),
        liouville_mismatch: second.floquet.liouville.mismatch,
    };
    if why_not.is_none() {
        return Ok(Attempt::Done(Outcome::Certified(certified)));
    }
    let leading = second.multipliers.first().copied().unwrap_or((0.0, 0.0));
    let spiral = match (follow, ctx.ev.period.clone()) {
        (true, Some(ev)) => Spiral::new(
            certified,
            ev,
            (second.points.clone(), leading, second.period),
            section,
            t,
        ),
        _ => None,
    };
    Ok(Attempt::Done(
        spiral.map_or(Outcome::Nothing, |sp| Outcome::Far(Box::new(sp))),
    ))
}

/// Distinct points among `pts` at scaled tolerance `tol`.
fn distinct(pts: &[[f64; 4]], scale: &[f64; 4], tol: f64) -> usize {
    let mut reps: Vec<[f64; 4]> = vec![];
    for x in pts {
        if !reps
            .iter()
            .any(|r| (0..3).all(|c| (r[c] - x[c]).abs() <= tol * scale[c]))
        {
            reps.push(*x);
        }
    }
    reps.len()
}

/// Writes the attempt into the evidence: the seed `(t, lag, seed_distance)`, the cycle at the
/// two tolerances with its distinct section points, the approach, and the verdict.
fn record(
    ctx: &mut Ctx<'_>,
    (t, lag, seed_distance): (f64, usize, f64),
    (first, second, distinct): (&Cycle<4>, &Cycle<4>, usize),
    (dist, largest): (&[f64], f64),
    predicted: f64,
    why_not: &Option<String>,
) {
    let s = ctx.s;
    let fl = &second.floquet;
    ctx.ev.say(match why_not {
        None => format!(
            "At t = {t:.1} s the section nearly repeats every {lag} crossings (scaled distance \
             {seed_distance:.1e}); Newton's method converges to a cycle of {} crossings, \
             T = {:.7} s (residual {:.1e} at rtol {:.0e}, {:.1e} at {:.0e}; periods agree to \
             {:.1e}), leading multiplier {:.4}, trivial one {:.1e} from 1; the trajectory's \
             median distance to it {} (largest {largest:.1e}): a stable cycle.",
            second.crossings,
            second.period,
            first.residuals.last().copied().unwrap_or(f64::NAN),
            s.rtol * s.shoot_rtol_factor,
            second.residuals.last().copied().unwrap_or(f64::NAN),
            s.rtol * s.shoot_rtol_factor * s.shoot_rtol_factor,
            (second.period / first.period - 1.0).abs(),
            second.leading_modulus(),
            fl.floquet_error,
            dist.iter()
                .map(|d| format!("{d:.1e}"))
                .collect::<Vec<_>>()
                .join(" → ")
        ),
        Some(why) => format!(
            "At t = {t:.1} s a cycle of {} crossings was found from a near-repeat every {lag} \
             crossings, but it is not accepted: {why}.",
            first.crossings
        ),
    });
    ctx.ev.period = Some(PeriodEvidence {
        crossings: second.crossings,
        distinct,
        period: second.period,
        floquet_error: fl.floquet_error,
        trivial_alignment: fl.trivial_alignment,
        flow_mismatch: fl.flow_mismatch,
        max_nontrivial_modulus: fl.max_nontrivial_modulus(),
        resolution: fl.resolution,
        resolved: fl.resolved.clone(),
        liouville: fl.liouville.clone(),
        accepted: why_not.is_none(),
        rejected_because: why_not.clone(),
        certificate: Some(CycleCertificate {
            t,
            seed_lag: lag,
            seed_distance,
            rtol: s.rtol * s.shoot_rtol_factor,
            residuals: first.residuals.clone(),
            period: first.period,
            multipliers: second.multipliers.clone(),
            mismatch: first.mismatch,
            confirm_rtol: s.rtol * s.shoot_rtol_factor * s.shoot_rtol_factor,
            confirm_crossings: second.crossings,
            confirm_period: second.period,
            confirm_residual: second.residuals.last().copied().unwrap_or(f64::NAN),
            confirm_leading_modulus: second.leading_modulus(),
            approach: dist.to_vec(),
            approach_predicted: predicted,
            approach_largest: largest,
            spiral: None,
        }),
    });
}
