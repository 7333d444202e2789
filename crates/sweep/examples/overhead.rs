//! The classifier's own cost per step: stage 2 (the transient's window sums, section event
//! check and budget tick) against the bare integrator over the same span from the same
//! state, which takes the very same steps. Both integrators, at (1e-2, 1e-4, 4) (the long
//! cycle, slips of microsecond steps) and (1e-3, 0.1, 2) (the torus), from the classifier's
//! `fixed_point` start (v raised by `perturb`), at the default rtol 1e-8, atol 1e-10.
//!
//! Each case runs `rounds` times, bare and staged in turn (so both see the same machine
//! load); printed are the median on-CPU ns per accepted step of each and the overhead,
//! (staged − bare) / bare, as a markdown table.
//!
//! `cargo run --profile ci -p peel-sweep --example overhead -- [rounds] [span]` (defaults
//! 7 rounds, 5 s).

use peel_model::{Params, TapeModel};
use peel_solver::Integrator;
use peel_sweep::classify::probe::{bare_span, transient_span};
use peel_sweep::ClassifierSettings;

fn cpu() -> f64 {
    cpu_time::ThreadTime::now().as_duration().as_secs_f64()
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = a.first().map_or(7, |s| s.parse().expect("rounds"));
    let span: f64 = a.get(1).map_or(5.0, |s| s.parse().expect("span"));
    println!(
        "| point (I, m, V) | integrator | steps | bare ns/step | stage 2 ns/step | overhead |"
    );
    println!("|---|---|---|---|---|---|");
    for (i, m, v) in [(1e-2, 1e-4, 4.0), (1e-3, 0.1, 2.0)] {
        let model = TapeModel::new(Params::new(i, m, v).expect("parameters")).expect("model");
        for integrator in [Integrator::Rosenbrock, Integrator::Ndf] {
            let s = ClassifierSettings {
                integrator,
                ..ClassifierSettings::default()
            };
            let mut y0 = model.fixed_point();
            y0[3] *= 1.0 + s.perturb;
            let (mut bare, mut staged, mut steps) = (vec![], vec![], 0);
            for _ in 0..rounds {
                let c0 = cpu();
                let b = bare_span(&model, &s, y0, span).expect("bare run");
                let c1 = cpu();
                let t = transient_span(&model, &s, y0, span).expect("stage 2");
                let c2 = cpu();
                assert_eq!(b.n_accepted, t.n_accepted, "the same steps");
                steps = b.n_accepted;
                bare.push((c1 - c0) / steps as f64 * 1e9);
                staged.push((c2 - c1) / steps as f64 * 1e9);
            }
            let (b, t) = (median(bare), median(staged));
            println!(
                "| ({i:e}, {m:e}, {v}) | {integrator:?} | {steps} | {b:.0} | {t:.0} | {:+.1} % |",
                (t - b) / b * 100.0
            );
        }
    }
}
