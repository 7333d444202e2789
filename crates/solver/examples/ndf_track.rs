//! Where does the NDF's trajectory leave the reference? From the committed `final_state` of
//! (1e-2, 1e-4, 4), the NDF and a Rodas4 reference (rtol 1e-13, dense output at the NDF's
//! step ends) run side by side; the step at which the error (scaled like the NDF's norm)
//! first exceeds each power of `jump` is printed.
//!
//! `cargo run --profile ci -p peel-solver --example ndf_track -- [rtol] [T] [jump] [ndf|rodas]`
//! (`rodas`: the same for Rodas4 at `rtol`, for comparison).

use peel_model::{Params, TapeModel};
use peel_solver::events::StepView;
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome, Tol};

const ON_CYCLE: [f64; 4] = [
    -0.233_642_318_355_493_6,
    11.636_748_313_545_19,
    0.412_144_153_753_553_2,
    4.014_450_570_444_87,
];

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().expect("a number"));
    let (rtol, t_end, jump) = (num(0, 1e-10), num(1, 1.0), num(2, 10.0));
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).expect("parameters")).expect("model");
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    if a.get(3).is_some_and(|w| w == "rodas") {
        let mut s = Rodas::new(&model, cfg.clone(), 0.0, ON_CYCLE).expect("Rodas4");
        s.set_stop_time(t_end).expect("stop");
        track(&model, &cfg, s, |s| (0, s.step().expect("Rodas4")), jump);
    } else {
        let mut s = Bdf::ndf(&model, cfg.common.clone(), 0.0, ON_CYCLE).expect("NDF");
        s.set_stop_time(t_end).expect("stop");
        track(
            &model,
            &cfg,
            s,
            |s| (s.order(), s.step().expect("NDF")),
            jump,
        );
    }
}

fn track<S: StepView<4>>(
    model: &TapeModel,
    cfg: &RodasConfig,
    mut s: S,
    mut adv: impl FnMut(&mut S) -> (usize, StepOutcome),
    jump: f64,
) {
    let rt = match cfg.common.rtol {
        Tol::Scalar(x) => x,
        Tol::Vector(_) => unreachable!("a scalar rtol"),
    };
    let at = rt * 1e-2;
    let rcfg = cfg.clone().with_rtol(1e-13).with_atol(1e-15);
    let mut r = Rodas::new(model, rcfg, 0.0, ON_CYCLE).expect("Rodas4");
    r.set_stop_time(f64::MAX).expect("stop");
    let (mut e_old, mut n, mut next) = (0.0f64, 0u64, jump);
    loop {
        let (order, out) = adv(&mut s);
        n += 1;
        while r.t() < s.t() {
            r.step().expect("Rodas4");
        }
        let want = r.dense_output(s.t());
        let e = ((0..4)
            .map(|i| ((s.y()[i] - want[i]) / (at + rt * want[i].abs())).powi(2))
            .sum::<f64>()
            / 4.0)
            .sqrt();
        if e > next {
            next *= jump;
            println!(
                "step {n} t {:.9} order {order} h {:.3e} err {e_old:.2e} -> {e:.2e}, y {:?}, ref {want:?}",
                s.t(),
                s.t() - s.t_prev(),
                s.y()
            );
        }
        e_old = e;
        if out == StepOutcome::ReachedStop {
            return;
        }
    }
}
