//! `peel plot …`: the figures of the paper (issue #5), each for any parameter point or sweep.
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

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use peel_lyapunov::{spectrum, Settings, Spectrum};
use peel_model::{Params, TapeDae};
use peel_solver::Config;
use peel_sweep::figures::{
    self, dae_slope_plot, dae_step_plot, force_plot, history_plot, num, phase_plot, point_label,
    return_map_plot, time_plot, DaeRun, Figure, FigureError, Plot, Sampling, Series, Style,
    Trajectory, BLACK_, PALETTE, RED_,
};
use peel_sweep::{diagram, runner};
use serde_json::json;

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
    match e {
        FigureError::Invalid { .. } | FigureError::Model(_) => usage(e.to_string()),
        e => e.into(),
    }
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

fn save(fig: &Figure, out: &Path, stem: &str) -> Result<()> {
    let files = fig.save(out, stem)?;
    eprintln!(
        "peel plot: wrote {} and {}",
        files.svg.display(),
        files.png.display()
    );
    Ok(())
}

fn write_json(out: &Path, stem: &str, value: &serde_json::Value) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join(format!("{stem}.json"));
    std::fs::write(&path, serde_json::to_string_pretty(value)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The summary of a trajectory for the JSON file next to a figure.
fn trajectory_summary(
    p: &Params,
    tr: &Trajectory,
    sampling: &Sampling,
    cfg: &Config,
) -> serde_json::Value {
    let interval = tr.slip_interval();
    // Over the last 100 slips (or half of them), periods up to 200 slips (the
    // classifier's max_long_period) or as many as the rest allows.
    let n = tr.slips.len();
    let tail = 100.min(n / 2);
    let recurrence = tr.recurrence(200.min(n - tail), tail);
    json!({
        "inertia": p.inertia, "mass": p.mass, "velocity": p.velocity,
        "transient": sampling.transient, "t_end": sampling.t_end, "dt": tr.dt,
        "rtol": cfg.rtol, "atol": cfg.atol,
        "samples": tr.samples, "points_kept": tr.len(),
        "v_range": [tr.v_range.0, tr.v_range.1], "force_range": [tr.force_range.0, tr.force_range.1],
        "slips": tr.slips.len(),
        "slip_interval_mean": interval.map(|i| i.0), "slip_interval_sd": interval.map(|i| i.1),
        "section_recurrence": recurrence.map(|(p, d)| json!({"period_slips": p, "max_force_dev": d})),
        "slip_force_range": [
            tr.slip_force.iter().copied().fold(f64::INFINITY, f64::min),
            tr.slip_force.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ],
        "stats": tr.stats, "wall_s": tr.wall_s,
    })
}

fn ode(p: Params, cfg: &Config, perturb: f64, sampling: &Sampling) -> Result<Trajectory> {
    let tr = figures::ode_trajectory(p, cfg, perturb, sampling)
        .map_err(fig_err)
        .with_context(|| format!("at {}", point_label(&p)))?;
    eprintln!(
        "peel plot: {}: {} s to {} s, {} steps, {} points, {:.1} s wall",
        point_label(&p),
        sampling.transient,
        sampling.t_end,
        tr.stats.n_steps,
        tr.len(),
        tr.wall_s
    );
    Ok(tr)
}

// ---------------------------------------------------------------------------------------
// force
// ---------------------------------------------------------------------------------------

fn force_figure(velocities: &[f64], v_max: f64) -> Result<Figure> {
    if !(v_max.is_finite() && v_max > 0.0) {
        return Err(usage(format!(
            "--v-max must be finite and > 0, got {v_max}"
        )));
    }
    let list: Vec<String> = velocities.iter().map(|v| num(*v)).collect();
    let plot = force_plot(
        &format!("(b) peel force f(v, V), V = {} m/s", list.join(", ")),
        velocities,
        v_max,
    )
    .map_err(fig_err)?;
    let mut fig = Figure::new(
        "Fig. 1(b): the peel force f(v, V) of the paper",
        vec![vec![plot]],
    );
    fig.width = 900;
    fig.row_height = 520;
    Ok(fig)
}

fn force_cmd(a: ForceArgs) -> Result<()> {
    let fig = force_figure(&a.velocities, a.v_max)?;
    let stem = a.out.name.as_deref().unwrap_or("force");
    save(&fig, &a.out.out, stem)?;
    let folds: Vec<serde_json::Value> = a
        .velocities
        .iter()
        .map(|&v| Ok(json!({"velocity": v, "folds": figures::folds(v).map_err(fig_err)?})))
        .collect::<Result<_>>()?;
    write_json(&a.out.out, stem, &json!({ "folds": folds }))
}

// ---------------------------------------------------------------------------------------
// phase
// ---------------------------------------------------------------------------------------

/// Most points of a return map.
const RETURN_MAP_POINTS: usize = 10_000;

const LETTERS: &str = "abcdefghijklmnopqrstuvwxyz";

fn letter(i: usize) -> char {
    LETTERS.as_bytes()[i % 26] as char
}

/// The window of the last `w` seconds of a run ending at `t_end`.
fn last(w: Option<f64>, t_end: f64) -> Option<(f64, f64)> {
    w.map(|w| (t_end - w, t_end))
}

fn phase_cmd(a: PhaseArgs) -> Result<()> {
    let cfg = config(&a.run.tol)?;
    check_perturb(a.run.perturb)?;
    let sampling = a.run.sampling()?.with_window(a.window).map_err(fig_err)?;
    let mut runs = Vec::new();
    for &m in &a.masses {
        let p = a.constants.params(a.inertia, m, a.velocity)?;
        runs.push((p, ode(p, &cfg, a.run.perturb, &sampling)?));
    }
    let n = runs.len();
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    let mut third = Vec::new();
    for (j, (p, tr)) in runs.iter().enumerate() {
        top.push(
            phase_plot(
                &format!("({}) v–F, m = {} kg", letter(j), num(p.mass)),
                "trajectory",
                tr,
                p.velocity,
            )
            .map_err(fig_err)?,
        );
        bottom.push(time_plot(
            &format!("({}) v(t), m = {} kg", letter(n + j), num(p.mass)),
            tr,
            last(a.window, sampling.t_end),
        ));
        third.push(return_map_plot(
            &format!(
                "({}) return map of the slips, m = {} kg",
                letter(2 * n + j),
                num(p.mass)
            ),
            tr,
            RETURN_MAP_POINTS,
        ));
    }
    let fig = Figure::new(
        format!(
            "v–F phase plots with f(v, V) (red) and v(t): I = {} kg m², V = {} m/s",
            num(a.inertia),
            num(a.velocity)
        ),
        vec![top, bottom, third],
    );
    let stem = a.out.name.as_deref().unwrap_or("phase");
    save(&fig, &a.out.out, stem)?;
    let runs_json: Vec<_> = runs
        .iter()
        .map(|(p, tr)| trajectory_summary(p, tr, &sampling, &cfg))
        .collect();
    write_json(&a.out.out, stem, &json!({ "runs": runs_json }))
}

// ---------------------------------------------------------------------------------------
// lyapunov-history
// ---------------------------------------------------------------------------------------

struct HistoryRun {
    params: Params,
    settings: Settings,
    cfg: Config,
    spectrum: Spectrum,
    wall_s: f64,
}

fn history_run(
    params: Params,
    tol: &TolArgs,
    tangent_tol: f64,
    perturb: f64,
    settings: Settings,
) -> Result<HistoryRun> {
    check_perturb(perturb)?;
    if !(tangent_tol.is_finite() && tangent_tol > 0.0) {
        return Err(usage(format!(
            "--tangent-tol must be finite and > 0, got {tangent_tol}"
        )));
    }
    if !(settings.history_dt.is_finite() && settings.history_dt > 0.0) {
        return Err(usage(format!(
            "--history-dt must be finite and > 0, got {}",
            settings.history_dt
        )));
    }
    let cfg = config(tol)?.with_tangent_tol(tangent_tol, tangent_tol);
    let model = peel_model::TapeModel::new(params)?;
    let start = Instant::now();
    let sp = spectrum(
        &model,
        &cfg,
        0.0,
        figures::perturbed_start(&model, perturb),
        &settings,
        None,
    )
    .map_err(|e| match e {
        peel_lyapunov::LyapunovError::InvalidSettings { .. } => usage(e.to_string()),
        e => anyhow::Error::from(e),
    })?;
    let wall_s = start.elapsed().as_secs_f64();
    eprintln!(
        "peel plot: {}: λ1 = {:.4} ± {:.4} 1/s over {} s, {} steps, {:.1} s wall",
        point_label(&params),
        sp.exponents[0],
        sp.stderr[0],
        sp.t_measured,
        sp.stats.n_steps,
        wall_s
    );
    Ok(HistoryRun {
        params,
        settings,
        cfg,
        spectrum: sp,
        wall_s,
    })
}

/// The estimates from the first 1/16, 1/8, …, all of the measured time, with block errors.
fn estimates_of(r: &HistoryRun) -> Vec<figures::RunningEstimate> {
    let t = r.spectrum.history.last().map_or(0.0, |h| h.t);
    let lengths: Vec<f64> = [16.0, 8.0, 4.0, 2.0, 1.0].iter().map(|d| t / d).collect();
    figures::running_estimates(&r.spectrum.history, &lengths, r.settings.n_blocks)
}

fn history_plot_of(r: &HistoryRun, title: &str, reference: Option<(f64, &str)>) -> Plot {
    let mut p = history_plot(
        title,
        &r.spectrum.history,
        &r.spectrum.exponents,
        &r.spectrum.stderr,
        reference,
    );
    p.series
        .extend(figures::error_bars(&estimates_of(r), 0, PALETTE[0]));
    p
}

fn write_history(out: &Path, stem: &str, r: &HistoryRun) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let path = out.join(format!("{stem}.csv"));
    let mut w = BufWriter::new(
        File::create(&path).with_context(|| format!("cannot create {}", path.display()))?,
    );
    write!(w, "t")?;
    for j in 0..r.settings.k {
        write!(w, ",lambda{}", j + 1)?;
    }
    writeln!(w)?;
    for h in &r.spectrum.history {
        write!(w, "{:e}", h.t)?;
        for l in &h.exponents {
            write!(w, ",{l:e}")?;
        }
        writeln!(w)?;
    }
    w.flush()?;
    let p = &r.params;
    write_json(
        out,
        stem,
        &json!({
            "inertia": p.inertia, "mass": p.mass, "velocity": p.velocity,
            "settings": r.settings, "rtol": r.cfg.rtol, "atol": r.cfg.atol,
            "tangent_tol": r.cfg.tangent_rtol,
            "exponents": r.spectrum.exponents, "stderr": r.spectrum.stderr,
            "t_measured": r.spectrum.t_measured, "stats": r.spectrum.stats, "wall_s": r.wall_s,
            "running_estimates": estimates_of(r),
        }),
    )
}

