//! `peel plot …`: the figures of the paper, each for any parameter point or sweep.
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

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use clap::{Args, Subcommand};
use peel_figures::{
    diagram, history_from_csv, history_run, paper, write_dae, write_force, write_history_figure,
    write_phase, DaePlan, FigureError, Output, Sampling,
};
use peel_lyapunov::Settings;
use peel_solver::Config;
use peel_sweep::runner;

use crate::cli::{ConstArgs, PointArgs, TolArgs};
use crate::UsageError;

#[derive(Debug, Args)]
pub struct PlotArgs {
    #[command(subcommand)]
    pub what: PlotCommand,
}

#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// Fig. 1(b): the peel force f(v, V) for each --velocity.
    Force(ForceArgs),
    /// v–F phase plots with f(v, V) drawn over them, and v(t): one column per mass (Figs. 3(a)–(d), 4).
    Phase(PhaseArgs),
    /// The running Lyapunov exponents of one point (Fig. 3(e)).
    LyapunovHistory(HistoryArgs),
    /// The singular m → 0 model (a DAE) beside the ODE, and the ODE as m decreases (Fig. 2).
    Dae(DaeArgs),
    /// The I–m phase diagram of a sweep's results directory (Fig. 5).
    Diagram(SweepPlotArgs),
    /// Every figure of the paper into one directory (Figs. 1(b)–5).
    Paper(PaperArgs),
}

/// Where the figure goes.
#[derive(Debug, Clone, Args)]
pub struct OutArgs {
    /// Output directory (created).
    #[arg(long, short = 'o', default_value = ".")]
    pub out: PathBuf,
    /// File stem: writes NAME.svg, NAME.png and NAME.json (default: the command's).
    #[arg(long)]
    pub name: Option<String>,
}

/// A trajectory run for plotting.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// End time (s).
    #[arg(long, default_value_t = 100.0)]
    pub t_end: f64,
    /// Time discarded before sampling (s).
    #[arg(long, default_value_t = 50.0)]
    pub transient: f64,
    /// Sampling interval of the dense output (s); default min(span/1e6, 1 ms).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Most points kept per series (extremes of v kept in each bucket).
    #[arg(long, default_value_t = Sampling::MAX_POINTS)]
    pub max_points: usize,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[command(flatten)]
    pub tol: TolArgs,
}

impl RunArgs {
    fn sampling(&self) -> Result<Sampling> {
        Sampling::new(self.transient, self.t_end, self.dt, self.max_points).map_err(fig_err)
    }
}

#[derive(Debug, Args)]
pub struct ForceArgs {
    /// Pull velocities V (m/s), one curve each (repeat or comma-separate).
    #[arg(long = "velocity", short = 'V', value_delimiter = ',', default_values_t = [1.0, 4.0])]
    pub velocities: Vec<f64>,
    /// Largest v drawn (m/s).
    #[arg(long, default_value_t = 12.0)]
    pub v_max: f64,
    #[command(flatten)]
    pub out: OutArgs,
}

#[derive(Debug, Args)]
pub struct PhaseArgs {
    /// Moment of inertia of the roll I (kg m^2).
    #[arg(long, short = 'I')]
    pub inertia: f64,
    /// Masses m (kg), one column each (repeat or comma-separate).
    #[arg(
        long = "mass",
        short = 'm',
        alias = "m-list",
        value_delimiter = ',',
        required = true
    )]
    pub masses: Vec<f64>,
    /// Pull velocity V (m/s).
    #[arg(long, short = 'V')]
    pub velocity: f64,
    #[command(flatten)]
    pub constants: ConstArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Show only the last W seconds in the v(t) panels (default: all after the transient).
    #[arg(long, value_name = "W")]
    pub window: Option<f64>,
    #[command(flatten)]
    pub out: OutArgs,
}

