//! The flags of `peel plot …` and their validation into the settings of `peel-figures`.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use peel_figures::{DaePlan, Sampling};
use peel_lyapunov::{Settings, ZeroMode};
use peel_model::Params;

use super::point::{perturb, positive, ConstArgs, PointArgs, TolArgs};
use crate::report::UsageError;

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
    /// File stem: writes NAME.svg and NAME.png, and NAME.json where the figure has numbers of
    /// its own (not `diagram`, whose numbers are the points.jsonl) (default: the command's).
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

/// A figure setting the library refused, as the user's error.
fn invalid(e: peel_figures::FigureError) -> UsageError {
    UsageError(e.to_string())
}

impl OutArgs {
    /// The file stem: `--name`, else the command's.
    pub fn stem<'a>(&'a self, default: &'a str) -> &'a str {
        self.name.as_deref().unwrap_or(default)
    }
}

impl ForceArgs {
    /// `--v-max`, checked.
    pub fn v_max(&self) -> Result<f64, UsageError> {
        positive("v_max", self.v_max)
    }
}

impl PhaseArgs {
    /// One point per mass, at `--inertia` and `--velocity`.
    pub fn points(&self) -> Result<Vec<Params>, UsageError> {
        self.masses
            .iter()
            .map(|&m| self.constants.params(self.inertia, m, self.velocity))
            .collect()
    }

    /// The sampling of the runs, with the `--window` of the `v(t)` panels.
    pub fn sampling(&self) -> Result<Sampling, UsageError> {
        let r = &self.run;
        Sampling::new(r.transient, r.t_end, r.dt, r.max_points)
            .and_then(|s| s.with_window(self.window))
            .map_err(invalid)
    }
}

impl HistoryArgs {
    /// The spectrum's settings (re-orthonormalised every step).
    pub fn settings(&self) -> Settings {
        Settings {
            k: self.k,
            zero: ZeroMode::Exact,
            transient: self.transient,
            tangent_transient: self.tangent_transient,
            t_measure: self.t_end,
            tau: 0.0,
            n_blocks: self.blocks,
            history_dt: self.history_dt,
            last_from_trace: false,
            ..Settings::default()
        }
    }

    /// `--y-range LO,HI`, checked.
    pub fn y_range(&self) -> Result<Option<(f64, f64)>, UsageError> {
        match self.y_range.as_deref() {
            None => Ok(None),
            Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi => Ok(Some((lo, hi))),
            Some(r) => Err(UsageError(format!(
                "--y-range must be LO,HI with LO < HI, got {r:?}"
            ))),
        }
    }

    /// `--perturb`, `--tangent-tol` and `--history-dt`, checked: what a computed history
    /// needs (one read back from `--from-csv` needs none of them).
    pub fn run_settings(&self) -> Result<(f64, f64), UsageError> {
        let p = perturb(self.perturb)?;
        let tangent_tol = positive("tangent_tol", self.tangent_tol)?;
        positive("history_dt", self.history_dt)?;
        Ok((p, tangent_tol))
    }
}

impl DaeArgs {
    /// What Fig. 2 is computed from.
    pub fn plan(&self) -> Result<DaePlan, UsageError> {
        let perturb = perturb(self.perturb)?;
        let at = |m| self.constants.params(self.inertia, m, self.velocity);
        Ok(DaePlan {
            ode: at(self.mass)?,
            family: self
                .m_list
                .iter()
                .map(|&m| at(m))
                .collect::<Result<_, _>>()?,
            dae_t_end: self.dae_t_end,
            transient: self.transient,
            t_end: self.t_end,
            max_points: self.max_points,
            perturb,
        })
    }
}
