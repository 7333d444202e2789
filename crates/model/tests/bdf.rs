//! The NDF/BDF integrator (`peel_solver::Bdf`) on the tape itself, against Rodas4 at a
//! tolerance two decades tighter, at the peer benchmark's two points (a chaotic one and the
//! stiff m = 1e-4 one), from the perturbed fixed point after a short transient. The error is
//! scaled per component by the largest |y_i| of the reference run, as in the benchmark.
//! Measured (rtol 1e-10, atol 1e-12): 2.5e-9 and 5.4e-9 over 0.5 s and 0.2 s, asserted
//! below 1e-7; the NDF takes a thirteenth and a twenty-ninth of Rodas4's right-hand sides
//! at the same rtol (asserted: fewer than a fifth).

use peel_model::{Params, TapeModel};
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome};

fn check(i: f64, m: f64, v: f64, span: f64) {
    let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
    let y0 = model.perturbed_start(0.01);
    let t0 = 5.0;
    let start = Rodas::new(&model, RodasConfig::default(), 0.0, y0)
        .unwrap()
        .integrate_to(t0)
        .unwrap();
    let tight = RodasConfig::default().with_rtol(1e-12).with_atol(1e-14);
    let mut r = Rodas::new(&model, tight, t0, start).unwrap();
    r.set_stop_time(t0 + span).unwrap();
    let mut scale = [0.0f64; 4];
    while r.step().unwrap() != StepOutcome::ReachedStop {
        for (s, y) in scale.iter_mut().zip(r.y()) {
            *s = s.max(y.abs());
        }
    }
    let reference = *r.y();
    let cfg = RodasConfig::default().with_rtol(1e-10).with_atol(1e-12);
    let mut b = Bdf::ndf(&model, cfg.common.clone(), t0, start).unwrap();
    let y = b.integrate_to(t0 + span).unwrap();
    let err = (0..4)
        .map(|k| (y[k] - reference[k]).abs() / scale[k])
        .fold(0.0, f64::max);
    let mut r4 = Rodas::new(&model, cfg, t0, start).unwrap();
    r4.integrate_to(t0 + span).unwrap();
    println!(
        "({i}, {m}, {v}): NDF error {err:.2e}, {:?}; Rodas4 {} right-hand sides",
        b.stats(),
        r4.stats().n_rhs
    );
    assert!(err < 1e-7, "({i}, {m}, {v}): {err:e}");
    assert!(5 * b.stats().n_rhs < r4.stats().n_rhs);
}

#[test]
fn ndf_on_the_tape_matches_a_tight_rosenbrock_run() {
    check(1e-2, 0.1, 1.0, 0.5);
    check(1e-3, 1e-4, 1.0, 0.2);
}