#[derive(Debug, Args)]
pub struct HistoryArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Measured time (s) after the transients.
    #[arg(long, default_value_t = 1000.0)]
    pub t_end: f64,
    /// State-only transient (s).
    #[arg(long, default_value_t = 100.0)]
    pub transient: f64,
    /// Tangent transient (s).
    #[arg(long, default_value_t = 10.0)]
    pub tangent_transient: f64,
    /// Number of exponents.
    #[arg(long, short = 'k', default_value_t = 1)]
    pub k: usize,
    /// Interval of the running estimates (s).
    #[arg(long, default_value_t = 1.0)]
    pub history_dt: f64,
    /// Blocks for the standard errors.
    #[arg(long, default_value_t = 20)]
    pub blocks: usize,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Relative (and absolute) tolerance of the tangent columns.
    #[arg(long, default_value_t = 1e-6)]
    pub tangent_tol: f64,
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    /// A value to draw as a dashed line, e.g. the paper's λ1 (1/s).
    #[arg(long)]
    pub reference: Option<f64>,
    /// Draw a history written by `peel lyapunov --history FILE` instead of computing one
    /// (the point's flags then only label the figure; --blocks still sets the error bars).
    #[arg(long, value_name = "FILE")]
    pub from_csv: Option<PathBuf>,
    /// Fixed range of the λ axis, `LO,HI` (1/s; default: fitted to the data).
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 1,
        value_name = "LO,HI",
        allow_negative_numbers = true
    )]
    pub y_range: Option<Vec<f64>>,
    #[command(flatten)]
    pub out: OutArgs,
}

#[derive(Debug, Args)]
pub struct DaeArgs {
    #[arg(long, short = 'I')]
    pub inertia: f64,
    #[arg(long, short = 'V')]
    pub velocity: f64,
    #[command(flatten)]
    pub constants: ConstArgs,
    /// End of the DAE run (s); it stops earlier where it breaks down.
    #[arg(long, default_value_t = 1.0)]
    pub dae_t_end: f64,
    /// Mass of the ODE drawn beside the DAE (kg).
    #[arg(long, default_value_t = 1e-4)]
    pub mass: f64,
    /// Masses of the ODE's convergence panel (kg; repeat or comma-separate).
    #[arg(long, value_delimiter = ',', default_values_t = [1e-3, 1e-4, 1e-5])]
    pub m_list: Vec<f64>,
    /// End of the ODE runs (s).
    #[arg(long, default_value_t = 3.0)]
    pub t_end: f64,
    /// Transient of the ODE runs (s).
    #[arg(long, default_value_t = 2.0)]
    pub transient: f64,
    #[arg(long, default_value_t = Sampling::MAX_POINTS)]
    pub max_points: usize,
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[command(flatten)]
    pub tol: TolArgs,
    #[command(flatten)]
    pub out: OutArgs,
}

#[derive(Debug, Args)]
pub struct SweepPlotArgs {
    /// Results directory of a sweep (with points.jsonl).
    pub dir: PathBuf,
    #[command(flatten)]
    pub out: OutArgs,
}

#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output directory.
    #[arg(long, short = 'o', default_value = "results/paper")]
    pub out: PathBuf,
    /// Seconds-long runs (for tests): the same figures, short trajectories.
    #[arg(long)]
    pub short: bool,
    /// Results of the Fig. 5 sweep (skipped with a note if it has no points.jsonl).
    #[arg(long, default_value = "results/paper-fig5")]
    pub sweep: PathBuf,
    #[command(flatten)]
    pub tol: TolArgs,
}

pub fn run(a: PlotArgs) -> Result<ExitCode> {
    match a.what {
        PlotCommand::Force(a) => force_cmd(a),
        PlotCommand::Phase(a) => phase_cmd(a),
        PlotCommand::LyapunovHistory(a) => history_cmd(a),
        PlotCommand::Dae(a) => dae_cmd(a),
        PlotCommand::Diagram(a) => diagram_cmd(a),
        PlotCommand::Paper(a) => paper_cmd(a),
    }?;
    Ok(ExitCode::SUCCESS)
}

fn usage(msg: impl Into<String>) -> anyhow::Error {
    UsageError(msg.into()).into()
}

fn fig_err(e: FigureError) -> anyhow::Error {
    if e.is_usage() {
        usage(e.to_string())
    } else {
        e.into()
    }
}

fn log(line: &str) {
    eprintln!("peel plot: {line}");
}

fn config(tol: &TolArgs) -> Result<Config> {
    if !(tol.rtol.is_finite() && tol.rtol > 0.0) {
        return Err(usage(format!(
            "--rtol must be finite and > 0, got {}",
            tol.rtol
        )));
    }
    if !(tol.atol.is_finite() && tol.atol >= 0.0) {
        return Err(usage(format!(
            "--atol must be finite and >= 0, got {}",
            tol.atol
        )));
    }
    Ok(Config::default().with_rtol(tol.rtol).with_atol(tol.atol))
}

fn check_perturb(p: f64) -> Result<()> {
    if p.is_finite() && p > -1.0 {
        Ok(())
    } else {
        Err(usage(format!("--perturb must be finite and > -1, got {p}")))
    }
}

