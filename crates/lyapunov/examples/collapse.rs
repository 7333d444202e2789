//! Does the model or the integrator stop the step at (4.22e-2, 1e-4, 4)? The classifier's
//! measurement there (NDF with tangents, rtol 1e-9 after the flow-defect re-check) ended with
//! "step size too small" at t = 1514.275 s, h = 1.1e-11, at the state below
//! (results/overnight-v4 at d89fbae). From that state, the state alone is integrated for
//! `T` s by the NDF and by Rodas4 at `rtol` (atol rtol/100); each prints its steps, its
//! smallest step after the first 1e-3 s, and how it ended. Then the classifier's
//! measurement itself from there: the NDF with the exact zero and two more columns,
//! tangent tolerance 100 rtol, growth cap 0.5, for `T` s.
//!
//! `cargo run --profile ci -p peel-lyapunov --example collapse -- [rtol] [T] [t0]`
//!
//! `t0` is the start time (default 0; the collapse happened at 1514.2751741260402 s, where
//! the smallest step then allowed, `1e-14 · |t|`, was 1.5e-11 s; now 10 ε |t|).

use peel_lyapunov::{spectrum, Integrator, Settings, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::events::StepView;
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome};

const AT_COLLAPSE: [f64; 4] = [
    -0.450_035_106_284_693_4,
    31.439_047_618_615_415,
    0.587_828_345_542_713_6,
    4.035_085_865_747_201,
];

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().expect("a number"));
    let (rtol, t_end, t0) = (num(0, 1e-9), num(1, 5.0), num(2, 0.0));
    let p = Params::new(0.042_169_650_342_9, 1e-4, 4.0).expect("parameters");
    let model = TapeModel::new(p).expect("model");
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    let mut r = Rodas::new(&model, cfg.clone(), t0, AT_COLLAPSE).expect("Rodas4");
    r.set_stop_time(t0 + t_end).expect("stop");
    report("Rodas4", &mut r, |s| s.step().map_err(|e| e.to_string()));
    let mut b = Bdf::ndf(&model, cfg.common.clone(), t0, AT_COLLAPSE).expect("NDF");
    b.set_stop_time(t0 + t_end).expect("stop");
    report("NDF", &mut b, |s| s.step().map_err(|e| e.to_string()));
    let tcfg = cfg
        .clone()
        .with_tangent_tol(100.0 * rtol, 100.0 * rtol)
        .with_tangent_growth_cap(Some(0.5));
    for integrator in [Integrator::Ndf, Integrator::Rosenbrock] {
        let settings = Settings {
            k: 3,
            transient: 0.0,
            tangent_transient: 0.0,
            t_measure: t_end,
            tau: 0.0,
            n_blocks: 2,
            history_dt: 0.0,
            zero: ZeroMode::Exact,
            integrator,
            ..Settings::default()
        };
        match spectrum(&model, &tcfg, t0, AT_COLLAPSE, &settings, None) {
            Ok(sp) => println!(
                "{integrator:?} with tangents: exponents {:?}, {} steps",
                sp.exponents, sp.stats.n_accepted
            ),
            Err(e) => println!("{integrator:?} with tangents: {e}"),
        }
    }
}

fn report<S: StepView<4>>(
    name: &str,
    s: &mut S,
    mut step: impl FnMut(&mut S) -> Result<StepOutcome, String>,
) {
    let t0 = s.t();
    let (mut n, mut h_min, mut t_min, mut v_min) = (0u64, f64::INFINITY, 0.0, f64::INFINITY);
    let end = loop {
        match step(s) {
            Ok(StepOutcome::ReachedStop) => break "reached the end".to_string(),
            Ok(_) => {}
            Err(e) => break e,
        }
        n += 1;
        let h = s.t() - s.t_prev();
        if s.t() > t0 + 1e-3 && h < h_min {
            (h_min, t_min) = (h, s.t());
        }
        v_min = v_min.min(s.y()[3]);
    };
    println!(
        "{name}: {n} steps, smallest h {h_min:.3e} at t = {t_min:.6} s, smallest v {v_min:.4e}, \
         t = {:.6} s: {end}",
        s.t()
    );
}
