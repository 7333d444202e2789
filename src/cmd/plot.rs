//! `peel plot …`: the figures of the paper, each for any parameter point or sweep; the
//! figures are composed in peel-figures, this only hands it the validated settings.
//!
//! - `peel plot force`: Fig. 1(b), `f(v, V)` for each `--velocity`.
//! - `peel plot phase`: `v`–`F` phase plots with `f(v, V)` over them and `v(t)`, one column
//!   per mass (Figs. 3(a)–(d), 4).
//! - `peel plot lyapunov-history`: the running exponents (Fig. 3(e)).
//! - `peel plot dae`: the singular `m → 0` model (a DAE) beside the ODE, where the DAE breaks
//!   down, and the ODE as `m` decreases (Fig. 2).
//! - `peel plot diagram DIR`: the I–m phase diagram of any sweep's results (Fig. 5).
//! - `peel plot paper`: all of them with the paper's parameters (`--short`: seconds-long
//!   runs, for the test).
//!
//! Every command writes `<name>.svg` and `<name>.png` into `--out`, and the numbers behind
//! the figure as `<name>.json` (and `.csv` for a Lyapunov history).

use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use peel_figures::{
    diagram, history_from_csv, history_run, paper, write_dae, write_force, write_history_figure,
    write_phase, Output,
};
use peel_sweep::store::POINTS_FILE;

use crate::cli::{
    DaeArgs, ForceArgs, HistoryArgs, PaperArgs, PhaseArgs, PlotArgs, PlotCommand, SweepPlotArgs,
};
use crate::report::{fig_err, usage};

pub fn run(a: PlotArgs) -> Result<ExitCode> {
    match a.what {
        PlotCommand::Force(a) => force(a),
        PlotCommand::Phase(a) => phase(a),
        PlotCommand::LyapunovHistory(a) => history(a),
        PlotCommand::Dae(a) => dae(a),
        PlotCommand::Diagram(a) => sweep_diagram(a),
        PlotCommand::Paper(a) => paper_figures(a),
    }?;
    Ok(ExitCode::SUCCESS)
}

/// Where the figures' progress lines go.
fn log(line: &str) {
    eprintln!("peel plot: {line}");
}

fn force(a: ForceArgs) -> Result<()> {
    let v_max = a.v_max()?;
    let out = Output::new(&a.out.out, &log);
    write_force(&out, a.out.stem("force"), &a.velocities, v_max).map_err(fig_err)
}

fn phase(a: PhaseArgs) -> Result<()> {
    let cfg = a.run.tol.config()?;
    let perturb = crate::cli::perturb(a.run.perturb)?;
    let sampling = a.sampling()?;
    let points = a.points()?;
    let out = Output::new(&a.out.out, &log);
    write_phase(&out, a.out.stem("phase"), &points, &cfg, perturb, &sampling).map_err(fig_err)
}

fn history(a: HistoryArgs) -> Result<()> {
    let params = a.point.params()?;
    let y_range = a.y_range()?;
    let out = Output::new(&a.out.out, &log);
    let r = match &a.from_csv {
        None => {
            let (perturb, tangent_tol) = a.run_settings()?;
            let cfg = a.tol.config()?.with_tangent_tol(tangent_tol, tangent_tol);
            history_run(params, &cfg, perturb, a.settings(), &out)
        }
        Some(path) => {
            let cfg = a
                .tol
                .config()?
                .with_tangent_tol(a.tangent_tol, a.tangent_tol);
            history_from_csv(path, params, &cfg, a.settings())
        }
    }
    .map_err(fig_err)?;
    let stem = a.out.stem("lyapunov-history");
    write_history_figure(&out, stem, &r, a.reference, y_range).map_err(fig_err)
}

fn dae(a: DaeArgs) -> Result<()> {
    let cfg = a.tol.config()?;
    let plan = a.plan()?;
    let out = Output::new(&a.out.out, &log);
    write_dae(&out, a.out.stem("dae"), &plan, &cfg).map_err(fig_err)
}

fn sweep_diagram(a: SweepPlotArgs) -> Result<()> {
    if !a.dir.is_dir() {
        return Err(usage(format!("{}: not a directory", a.dir.display())));
    }
    let drawn = diagram::draw_sweep(&a.dir, &a.out.out, a.out.stem("phase-diagram"));
    match drawn.map_err(fig_err)? {
        Some(files) => {
            log(&format!(
                "wrote {} and {} ({} points)",
                files.svg.display(),
                files.png.display(),
                files.points
            ));
            Ok(())
        }
        None => Err(usage(format!(
            "{}: no points",
            a.dir.join(POINTS_FILE).display()
        ))),
    }
}

fn paper_figures(a: PaperArgs) -> Result<()> {
    let cfg = a.tol.config()?;
    let started = Instant::now();
    paper(&Output::new(&a.out, &log), a.short, &a.sweep, &cfg).map_err(fig_err)?;
    eprintln!(
        "peel plot paper: done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
