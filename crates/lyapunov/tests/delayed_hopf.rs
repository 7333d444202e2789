//! Why no integrator's trajectory converges with the tolerance on the long cycle of
//! (I, m, V) = (1e-2, 1e-4, 4): the cycle's longest slip passes slowly through a Hopf
//! bifurcation of the fast subsystem, and the exit from it is set by the computation's
//! noise, not by the model (docs/long-cycle.md).
//!
//! During the slip after the burst of 17 (golden cycle, segment 20: 0.082 s with v > V) the
//! fast eigenvalue pair of J drifts from Re λ ≈ −5e3 through 0 (t ≈ 0.071 s) to +3.4e3 1/s
//! before the slip collapses. An error made at the Hopf point is amplified by
//! exp(∫ Re λ dt) over the unstable part, measured here at more than e^20 ≈ 5e8; the trajectory
//! leaves when the amplified noise reaches O(1) (the noise-limited delay of a slow passage
//! through a Hopf bifurcation: Baer, Erneux & Rinzel, SIAM J. Appl. Math. 49 (1989) 55), so a
//! smaller noise, a tighter tolerance, leaves later.

use peel_lyapunov::{seed_condition, shoot, CoordinateSection, ShootingSettings};
use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Problem, Rodas, RodasConfig, StepOutcome};

/// The Newton-converged cycle of `shoot_tape` (Rodas4, rtol 1e-9), 34 crossings.
const GOLDEN: &str = include_str!("data/tape-cycle-1e-2-1e-4-4.json");
/// The crossing that starts the long slip (the 21st of the golden cycle).
const SLIP: usize = 20;

fn golden() -> (Vec<[f64; 4]>, Vec<f64>, [f64; 4]) {
    let g: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let points = g["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| std::array::from_fn(|c| num(&p[c])))
        .collect();
    let durations = g["durations"].as_array().unwrap().iter().map(num).collect();
    let scale = std::array::from_fn(|c| num(&g["scale"][c]));
    (points, durations, scale)
}

/// The section v = V upward.
fn section() -> CoordinateSection {
    CoordinateSection {
        index: 3,
        value: 4.0,
        direction: Direction::Rising,
    }
}

fn model() -> TapeModel {
    TapeModel::new(Params::new(1e-2, 1e-4, 4.0).unwrap()).unwrap()
}

fn cfg(rtol: f64) -> RodasConfig {
    RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX)
}

