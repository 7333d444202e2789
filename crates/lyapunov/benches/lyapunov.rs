//! What a Lyapunov spectrum of the tape model costs, and what the tangent error control buys.
//!
//! `cargo bench -p peel-lyapunov --bench lyapunov` (plain harness: prints markdown tables).
//!
//! `rtol = 1e-8`, `atol = 1e-10`, from the fixed point with `v` raised by 1%: a 20 s
//! state-only transient and a tangent transient (neither timed), then the measured window with
//! QR after every step (`Settings::default().tau = 0`) and the trace quadrature, timed.
//! Rows: state only (no tangents), and `k` = 1..4 tangent columns with the tangent error
//! control on (the default) and off (`RodasConfig::with_tangent_error_control(false)`). The table
//! gives steps, ns per step, the median on-CPU time of the thread (`CLOCK_THREAD_CPUTIME_ID`)
//! and the median wall time over `R` runs (round robin; the machine is shared and
//! oversubscribed, so wall time includes waiting for a core), the exponents, `⟨trace J⟩` and the Liouville mismatch (k = 4); for k = 3 also the
//! fourth exponent from Liouville, `⟨tr J⟩ − λ1 − λ2 − λ3`.
//!
//! Windows (the cost is linear in T, so longer runs scale from these):
//! - `(1e-2, 0.1, 1)`: tangent transient `PEEL_LYAP_TT1` = 10 s, measured `PEEL_LYAP_T1` =
//!   100 s (k = 4 with control: `PEEL_LYAP_T1_STIFF`, default the same).
//! - `(1e-3, 1e-4, 1)`: tangent transient `PEEL_LYAP_TT2` = 0.02 s, measured `PEEL_LYAP_T2` =
//!   10 s, but k = 4 with tangent control over `PEEL_LYAP_T2_STIFF` = 0.1 s only: its steps
//!   follow the fastest contracting direction (λ ~ −7e6 1/s), ~4e7 steps per simulated second.
//!
//! `PEEL_LYAP_REPEATS` (default 3), `PEEL_LYAP_POINTS` (default "1,2"). Without `--bench`
//! (`cargo test --benches`) it runs a short smoke version.

