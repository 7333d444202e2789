//! The crate's error types: [`ModelError`] for a model and its parameters, [`StudyError`] for
//! the runs of the DAE study, which can also fail in the integrator.

use peel_solver::SolverError;

/// What can go wrong when building or analysing a model.
///
/// Leaving the state domain during integration is *not* a `ModelError`: the
/// [`peel_solver::Problem`] methods answer it with [`peel_solver::OutOfDomain`], which the
/// integrator treats as "reject the step", not as a failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter or constant has a value for which the model is not defined.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter, in words and with the paper's symbol (e.g. `"inertia I"`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// faer's eigenvalue solver did not converge on the Jacobian at the fixed point.
    #[error("eigenvalue solver failed on the fixed-point Jacobian: {0}")]
    Eigen(String),
}

/// What can go wrong in a run of the DAE study ([`crate::dae_study`]): a parameter, a setting
/// of the run, or the integration. The DAE's breakdown at a fold of `f` is not an error: it is
/// what the study records.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("integration failed: {0}")]
    Solver(#[from] SolverError),
    /// A setting out of range (the caller's to fix).
    #[error("invalid {field}: {reason}")]
    Invalid { field: &'static str, reason: String },
}
