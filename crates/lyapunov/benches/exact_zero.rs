//! What the exact zero, the flow-direction defect and the tangent growth cap cost.
//!
//! `cargo bench -p peel-lyapunov --bench exact_zero` (plain harness: prints a markdown table).
//!
//! At three points of the tape model, from a state on the attractor (a state-only transient,
//! not timed: 100 s, and 400 s at (1e-2, 1e-4, 4), whose attractor comes after a 260-s
//! spiral), three tangent columns integrated with the state over a window (QR every step,
//! rtol 1e-8, tangents in the error control at 1e-6), in four modes: the zero measured like
//! the other exponents (the old way), the exact zero without and with the growth cap (the
//! default), and the exact zero with the cap at rtol 1e-9 (what the classifier escalates to
//! where the defect is too large). Round robin over `PEEL_EZ_REPEATS` (default 3) runs: the
//! median on-CPU time of the thread, steps, steps the cap shortened, the defect, and the
//! exponents. Windows: `PEEL_EZ_T` = 20 s at m = 0.1, `PEEL_EZ_T_STIFF` = 5 s at m = 1e-4.
//! Without `--bench` (`cargo test --benches`) a 0.2-s smoke version.

use cpu_time::ThreadTime;
use peel_lyapunov::{Spectrum, Tracker, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::{Rodas, RodasConfig, StepOutcome};

#[derive(Clone, Copy)]
struct Mode {
    name: &'static str,
    zero: ZeroMode,
    cap: Option<f64>,
    rtol: f64,
}

const MODES: [Mode; 4] = [
    Mode {
        name: "measured zero, no cap",
        zero: ZeroMode::Measured,
        cap: None,
        rtol: 1e-8,
    },
    Mode {
        name: "exact zero, no cap",
        zero: ZeroMode::Exact,
        cap: None,
        rtol: 1e-8,
    },
    Mode {
        name: "exact zero, cap 0.5",
        zero: ZeroMode::Exact,
        cap: Some(0.5),
        rtol: 1e-8,
    },
    Mode {
        name: "exact zero, cap 0.5, rtol 1e-9",
        zero: ZeroMode::Exact,
        cap: Some(0.5),
        rtol: 1e-9,
    },
];

fn env_f64(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn run(model: &TapeModel, y: [f64; 4], t: f64, mode: Mode) -> (f64, Spectrum) {
    let cfg = RodasConfig::default()
        .with_rtol(mode.rtol)
        .with_atol(mode.rtol * 1e-2)
        .with_tangent_growth_cap(mode.cap);
    let solver = Rodas::new(model, cfg, 0.0, y).unwrap();
    let mut tr = Tracker::new(solver, 3, 0.0, mode.zero, t / 10.0).unwrap();
    tr.start_measuring().unwrap();
    tr.set_stop_time(t).unwrap();
    let cpu = ThreadTime::now();
    while tr.step().unwrap() == StepOutcome::Stepped {}
    (cpu.elapsed().as_secs_f64(), tr.estimate(5))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let bench = std::env::args().any(|a| a == "--bench");
    let repeats = if bench {
        env_f64("PEEL_EZ_REPEATS", 3.0) as usize
    } else {
        1
    };
    let (t, t_stiff) = if bench {
        (env_f64("PEEL_EZ_T", 20.0), env_f64("PEEL_EZ_T_STIFF", 5.0))
    } else {
        (0.2, 0.05)
    };
    println!("| point | mode | window (s) | on-CPU (s), median | vs measured zero | steps | capped steps | defect (1/s) | exponents (1/s) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (i, m, v, transient, window) in [
        (1e-2, 0.1, 1.0, 100.0, t),
        (1e-3, 1e-4, 1.0, 100.0, t_stiff),
        (1e-2, 1e-4, 4.0, 400.0, t_stiff),
    ] {
        let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
        let transient = if bench { transient } else { 1.0 };
        let mut s = Rodas::new(
            &model,
            RodasConfig::default(),
            0.0,
            model.perturbed_start(0.01),
        )
        .unwrap();
        let y = s.integrate_to(transient).unwrap();
        let mut cpu = vec![vec![]; MODES.len()];
        let mut last: Vec<Option<Spectrum>> = vec![None; MODES.len()];
        for _ in 0..repeats {
            for (c, &mode) in MODES.iter().enumerate() {
                let (secs, sp) = run(&model, y, window, mode);
                cpu[c].push(secs);
                last[c] = Some(sp);
            }
        }
        let base = median(cpu[0].clone());
        for (c, mode) in MODES.iter().enumerate() {
            let sp = last[c].as_ref().unwrap();
            let med = median(cpu[c].clone());
            println!(
                "| ({i}, {m}, {v}) | {} | {window} | {med:.3} | {:.2}× | {} | {} | {} | {} |",
                mode.name,
                med / base,
                sp.stats.n_steps,
                sp.stats.n_growth_capped,
                sp.flow_defect
                    .map_or("—".into(), |d| format!("{:+.2e}", d.rate)),
                sp.exponents
                    .iter()
                    .map(|e| format!("{e:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
}
