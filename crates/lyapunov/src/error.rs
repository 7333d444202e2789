//! [`LyapunovError`]: the crate's one error type, below everything that can fail.

use peel_solver::SolverError;
use serde::Serialize;

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum LyapunovError {
    #[error(transparent)]
    Solver(#[from] SolverError),
    #[error("invalid Lyapunov setting `{field}`: {reason}")]
    InvalidSettings { field: &'static str, reason: String },
    #[error("no crossing of the Poincaré section within {t_max} s (after t = {t})")]
    NoCrossing { t: f64, t_max: f64 },
    #[error(
        "the flow vanishes at t = {t} (an equilibrium): the exact zero exponent needs a moving \
         orbit; measure every exponent instead"
    )]
    NoFlow { t: f64 },
}

impl LyapunovError {
    /// Whether the error is in what the caller asked for (a setting, a tolerance, a start
    /// on an equilibrium with the exact zero) rather than a failure of the run: front ends
    /// give these exit code 2.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            LyapunovError::InvalidSettings { .. }
                | LyapunovError::NoFlow { .. }
                | LyapunovError::Solver(SolverError::InvalidConfig { .. })
        )
    }
}
