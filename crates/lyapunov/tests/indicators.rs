//! The second indicators on flows: the 0–1 test for chaos on a Poincaré-section series and
//! the broadband fraction of a sampled signal's spectrum, on Lorenz (chaotic) and on the tape
//! model's chaotic (1e-2, 0.1, 1) and periodic (1e-2, 1e-2, 1) points. (The maps and synthetic
//! signals are the unit tests of `zero_one` and `psd`.)

use peel_lyapunov::psd::Welch;
use peel_lyapunov::zero_one::zero_one_test;
use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::problems::Lorenz;
use peel_solver::{Problem, Rodas, RodasConfig, StepOutcome};

/// Section values `value(y)` at upward crossings of `g(y) = 0` over `[t0, t1]`, and `signal(y)`
/// sampled every `dt` into a Welch spectrum with segments of `seg` samples.
fn observe<P: Problem<N>, const N: usize>(
    p: &P,
    y0: [f64; N],
    (t0, t1): (f64, f64),
    g: impl Fn(&[f64; N]) -> f64 + Copy,
    value: impl Fn(&[f64; N]) -> f64,
    signal: impl Fn(&[f64; N]) -> f64,
    (dt, seg): (f64, usize),
) -> (Vec<f64>, Welch) {
    let cfg = RodasConfig::default();
    let mut s = Rodas::new(p, cfg, 0.0, y0).unwrap();
    s.integrate_to(t0).unwrap();
    s.set_stop_time(t1).unwrap();
    let mut ev = EventDetector::new(g, Direction::Rising);
    ev.prime(&s);
    let (mut series, mut welch, mut next) = (vec![], Welch::new(seg), t0);
    loop {
        let out = s.step().unwrap();
        while next <= s.t() {
            welch.push(signal(&s.dense_output(next)));
            next += dt;
        }
        if let Some(c) = ev.check(&s) {
            series.push(value(&c.y));
        }
        if out == StepOutcome::ReachedStop {
            return (series, welch);
        }
    }
}

/// Lorenz: x at the upward crossings of z = 27 (about 1.3 per unit time), 2000 of them: K near
/// 1 (Gottwald & Melbourne 2004 report K ≈ 1 for the Lorenz attractor); x(t) is broadband.
#[test]
fn lorenz_is_chaotic_by_both_indicators() {
    let p = Lorenz::CLASSICAL;
    let (series, welch) = observe(
        &p,
        Lorenz::Y0,
        (50.0, 1700.0),
        |y: &[f64; 3]| y[2] - 27.0,
        |y| y[0],
        |y| y[0],
        (0.05, 1024),
    );
    assert!(series.len() > 2000, "{} crossings", series.len());
    let k = zero_one_test(&series, 100, 1e-5).unwrap();
    assert!(k.k > 0.9 && k.k_iqr < 0.2, "{k:?}");
    assert_eq!(k.period, None, "a chaotic series does not repeat");
    let b = welch.summary(0.02).unwrap().broadband_fraction;
    assert!(b > 0.1, "broadband fraction {b}");
}

/// The tape model: u at the slips (v = V upward) and F(t) every 2 ms. At (1e-2, 0.1, 1) K near
/// 1 and a broadband spectrum (B > 0.03, the classifier's `broadband_chaotic`; measured 0.085);
/// on the 4-slip cycle at (1e-2, 1e-2, 1) K near 0 and lines (B < 0.01, `broadband_lines`;
/// measured 5.7e-3: the slips' harmonics spread over more than the top 2 % of the bins).
#[test]
fn tape_chaotic_and_periodic_points_by_both_indicators() {
    for (m, chaotic, t_end) in [(0.1, true, 300.0), (1e-2, false, 200.0)] {
        let model = TapeModel::new(Params::new(1e-2, m, 1.0).unwrap()).unwrap();
        let (series, welch) = observe(
            &model,
            model.perturbed_start(0.01),
            (100.0, t_end),
            |y: &[f64; 4]| y[3] - 1.0,
            |y| y[2],
            |y| 1000.0 * y[2],
            (2e-3, 4096),
        );
        let k = zero_one_test(&series, 100, 1e-5).unwrap();
        let b = welch.summary(0.02).unwrap().broadband_fraction;
        eprintln!("m = {m}: {} slips, {k:?}, broadband {b:.2e}", series.len());
        if chaotic {
            assert!(k.k > 0.9, "{k:?}");
            assert!(b > 0.03, "{b}");
            assert_eq!(k.period, None, "{k:?}");
        } else {
            assert!(k.k < 0.1, "{k:?}");
            assert_eq!(k.period, Some(4), "the 4-slip cycle repeats: {k:?}");
            assert!(b < 1e-2, "{b}");
        }
    }
}
