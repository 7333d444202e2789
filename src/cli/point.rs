//! The flags every computing command shares, a parameter point, the constants and the
//! tolerances, handed to the libraries' checks (`Params`, `peel_sweep::request`).

use clap::Args;
use peel_model::{Constants, Params};
use peel_solver::{Method, RodasConfig};
use peel_sweep::request::{self, Tolerances};

use crate::report::UsageError;

/// One parameter point; the constants default to the paper's.
#[derive(Debug, Clone, Args)]
pub struct PointArgs {
    /// Moment of inertia of the roll I (kg m^2).
    #[arg(long, short = 'I')]
    pub inertia: f64,
    /// Mass of the stretched tape m (kg).
    #[arg(long, short = 'm')]
    pub mass: f64,
    /// Pull velocity V (m/s).
    #[arg(long, short = 'V')]
    pub velocity: f64,
    #[command(flatten)]
    pub constants: ConstArgs,
}

impl PointArgs {
    pub fn params(&self) -> Result<Params, UsageError> {
        self.constants
            .params(self.inertia, self.mass, self.velocity)
    }
}

/// The constants, defaulting to the paper's (shared by every command that takes a point).
#[derive(Debug, Clone, Args)]
pub struct ConstArgs {
    /// Elastic constant of the tape k (N/m).
    #[arg(long, default_value_t = 1000.0)]
    pub stiffness: f64,
    /// Roll radius R (m).
    #[arg(long, default_value_t = 0.1)]
    pub radius: f64,
    /// Distance l from the roll axis to the motor (m).
    #[arg(long, default_value_t = 1.0)]
    pub distance: f64,
}

impl ConstArgs {
    /// The validated parameters of a point with these constants.
    pub fn params(&self, inertia: f64, mass: f64, velocity: f64) -> Result<Params, UsageError> {
        let constants = Constants {
            k: self.stiffness,
            r: self.radius,
            l: self.distance,
        };
        Params::with_constants(inertia, mass, velocity, constants)
            .map_err(|e| UsageError(e.to_string()))
    }
}

/// The solver's tolerances of the state.
#[derive(Debug, Clone, Args)]
pub struct TolArgs {
    /// Relative tolerance of the state.
    #[arg(long, default_value_t = Tolerances::DEFAULT.rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the state.
    #[arg(long, default_value_t = Tolerances::DEFAULT.atol)]
    pub atol: f64,
    /// The Rosenbrock method: rodas4 (order 4, the default) or rodas5p (order 5, fewer steps
    /// at tight tolerances).
    #[arg(long, default_value = Tolerances::DEFAULT.method.name(), value_parser = parse_method)]
    pub method: Method,
}

fn parse_method(s: &str) -> Result<Method, String> {
    s.parse()
}

impl TolArgs {
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol: self.atol,
            method: self.method,
        }
    }

    /// The solver's configuration with these tolerances.
    pub fn config(&self) -> Result<RodasConfig, UsageError> {
        Ok(self.tolerances().config()?)
    }
}

/// `--NAME` (`name` in the library's words, `t_max`) must be finite and positive.
pub fn positive(name: &'static str, v: f64) -> Result<f64, UsageError> {
    Ok(request::positive(name, v)?)
}

/// `--NAME` must be finite and not negative.
pub fn non_negative(name: &'static str, v: f64) -> Result<f64, UsageError> {
    Ok(request::non_negative(name, v)?)
}

/// `--perturb`, the relative raise of `v` at the fixed point: the start must keep `v > 0`.
pub fn perturb(p: f64) -> Result<f64, UsageError> {
    Ok(request::perturbation(p)?)
}
