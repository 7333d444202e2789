//! Stage 1, linear stability: where the steady-peeling fixed point is stable, does the run
//! from the perturbed start come back to it?
//!
//! The perturbation's decay is followed against the eigenvalues, not for a fixed time: with
//! `σ = max Re λ < 0`, linear decay needs `T = ln(d0 / tol) / |σ|` to bring the scaled distance
//! from `d0` to `fixed_point_tol`, and near the edges of the unstable window `σ → 0` makes
//! that long. The run is followed for `max(fixed_point_t, 3T)` (at most `fixed_point_t_max`),
//! the distance's envelope recorded per window of `clamp(1/|σ|, 0.5, 50)` s. The point is a
//! fixed point when the distance falls below the tolerance, or when over the last three
//! windows the envelope decays at the linear rate (within 0.8–1.25 σ) from within the linear
//! regime (distance below 1e-2): linear theory then guarantees the return. It is not when,
//! after `fixed_point_t` (a non-normal Jacobian may make the distance grow before it decays),
//! the envelope decays at less than half that rate (or grows) over three windows, or the time
//! runs out: another attractor coexists, and the later stages classify it (the transient
//! still notices a late return to the fixed point).

use peel_model::Stability;
use peel_solver::{Rodas, StepOutcome};

use super::ctx::Ctx;
use crate::record::StabilityEvidence;
use crate::ClassifyError;

/// What the stage found.
pub(super) enum Outcome {
    /// Back at the fixed point at time `t`.
    FixedPoint { t: f64 },
    /// Not coming back: go on from `(t, y)`.
    Elsewhere { t: f64, y: [f64; 4] },
}

/// Scaled distance to the fixed point, as the solver measures error.
pub(super) fn distance(y: &[f64; 4], fp: &[f64; 4], atol: f64) -> f64 {
    (0..4)
        .map(|i| ((y[i] - fp[i]) / (atol.max(1e-12) + fp[i].abs().max(1e-3))).abs())
        .fold(0.0f64, f64::max)
}

/// The envelope's decay rate over its last three windows (1/s).
fn envelope_rate(env: &[(f64, f64)]) -> Option<f64> {
    let n = env.len();
    (n >= 4).then(|| {
        let (a, b) = (env[n - 4], env[n - 1]);
        (b.1 / a.1).ln() / (b.0 - a.0)
    })
}

pub(super) fn run(
    ctx: &mut Ctx<'_>,
    st: &Stability,
    y0: [f64; 4],
) -> Result<Outcome, ClassifyError> {
    let s = ctx.s;
    let fp = st.fixed_point;
    let sigma = st.max_real_part();
    let d0 = distance(&y0, &fp, s.atol);
    let t_linear = (d0 / s.fixed_point_tol).ln().max(0.0) / sigma.abs();
    let t_allowed = s.fixed_point_t.max(3.0 * t_linear).min(s.fixed_point_t_max);
    let window = (1.0 / sigma.abs()).clamp(0.5, 50.0);
    let mut solver = Rodas::new(ctx.model, ctx.cfg.clone(), 0.0, y0)?;
    solver.set_stop_time(t_allowed)?;
    let mut ev = StabilityEvidence {
        stable: true,
        max_real_part: sigma,
        t_followed: 0.0,
        t_allowed,
        envelope_rate: None,
        envelope: vec![(0.0, d0)],
        returned: false,
    };
    let (mut w_end, mut w_max) = (window, 0.0f64);
    let outcome = loop {
        let out = solver.step()?;
        ctx.tick_budget()?;
        let (t, d) = (solver.t(), distance(solver.y(), &fp, s.atol));
        w_max = w_max.max(d);
        if d < s.fixed_point_tol {
            ev.returned = true;
            break Outcome::FixedPoint { t };
        }
        if t >= w_end {
            ev.envelope.push((t, w_max));
            (w_end, w_max) = (t + window, 0.0);
            if let Some(rate) = envelope_rate(&ev.envelope) {
                ev.envelope_rate = Some(rate);
                if rate <= 0.8 * sigma && rate >= 1.25 * sigma && d < 1e-2 {
                    ev.returned = true;
                    break Outcome::FixedPoint { t };
                }
                // Not before `fixed_point_t`: a non-normal Jacobian lets the distance grow for a
                // while before it decays.
                if rate > 0.5 * sigma && t >= s.fixed_point_t {
                    break Outcome::Elsewhere { t, y: *solver.y() };
                }
            }
        }
        if out == StepOutcome::ReachedStop {
            break Outcome::Elsewhere { t, y: *solver.y() };
        }
    };
    ctx.stats += *solver.stats();
    ev.t_followed = solver.t();
    match &outcome {
        Outcome::FixedPoint { t } => ctx.ev.say(format!(
            "The fixed point is stable (max Re λ = {sigma:.4} 1/s) and the perturbed start came back to it \
             by t = {t:.1} s (envelope decaying at {} 1/s).",
            ev.envelope_rate.map_or("—".into(), |r| format!("{r:.4}"))
        )),
        Outcome::Elsewhere { t, .. } => ctx.ev.say(format!(
            "The fixed point is stable (max Re λ = {sigma:.4} 1/s), but the perturbed start did not come back \
             within {t:.1} s (envelope rate {}): another attractor.",
            ev.envelope_rate.map_or("—".into(), |r| format!("{r:.4} 1/s"))
        )),
    }
    ctx.ev.stability = Some(ev);
    Ok(outcome)
}