/// A run read back from a `peel lyapunov --history` file (`t,lambda1,…`): the exponents
/// are its last row, their errors from the blocks of the history.
fn history_from_csv(
    path: &Path,
    params: Params,
    tol: &TolArgs,
    tangent_tol: f64,
    mut settings: Settings,
) -> Result<HistoryRun> {
    let text =
        std::fs::read_to_string(path).map_err(|e| usage(format!("{}: {e}", path.display())))?;
    let mut history = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let vals: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| usage(format!("{}: line {}: {e}", path.display(), i + 1)))?;
        if vals.len() < 2 {
            return Err(usage(format!(
                "{}: line {}: expected t,lambda1,...",
                path.display(),
                i + 1
            )));
        }
        history.push(peel_lyapunov::HistoryPoint {
            t: vals[0],
            exponents: vals[1..].to_vec(),
        });
    }
    let Some(last) = history.last().cloned() else {
        return Err(usage(format!("{}: no history rows", path.display())));
    };
    settings.k = last.exponents.len();
    settings.t_measure = last.t;
    let full = figures::running_estimates(&history, &[last.t], settings.n_blocks);
    let stderr = full
        .first()
        .map_or(vec![f64::NAN; settings.k], |r| r.stderr.clone());
    let spectrum = Spectrum {
        kaplan_yorke: peel_lyapunov::kaplan_yorke(&last.exponents),
        exponents: last.exponents.clone(),
        stderr,
        trace_mean: f64::NAN,
        liouville_mismatch: None,
        t_measured: last.t,
        stats: Default::default(),
        history,
        final_state: Vec::new(),
        final_t: f64::NAN,
    };
    Ok(HistoryRun {
        params,
        settings,
        cfg: config(tol)?.with_tangent_tol(tangent_tol, tangent_tol),
        spectrum,
        wall_s: 0.0,
    })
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
    let r = match &a.from_csv {
        None => history_run(params, &a.tol, a.tangent_tol, a.perturb, settings)?,
        Some(path) => history_from_csv(path, params, &a.tol, a.tangent_tol, settings)?,
    };
    let mut plot = history_plot_of(
        &r,
        "running Lyapunov exponents (QR method)",
        a.reference.map(|v| (v, "reference")),
    );
    if let Some(r) = &a.y_range {
        match r.as_slice() {
            &[lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => {
                plot.y_range = Some((lo, hi))
            }
            _ => {
                return Err(usage(format!(
                    "--y-range must be LO,HI with LO < HI, got {r:?}"
                )))
            }
        }
    }
    let mut fig = Figure::new(point_label(&params), vec![vec![plot]]);
    fig.width = 1000;
    let stem = a.out.name.as_deref().unwrap_or("lyapunov-history");
    save(&fig, &a.out.out, stem)?;
    write_history(&a.out.out, stem, &r)
}