use cpu_time::ThreadTime;
use peel_lyapunov::{Settings, Spectrum, Tracker, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::{Rodas, RodasConfig, Stats, StepOutcome};
use std::hint::black_box;
use std::time::Instant;

const T_TRANSIENT: f64 = 20.0;

fn config(tangent_control: bool) -> RodasConfig {
    RodasConfig::default()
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
    /// On-CPU time of the thread (s): the machine is shared and oversubscribed, so wall time
    /// includes waiting for a core.
    cpu: f64,
    stats: Stats,
    spectrum: Option<Spectrum>,
}

fn diff(a: &Stats, b: &Stats) -> Stats {
    *a - *b
}

fn run(
    model: &TapeModel,
    (t0, y_att): (f64, [f64; 4]),
    t_tan: f64,
    t_measure: f64,
    case: Case,
) -> Run {
    let cfg = config(case.tangent_control);
    if case.k == 0 {
        // Same window as the tangent runs: after the (untimed) tangent-transient time.
        let mut s = Rodas::new(model, cfg, t0, y_att).unwrap();
        s.integrate_to(t0 + t_tan).unwrap();
        let st0 = *s.stats();
        let cpu = ThreadTime::now();
        let start = Instant::now();
        black_box(s.integrate_to(t0 + t_tan + t_measure).unwrap());
        let wall = start.elapsed().as_secs_f64();
        return Run {
            wall,
            cpu: cpu.elapsed().as_secs_f64(),
            stats: diff(s.stats(), &st0),
            spectrum: None,
        };
    }
    let settings = Settings::default();
    let solver = Rodas::new(model, cfg, t0, y_att).unwrap();
    let block_len = t_measure / settings.n_blocks as f64 * (1.0 - 1e-9);
    // Measured zero: the bench times k generic columns, the cost that grows with k.
    let mut tr = Tracker::new(solver, case.k, settings.tau, ZeroMode::Measured, block_len).unwrap();
    tr.set_stop_time(t0 + t_tan).unwrap();
    while tr.step().unwrap() == StepOutcome::Stepped {}
    tr.start_measuring().unwrap();
    tr.set_stop_time(t0 + t_tan + t_measure).unwrap();
    let st0 = *tr.solver().stats();
    let cpu = ThreadTime::now();
    let start = Instant::now();
    while tr.step().unwrap() == StepOutcome::Stepped {}
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu.elapsed().as_secs_f64();
    let stats = diff(tr.solver().stats(), &st0);
    Run {
        wall,
        cpu,
        stats,
        spectrum: Some(tr.estimate(settings.n_blocks)),
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Measured window of a case: `t_stiff` for the expensive one (the full spectrum, k = 4,
/// under tangent error control), `t_measure` for the rest.
struct Windows {
    /// State-only transient (s).
    t0: f64,
    t_tan: f64,
    t_measure: f64,
    t_stiff: f64,
}

impl Windows {
    fn of(&self, case: Case) -> f64 {
        if case.k == 4 && case.tangent_control {
            self.t_stiff
        } else {
            self.t_measure
        }
    }
}

fn bench_point(label: &str, (i, m, v): (f64, f64, f64), win: &Windows, repeats: usize) {
    let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
    let mut y0 = model.fixed_point();
    y0[3] *= 1.01;
    let mut s = Rodas::new(&model, config(true), 0.0, y0).unwrap();
    let y_att = s.integrate_to(win.t0).unwrap();

    let mut cases = vec![Case {
        k: 0,
        tangent_control: true,
    }];
    for k in [1, 2, 3, 4] {
        for tangent_control in [true, false] {
            cases.push(Case { k, tangent_control });
        }
    }
    let mut walls = vec![Vec::new(); cases.len()];
    let mut cpus = vec![Vec::new(); cases.len()];
    let mut results: Vec<Option<Run>> = (0..cases.len()).map(|_| None).collect();
    for r in 0..repeats {
        for (c, case) in cases.iter().enumerate() {
            let out = run(&model, (win.t0, y_att), win.t_tan, win.of(*case), *case);
            eprintln!(
                "[{label} repeat {r}] {:<24} {:>9.3} s on-CPU, {:>9.3} s wall, {} accepted",
                case.name(),
                out.cpu,
                out.wall,
                out.stats.n_accepted
            );
            walls[c].push(out.wall);
            cpus[c].push(out.cpu);
            if let Some(prev) = &results[c] {
                // Deterministic: every repeat takes the same steps.
                assert_eq!(prev.stats, out.stats, "{}: runs differ", case.name());
            }
            results[c] = Some(out);
        }
    }

    println!(
        "\n== {label}: (I, m, V) = ({i:e}, {m:e}, {v}), {} s transient, tangent transient {} s, \
         median of {repeats} runs; ns/step and ratios from on-CPU time ==",
        win.t0, win.t_tan
    );
    println!(
        "| case | measured T (s) | accepted steps | attempts | steps per sim s | on-CPU (s) median [min, max] | wall (s) median | ns/step | ns/step vs state only | on-CPU per sim s (ms) | per sim s vs state only |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let state = results[0].as_ref().unwrap();
    let state_cpu = median(&mut cpus[0].clone());
    let state_ns = state_cpu * 1e9 / state.stats.n_accepted as f64;
    let state_per_s = state_cpu / win.of(cases[0]);
    for (c, case) in cases.iter().enumerate() {
        let res = results[c].as_ref().unwrap();
        let t = win.of(*case);
        let w = &mut cpus[c];
        let med = median(w);
        let (lo, hi) = (w[0], w[w.len() - 1]);
        let wall = median(&mut walls[c]);
        let st = res.stats;
        let ns = med * 1e9 / st.n_accepted as f64;
        println!(
            "| {} | {t} | {} | {} | {:.0} | {med:.3} [{lo:.3}, {hi:.3}] | {wall:.3} | {ns:.0} | {:.2} | {:.1} | {:.1} |",
            case.name(),
            st.n_accepted,
            st.n_steps,
            st.n_accepted as f64 / t,
            ns / state_ns,
            1e3 * med / t,
            med / t / state_per_s,
        );
    }
    println!(
        "\n| case | exponents (1/s) | stderr | sum | <trace J> | liouville_mismatch | λ_4 = <tr J> − Σλ (k = 3) |"
    );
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
        let from_liouville = if case.k == 3 {
            format!("{:.4}", sp.trace_mean - sum)
        } else {
            "-".into()
        };
        println!(
            "| {} | {} | {} | {sum:.4} | {:.4} | {} | {from_liouville} |",
            case.name(),
            fmt(&sp.exponents),
            fmt(&sp.stderr),
            sp.trace_mean,
            sp.liouville_mismatch
                .map_or("-".into(), |x| format!("{x:.2e}")),
        );
    }
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let repeats = if full {
        env_f64("PEEL_LYAP_REPEATS", 3.0) as usize
    } else {
        1
    };
    let (w1, w2) = if full {
        let t1 = env_f64("PEEL_LYAP_T1", 100.0);
        let t2 = env_f64("PEEL_LYAP_T2", 10.0);
        (
            Windows {
                t0: T_TRANSIENT,
                t_tan: env_f64("PEEL_LYAP_TT1", 10.0),
                t_measure: t1,
                t_stiff: env_f64("PEEL_LYAP_T1_STIFF", t1),
            },
            Windows {
                t0: T_TRANSIENT,
                t_tan: env_f64("PEEL_LYAP_TT2", 0.02),
                t_measure: t2,
                t_stiff: env_f64("PEEL_LYAP_T2_STIFF", 0.1),
            },
        )
    } else {
        let w = |t| Windows {
            t0: 0.2,
            t_tan: t,
            t_measure: t,
            t_stiff: t,
        };
        (w(0.05), w(1e-4))
    };
    let points = std::env::var("PEEL_LYAP_POINTS").unwrap_or_else(|_| "1,2".into());
    let start = Instant::now();
    if points.contains('1') {
        bench_point("tape_I1e-2_m1e-1_V1", (1e-2, 0.1, 1.0), &w1, repeats.max(1));
    }
    if points.contains('2') {
        bench_point(
            "tape_I1e-3_m1e-4_V1",
            (1e-3, 1e-4, 1.0),
            &w2,
            repeats.max(1),
        );
    }
    eprintln!("total {:.1} s", start.elapsed().as_secs_f64());
}
