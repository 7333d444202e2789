//! Stage 2, the transient: integrate until the trajectory's window statistics stop drifting
//! (see `windows`), watching the Poincaré section `v = V` upward.
//!
//! Windows last at least `window_s`, at least `window_periods` periods of the fixed point's
//! slowest oscillation (its eigenvalue with the smallest nonzero imaginary part) and at least
//! `window_crossings` crossings, and end at a crossing. The transient ends when the last
//! `stationary_windows` windows pass the trend test, at the earliest after that many
//! windows; at `t_transient_max` the measurement starts anyway, marked not stationary.

use peel_solver::events::{Direction, EventDetector};
use peel_solver::{SolverError, StepOutcome, Stepper, TangentFlow, Task};

use super::certify::{self, Certified, Outcome, Seeding};
use super::ctx::Ctx;
use super::section::Section;
use super::spiral::{Judgement, Spiral};
use super::windows::Windows;
use crate::record::TransientEvidence;
use crate::ClassifyError;

/// Where the transient ended.
pub(super) struct Reached {
    pub t: f64,
    pub y: [f64; 4],
    pub section: Section,
    pub windows: Windows,
    /// Index of the first of the windows that passed the trend test.
    pub stationary_from: Option<usize>,
    /// The run came back to the stable fixed point after all, at this time.
    pub at_fixed_point: Option<f64>,
    /// A cycle certified at the end of a window (`certify_early`), which ended the transient.
    pub certified: Option<Certified>,
}

/// Window length for a point whose slowest oscillation has period `t_slow`.
pub(super) fn window_len(ctx: &Ctx<'_>, t_slow: Option<f64>) -> f64 {
    let s = ctx.s;
    s.window_s.max(t_slow.map_or(0.0, |t| s.window_periods * t))
}

/// Whether a state is back at the stable fixed point.
pub(super) type AtFixedPoint<'a> = &'a dyn Fn(&[f64; 4]) -> bool;

/// From `(t0, y0)`; `fixed_point` tells a return to the stable fixed point, if it is one,
/// watched for a late return.
pub(super) fn run(
    ctx: &mut Ctx<'_>,
    t0: f64,
    y0: [f64; 4],
    t_slow: Option<f64>,
    fixed_point: Option<AtFixedPoint<'_>>,
) -> Result<Reached, ClassifyError> {
    let integrator = ctx.s.integrator.configure(&ctx.cfg);
    let model = ctx.model;
    let transient = Transient {
        ctx,
        t0,
        y0,
        t_slow,
        fixed_point,
    };
    integrator.run(model, transient)
}

/// [`run`]'s arguments, for whichever integrator the settings chose.
struct Transient<'c, 'm, 'f> {
    ctx: &'c mut Ctx<'m>,
    t0: f64,
    y0: [f64; 4],
    t_slow: Option<f64>,
    fixed_point: Option<AtFixedPoint<'f>>,
}

impl Task<4> for Transient<'_, '_, '_> {
    type Output = Result<Reached, ClassifyError>;
    fn run<S: TangentFlow<4>>(
        self,
        make: impl Fn(f64, [f64; 4]) -> Result<S, SolverError>,
    ) -> Self::Output {
        let solver = make(self.t0, self.y0)?;
        follow(self.ctx, solver, self.t_slow, self.fixed_point)
    }
}

