//! Does the NDF stay on the long cycle of (1e-2, 1e-4, 4) when started on it? From the
//! committed sweep's `final_state` (a Rodas4 trajectory on the cycle), integrate `T` s and
//! print the largest lag-34 distance of the upward crossings of v = V over the last 200
//! crossings, on the classifier's scales (as `section_noise` measures it from the fixed point).
//!
//! `cargo run --profile ci -p peel-solver --example ndf_cycle -- [rtol] [T] [rodas|ndf]`
//! (defaults 1e-10, 20 s, ndf; atol = rtol · 1e-2). `rodas <kick>`: Rodas4 restarted after
//! every crossing from its state with each component multiplied by `1 + kick · r`, `r`
//! pseudo-random in [−1, 1]: how far non-repeating errors of that size carry the section;
//! `rodas <kick> <every>`: the same every `every` s instead, at all phases of the cycle.

use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector, StepView};
use peel_solver::{Bdf, Rodas, RodasConfig, StepOutcome};

const ON_CYCLE: [f64; 4] = [
    -0.233_642_318_355_493_6,
    11.636_748_313_545_19,
    0.412_144_153_753_553_2,
    4.014_450_570_444_87,
];
const LAG: usize = 34;

fn crossings<S: StepView<4>>(
    mut s: S,
    mut adv: impl FnMut(&mut S) -> StepOutcome,
) -> Vec<[f64; 3]> {
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    ev.prime(&s);
    let mut pts = vec![];
    loop {
        let out = adv(&mut s);
        if let Some(c) = ev.check(&s) {
            pts.push([c.y[0], c.y[1], c.y[2]]);
        }
        if out == StepOutcome::ReachedStop {
            return pts;
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let rtol: f64 = a.first().map_or(1e-10, |s| s.parse().expect("rtol"));
    let t_end: f64 = a.get(1).map_or(20.0, |s| s.parse().expect("T"));
    let which = a.get(2).map_or("ndf", String::as_str);
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).expect("parameters")).expect("model");
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    let kick: f64 = a.get(3).map_or(0.0, |s| s.parse().expect("kick"));
    let pts = if which == "rodas" && kick > 0.0 {
        let every: f64 = a.get(4).map_or(0.0, |s| s.parse().expect("every"));
        kicked_rodas(&model, &cfg, t_end, kick, every)
    } else if which == "rodas" {
        let mut r = Rodas::new(&model, cfg, 0.0, ON_CYCLE).expect("Rodas4");
        r.set_stop_time(t_end).expect("stop");
        crossings(r, |s| s.step().expect("step"))
    } else {
        let mut b = Bdf::ndf(&model, cfg.common.clone(), 0.0, ON_CYCLE).expect("NDF");
        b.set_stop_time(t_end).expect("stop");
        crossings(b, |s| s.step().expect("step"))
    };
    let n = pts.len();
    assert!(n > 200 + LAG, "only {n} crossings");
    let mut sc = [1e-3, 1e-3, 1e-6];
    for q in &pts[n - 200..] {
        for c in 0..3 {
            sc[c] = f64::max(sc[c], q[c].abs());
        }
    }
    let dist = |i: usize| {
        (0..3)
            .map(|c| (pts[i][c] - pts[i - LAG][c]).abs() / sc[c])
            .fold(0.0, f64::max)
    };
    let blocks: Vec<String> = (LAG..n)
        .step_by(340)
        .map(|b| {
            format!(
                "{:.1e}",
                (b..(b + 340).min(n)).map(dist).fold(0.0, f64::max)
            )
        })
        .collect();
    println!(
        "{which} rtol {rtol:e}, {t_end} s: {n} crossings; lag-{LAG} distance per 340: {}",
        blocks.join(" ")
    );
}

/// Rodas4 restarted after every crossing (or every `every` s, when positive) from its
/// state perturbed by `kick` (relative).
fn kicked_rodas(
    model: &TapeModel,
    cfg: &RodasConfig,
    t_end: f64,
    kick: f64,
    every: f64,
) -> Vec<[f64; 3]> {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut rand = move || {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let (mut t, mut y) = (0.0, ON_CYCLE);
    let mut pts = vec![];
    while t < t_end {
        let mut r = Rodas::new(model, cfg.clone(), t, y).expect("Rodas4");
        let stop = if every > 0.0 {
            (t + every).min(t_end)
        } else {
            t_end
        };
        r.set_stop_time(stop).expect("stop");
        let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
        ev.prime(&r);
        loop {
            let out = r.step().expect("step");
            let hit = ev.check(&r);
            if let Some(c) = &hit {
                pts.push([c.y[0], c.y[1], c.y[2]]);
            }
            if (hit.is_some() && every <= 0.0) || out == StepOutcome::ReachedStop {
                break;
            }
        }
        t = r.t();
        y = std::array::from_fn(|i| r.y()[i] * (1.0 + kick * rand()));
    }
    pts
}
