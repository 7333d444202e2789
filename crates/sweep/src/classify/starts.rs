//! Where the runs of a point start ([`StartKind`]): the perturbed fixed point, and two
//! large-amplitude states of a stick-slip cycle, so that an attractor that does not grow out
//! of the fixed point's neighbourhood is found too.
//!
//! A relaxation cycle of the tape jumps from the stick branch of `f(v)` (left of its maximum
//! `f_max` at `v_max`) to the slip branch (right of its minimum `f_min` at `v_min`) at the
//! force `F = f_max`, and back at `F = f_min` (the paper's Fig. 1(b) and its v–F plots). The
//! `slip` start is the state just after the first jump, `F = k u = f_max` with `v` on the
//! slip branch where `f(v) = f_max`; the `stick` start the state just after the second,
//! `F = f_min` with `v` on the stick branch where `f(v) = f_min`. Both keep the fixed point's
//! `α = 0`. Where `f(·, V)` has no maximum and minimum they fall back to `v = 10 V` and
//! `v = V/10` at the fixed point's force.
//!
//! Where the fixed point is linearly stable (outside the unstable window) a point's further
//! `slip`, `stick` and `slip_steady_roll` starts are skipped ([`exists`]): they begin a
//! relaxation cycle that the stable steady state does not sustain, and from a heavy roll the
//! slip start brings the front to rest (at `(I, m, V) = (1e-2, 0.1, 0.3)` in 0.17 s), an
//! arrest of the kick, not an outcome of the point. A cycle coexisting with a stable fixed point is then not searched
//! for (none is among the committed grids' multistable points, all inside the window).
//!
//! The roll's `ω` after the jump to the slip branch depends on which of the two bodies that
//! meet at the contact point is the heavier: the roll, of inertia `I/R²` there, or the tape,
//! of mass `m` (the two inertias of Eq. (8)). A heavy roll cannot follow the fast jump of `v`
//! and keeps turning at `V/R`; a light one turns with the front, `ω = v/R` (`α̇ = 0`, as on
//! the slip of a light roll's cycle). The `slip` start takes their mean, weighted by those
//! inertias: `R ω = (I/R² · V + m v) / (I/R² + m)` (the fallback outside the window, no jump
//! of a cycle, keeps `ω = V/R`). Either end alone puts the other kind of
//! roll out of step with the front by `|v − V|/R`, and the swing of `α` that sets off can
//! bring the front to rest: at `V = 1` (`v = 14.0 m/s` after the jump) `ω = V/R` does so in
//! 0.023 s at `(I, m) = (1e-5, 0.1)` and 0.029 s at `(1e-4, 0.1)`, and `ω = v/R` in 0.052 s
//! at `(1e-2, 0.1)`, while the weighted mean runs on at all three (Rodas4, rtol 1e-8). The
//! `stick` start keeps `ω = V/R`: its jump leaves `v` within `V` of the steady speed, so the
//! roll is at most `V/R` out of step.
//!
//! The `slip_steady_roll` start is the `slip` start with the roll left at `ω = V/R`. The two
//! `ω` lead into different basins: at `(1e-5, 1e-4, 4)` only the steady roll reaches a stable
//! cycle of period 0.0019 s beside the period-0.032 s cycle of the other starts, and at
//! `(1e-4, 1e-2, 1)` only the weighted `ω` reaches a chaotic attractor beside the period-0.145 s
//! cycle. Where either stops the front (the steady roll at the light rolls above), its run
//! names no attractor: the arrest is the kick's (`multistart`).

use peel_model::{PeelForce, Stability, TapeModel};

use crate::record::StartKind;

/// The force's local maximum and minimum `(v_max, v_min)` at this `V`, if it has both:
/// sign changes of `∂f/∂v` on a log grid over 1e-6…1e3 m/s, refined by bisection.
fn extrema(f: &PeelForce) -> Option<(f64, f64)> {
    let n = 900;
    let v_at = |i: usize| 10f64.powf(-6.0 + 9.0 * i as f64 / n as f64);
    let dv = |v: f64| f.dv(v).unwrap_or(f64::NAN);
    let mut roots = vec![];
    for i in 0..n {
        let (a, b) = (v_at(i), v_at(i + 1));
        if dv(a) * dv(b) < 0.0 {
            roots.push(bisect(&dv, a, b));
        }
    }
    match roots[..] {
        [v_max, v_min, ..] if dv(v_max * 0.999) > 0.0 => Some((v_max, v_min)),
        _ => None,
    }
}

