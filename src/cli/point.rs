//! The flags every computing command shares, a parameter point, the constants and the
//! tolerances, and their validation into the libraries' types, done here once.

use clap::Args;
use peel_model::{Constants, Params};
use peel_solver::{Method, RodasConfig};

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
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Absolute tolerance of the state.
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// The Rosenbrock method: rodas4 (order 4, the default) or rodas5p (order 5, fewer steps
    /// at tight tolerances).
    #[arg(long, default_value = "rodas4", value_parser = parse_method)]
    pub method: Method,
}

fn parse_method(s: &str) -> Result<Method, String> {
    s.parse()
}

impl TolArgs {
    /// The solver's configuration with these tolerances.
    pub fn config(&self) -> Result<RodasConfig, UsageError> {
        positive("rtol", self.rtol)?;
        non_negative("atol", self.atol)?;
        Ok(RodasConfig::default()
            .with_method(self.method)
            .with_rtol(self.rtol)
            .with_atol(self.atol))
    }
}

/// `--NAME` must be finite and positive.
pub fn positive(name: &str, v: f64) -> Result<f64, UsageError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(UsageError(format!(
            "--{name} must be finite and > 0, got {v}"
        )))
    }
}

/// `--NAME` must be finite and not negative.
pub fn non_negative(name: &str, v: f64) -> Result<f64, UsageError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(UsageError(format!(
            "--{name} must be finite and >= 0, got {v}"
        )))
    }
}

/// `--perturb`, the relative raise of `v` at the fixed point: the start must keep `v > 0`.
pub fn perturb(p: f64) -> Result<f64, UsageError> {
    if p.is_finite() && p > -1.0 {
        Ok(p)
    } else {
        Err(UsageError(format!(
            "--perturb must be finite and > -1, got {p}"
        )))
    }
}
