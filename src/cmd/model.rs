//! `peel simulate`, `peel stability`, `peel lyapunov` and `peel floquet`: one point of the
//! model, integrated or analysed.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use peel_lyapunov::{floquet, spectrum, Floquet, Spectrum};
use peel_model::TapeModel;
use peel_solver::events::Direction;
use peel_solver::{Rodas, StepOutcome};
use serde_json::json;

use super::writer::TrajectoryWriter;
use crate::cli::{non_negative, positive, FloquetArgs, LyapunovArgs, SimulateArgs, StabilityArgs};
use crate::report::{fig_err, usage};

pub fn simulate(a: SimulateArgs) -> Result<ExitCode> {
    let run = a.validated()?;
    let model = TapeModel::new(run.params)?;
    let cfg = run.config;
    let sink: Option<Box<dyn Write>> = match (&a.out, a.json) {
        (Some(p), _) => Some(Box::new(BufWriter::new(
            File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        ))),
        (None, false) => Some(Box::new(BufWriter::new(std::io::stdout().lock()))),
        (None, true) => None,
    };
    let mut writer = sink
        .map(|s| TrajectoryWriter::new(s, a.format))
        .transpose()?;
    let start = Instant::now();
    let mut s = Rodas::new(&model, cfg, 0.0, model.perturbed_start(run.perturb))?;
    s.set_stop_time(a.t_end)?;
    // Sample times are i·dt from the end of the transient, computed by multiplication so
    // that no rounding error accumulates over millions of samples.
    let mut i: u64 = 0;
    let sample = |i: u64| run.grid.at(i);
    let mut row = [0.0; 6];
    let mut y = [0.0; 4];
    let result: Result<()> = (|| loop {
        let out = s.step()?;
        if let Some(w) = writer.as_mut() {
            while sample(i) <= s.t() {
                let t = sample(i);
                s.dense_output_into(t, &mut y);
                row[0] = t;
                row[1..5].copy_from_slice(&y);
                row[5] = model.pull_force(y[2]);
                w.row(&row)?;
                i += 1;
            }
        }
        if out == StepOutcome::ReachedStop {
            return Ok(());
        }
    })();
    let rows = match writer {
        Some(w) => w.finish()?,
        None => 0,
    };
    let wall = start.elapsed().as_secs_f64();
    let stats = *s.stats();
    if let Err(e) = result {
        return Err(e.context(format!("integration stopped at t = {}", s.t())));
    }
    let summary = json!({
        "inertia": model.params().inertia, "mass": model.params().mass, "velocity": model.params().velocity,
        "t_end": s.t(), "rows": rows, "final_state": s.y(), "stats": stats, "wall_s": wall,
        "steps_per_simulated_s": stats.n_accepted as f64 / a.t_end,
        "ns_per_step": wall * 1e9 / stats.n_steps.max(1) as f64,
    });
    if a.json && a.out.is_none() {
        println!("{summary}");
    } else {
        eprintln!(
            "peel simulate: {} rows, {} steps ({} accepted, {} rejected), {} rhs, {} jac, {} LU, {:.3} s wall",
            rows, stats.n_steps, stats.n_accepted, stats.n_rejected, stats.n_rhs, stats.n_jac, stats.n_lu, wall
        );
        if a.json {
            println!("{summary}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub fn stability(a: StabilityArgs) -> Result<ExitCode> {
    let model = TapeModel::new(a.point.params()?)?;
    let st = model.stability()?;
    if a.json {
        println!("{}", peel_sweep::request::json::stability(&st));
    } else {
        let fp = st.fixed_point;
        println!(
            "fixed point: alpha = {:.6}, omega = {:.6} 1/s, u = {:.6e} m, v = {:.6} m/s",
            fp[0], fp[1], fp[2], fp[3]
        );
        println!("eigenvalues of the Jacobian:");
        for e in &st.eigenvalues {
            println!("  {:+.6e} {:+.6e} i", e.re, e.im);
        }
        println!(
            "{}",
            if st.stable {
                "stable: steady peeling is the attractor"
            } else {
                "unstable (Hopf): stick-slip expected"
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn progress_bar(quiet: bool, len: u64) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} s simulated, ETA {eta} {msg}",
        )
        .expect("valid template"),
    );
    pb
}

pub fn lyapunov(a: LyapunovArgs) -> Result<ExitCode> {
    let run = a.validated(a.history.is_some())?;
    let model = TapeModel::new(run.params)?;
    let (cfg, settings) = (run.config, run.settings);
    let total = a.transient + a.tangent_transient + a.t_end;
    let pb = progress_bar(a.quiet, total.ceil() as u64);
    let start = Instant::now();
    let mut obs = |p: peel_lyapunov::Progress<'_>| {
        pb.set_position(p.t as u64);
        if let Some(l) = p.running.first() {
            pb.set_message(format!("λ1 ≈ {l:.4}"));
        }
    };
    let sp = spectrum(
        &model,
        &cfg,
        0.0,
        model.perturbed_start(a.perturb),
        &settings,
        Some(&mut obs),
    )
    .map_err(|e| {
        if e.is_usage() {
            usage(e.to_string())
        } else {
            anyhow::Error::from(e)
        }
    })?;
    pb.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if let Some(p) = &a.history {
        peel_figures::write_csv(p, a.k, &sp.history).map_err(fig_err)?;
    }
    if a.json {
        println!("{}", peel_sweep::request::json::lyapunov(&sp, wall));
    } else {
        print_spectrum(&sp, a.k, wall);
    }
    Ok(ExitCode::SUCCESS)
}

/// The spectrum as text: each exponent, the flow-direction defect, Liouville's check, the
/// Kaplan-Yorke dimension and the cost.
fn print_spectrum(sp: &Spectrum, k: usize, wall: f64) {
    println!(
        "Lyapunov exponents (1/s), measured over {:.1} s:",
        sp.t_measured
    );
    for (j, (l, e)) in sp.exponents.iter().zip(&sp.stderr).enumerate() {
        if sp.zero_index == Some(j) {
            println!(
                "  lambda{} = 0 (exact: the flow direction, first tangent column)",
                j + 1
            );
        } else if sp.from_trace == Some(j) {
            println!(
                "  lambda{} = {:+.5e} ± {:.1e} (from the trace: <trace J> minus the others)",
                j + 1,
                l,
                e
            );
        } else {
            println!("  lambda{} = {:+.5e} ± {:.1e}", j + 1, l, e);
        }
    }
    if let Some(d) = sp.flow_defect {
        println!(
            "flow-direction defect: {:+.2e} 1/s (largest relative error per step {:.1e}){}",
            d.rate,
            d.max_relative,
            if d.rate.abs() > 1e-3 {
                "; above 1e-3 1/s: tighten --tangent-tol before trusting small exponents"
            } else {
                ""
            }
        );
        if d.flow_norm_rate < -0.01 {
            println!(
                "|f| falls at {:.3} 1/s: the orbit may be falling into an equilibrium, where \
                 the exact zero is wrong (use --measured-zero)",
                d.flow_norm_rate
            );
        }
    }
    let sum: f64 = sp.exponents.iter().sum();
    match sp.liouville_mismatch {
        Some(m) => println!(
            "Liouville: sum = {sum:.6e}, <trace J> = {:.6e}, mismatch {m:.1e}",
            sp.trace_mean
        ),
        None => println!(
            "<trace J> = {:.6e} (sum of the k = {} computed exponents: {sum:.6e})",
            sp.trace_mean, k
        ),
    }
    println!("Kaplan-Yorke dimension: {:.4}", sp.kaplan_yorke);
    println!(
        "cost: {} steps ({} rejected, {} shortened by the growth cap), {:.2} s wall, {:.0} ns/step",
        sp.stats.n_steps,
        sp.stats.n_rejected,
        sp.stats.n_growth_capped,
        wall,
        wall * 1e9 / sp.stats.n_steps.max(1) as f64
    );
}

pub fn floquet_cmd(a: FloquetArgs) -> Result<ExitCode> {
    let model = TapeModel::new(a.point.params()?)?;
    positive("t_max", a.t_max)?;
    non_negative("transient", a.transient)?;
    positive("tangent_tol", a.tangent_tol)?;
    let cfg = a
        .tol
        .config()?
        .with_tangent_tol(a.tangent_tol, a.tangent_tol);
    let start = Instant::now();
    let mut s = Rodas::new(&model, cfg.clone(), 0.0, model.perturbed_start(a.perturb))?;
    let y = s.integrate_to(a.transient)?;
    let v_pull = model.params().velocity;
    let fl = floquet(
        &model,
        &cfg,
        s.t(),
        y,
        move |x: &[f64; 4]| x[3] - v_pull,
        Direction::Rising,
        a.crossings,
        a.t_max,
    )?;
    let wall = start.elapsed().as_secs_f64();
    if a.json {
        println!("{}", floquet_json(&fl, wall));
    } else {
        println!(
            "period T = {:.9} s (orbit closes to {:.1e})",
            fl.period, fl.closure
        );
        for (i, ((re, im), l)) in fl.multipliers.iter().zip(&fl.exponents).enumerate() {
            let what = if i == fl.trivial {
                "0 (trivial: the flow direction)".to_string()
            } else if fl.resolved[i] {
                format!("{l:+.6e} 1/s")
            } else {
                format!("< {l:.1} 1/s (below the resolution {:.1e})", fl.resolution)
            };
            println!("  mu = {re:+.6e} {im:+.6e} i   log|mu|/T = {what}");
        }
        println!(
            "Floquet error |mu_trivial - 1| = {:.2e}, flow mismatch {:.2e}; {}",
            fl.floquet_error,
            fl.flow_mismatch,
            if fl.is_stable_cycle() {
                "every other multiplier below 1 - error: a stable cycle"
            } else {
                "NOT a stable cycle as computed"
            }
        );
        let l = &fl.liouville;
        match (l.mismatch, l.unresolved_sum) {
            (Some(m), _) => println!(
                "Liouville: mismatch {m:.1e} (<trace J> = {:.6e})",
                l.trace_mean
            ),
            (None, Some(rest)) => println!(
                "Liouville: the unresolved exponents sum to {rest:.4e} 1/s ({})",
                if l.consistent {
                    "below their bounds, consistent"
                } else {
                    "ABOVE their bounds"
                }
            ),
            _ => {}
        }
        println!("{:.2} s wall", wall);
    }
    Ok(ExitCode::SUCCESS)
}

/// `peel floquet --json`.
fn floquet_json(fl: &Floquet, wall: f64) -> serde_json::Value {
    json!({
        "period": fl.period,
        "multipliers": fl.multipliers.iter().map(|(re, im)| json!({"re": re, "im": im})).collect::<Vec<_>>(),
        "exponents": fl.exponents, "resolved": fl.resolved, "trivial": fl.trivial,
        "floquet_error": fl.floquet_error, "trivial_alignment": fl.trivial_alignment,
        "flow_mismatch": fl.flow_mismatch, "resolution": fl.resolution,
        "liouville": fl.liouville, "stable_cycle": fl.is_stable_cycle(),
        "closure": fl.closure, "stats": fl.stats, "wall_s": wall,
    })
}
