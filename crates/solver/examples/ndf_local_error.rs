//! The NDF's local error estimate against the true local error, step by step, on the tape at
//! (1e-2, 1e-4, 4): every accepted step is repeated by Rodas4 at rtol 1e-13 from the step's
//! start state, and the steps whose true error (in the NDF's own scaled norm) exceeds
//! `ratio` times what the error test allows are printed with their order, size and state.
//!
//! `cargo run --profile ci -p peel-solver --example ndf_local_error -- [rtol] [T] [ratio]`
//! (defaults 1e-10, one period 0.2343 s, 3), from the committed sweep's `final_state`.

use peel_model::{Params, TapeModel};
use peel_solver::{Bdf, Rodas, RodasConfig};

const ON_CYCLE: [f64; 4] = [
    -0.233_642_318_355_493_6,
    11.636_748_313_545_19,
    0.412_144_153_753_553_2,
    4.014_450_570_444_87,
];

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("a number"))
        .collect();
    let rtol = a.first().copied().unwrap_or(1e-10);
    let t_end = a.get(1).copied().unwrap_or(0.234_254_990_732_210_9);
    let ratio = a.get(2).copied().unwrap_or(3.0);
    let atol = rtol * 1e-2;
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).expect("parameters")).expect("model");
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(atol)
        .with_max_steps(u64::MAX);
    let mut b = Bdf::ndf(&model, cfg.common.clone(), 0.0, ON_CYCLE).expect("NDF");
    b.set_stop_time(t_end).expect("stop");
    let norm = |e: &[f64; 4], y: &[f64; 4]| {
        ((0..4)
            .map(|i| (e[i] / (atol + rtol * y[i].abs())).powi(2))
            .sum::<f64>()
            / 4.0)
            .sqrt()
    };
    let (mut n, mut worst, mut above) = (0u64, 0.0f64, 0u64);
    let mut hist = [0u64; 8];
    while b.t() < t_end {
        let order = b.order();
        b.step().expect("NDF step");
        let (t0, t1) = (b.t_prev(), b.t());
        let rcfg = RodasConfig::default()
            .with_rtol(1e-13)
            .with_atol(1e-15)
            .with_h0((t1 - t0) / 4.0);
        let mut r = Rodas::new(&model, rcfg, t0, *b.y_prev()).expect("Rodas4");
        let want = r.integrate_to(t1).expect("reference step");
        let e: [f64; 4] = std::array::from_fn(|i| b.y()[i] - want[i]);
        let q = norm(&e, &want);
        n += 1;
        worst = worst.max(q);
        let bin = if q <= 0.0 {
            0
        } else {
            (q.log10() + 3.0).clamp(0.0, 7.0) as usize
        };
        hist[bin] += 1;
        if q > ratio {
            above += 1;
            println!(
                "t {t1:.9} order {order} h {:.3e} true err {q:.2e} y {:?}",
                t1 - t0,
                b.y()
            );
        }
    }
    println!("{n} steps, {above} with true error above {ratio}, worst {worst:.2e}");
    println!("histogram of log10(true err) from -3 (bins of 1 decade): {hist:?}");
    println!("{:?}", b.stats());
}
