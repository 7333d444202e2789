//! The flags of `peel simulate`, `peel stability`, `peel lyapunov` and `peel floquet`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use peel_lyapunov::{Integrator, Settings, ZeroMode};
use peel_model::dae_study::Grid;
use peel_model::Params;
use peel_solver::RodasConfig;

use super::point::{non_negative, perturb, positive, PointArgs, TolArgs};
use crate::report::UsageError;

/// How `peel simulate` writes the trajectory.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Csv,
    Jsonl,
}

/// The integrator of `peel lyapunov`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum IntegratorArg {
    Rosenbrock,
    Ndf,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// End time (s).
    #[arg(long, default_value_t = 100.0)]
    pub t_end: f64,
    /// Time discarded before output starts (s).
    #[arg(long, default_value_t = 0.0)]
    pub transient: f64,
    /// Output sampling interval (s), from the dense output.
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Trajectory file (default: standard output, unless --json).
    #[arg(long, short = 'o')]
    pub out: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Print the solver statistics as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub point: PointArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct LyapunovArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Measured time (s) after the transients.
    #[arg(long, default_value_t = 1000.0)]
    pub t_end: f64,
    /// State-only transient (s).
    #[arg(long, default_value_t = 100.0)]
    pub transient: f64,
    /// Tangent transient (s): tangents align before they are counted.
    #[arg(long, default_value_t = 10.0)]
    pub tangent_transient: f64,
    /// Number of exponents.
    #[arg(long, short = 'k', default_value_t = 4)]
    pub k: usize,
    /// Re-orthonormalisation interval (s); 0 = every step.
    #[arg(long, default_value_t = 0.0)]
    pub tau: f64,
    /// Blocks for the standard errors.
    #[arg(long, default_value_t = 20)]
    pub blocks: usize,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Relative (and absolute) tolerance of the tangent columns.
    #[arg(long, default_value_t = 1e-6)]
    pub tangent_tol: f64,
    /// Leave the tangent columns out of the error control (wrong where stiff; for comparison).
    #[arg(long)]
    pub no_tangent_control: bool,
    /// Keep h · max(Re λ(J), 0) below this while tangents are integrated (0 < C < 4).
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub growth_cap: f64,
    /// No growth cap (for comparison).
    #[arg(long)]
    pub no_growth_cap: bool,
    /// Measure the flow's zero like every other exponent (all columns generic), instead of
    /// putting the flow direction in the first column; needed where the orbit falls into an
    /// equilibrium.
    #[arg(long)]
    pub measured_zero: bool,
    /// With -k 4: integrate 3 tangent columns and take λ4 from Liouville's formula
    /// (Σλ = ⟨trace J⟩); the stiff contracting direction is then not resolved, at a fraction
    /// of the cost, and the Liouville mismatch is no longer a check.
    #[arg(long)]
    pub last_from_trace: bool,
    /// The integrator: the Rosenbrock method of --method, or the variable-order NDF (`ndf`:
    /// the tangent columns ride on its history, recombined at each QR).
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rosenbrock)]
    pub integrator: IntegratorArg,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    /// Write the running estimates (CSV: t,lambda1,...).
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Interval of the running estimates in --history (s).
    #[arg(long, default_value_t = 1.0)]
    pub history_dt: f64,
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct FloquetArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Transient before the orbit is followed (s).
    #[arg(long, default_value_t = 100.0)]
    pub transient: f64,
    /// Section crossings (v = V, upward) per period.
    #[arg(long, default_value_t = 1)]
    pub crossings: usize,
    /// Longest time to wait for the crossings (s).
    #[arg(long, default_value_t = 1000.0)]
    pub t_max: f64,
    #[command(flatten)]
    pub tol: TolArgs,
    #[arg(long, default_value_t = 1e-8)]
    pub tangent_tol: f64,
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[arg(long)]
    pub json: bool,
}

/// What `peel simulate` (and the Python `peel.simulate`) runs, validated.
#[derive(Debug, Clone)]
pub struct SimulateRun {
    pub params: Params,
    /// The output samples: every `dt` from the end of the transient to `t_end`.
    pub grid: Grid,
    /// Relative raise of `v` at the fixed point, the initial state.
    pub perturb: f64,
    pub config: RodasConfig,
}

impl SimulateArgs {
    /// Checks the flags, in the order their errors are reported.
    pub fn validated(&self) -> Result<SimulateRun, UsageError> {
        let params = self.point.params()?;
        positive("t-end", self.t_end)?;
        positive("dt", self.dt)?;
        non_negative("transient", self.transient)?;
        if self.transient >= self.t_end {
            return Err(UsageError(format!(
                "--transient ({}) must be below --t-end ({})",
                self.transient, self.t_end
            )));
        }
        let perturb = perturb(self.perturb)?;
        let config = self.tol.config()?;
        let grid = Grid {
            from: self.transient,
            t_end: self.t_end,
            dt: self.dt,
        };
        Ok(SimulateRun {
            params,
            grid,
            perturb,
            config,
        })
    }
}

/// What `peel lyapunov` (and the Python `peel.lyapunov`) runs, validated; the spectrum
/// settings are checked by `peel_lyapunov::spectrum` itself.
#[derive(Debug, Clone)]
pub struct LyapunovRun {
    pub params: Params,
    pub config: RodasConfig,
    pub settings: Settings,
}

impl LyapunovArgs {
    /// Checks the flags, in the order their errors are reported; `history` asks for the
    /// running estimates every `history_dt` (the CLI's `--history FILE`).
    pub fn validated(&self, history: bool) -> Result<LyapunovRun, UsageError> {
        let params = self.point.params()?;
        positive("t-end", self.t_end)?;
        positive("tangent-tol", self.tangent_tol)?;
        non_negative("history-dt", self.history_dt)?;
        let cap = (!self.no_growth_cap).then_some(self.growth_cap);
        let config = self
            .tol
            .config()?
            .with_tangent_tol(self.tangent_tol, self.tangent_tol)
            .with_tangent_error_control(!self.no_tangent_control)
            .with_tangent_growth_cap(cap);
        let zero = if self.measured_zero {
            ZeroMode::Measured
        } else {
            ZeroMode::Exact
        };
        let settings = Settings {
            k: self.k,
            zero,
            transient: self.transient,
            tangent_transient: self.tangent_transient,
            t_measure: self.t_end,
            tau: self.tau,
            n_blocks: self.blocks,
            history_dt: if history { self.history_dt } else { 0.0 },
            last_from_trace: self.last_from_trace,
            integrator: match self.integrator {
                IntegratorArg::Rosenbrock => Integrator::Rosenbrock,
                IntegratorArg::Ndf => Integrator::Ndf,
            },
        };
        Ok(LyapunovRun {
            params,
            config,
            settings,
        })
    }
}
