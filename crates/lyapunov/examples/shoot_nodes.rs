//! Newton shooting of the long cycle of (1e-2, 1e-4, 4) (the golden cycle of
//! `tests/data/`) with and without interior nodes in its delayed Hopf exit: per rtol the
//! nodes added, the condition number of Newton's first matrix, the residual history,
//! crossings, period, leading multiplier and cost (docs/long-cycle.md).
//!
//! ```text
//! cargo run --release -p peel-lyapunov --example shoot_nodes -- max_growth rtol...
//! ```
//!
//! `max_growth` `inf` shoots with one node per crossing; a finite one puts nodes into the
//! segments whose two runs land more than Newton's tolerance (1e-3 √rtol) apart.

use peel_lyapunov::{seed_condition, shoot, CoordinateSection, ShootingSettings};
use peel_model::{Params, TapeModel};
use peel_solver::events::Direction;
use peel_solver::RodasConfig;

const GOLDEN: &str = include_str!("../tests/data/tape-cycle-1e-2-1e-4-4.json");

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let g: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let points: Vec<[f64; 4]> = g["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| std::array::from_fn(|c| num(&p[c])))
        .collect();
    let durations: Vec<f64> = g["durations"].as_array().unwrap().iter().map(num).collect();
    let scale: [f64; 4] = std::array::from_fn(|c| num(&g["scale"][c]));
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).unwrap()).unwrap();
    let sec = CoordinateSection {
        index: 3,
        value: 4.0,
        direction: Direction::Rising,
    };
    for &rtol in &args[1..] {
        let cfg = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(rtol * 1e-2)
            .with_max_steps(u64::MAX)
            .with_tangent_tol(rtol, rtol * 1e-2);
        let settings = ShootingSettings {
            tol: 1e-3 * rtol.sqrt(),
            max_growth: args[0],
            ..ShootingSettings::default()
        };
        let (_, cond) =
            seed_condition(&model, &cfg, &sec, &points, &durations, &scale, &settings).unwrap();
        let t0 = std::time::Instant::now();
        let c = shoot(&model, &cfg, &sec, &points, &durations, &scale, &settings).unwrap();
        println!(
            "rtol {rtol:.0e}: nodes {}, condition {cond:.2e}, residuals {:?}, crossings {}, period {:.10}, |mu1| {:.4}, steps {}, {:.1} s",
            c.interior_nodes,
            c.residuals.iter().map(|r| format!("{r:.1e}")).collect::<Vec<_>>(),
            c.crossings,
            c.period,
            c.leading_modulus(),
            c.stats.n_steps,
            t0.elapsed().as_secs_f64()
        );
    }
}
