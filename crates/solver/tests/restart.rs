//! A run restarted late must start as it would at t = 0: the tape ODE is autonomous, so the
//! time origin changes nothing but the rounding of `t`.
//!
//! The state is where the classifier's re-check at (4.22e-2, 1e-4, 4) restarted the NDF at
//! t = 1514.2751741260402 s with rtol 1e-10, atol 1e-12, in a slip (results/overnight-v4,
//! commit 3f8f68c: "step size too small", h = 1.1458720944326788e-11 s, before the first
//! step). The starting step of order 1 (Hairer, Nørsett & Wanner I, Sect. II.4) is that
//! small there at any t; the old floor `1e-14 · |t|` = 1.5e-11 s refused it.

use peel_model::{Params, TapeModel};
use peel_solver::{Bdf, RodasConfig, StepOutcome};

const AT_RESTART: [f64; 4] = [
    -0.450_035_106_284_693_4,
    31.439_047_618_615_415,
    0.587_828_345_542_713_6,
    4.035_085_865_747_201,
];
const T_RESTART: f64 = 1_514.275_174_126_040_2;

fn model() -> TapeModel {
    TapeModel::new(Params::new(0.042_169_650_342_9, 1e-4, 4.0).unwrap()).unwrap()
}

fn cfg() -> RodasConfig {
    RodasConfig::default().with_rtol(1e-10).with_atol(1e-12)
}

/// The NDF over 10 ms from the restart, and from the same state at t = 0: both get through,
/// with the same accepted steps (the time origin enters only through rounding), and the end
/// states agree to the tolerance's level.
#[test]
fn the_ndf_restarted_at_1514_s_takes_the_steps_it_takes_at_0() {
    let m = model();
    let run = |t0: f64| {
        let mut s = Bdf::ndf(&m, cfg().common.clone(), t0, AT_RESTART).unwrap();
        s.set_stop_time(t0 + 0.01).unwrap();
        while s.step().unwrap() == StepOutcome::Stepped {}
        (*s.y(), s.stats().n_accepted)
    };
    let (late, n_late) = run(T_RESTART);
    let (early, n_early) = run(0.0);
    // 7 720 accepted steps measured from t = 0 (examples/collapse in peel-lyapunov).
    let rel = (n_late as f64 / n_early as f64 - 1.0).abs();
    assert!(rel < 0.01, "{n_late} steps late, {n_early} at 0");
    for i in 0..4 {
        let scale = 1e-12 + 1e-10 * early[i].abs();
        assert!(
            (late[i] - early[i]).abs() < 1e3 * scale,
            "component {i}: {} against {}",
            late[i],
            early[i]
        );
    }
}

/// The cause, kept as a check: with the old floor the same restart fails before its first
/// step, with the h the classifier recorded.
#[test]
fn the_old_floor_refused_the_starting_step() {
    let m = model();
    let mut common = cfg().common.clone();
    common.h_min_rel = 1e-14;
    let mut s = Bdf::ndf(&m, common, T_RESTART, AT_RESTART).unwrap();
    s.set_stop_time(T_RESTART + 0.01).unwrap();
    let e = s.step().unwrap_err().to_string();
    assert!(e.contains("h = 1.1458720944326788e-11"), "{e}");
}

/// The floor still stops a step that would barely move `t`: at t = 1e6 s a step of 1e-9 s
/// is below 10 ε |t| = 2.2e-9 s (about twenty spacings of t) and is refused.
#[test]
fn a_step_that_barely_moves_t_is_still_refused() {
    let m = model();
    let mut common = cfg().common.clone();
    common.h0 = Some(1e-9);
    let mut s = Bdf::ndf(&m, common, 1e6, AT_RESTART).unwrap();
    s.set_stop_time(1e6 + 1.0).unwrap();
    let e = s.step().unwrap_err();
    assert!(e.to_string().contains("step size too small"), "{e}");
}