// ---------------------------------------------------------------------------------------
// dae
// ---------------------------------------------------------------------------------------

struct DaePlan {
    inertia: f64,
    velocity: f64,
    constants: ConstArgs,
    dae_t_end: f64,
    mass: f64,
    m_list: Vec<f64>,
    transient: f64,
    t_end: f64,
    max_points: usize,
    perturb: f64,
}

/// Fig. 2: the DAE beside the ODE at `mass`, and the ODE for each of `m_list` overlaid.
///
/// The DAE starts where a stick phase of the ODE (at `mass`) starts, at the ODE's least `v`
/// after the transient, projected onto the constraint: `α`, `ω`, `u` kept, `v` solving
/// `f(v, V) = k u (1 - cos θ)` on the lower branch. From there the DAE climbs the lower
/// branch to the fold of `f`, where it breaks down. Returns the figure and its numbers.
fn dae_figure(plan: &DaePlan, tol: &TolArgs) -> Result<(Figure, serde_json::Value)> {
    let cfg = config(tol)?;
    check_perturb(plan.perturb)?;
    let sampling =
        Sampling::new(plan.transient, plan.t_end, None, plan.max_points).map_err(fig_err)?;
    let p_ode = plan
        .constants
        .params(plan.inertia, plan.mass, plan.velocity)?;
    let ode_main = ode(p_ode, &cfg, plan.perturb, &sampling)?;
    let mut family = Vec::new();
    for &m in &plan.m_list {
        let p = plan.constants.params(plan.inertia, m, plan.velocity)?;
        family.push((p, ode(p, &cfg, plan.perturb, &sampling)?));
    }

    // The DAE, from the start of a stick phase of the ODE.
    let (t_from, y_from) =
        figures::ode_state_at_min_v(p_ode, &cfg, plan.perturb, plan.transient, plan.t_end)
            .map_err(fig_err)?;
    let dae = TapeDae::new(p_ode)?;
    let start =
        figures::dae_start(&dae, y_from[0], y_from[1], y_from[2], y_from[3]).map_err(fig_err)?;
    // Undecimated (20 000 samples), so that the ODE from the same start compares sample by
    // sample.
    let dae_sampling = Sampling::new(0.0, plan.dae_t_end, Some(plan.dae_t_end / 20_000.0), 50_000)
        .map_err(fig_err)?;
    let run: DaeRun = figures::dae_run(p_ode, &cfg, start, &dae_sampling).map_err(fig_err)?;
    match &run.breakdown {
        Some(b) => eprintln!(
            "peel plot: DAE at I = {}, V = {}: broke down at t = {:.6} s (v = {:.5} m/s, ∂f/∂v = {:.3e} N s/m, h {:.1e} → {:.1e} s): {}",
            num(plan.inertia),
            num(plan.velocity),
            b.t,
            b.v,
            b.dfdv,
            b.h_max,
            b.h_refused.unwrap_or(b.h_last),
            b.error
        ),
        None => eprintln!("peel plot: DAE reached t = {} s", run.trajectory.t_reached),
    }

    // (a) the DAE as far as it goes, over the ODE at the smallest mass (grey).
    let (lo, hi) = ode_main.v_range;
    let mut a = Plot::new(
        format!(
            "(a) DAE (m → 0), I = {} kg m², V = {} m/s",
            num(plan.inertia),
            num(plan.velocity)
        ),
        "v [m/s]",
        "F [N]",
    );
    if let Some((p, tr)) = family.iter().min_by(|x, y| x.0.mass.total_cmp(&y.0.mass)) {
        a.series.push(Series::new(
            format!("ODE, m = {} kg", num(p.mass)),
            [175, 175, 175],
            Style::Line(1),
            tr.phase_points(),
        ));
    }
    a.series.push(Series::new(
        format!("f(v, {})", num(plan.velocity)),
        RED_,
        Style::Line(2),
        figures::force_curve(plan.velocity, lo.max(1e-6), hi, 800).map_err(fig_err)?,
    ));
    a.series.push(Series::new(
        "DAE",
        BLACK_,
        Style::Line(2),
        run.trajectory.phase_points(),
    ));
    a.series.push(Series::new(
        "DAE start",
        PALETTE[0],
        Style::Dots(5),
        vec![(start[3], p_ode.constants.k * start[2])],
    ));
    if let Some(b) = &run.breakdown {
        a.series.push(Series::new(
            "DAE breakdown",
            RED_,
            Style::Crosses(7),
            vec![(b.v, b.force)],
        ));
        a.notes.push(format!(
            "DAE stops at t = {:.5} s: v = {:.4} m/s, F = {:.2} N",
            b.t, b.v, b.force
        ));
        a.notes.push(format!(
            "∂f/∂v = {:.2e} N s/m there ({:.1} at the start)",
            b.dfdv, b.dfdv_start
        ));
        a.notes
            .push("it cannot jump to the upper branch".to_string());
    }
    let b = phase_plot(
        &format!("(b) ODE, m = {} kg", num(plan.mass)),
        "ODE",
        &ode_main,
        plan.velocity,
    )
    .map_err(fig_err)?;
    let mut c = Plot::new("(c) ODE as m decreases: v–F", "v [m/s]", "F [N]");
    for (j, (p, tr)) in family.iter().enumerate() {
        c.series.push(Series::new(
            format!("m = {} kg", num(p.mass)),
            if j + 1 == family.len() {
                BLACK_
            } else {
                PALETTE[j % PALETTE.len()]
            },
            Style::Line(1),
            tr.phase_points(),
        ));
        match tr.slip_interval() {
            Some((mean, sd)) => c.notes.push(format!(
                "m = {}: period {:.5} ± {:.1e} s, F in [{:.2}, {:.2}] N, v ≤ {:.2} m/s",
                num(p.mass),
                mean,
                sd,
                tr.force_range.0,
                tr.force_range.1,
                tr.v_range.1
            )),
            None => c.notes.push(format!(
                "m = {}: F in [{:.2}, {:.2}] N ({} slips)",
                num(p.mass),
                tr.force_range.0,
                tr.force_range.1,
                tr.slips.len()
            )),
        }
    }
    // (d) The ODE for each mass from the DAE's start, against the DAE: F(t).
    let mut d = Plot::new(
        "(d) from the DAE's start: F(t), DAE and ODE",
        "t [s]",
        "F [N]",
    );
    let t_show = run
        .breakdown
        .as_ref()
        .map_or(plan.dae_t_end, |b| (1.25 * b.t).min(plan.dae_t_end));
    let mut comparisons = Vec::new();
    d.series.push(Series::new(
        "DAE",
        BLACK_,
        Style::Line(2),
        run.trajectory
            .t
            .iter()
            .zip(&run.trajectory.force)
            .map(|(t, f)| (*t, *f))
            .collect(),
    ));
    for (j, m) in plan.m_list.iter().enumerate() {
        let p = plan.constants.params(plan.inertia, *m, plan.velocity)?;
        let (tr, cmp) =
            figures::ode_from_dae_start(p, &cfg, &run, &dae_sampling).map_err(fig_err)?;
        d.series.push(Series::new(
            format!("ODE, m = {} kg", num(*m)),
            PALETTE[j % PALETTE.len()],
            Style::Line(1),
            // Every few samples: the curves are smooth, and the figure stays light.
            tr.t.iter()
                .zip(&tr.force)
                .filter(|(t, _)| **t <= t_show)
                .step_by(4)
                .map(|(t, f)| (*t, *f))
                .collect(),
        ));
        d.notes.push(format!(
            "m = {}: |ΔF| ≤ {:.1e} N to t = {:.4} s; slip at {}",
            num(*m),
            cmp.max_force_dev,
            cmp.t_compared,
            cmp.t_slip.map_or("-".to_string(), |t| format!("{t:.4} s"))
        ));
        comparisons.push(cmp);
    }
    if let Some(b) = &run.breakdown {
        d.notes.push(format!("DAE breaks down at {:.4} s", b.t));
    }
    let e = dae_step_plot("(e) DAE: step size", &run);
    let f = dae_slope_plot("(f) DAE: ∂f/∂v along the run", &run);
    let mut fig = Figure::new(
        format!(
            "Fig. 2: DAE and ODE at I = {} kg m², V = {} m/s",
            num(plan.inertia),
            num(plan.velocity)
        ),
        vec![vec![a, b], vec![c, d], vec![e, f]],
    );
    fig.width = 1100;
    fig.row_height = 420;

    let fam: Vec<_> = family
        .iter()
        .map(|(p, tr)| trajectory_summary(p, tr, &sampling, &cfg))
        .collect();
    let last_steps: Vec<_> = run.steps.iter().rev().take(12).rev().collect();
    let numbers = json!({
        "dae": {
            "inertia": plan.inertia, "velocity": plan.velocity, "t_end": plan.dae_t_end,
            "rtol": cfg.rtol, "atol": cfg.atol,
            "start_from_ode": {"mass": plan.mass, "t": t_from, "state": y_from},
            "start": run.start, "folds": run.folds, "breakdown": run.breakdown,
            "accepted_steps": run.steps.len(), "last_steps": last_steps,
            "stats": run.trajectory.stats,
            "ode_from_dae_start": comparisons,
        },
        "ode": trajectory_summary(&p_ode, &ode_main, &sampling, &cfg),
        "ode_family": fam,
    });
    Ok((fig, numbers))
}

