//! The NDF's trajectory on the tape converges with the tolerance where the problem lets any
//! integrator's converge: at (1e-2, 1e-4, 4), from the committed sweep's `final_state` on the
//! long cycle, the section point (α, ω, u at the upward crossing of v = V) of the 17th
//! crossing (t = 0.0387 s, the last before the long stick and the slip at t ≈ 0.12 s whose
//! growing v oscillation amplifies every integrator's error about 1e5-fold in 5 ms; see
//! `examples/ndf_precision.rs`) against Rodas4 at rtol 1e-13.

use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome};

/// `final_state` of (1e-2, 1e-4, 4) in results/paper-fig5/points.jsonl.
const ON_CYCLE: [f64; 4] = [
    -0.233_642_318_355_493_6,
    11.636_748_313_545_19,
    0.412_144_153_753_553_2,
    4.014_450_570_444_87,
];
const T_END: f64 = 0.04;
const CROSSING: usize = 17;

fn cfg(rtol: f64) -> RodasConfig {
    RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX)
}

/// The section points up to `T_END`; `ndf` false: Rodas4.
fn section(model: &TapeModel, rtol: f64, ndf: bool) -> Vec<[f64; 3]> {
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    let mut pts = vec![];
    let mut push = |c: Option<peel_solver::events::Crossing<4>>| {
        if let Some(c) = c {
            pts.push([c.y[0], c.y[1], c.y[2]]);
        }
    };
    if ndf {
        let mut s = Bdf::ndf(model, cfg(rtol).common, 0.0, ON_CYCLE).unwrap();
        s.set_stop_time(T_END).unwrap();
        ev.prime(&s);
        while s.step().unwrap() == StepOutcome::Stepped {
            push(ev.check(&s));
        }
        push(ev.check(&s));
    } else {
        let mut s = Rodas::new(model, cfg(rtol), 0.0, ON_CYCLE).unwrap();
        s.set_stop_time(T_END).unwrap();
        ev.prime(&s);
        while s.step().unwrap() == StepOutcome::Stepped {
            push(ev.check(&s));
        }
        push(ev.check(&s));
    }
    pts
}

/// Tolerance proportionality on the tape: the error of the 17th section point falls with
/// `rtol` as a convergent code with error-per-step control does. Such a code holds the local
/// error `C h^{k+1}` of order `k` at `rtol`, so `h ∝ rtol^{1/(k+1)}`, and the global error,
/// `h^k` times a constant, goes as `rtol^{k/(k+1)}`: slope 0.67 at order 2, 0.83 at order 5.
/// Hence slope > 0.6 and a fall by more than 300 over the four decades (0.67 gives 460). Measured: slope 0.70, a fall by 660
/// (5.3e-7 at 1e-6, 8.0e-10 at 1e-10).
#[test]
fn ndf_section_point_error_follows_the_tolerance() {
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).unwrap()).unwrap();
    let want = section(&model, 1e-13, false);
    assert!(want.len() >= CROSSING, "{} crossings", want.len());
    let w = want[CROSSING - 1];
    let floor = [1e-3, 1e-3, 1e-6];
    let rtols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let errs: Vec<f64> = rtols
        .iter()
        .map(|&rtol| {
            let pts = section(&model, rtol, true);
            assert_eq!(pts.len(), want.len(), "rtol {rtol:e}: crossings");
            let y = pts[CROSSING - 1];
            (0..3)
                .map(|c| (y[c] - w[c]).abs() / w[c].abs().max(floor[c]))
                .fold(0.0, f64::max)
        })
        .collect();
    // Least-squares slope of log10(error) against log10(rtol).
    let xs: Vec<f64> = rtols.iter().map(|r| r.log10()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.log10()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let slope = sxy / sxx;
    println!("errors {errs:?}, slope {slope:.3}");
    assert!(slope > 0.6, "slope {slope}, errors {errs:?}");
    assert!(errs[4] < errs[0] / 300.0, "errors {errs:?}");
}
