//! What a Lyapunov spectrum of the tape model costs, and what the tangent error control buys.
//!
//! `cargo bench -p peel-lyapunov --bench lyapunov` (plain harness: prints a table).
//!
//! At `(I, m, V)` = `(1e-2, 0.1, 1)` over `T1` measured seconds and at `(1e-3, 1e-4, 1)` over
//! `T2`, `rtol = 1e-8`, `atol = 1e-10`, from the fixed point with `v` raised by 1%: a 20 s
//! state-only transient and a 10 s tangent transient (neither timed), then the measured window
//! with QR after every step (`Settings::default().tau = 0`) and the trace quadrature, timed.
//! Rows: state only (no tangents), and `k` = 1, 2, 4 tangent columns with the tangent error
//! control on (the default) and off (`Config::with_tangent_error_control(false)`).
//! Each configuration is run `R` times, round robin (the machine is shared); the table gives
//! the median wall time, and the exponents, `⟨trace J⟩` and the Liouville mismatch (k = 4).
//!
//! Environment: `PEEL_LYAP_T1` (default 100 s), `PEEL_LYAP_T2` (default 10 s),
//! `PEEL_LYAP_REPEATS` (default 3). Without `--bench` (`cargo test --benches`) it runs a
//! short smoke version.

use peel_lyapunov::{Settings, Spectrum, Tracker};
use peel_model::{Params, TapeModel};
use peel_solver::{Config, Rodas, Stats, StepOutcome};
use std::hint::black_box;
use std::time::Instant;

const T_TRANSIENT: f64 = 20.0;

fn config(tangent_control: bool) -> Config {
    Config::default()
        .with_rtol(1e-8)
        .with_atol(1e-10)
        .with_tangent_error_control(tangent_control)
}