/// Largest real part of J's eigenvalues at `y` (faer).
fn max_re(model: &TapeModel, y: &[f64; 4]) -> f64 {
    let mut jac = [[0.0; 4]; 4];
    model.jacobian_inplace(y, &mut jac).unwrap();
    faer::Mat::<f64>::from_fn(4, 4, |i, j| jac[i][j])
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// From the long slip's first crossing at `rtol`: the time to the next crossing, and along
/// the way the largest real part at its most negative (after the slip's onset) and
/// `∫ max Re λ dt` from the last time it was negative to the slip's end (v < V).
fn slip(rtol: f64) -> (f64, f64, f64) {
    let model = model();
    let (points, ..) = golden();
    let mut r = Rodas::new(&model, cfg(rtol), 0.0, points[SLIP]).unwrap();
    r.set_stop_time(1.0).unwrap();
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    ev.prime(&r);
    let (mut lowest, mut gain, mut ended) = (f64::INFINITY, 0.0, false);
    loop {
        let out = r.step().unwrap();
        let re = max_re(&model, r.y());
        if r.t() > 0.002 && !ended {
            lowest = lowest.min(re);
            gain = if re < 0.0 {
                0.0
            } else {
                gain + re * (r.t() - r.t_prev())
            };
            ended = r.y()[3] < 4.0;
        }
        if let Some(c) = ev.check(&r) {
            return (c.t, lowest, gain);
        }
        assert!(out != StepOutcome::ReachedStop, "no crossing within 1 s");
    }
}

/// Measured (Rodas4, rtol 1e-10): before the Hopf point the largest real part is the slow
/// pair's (−0.3 … −3.03; the fast pair lies at −8e3 … −400), and from the fast pair's
/// crossing of 0 to the slip's end ∫ Re λ dt = 22.9, an amplification of 9e9.
#[test]
fn the_long_slip_passes_a_hopf_point_that_amplifies_errors_beyond_e20() {
    let (_, lowest, gain) = slip(1e-10);
    println!("lowest max Re λ {lowest:.3}, gain ∫ Re λ dt = {gain:.2}");
    assert!(
        lowest < 0.0,
        "the slip is stable before the Hopf point: {lowest}"
    );
    assert!(gain > 20.0, "amplification e^{gain}");
}

/// Less noise, later exit: where the noise is the integrator's error, each decade of
/// tolerance delays the exit by about ln 10 / Re λ at the exit (Re λ = 2e3 … 3.4e3 1/s there:
/// 0.68 … 1.15 ms). Measured (Rodas4 from the golden point): the slip lasts 81.777, 82.586 and
/// 84.056 ms at rtol 1e-8, 1e-10, 1e-12, 0.735 ms per decade from 1e-10 to 1e-12. A
/// convergent duration would change by ~rtol-sized amounts instead.
#[test]
fn the_long_slip_lasts_longer_by_ln10_over_re_lambda_per_decade_of_tolerance() {
    let d: Vec<f64> = [1e-8, 1e-10, 1e-12].iter().map(|&r| slip(r).0).collect();
    println!("durations {d:?}");
    assert!(d[0] < d[1] && d[1] < d[2], "durations {d:?}");
    let per_decade = (d[2] - d[1]) / 2.0;
    assert!(
        (4e-4..1.2e-3).contains(&per_decade),
        "{per_decade} s per decade"
    );
}

/// The cycle solved by Newton's method moves with the tolerance in the same way: its period
/// grows as the tolerance tightens while its 34 crossings and its leading multiplier stay
/// (the class is robust, the period is not computable to better than about 1e-3 relative).
#[test]
fn the_solved_cycle_lengthens_as_the_tolerance_tightens() {
    let model = model();
    let (points, durations, scale) = golden();
    let sec = section();
    let cycles: Vec<_> = [1e-9, 1e-10, 1e-12]
        .iter()
        .map(|&rtol| {
            let c = cfg(rtol).with_tangent_tol(rtol, rtol * 1e-2);
            let settings = ShootingSettings {
                tol: 1e3 * rtol,
                ..ShootingSettings::default()
            };
            shoot(&model, &c, &sec, &points, &durations, &scale, &settings).unwrap()
        })
        .collect();
    let t: Vec<f64> = cycles.iter().map(|c| c.period).collect();
    let mu: Vec<f64> = cycles.iter().map(|c| c.leading_modulus()).collect();
    println!("periods {t:?}, leading multipliers {mu:?}");
    assert!(cycles.iter().all(|c| c.crossings == 34));
    assert!(mu.iter().all(|&m| (0.1..0.3).contains(&m)), "{mu:?}");
    assert!(t[0] < t[1] && t[1] < t[2], "periods {t:?}");
    assert!((t[2] - t[0]) / t[0] > 1e-4, "periods {t:?}");
}

/// Interior shooting nodes in the exit (one wherever `∫ max(0, Re λ) dt` reaches 3, in the
/// segment whose two runs land apart) do not tame it, they expose it: Newton's matrix, well
/// conditioned with one node per crossing (measured 2.8e2 at rtol 1e-9), becomes singular as
/// computed (1.5e15 with 7 nodes). A transverse change of size ε·e^{-G} at a node after the
/// Hopf point, G the growth still to come, moves the exit by a time shift of size ε, which
/// the crossing map from the last node projects out: the cycle's phase at the exit is
/// determined only to the local errors times e^G (docs/long-cycle.md).
#[test]
fn interior_nodes_in_the_exit_make_the_shooting_system_singular() {
    let model = model();
    let (points, durations, scale) = golden();
    let sec = section();
    let rtol = 1e-9;
    let c = cfg(rtol).with_tangent_tol(rtol, rtol * 1e-2);
    let at = |max_growth: f64| {
        let settings = ShootingSettings {
            tol: 1e-3 * rtol.sqrt(),
            max_growth,
            ..ShootingSettings::default()
        };
        seed_condition(&model, &c, &sec, &points, &durations, &scale, &settings).unwrap()
    };
    let (plain_nodes, plain) = at(f64::INFINITY);
    let (nodes, split) = at(3.0);
    println!("condition {plain:.2e} without nodes, {split:.2e} with {nodes}");
    assert_eq!(plain_nodes, 0);
    assert!(
        nodes > 0 && plain < 1e4 && split > 1e12,
        "{plain:e} {split:e}"
    );
}