fn dae_cmd(a: DaeArgs) -> Result<()> {
    let plan = DaePlan {
        inertia: a.inertia,
        velocity: a.velocity,
        constants: a.constants.clone(),
        dae_t_end: a.dae_t_end,
        mass: a.mass,
        m_list: a.m_list.clone(),
        transient: a.transient,
        t_end: a.t_end,
        max_points: a.max_points,
        perturb: a.perturb,
    };
    let (fig, numbers) = dae_figure(&plan, &a.tol)?;
    let stem = a.out.name.as_deref().unwrap_or("dae");
    save(&fig, &a.out.out, stem)?;
    write_json(&a.out.out, stem, &numbers)
}

// ---------------------------------------------------------------------------------------
// diagram
// ---------------------------------------------------------------------------------------

/// Draws the phase diagram of the sweep in `dir` to `out/<stem>.svg|png`; `None` when `dir`
/// has no points.
fn sweep_diagram(dir: &Path, out: &Path, stem: &str) -> Result<Option<usize>> {
    let path = dir.join(runner::POINTS_FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let points = runner::read_points(&path)?;
    if points.is_empty() {
        return Ok(None);
    }
    let name = diagram::sweep_name(dir);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let (svg, png) = (
        out.join(format!("{stem}.svg")),
        out.join(format!("{stem}.png")),
    );
    diagram::draw(
        &points,
        &format!(
            "{name}: phase diagram in the I–m plane ({} points)",
            points.len()
        ),
        &svg,
        &png,
    )?;
    eprintln!(
        "peel plot: wrote {} and {} ({} points)",
        svg.display(),
        png.display(),
        points.len()
    );
    Ok(Some(points.len()))
}

fn diagram_cmd(a: SweepPlotArgs) -> Result<()> {
    if !a.dir.is_dir() {
        return Err(usage(format!("{}: not a directory", a.dir.display())));
    }
    let stem = a.out.name.as_deref().unwrap_or("phase-diagram");
    match sweep_diagram(&a.dir, &a.out.out, stem)? {
        Some(_) => Ok(()),
        None => Err(usage(format!(
            "{}: no points",
            a.dir.join(runner::POINTS_FILE).display()
        ))),
    }
}

// ---------------------------------------------------------------------------------------
// paper
// ---------------------------------------------------------------------------------------

/// Run lengths of `peel plot paper`: the full figures, or `--short` ones for the test.
struct PaperPlan {
    /// Fig. 2: the DAE's end, the ODE's transient and end; points per series.
    fig2: (f64, f64, f64),
    fig2_points: usize,
    /// Figs. 3(a)–(d) and 4: transient, end, and the v(t) windows for m = 1e-4 and 0.1.
    fig3: (f64, f64, [f64; 2]),
    fig4: (f64, f64, [f64; 2]),
    /// Fig. 3(e): transient, measured time, history interval.
    fig3e: (f64, f64, f64),
    max_points: usize,
}

impl PaperPlan {
    fn new(short: bool) -> Self {
        if short {
            Self {
                fig2: (0.2, 0.2, 0.4),
                fig2_points: 4000,
                fig3: (0.5, 1.0, [0.5, 0.5]),
                fig4: (0.2, 0.4, [0.05, 0.2]),
                fig3e: (1.0, 3.0, 0.02),
                max_points: 4000,
            }
        } else {
            Self {
                fig2: (0.2, 2.0, 3.0),
                fig2_points: 15_000,
                fig3: (100.0, 130.0, [3.0, 3.0]),
                fig4: (20.0, 25.0, [0.1, 0.5]),
                fig3e: (100.0, 1000.0, 1.0),
                max_points: Sampling::MAX_POINTS,
            }
        }
    }
}

fn paper_cmd(a: PaperArgs) -> Result<()> {
    let plan = PaperPlan::new(a.short);
    let out = &a.out;
    let cfg = config(&a.tol)?;
    let consts = ConstArgs {
        stiffness: 1000.0,
        radius: 0.1,
        distance: 1.0,
    };
    let started = Instant::now();
    let mut index = Vec::new();

    // Fig. 1(b).
    save(&force_figure(&[1.0, 4.0], 12.0)?, out, "fig1b")?;
    index.push(json!({"figure": "fig1b", "what": "f(v, V) for V = 1 and 4"}));

    // Fig. 2.
    let (dae_t_end, transient, t_end) = plan.fig2;
    let (fig2, numbers2) = dae_figure(
        &DaePlan {
            inertia: 1e-5,
            velocity: 1.0,
            constants: consts.clone(),
            dae_t_end,
            mass: 1e-4,
            m_list: vec![1e-3, 1e-4, 1e-5],
            transient,
            t_end,
            max_points: plan.fig2_points,
            perturb: 0.01,
        },
        &a.tol,
    )?;
    save(&fig2, out, "fig2")?;
    write_json(out, "fig2", &numbers2)?;
    index.push(json!({"figure": "fig2", "numbers": "fig2.json"}));

    // Figs. 3(a)–(d) and 4: v–F and v(t) at I = 1e-2 for m = 1e-4 and 0.1.
    let mut phase_json = Vec::new();
    let mut sections = Vec::new();
    for (fig, velocity, (transient, t_end, windows)) in
        [("fig3", 1.0, plan.fig3), ("fig4", 4.0, plan.fig4)]
    {
        let sampling = Sampling::new(transient, t_end, None, plan.max_points).map_err(fig_err)?;
        let mut runs = Vec::new();
        for (j, m) in [1e-4, 0.1].into_iter().enumerate() {
            let p = consts.params(1e-2, m, velocity)?;
            let s = sampling.with_window(Some(windows[j])).map_err(fig_err)?;
            runs.push((p, ode(p, &cfg, 0.01, &s)?));
        }
        let vf = |j: usize, tag: char| -> Result<Plot> {
            let (p, tr) = &runs[j];
            phase_plot(
                &format!("({tag}) v–F, m = {} kg", num(p.mass)),
                "trajectory",
                tr,
                velocity,
            )
            .map_err(fig_err)
        };
        let vt = |j: usize, tag: char| -> Plot {
            let (p, tr) = &runs[j];
            let w = Some((t_end - windows[j], t_end));
            time_plot(&format!("({tag}) v(t), m = {} kg", num(p.mass)), tr, w)
        };
        let title = format!("I = 1e-2 kg m², V = {velocity} m/s");
        if fig == "fig3" {
            let f = Figure::new(
                format!("Fig. 3(a)–(d): {title}; f(v, 1) in red"),
                vec![vec![vf(0, 'a')?, vf(1, 'b')?], vec![vt(0, 'c'), vt(1, 'd')]],
            );
            save(&f, out, "fig3")?;
        } else {
            let f = Figure::new(
                format!("Fig. 4: {title}; f(v, 4) in red"),
                vec![
                    vec![vt(0, 'a')],
                    vec![vt(1, 'b')],
                    vec![vf(0, 'c')?, vf(1, 'd')?],
                ],
            );
            save(&f, out, "fig4")?;
        }
        for (p, tr) in &runs {
            phase_json
                .push(json!({"figure": fig, "run": trajectory_summary(p, tr, &sampling, &cfg)}));
            sections.push(return_map_plot(
                &format!("{fig}: m = {} kg, V = {} m/s", num(p.mass), num(p.velocity)),
                tr,
                RETURN_MAP_POINTS,
            ));
        }
    }
    let mut right = sections.split_off(2);
    let mut left = sections;
    for (j, p) in left.iter_mut().chain(right.iter_mut()).enumerate() {
        p.title = format!("({}) {}", letter(j), p.title);
    }
    save(
        &Figure::new(
            "Return maps of the slips (section v = V, upward) at I = 1e-2 kg m²",
            vec![left, right],
        ),
        out,
        "sections",
    )?;
    index.push(
        json!({"figure": "sections", "what": "return maps F_n+1(F_n) of the Fig. 3 and 4 runs"}),
    );
    write_json(out, "fig3-fig4", &json!({ "runs": phase_json }))?;
    index.push(json!({"figure": "fig3", "numbers": "fig3-fig4.json"}));
    index.push(json!({"figure": "fig4", "numbers": "fig3-fig4.json"}));

    // Fig. 3(e): the running largest exponent at m = 0.1.
    let (transient, t_measure, history_dt) = plan.fig3e;
    let hr = history_run(
        consts.params(1e-2, 0.1, 1.0)?,
        &a.tol,
        1e-6,
        0.01,
        Settings {
            k: 1,
            transient,
            tangent_transient: 10.0f64.min(transient),
            t_measure,
            tau: 0.0,
            n_blocks: 20,
            history_dt,
        },
    )?;
    let mut f3e = Figure::new(
        "Fig. 3(e): largest Lyapunov exponent, I = 1e-2 kg m², m = 0.1 kg, V = 1 m/s",
        vec![vec![history_plot_of(
            &hr,
            "(e) running λ1 (QR method)",
            Some((4.4, "paper: λ ≈ 4.4 1/s")),
        )]],
    );
    f3e.width = 1000;
    save(&f3e, out, "fig3e")?;
    write_history(out, "fig3e", &hr)?;
    index.push(json!({"figure": "fig3e", "numbers": "fig3e.json", "history": "fig3e.csv"}));

    // Fig. 5 from the sweep's results.
    match sweep_diagram(&a.sweep, out, "fig5")? {
        Some(n) => index.push(json!({"figure": "fig5", "sweep": a.sweep, "points": n})),
        None => eprintln!(
            "peel plot: no points in {}: fig5 skipped (run `peel sweep sweeps/paper-fig5.json`)",
            a.sweep.display()
        ),
    }
    write_json(
        out,
        "figures",
        &json!({
            "short": a.short, "rtol": cfg.rtol, "atol": cfg.atol,
            "figures": index, "wall_s": started.elapsed().as_secs_f64(),
        }),
    )?;
    eprintln!(
        "peel plot paper: done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