fn env_f64(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// One configuration: `k = 0` is the state-only baseline.
#[derive(Clone, Copy)]
struct Case {
    k: usize,
    tangent_control: bool,
}

impl Case {
    fn name(&self) -> String {
        match (self.k, self.tangent_control) {
            (0, _) => "state only".into(),
            (k, true) => format!("k={k}, tangent ctrl on"),
            (k, false) => format!("k={k}, tangent ctrl off"),
        }
    }
}

/// The measured window's work, wall time, and (with tangents) the estimate.
struct Run {
    wall: f64,
    stats: Stats,
    spectrum: Option<Spectrum>,
}

fn diff(a: &Stats, b: &Stats) -> Stats {
    Stats {
        n_steps: a.n_steps - b.n_steps,
        n_accepted: a.n_accepted - b.n_accepted,
        n_rejected: a.n_rejected - b.n_rejected,
        n_domain_rejections: a.n_domain_rejections - b.n_domain_rejections,
        n_rhs: a.n_rhs - b.n_rhs,
        n_jac: a.n_jac - b.n_jac,
        n_jac_derivative: a.n_jac_derivative - b.n_jac_derivative,
        n_lu: a.n_lu - b.n_lu,
        n_solve: a.n_solve - b.n_solve,
    }
}

fn run(model: &TapeModel, y_att: [f64; 4], t_tan: f64, t_measure: f64, case: Case) -> Run {
    let cfg = config(case.tangent_control);
    let t0 = T_TRANSIENT;
    if case.k == 0 {
        // Same window as the tangent runs: after the (untimed) tangent-transient time.
        let mut s = Rodas::new(model, cfg, t0, y_att).unwrap();
        s.integrate_to(t0 + t_tan).unwrap();
        let st0 = *s.stats();
        let start = Instant::now();
        black_box(s.integrate_to(t0 + t_tan + t_measure).unwrap());
        let wall = start.elapsed().as_secs_f64();
        return Run {
            wall,
            stats: diff(s.stats(), &st0),
            spectrum: None,
        };
    }
    let settings = Settings::default();
    let solver = Rodas::new(model, cfg, t0, y_att).unwrap();
    let block_len = t_measure / settings.n_blocks as f64 * (1.0 - 1e-9);
    let mut tr = Tracker::new(solver, case.k, settings.tau, block_len).unwrap();
    tr.set_stop_time(t0 + t_tan).unwrap();
    while tr.step().unwrap() == StepOutcome::Stepped {}
    tr.start_measuring();
    tr.set_stop_time(t0 + t_tan + t_measure).unwrap();
    let st0 = *tr.solver().stats();
    let start = Instant::now();
    while tr.step().unwrap() == StepOutcome::Stepped {}
    let wall = start.elapsed().as_secs_f64();
    let stats = diff(tr.solver().stats(), &st0);
    Run {
        wall,
        stats,
        spectrum: Some(tr.estimate()),
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench_point(
    label: &str,
    (i, m, v): (f64, f64, f64),
    t_tan: f64,
    t_measure: f64,
    repeats: usize,
) {
    let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
    let mut y0 = model.fixed_point();
    y0[3] *= 1.01;
    let mut s = Rodas::new(&model, config(true), 0.0, y0).unwrap();
    let y_att = s.integrate_to(T_TRANSIENT).unwrap();

    let mut cases = vec![Case {
        k: 0,
        tangent_control: true,
    }];
    for k in [1, 2, 4] {
        for tangent_control in [true, false] {
            cases.push(Case { k, tangent_control });
        }
    }
    let mut walls = vec![Vec::new(); cases.len()];
    let mut results: Vec<Option<Run>> = (0..cases.len()).map(|_| None).collect();
    for r in 0..repeats {
        for (c, case) in cases.iter().enumerate() {
            let out = run(&model, y_att, t_tan, t_measure, *case);
            eprintln!(
                "[{label} repeat {r}] {:<24} {:>9.3} s wall, {} accepted",
                case.name(),
                out.wall,
                out.stats.n_accepted
            );
            walls[c].push(out.wall);
            if let Some(prev) = &results[c] {
                // Deterministic: every repeat takes the same steps.
                assert_eq!(prev.stats, out.stats, "{}: runs differ", case.name());
            }
            results[c] = Some(out);
        }
    }

    println!(
        "\n== {label}: (I, m, V) = ({i:e}, {m:e}, {v}), tangent transient {t_tan} s, \
         measured T = {t_measure} s, median of {repeats} runs =="
    );
    println!(
        "| case | accepted steps | attempts | steps/sim s | wall (s) median [min, max] | ns/step | wall / state only | wall per sim s (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let wall_state = median(&mut walls[0].clone());
    for (c, case) in cases.iter().enumerate() {
        let res = results[c].as_ref().unwrap();
        let w = &mut walls[c];
        let med = median(w);
        let (lo, hi) = (w[0], w[w.len() - 1]);
        let st = res.stats;
        println!(
            "| {} | {} | {} | {:.0} | {med:.3} [{lo:.3}, {hi:.3}] | {:.0} | {:.2} | {:.2} |",
            case.name(),
            st.n_accepted,
            st.n_steps,
            st.n_accepted as f64 / t_measure,
            med * 1e9 / st.n_accepted as f64,
            med / wall_state,
            1e3 * med / t_measure,
        );
    }
    println!("\n| case | exponents (1/s) | stderr | sum | <trace J> | liouville_mismatch | rejected (domain) |");
    println!("|---|---|---|---|---|---|---|");
    for (c, case) in cases.iter().enumerate() {
        let res = results[c].as_ref().unwrap();
        let Some(sp) = &res.spectrum else { continue };
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let sum: f64 = sp.exponents.iter().sum();
        println!(
            "| {} | {} | {} | {sum:.4} | {:.4} | {} | {} ({}) |",
            case.name(),
            fmt(&sp.exponents),
            fmt(&sp.stderr),
            sp.trace_mean,
            sp.liouville_mismatch
                .map_or("-".into(), |x| format!("{x:.2e}")),
            res.stats.n_rejected,
            res.stats.n_domain_rejections,
        );
    }
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let (t1, t2, tt1, tt2, repeats) = if full {
        (
            env_f64("PEEL_LYAP_T1", 100.0),
            env_f64("PEEL_LYAP_T2", 10.0),
            env_f64("PEEL_LYAP_TT1", 10.0),
            env_f64("PEEL_LYAP_TT2", 1.0),
            env_f64("PEEL_LYAP_REPEATS", 3.0) as usize,
        )
    } else {
        (0.5, 0.01, 0.5, 0.01, 1)
    };
    let points = std::env::var("PEEL_LYAP_POINTS").unwrap_or_else(|_| "1,2".into());
    let start = Instant::now();
    if points.contains('1') {
        bench_point(
            "tape_I1e-2_m1e-1_V1",
            (1e-2, 0.1, 1.0),
            tt1,
            t1,
            repeats.max(1),
        );
    }
    if points.contains('2') {
        bench_point(
            "tape_I1e-3_m1e-4_V1",
            (1e-3, 1e-4, 1.0),
            tt2,
            t2,
            repeats.max(1),
        );
    }
    eprintln!("total {:.1} s", start.elapsed().as_secs_f64());
}