/// A root of `g` in `[a, b]` where `g` changes sign (60 halvings: to the last bit).
fn bisect(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if (g(m) > 0.0) == (ga > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Whether a further start of `kind` is run at a point of fixed-point stability `st`: the
/// `slip` and `stick` starts only where the fixed point is unstable (module docs).
pub(super) fn exists(st: &Stability, kind: StartKind) -> bool {
    match kind {
        StartKind::Slip | StartKind::Stick | StartKind::SlipSteadyRoll => st.max_real_part() >= 0.0,
        _ => true,
    }
}

/// The state a start of `kind` begins at (`seed` for [`StartKind::Seed`]).
pub(super) fn state(model: &TapeModel, kind: StartKind, perturb: f64, seed: [f64; 4]) -> [f64; 4] {
    let fp = model.fixed_point();
    let f = model.force();
    let p = model.params();
    let (k, v, r) = (p.constants.k, p.velocity, p.constants.r);
    let roll = p.inertia / (r * r);
    let with_front = |v_new: f64| (roll * v + p.mass * v_new) / ((roll + p.mass) * r);
    let on_branch = |force: f64, lo: f64, hi: f64| {
        let g = |x: f64| f.value(x).unwrap_or(f64::NAN) - force;
        (g(lo) * g(hi) < 0.0).then(|| bisect(&g, lo, hi))
    };
    let jump = |force: f64, v_new: Option<f64>, fallback: f64| match v_new {
        Some(v_new) => [fp[0], fp[1], force / k, v_new],
        None => [fp[0], fp[1], fp[2], fallback],
    };
    let slip = |y: [f64; 4]| [y[0], with_front(y[3]), y[2], y[3]];
    match kind {
        StartKind::FixedPoint => model.perturbed_start(perturb),
        StartKind::Seed | StartKind::Up | StartKind::Down => seed,
        StartKind::Slip | StartKind::SlipSteadyRoll => match extrema(f) {
            Some((v_max, v_min)) => {
                let f_max = f.value(v_max).unwrap_or(fp[2] * k);
                let y = jump(f_max, on_branch(f_max, v_min, 1e3), 10.0 * v);
                if kind == StartKind::Slip {
                    slip(y)
                } else {
                    y
                }
            }
            None => jump(fp[2] * k, None, 10.0 * v),
        },
        StartKind::Stick => match extrema(f) {
            Some((v_max, v_min)) => {
                let f_min = f.value(v_min).unwrap_or(fp[2] * k);
                jump(f_min, on_branch(f_min, 1e-9, v_max), 0.1 * v)
            }
            None => jump(fp[2] * k, None, 0.1 * v),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use peel_model::Params;

    #[test]
    fn the_jumps_land_on_the_branches_at_the_extreme_forces() {
        // docs/model.md: at V = 1, f has its maximum 280.8 N at v = 0.673 m/s and its minimum
        // 198.3 N at v = 8.24 m/s.
        let model = TapeModel::new(Params::new(1e-2, 1e-3, 1.0).unwrap()).unwrap();
        let (v_max, v_min) = extrema(model.force()).unwrap();
        assert!((v_max - 0.673).abs() < 5e-3 && (v_min - 8.24).abs() < 5e-2);
        let k = model.params().constants.k;
        let slip = state(&model, StartKind::Slip, 0.01, [0.0; 4]);
        let stick = state(&model, StartKind::Stick, 0.01, [0.0; 4]);
        assert!((slip[2] * k - 280.8).abs() < 0.1 && slip[3] > v_min);
        assert!((stick[2] * k - 198.3).abs() < 0.1 && stick[3] < v_max);
        for y in [slip, stick] {
            let f = model.force().value(y[3]).unwrap();
            assert!((f - y[2] * k).abs() < 1e-9 * f, "on f(v) at the jump");
        }
    }

    #[test]
    fn the_slip_start_runs_on_and_the_steady_roll_stops_light_rolls() {
        // With the roll at V/R after the jump, Rodas4 (rtol 1e-8, atol 1e-10, the default
        // tolerances) stalled at t = 0.0225 s at (1e-5, 0.1, 1) with v = 1e-16 m/s, and at
        // 0.0289 s at (1e-4, 0.1, 1); with ω = v/R it stalls at 0.052 s at (1e-2, 0.1, 1).
        // The weighted ω runs past 0.1 s at all three, and keeps v on the scale of V.
        let s = crate::ClassifierSettings::default();
        for (inertia, weight) in [(1e-5, 0.99), (1e-4, 0.91), (1e-2, 0.09)] {
            let model = TapeModel::new(Params::new(inertia, 0.1, 1.0).unwrap()).unwrap();
            let y0 = state(&model, StartKind::Slip, 0.01, [0.0; 4]);
            let r = model.params().constants.r;
            // ω between V/R and v/R, nearer the lighter body's pace: `weight` is m/(I/R² + m).
            let share = (y0[1] - 1.0 / r) / (y0[3] / r - 1.0 / r);
            assert!(
                (share - weight).abs() < 5e-3,
                "I = {inertia}: share {share}"
            );
            let mut run = peel_solver::Rodas::new(&model, s.solver_config(), 0.0, y0).unwrap();
            let y = run
                .integrate_to(0.1)
                .unwrap_or_else(|e| panic!("I = {inertia}: {e}"));
            assert!(y[3] > 1e-6, "I = {inertia}: v = {}", y[3]);
            // The steady roll: the same jump, ω = V/R, which stops the front of the light
            // rolls (a step-size collapse at v → 0) and runs on for the heavy one.
            let steady = state(&model, StartKind::SlipSteadyRoll, 0.01, [0.0; 4]);
            assert_eq!([steady[0], steady[2], steady[3]], [y0[0], y0[2], y0[3]]);
            assert!(
                (steady[1] * r - 1.0).abs() < 1e-12,
                "I = {inertia}: ω = V/R"
            );
            let run = peel_solver::Rodas::new(&model, s.solver_config(), 0.0, steady)
                .unwrap()
                .integrate_to(0.1);
            assert_eq!(run.is_err(), inertia < 1e-3, "I = {inertia}: {run:?}");
        }
    }
}