/// [`run`] on the integrator `solver`, from its current state (no tangents are carried).
fn follow<S: Stepper<4>>(
    ctx: &mut Ctx<'_>,
    mut solver: S,
    t_slow: Option<f64>,
    fixed_point: Option<AtFixedPoint<'_>>,
) -> Result<Reached, ClassifyError> {
    let t0 = solver.t();
    let s = ctx.s;
    let len = window_len(ctx, t_slow);
    let mut windows = Windows::new(len, s.window_crossings, ctx.model.params().constants.k, t0);
    let mut section = Section::new(
        2 * s.max_long_period + 8 + 2 * s.window_crossings,
        s.zero_one_max_points,
    );
    let t_end = t0 + s.t_transient_max;
    solver.set_stop_time(t_end)?;
    let v = ctx.model.params().velocity;
    let mut ev = EventDetector::new(move |y: &[f64; 4]| y[3] - v, Direction::Rising);
    ev.prime(&solver);
    let mut stationary_from = None;
    let mut trend = None;
    let mut at_fixed_point = None;
    let mut certified = None;
    let mut spiral: Option<Spiral> = None;
    // The closest seed that Newton's method has failed from: a new attempt waits for one ten
    // times closer.
    let mut failed_from = f64::INFINITY;
    loop {
        let out = solver.step()?;
        ctx.tick_budget()?;
        if fixed_point.is_some_and(|back| back(solver.y())) {
            at_fixed_point = Some(solver.t());
            break;
        }
        windows.step(solver.t_prev(), solver.y_prev(), solver.t(), solver.y());
        if let Some(c) = ev.check(&solver) {
            section.push(c.t, &c.y);
            if windows.crossing(c.t, &c.y) {
                if let Some(sp) = spiral.take() {
                    match follow_spiral(ctx, sp, &section, c.t) {
                        Followed::Accepted(c) => {
                            certified = Some(c);
                            break;
                        }
                        Followed::Still(sp) => spiral = Some(*sp),
                        Followed::Rejected => {}
                    }
                }
                trend = windows.trend_last(s.stationary_windows, s.drift_rel);
                // A spiral being followed holds a stationary transient open until its
                // judgement is due, if that is before the transient's end.
                let held = spiral
                    .as_ref()
                    .is_some_and(|sp| sp.due(s.spiral_shrink) <= t_end);
                if trend.as_ref().is_some_and(|t| t.stationary) && !held {
                    stationary_from = Some(windows.done.len() - s.stationary_windows);
                    break;
                }
                if s.certify_early {
                    let best = section
                        .near_repeats(s.max_long_period, s.shoot_seed_tol)
                        .iter()
                        .map(|r| r.1)
                        .fold(f64::INFINITY, f64::min);
                    if best < 0.1 * failed_from {
                        match certify::run_following(ctx, &section, c.t, Seeding::Repeats)? {
                            Outcome::Certified(c) => {
                                certified = Some(c);
                                break;
                            }
                            Outcome::Far(sp) if spiral.is_none() => {
                                announce(ctx, &sp, c.t);
                                spiral = Some(*sp);
                            }
                            Outcome::Far(_) => {}
                            Outcome::Nothing => {}
                        }
                        failed_from = best;
                    }
                }
            }
        }
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    ctx.stats += *solver.stats();
    let t = solver.t();
    if let Some(tf) = at_fixed_point {
        ctx.ev.say(format!(
            "The run came back to the stable fixed point at t = {tf:.1} s after all."
        ));
        return Ok(Reached {
            t,
            y: *solver.y(),
            section,
            windows,
            stationary_from: None,
            at_fixed_point,
            certified: None,
        });
    }
    if section.count == 0 {
        return Err(ClassifyError::NoCrossing { t });
    }
    match (&stationary_from, &trend) {
        _ if certified.is_some() => ctx.ev.say(format!(
            "Transient: windows of {len:.1} s; a certified cycle ended it at t = {t:.1} s."
        )),
        (Some(_), _) => ctx.ev.say(format!(
            "Transient: windows of {len:.1} s; the last {} passed the trend test at t = {t:.1} s \
             (largest drift {} {:.3e} against {:.3e} allowed).",
            s.stationary_windows,
            trend.as_ref().map_or("", |t| t.worst.as_str()),
            trend.as_ref().map_or(0.0, |t| t.drift),
            trend.as_ref().map_or(0.0, |t| t.allowed),
        )),
        (None, _) => ctx.ev.say(format!(
            "Transient: windows of {len:.1} s never passed the trend test by t = {t:.1} s ({}); \
             measured anyway.",
            trend.as_ref().map_or("too few windows".into(), |t| format!(
                "{} drifted {:.3e} against {:.3e} allowed",
                t.worst, t.drift, t.allowed
            ))
        )),
    }
    ctx.ev.transient = Some(TransientEvidence {
        window_s: len,
        windows: windows.done.len(),
        t_end: t,
        stationary: stationary_from.is_some(),
        trend,
        restarts: vec![],
    });
    Ok(Reached {
        t,
        y: *solver.y(),
        section,
        windows,
        stationary_from,
        at_fixed_point: None,
        certified,
    })
}

/// Says that a far cycle is followed from `t`.
fn announce(ctx: &mut Ctx<'_>, sp: &Spiral, t: f64) {
    let due = sp.due(ctx.s.spiral_shrink);
    ctx.ev.say(format!(
        "From t = {t:.1} s the trajectory's distance to that cycle is followed: its leading \
         multiplier predicts a shrink by {} at t = {due:.1} s.",
        ctx.s.spiral_shrink
    ));
}

/// A followed spiral after its judgement at a window's end.
enum Followed {
    Accepted(Certified),
    Still(Box<Spiral>),
    Rejected,
}

/// The spiral's judgement at a window's end (a rejection is said into the evidence).
fn follow_spiral(ctx: &mut Ctx<'_>, sp: Spiral, section: &Section, t: f64) -> Followed {
    let s = ctx.s;
    let ev = match sp.judge(section, t, s.spiral_shrink, s.spiral_rel) {
        Judgement::Wait => return Followed::Still(Box::new(sp)),
        Judgement::Reject(why) => {
            ctx.ev.say(format!(
                "At t = {t:.1} s the followed cycle is not accepted: {why}."
            ));
            return Followed::Rejected;
        }
        Judgement::Accept(ev) => ev,
    };
    ctx.ev.say(format!(
        "By t = {t:.1} s the trajectory's largest distance to the cycle over a turn of \
         {} crossings fell from {:.2e} (t = {:.1} s) to {:.2e}: ln ratio {:.3}, where the \
         leading multiplier's exponent {:.3e} 1/s predicts {:.3}; a stable cycle, approached \
         along its slow spiral.",
        ev.turn, ev.d0, ev.t0, ev.d, ev.observed_log, ev.rate, ev.predicted_log
    ));
    let mut period = sp.evidence;
    period.accepted = true;
    period.rejected_because = None;
    if let Some(c) = period.certificate.as_mut() {
        c.spiral = Some(ev);
    }
    ctx.ev.period = Some(period);
    Followed::Accepted(sp.certified)
}