fn force_cmd(a: ForceArgs) -> Result<()> {
    if !(a.v_max.is_finite() && a.v_max > 0.0) {
        return Err(usage(format!(
            "--v-max must be finite and > 0, got {}",
            a.v_max
        )));
    }
    let out = Output::new(&a.out.out, &log);
    let stem = a.out.name.as_deref().unwrap_or("force");
    write_force(&out, stem, &a.velocities, a.v_max).map_err(fig_err)
}

fn phase_cmd(a: PhaseArgs) -> Result<()> {
    let cfg = config(&a.run.tol)?;
    check_perturb(a.run.perturb)?;
    let sampling = a.run.sampling()?.with_window(a.window).map_err(fig_err)?;
    let points = a
        .masses
        .iter()
        .map(|&m| a.constants.params(a.inertia, m, a.velocity))
        .collect::<Result<Vec<_>, _>>()?;
    let out = Output::new(&a.out.out, &log);
    let stem = a.out.name.as_deref().unwrap_or("phase");
    write_phase(&out, stem, &points, &cfg, a.run.perturb, &sampling).map_err(fig_err)
}

fn history_cmd(a: HistoryArgs) -> Result<()> {
    let params = a.point.params()?;
    let settings = Settings {
        k: a.k,
        transient: a.transient,
        tangent_transient: a.tangent_transient,
        t_measure: a.t_end,
        tau: 0.0,
        n_blocks: a.blocks,
        history_dt: a.history_dt,
    };
    let y_range = match a.y_range.as_deref() {
        None => None,
        Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi => Some((lo, hi)),
        Some(r) => {
            return Err(usage(format!(
                "--y-range must be LO,HI with LO < HI, got {r:?}"
            )))
        }
    };
    let out = Output::new(&a.out.out, &log);
    let r = match &a.from_csv {
        None => {
            check_perturb(a.perturb)?;
            if !(a.tangent_tol.is_finite() && a.tangent_tol > 0.0) {
                return Err(usage(format!(
                    "--tangent-tol must be finite and > 0, got {}",
                    a.tangent_tol
                )));
            }
            if !(a.history_dt.is_finite() && a.history_dt > 0.0) {
                return Err(usage(format!(
                    "--history-dt must be finite and > 0, got {}",
                    a.history_dt
                )));
            }
            let cfg = config(&a.tol)?.with_tangent_tol(a.tangent_tol, a.tangent_tol);
            history_run(params, &cfg, a.perturb, settings, &out)
        }
        Some(path) => {
            let cfg = config(&a.tol)?.with_tangent_tol(a.tangent_tol, a.tangent_tol);
            history_from_csv(path, params, &cfg, settings)
        }
    }
    .map_err(fig_err)?;
    let stem = a.out.name.as_deref().unwrap_or("lyapunov-history");
    write_history_figure(&out, stem, &r, a.reference, y_range).map_err(fig_err)
}

fn dae_cmd(a: DaeArgs) -> Result<()> {
    let cfg = config(&a.tol)?;
    check_perturb(a.perturb)?;
    let family = a
        .m_list
        .iter()
        .map(|&m| a.constants.params(a.inertia, m, a.velocity))
        .collect::<Result<Vec<_>, _>>()?;
    let plan = DaePlan {
        ode: a.constants.params(a.inertia, a.mass, a.velocity)?,
        family,
        dae_t_end: a.dae_t_end,
        transient: a.transient,
        t_end: a.t_end,
        max_points: a.max_points,
        perturb: a.perturb,
    };
    let out = Output::new(&a.out.out, &log);
    let stem = a.out.name.as_deref().unwrap_or("dae");
    write_dae(&out, stem, &plan, &cfg).map_err(fig_err)
}

fn diagram_cmd(a: SweepPlotArgs) -> Result<()> {
    if !a.dir.is_dir() {
        return Err(usage(format!("{}: not a directory", a.dir.display())));
    }
    let stem = a.out.name.as_deref().unwrap_or("phase-diagram");
    match diagram::draw_sweep(&a.dir, &a.out.out, stem).map_err(fig_err)? {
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
            a.dir.join(runner::POINTS_FILE).display()
        ))),
    }
}

fn paper_cmd(a: PaperArgs) -> Result<()> {
    let cfg = config(&a.tol)?;
    let started = Instant::now();
    paper(&Output::new(&a.out, &log), a.short, &a.sweep, &cfg).map_err(fig_err)?;
    eprintln!(
        "peel plot paper: done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
