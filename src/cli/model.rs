//! The flags of `peel simulate`, `peel stability`, `peel lyapunov` and `peel floquet`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use peel_lyapunov::{Integrator, ZeroMode};
use peel_sweep::request::{Lyapunov, LyapunovRun, Simulate, SimulateRun};

use super::point::{PointArgs, TolArgs};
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
    #[arg(long, default_value_t = Simulate::DEFAULT.t_end)]
    pub t_end: f64,
    /// Time discarded before output starts (s).
    #[arg(long, default_value_t = Simulate::DEFAULT.transient)]
    pub transient: f64,
    /// Output sampling interval (s), from the dense output.
    #[arg(long, default_value_t = Simulate::DEFAULT.dt)]
    pub dt: f64,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = Simulate::DEFAULT.perturb)]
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
    #[arg(long, default_value_t = Lyapunov::DEFAULT.t_end)]
    pub t_end: f64,
    /// State-only transient (s).
    #[arg(long, default_value_t = Lyapunov::DEFAULT.transient)]
    pub transient: f64,
    /// Tangent transient (s): tangents align before they are counted.
    #[arg(long, default_value_t = Lyapunov::DEFAULT.tangent_transient)]
    pub tangent_transient: f64,
    /// Number of exponents.
    #[arg(long, short = 'k', default_value_t = Lyapunov::DEFAULT.k)]
    pub k: usize,
    /// Re-orthonormalisation interval (s); 0 = every step.
    #[arg(long, default_value_t = Lyapunov::DEFAULT.tau)]
    pub tau: f64,
    /// Blocks for the standard errors.
    #[arg(long, default_value_t = Lyapunov::DEFAULT.blocks)]
    pub blocks: usize,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Relative (and absolute) tolerance of the tangent columns.
    #[arg(long, default_value_t = Lyapunov::DEFAULT.tangent_tol)]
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
    #[arg(long, default_value_t = Lyapunov::DEFAULT.perturb)]
    pub perturb: f64,
    /// Write the running estimates (CSV: t,lambda1,...).
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Interval of the running estimates in --history (s).
    #[arg(long, default_value_t = Lyapunov::DEFAULT.history_dt)]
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

impl SimulateArgs {
    /// The run the flags ask for.
    pub fn request(&self) -> Simulate {
        Simulate {
            t_end: self.t_end,
            transient: self.transient,
            dt: self.dt,
            perturb: self.perturb,
            tol: self.tol.tolerances(),
        }
    }

    /// Checks the flags, in the order their errors are reported.
    pub fn validated(&self) -> Result<SimulateRun, UsageError> {
        let params = self.point.params()?;
        Ok(self.request().validated(params)?)
    }
}

impl LyapunovArgs {
    /// The spectrum the flags ask for; `history`: the running estimates every
    /// `--history-dt` (the CLI's `--history FILE`).
    pub fn request(&self, history: bool) -> Lyapunov {
        Lyapunov {
            t_end: self.t_end,
            transient: self.transient,
            tangent_transient: self.tangent_transient,
            k: self.k,
            tau: self.tau,
            blocks: self.blocks,
            tol: self.tol.tolerances(),
            tangent_tol: self.tangent_tol,
            tangent_control: !self.no_tangent_control,
            growth_cap: (!self.no_growth_cap).then_some(self.growth_cap),
            zero: if self.measured_zero {
                ZeroMode::Measured
            } else {
                ZeroMode::Exact
            },
            last_from_trace: self.last_from_trace,
            integrator: match self.integrator {
                IntegratorArg::Rosenbrock => Integrator::Rosenbrock,
                IntegratorArg::Ndf => Integrator::Ndf,
            },
            perturb: self.perturb,
            history_dt: self.history_dt,
            history,
        }
    }

    /// Checks the flags, in the order their errors are reported.
    pub fn validated(&self, history: bool) -> Result<LyapunovRun, UsageError> {
        let params = self.point.params()?;
        Ok(self.request(history).validated(params)?)
    }
}
