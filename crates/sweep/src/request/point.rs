//! The runs of one point that the front ends offer besides classification: a trajectory
//! (`simulate`) and a Lyapunov spectrum, each checked into what the libraries run.

use peel_lyapunov::{Integrator, Settings, ZeroMode};
use peel_model::dae_study::Grid;
use peel_model::Params;
use peel_solver::{Method, RodasConfig};

use super::range::{non_negative, perturbation, positive, Bound, RangeError};

/// The solver's tolerances of the state and its Rosenbrock method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
    pub method: Method,
}

impl Tolerances {
    pub const DEFAULT: Tolerances = Tolerances {
        rtol: 1e-8,
        atol: 1e-10,
        method: Method::Rodas4,
    };

    /// The solver's configuration with these tolerances: `rtol > 0`, `atol >= 0`.
    pub fn config(&self) -> Result<RodasConfig, RangeError> {
        positive("rtol", self.rtol)?;
        non_negative("atol", self.atol)?;
        Ok(RodasConfig::default()
            .with_method(self.method)
            .with_rtol(self.rtol)
            .with_atol(self.atol))
    }
}

/// A trajectory from the perturbed fixed point, sampled every `dt` from `transient` to
/// `t_end` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulate {
    pub t_end: f64,
    pub transient: f64,
    pub dt: f64,
    /// Relative raise of `v` at the fixed point, the initial state.
    pub perturb: f64,
    pub tol: Tolerances,
}

/// What a [`Simulate`] runs, checked.
#[derive(Debug, Clone)]
pub struct SimulateRun {
    pub params: Params,
    /// The output samples: every `dt` from the end of the transient to `t_end`.
    pub grid: Grid,
    pub perturb: f64,
    pub config: RodasConfig,
}

impl Simulate {
    pub const DEFAULT: Simulate = Simulate {
        t_end: 100.0,
        transient: 0.0,
        dt: 1e-3,
        perturb: 0.01,
        tol: Tolerances::DEFAULT,
    };

    /// Checks the settings, in the order their errors are reported.
    pub fn validated(&self, params: Params) -> Result<SimulateRun, RangeError> {
        positive("t_end", self.t_end)?;
        positive("dt", self.dt)?;
        non_negative("transient", self.transient)?;
        if self.transient >= self.t_end {
            return Err(RangeError {
                name: "transient",
                value: self.transient,
                bound: Bound::Below {
                    name: "t_end",
                    limit: self.t_end,
                },
            });
        }
        let perturb = perturbation(self.perturb)?;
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

/// A Lyapunov spectrum of one point: the spectrum's settings as the front ends name them,
/// the tolerances of the state and of the tangent columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lyapunov {
    /// Measured time (s) after the transients.
    pub t_end: f64,
    pub transient: f64,
    pub tangent_transient: f64,
    pub k: usize,
    pub tau: f64,
    pub blocks: usize,
    pub tol: Tolerances,
    /// Relative (and absolute) tolerance of the tangent columns.
    pub tangent_tol: f64,
    /// Whether the tangent columns are in the error control.
    pub tangent_control: bool,
    /// `h · max(Re λ(J), 0)` is kept below this while tangents are integrated; `None`: no cap.
    pub growth_cap: Option<f64>,
    pub zero: ZeroMode,
    pub last_from_trace: bool,
    pub integrator: Integrator,
    /// Relative raise of `v` at the fixed point, the initial state (not checked: the
    /// spectrum starts wherever it is put).
    pub perturb: f64,
    /// Interval of the running estimates (s), checked even when none are asked for.
    pub history_dt: f64,
    /// Whether the running estimates are recorded.
    pub history: bool,
}

/// What a [`Lyapunov`] runs, checked; the spectrum settings are checked by
/// `peel_lyapunov::spectrum` itself.
#[derive(Debug, Clone)]
pub struct LyapunovRun {
    pub params: Params,
    pub config: RodasConfig,
    pub settings: Settings,
}

impl Lyapunov {
    pub const DEFAULT: Lyapunov = Lyapunov {
        t_end: 1000.0,
        transient: 100.0,
        tangent_transient: 10.0,
        k: 4,
        tau: 0.0,
        blocks: 20,
        tol: Tolerances::DEFAULT,
        tangent_tol: 1e-6,
        tangent_control: true,
        growth_cap: Some(0.5),
        zero: ZeroMode::Exact,
        last_from_trace: false,
        integrator: Integrator::Rosenbrock,
        perturb: 0.01,
        history_dt: 1.0,
        history: false,
    };

    /// Checks the settings, in the order their errors are reported.
    pub fn validated(&self, params: Params) -> Result<LyapunovRun, RangeError> {
        positive("t_end", self.t_end)?;
        positive("tangent_tol", self.tangent_tol)?;
        non_negative("history_dt", self.history_dt)?;
        let config = self
            .tol
            .config()?
            .with_tangent_tol(self.tangent_tol, self.tangent_tol)
            .with_tangent_error_control(self.tangent_control)
            .with_tangent_growth_cap(self.growth_cap);
        let settings = Settings {
            k: self.k,
            zero: self.zero,
            transient: self.transient,
            tangent_transient: self.tangent_transient,
            t_measure: self.t_end,
            tau: self.tau,
            n_blocks: self.blocks,
            history_dt: if self.history { self.history_dt } else { 0.0 },
            last_from_trace: self.last_from_trace,
            integrator: self.integrator,
        };
        Ok(LyapunovRun {
            params,
            config,
            settings,
        })
    }
}

/// The integrator by its name in settings files: `rosenbrock` or `ndf`.
pub fn parse_integrator(s: &str) -> Result<Integrator, String> {
    match s {
        "rosenbrock" => Ok(Integrator::Rosenbrock),
        "ndf" => Ok(Integrator::Ndf),
        _ => Err(format!("unknown integrator {s:?} (rosenbrock or ndf)")),
    }
}
