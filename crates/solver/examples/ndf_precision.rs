//! Work–precision of the NDF on the tape at (1e-2, 1e-4, 4), whose attractor is a long
//! cycle of 34 section crossings (T ≈ 0.2343 s): the error of the section point (α, ω, u at
//! the upward crossing of v = V) at t ≈ 0.1 s and one period and ten after the first crossing,
//! against a Rodas4 reference at rtol 1e-13, per tolerance, as a markdown table. A section
//! point is free of the phase error that makes the end state at a fixed time meaningless
//! here (the orbit's slips amplify a phase shift into an O(1) state difference).
//!
//! `cargo run --profile ci -p peel-solver --example ndf_precision -- [each] [rtol...]`
//! (default rtol 1e-6 … 1e-12; `each`: also the error at every crossing of the first period). The start is the committed sweep's `final_state` at
//! (1e-2, 1e-4, 4) (results/paper-fig5/points.jsonl), on the attractor; `atol = rtol · 1e-2`,
//! as the classifier and `section_noise` take it. Errors are relative to the classifier's
//! scales (magnitudes with floors 1e-3, 1e-3, 1e-6).

use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector, StepView};
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome};

/// `final_state` of (1e-2, 1e-4, 4) in results/paper-fig5/points.jsonl.
const ON_CYCLE: [f64; 4] = [
    -0.233_642_318_355_493_6,
    11.636_748_313_545_19,
    0.412_144_153_753_553_2,
    4.014_450_570_444_87,
];
/// Ten periods and a margin (T = 0.2343 s).
const T_END: f64 = 2.40;
const REFERENCE_RTOL: f64 = 1e-13;
/// The period of the cycle (the committed sweep's `period`).
const PERIOD: f64 = 0.234_254_990_732_210_9;
/// The last crossing (t = 0.0387 s) before the long stick and the slip at t ≈ 0.116–0.122 s,
/// whose growing v oscillation amplifies any error, Rodas4's as much as the NDF's, about
/// 1e5-fold in 5 ms (`ndf_track`): up to it the section points converge with `rtol`, after
/// it no integrator's do at rtol ≥ 1e-12.
const BEFORE_SLIP: f64 = 0.0387;

fn cfg(rtol: f64) -> RodasConfig {
    RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX)
}

/// The section points `(t, α, ω, u)` up to `T_END`.
fn crossings<S: StepView<4>>(
    mut s: S,
    mut adv: impl FnMut(&mut S) -> StepOutcome,
) -> Vec<[f64; 4]> {
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    ev.prime(&s);
    let mut pts = vec![];
    loop {
        let out = adv(&mut s);
        if let Some(c) = ev.check(&s) {
            pts.push([c.t, c.y[0], c.y[1], c.y[2]]);
        }
        if out == StepOutcome::ReachedStop {
            return pts;
        }
    }
}

/// The largest error of `(α, ω, u)` at the reference's crossing nearest to `t`, on the
/// classifier's scales. The crossing is the one nearest in time to the reference's: in
/// the slip the orbit's v oscillates about V with a growing amplitude, and whether one of
/// its shallow upward crossings exists differs between integrators, so counting crossings
/// would compare different points.
fn error(pts: &[[f64; 4]], want: &[[f64; 4]], t: f64) -> f64 {
    let nearest = |p: &[[f64; 4]], t: f64| {
        *p.iter()
            .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
            .expect("crossings")
    };
    let w = nearest(want, t);
    let y = nearest(pts, w[0]);
    let floor = [1e-3, 1e-3, 1e-6];
    (1..4)
        .map(|c| (y[c] - w[c]).abs() / w[c].abs().max(floor[c - 1]))
        .fold(0.0, f64::max)
}

fn ndf(model: &TapeModel, rtol: f64) -> (Vec<[f64; 4]>, u64) {
    let mut s = Bdf::ndf(model, cfg(rtol).common, 0.0, ON_CYCLE).expect("NDF");
    s.set_stop_time(T_END).expect("stop");
    let mut steps = 0;
    let pts = crossings(s, |s| {
        steps += 1;
        s.step().expect("NDF")
    });
    (pts, steps)
}

fn rodas(model: &TapeModel, rtol: f64) -> (Vec<[f64; 4]>, u64) {
    let mut s = Rodas::new(model, cfg(rtol), 0.0, ON_CYCLE).expect("Rodas4");
    s.set_stop_time(T_END).expect("stop");
    let mut steps = 0;
    let pts = crossings(s, |s| {
        steps += 1;
        s.step().expect("Rodas4")
    });
    (pts, steps)
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let each = args.first().is_some_and(|a| a == "each");
    if each {
        args.remove(0);
    }
    let rtols: Vec<f64> = if args.is_empty() {
        vec![1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
    } else {
        args.iter().map(|s| s.parse().expect("a number")).collect()
    };
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).expect("parameters")).expect("model");
    let (want, _) = rodas(&model, REFERENCE_RTOL);
    println!(
        "(I, m, V) = (1e-2, 1e-4, 4): section-point error at t ≈ {BEFORE_SLIP} s, one period \
         and ten after the first crossing, against Rodas4 at rtol {REFERENCE_RTOL:e}\n"
    );
    println!(
        "| rtol | NDF, {BEFORE_SLIP} s | NDF, 1 T | NDF, 10 T | NDF steps | Rodas4, {BEFORE_SLIP} s \
         | Rodas4, 1 T | Rodas4, 10 T | Rodas4 steps |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for rtol in rtols {
        let (p_n, s_n) = ndf(&model, rtol);
        let (p_r, s_r) = rodas(&model, rtol);
        if each {
            for w in want.iter().take_while(|w| w[0] < want[0][0] + PERIOD) {
                println!(
                    "  crossing at t {:.6}: NDF {:.2e}, Rodas4 {:.2e}",
                    w[0],
                    error(&p_n, &want, w[0]),
                    error(&p_r, &want, w[0])
                );
            }
        }
        let at = [BEFORE_SLIP, want[0][0] + PERIOD, want[0][0] + 10.0 * PERIOD];
        let [a, b, c] = at.map(|t| error(&p_n, &want, t));
        let [d, e, f] = at.map(|t| error(&p_r, &want, t));
        println!(
            "| {rtol:.0e} | {a:.2e} | {b:.2e} | {c:.2e} | {s_n} | {d:.2e} | {e:.2e} | {f:.2e} | {s_r} |"
        );
    }
}
