use serde::Serialize;

/// Everything that can stop an integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum SolverError {
    /// `y` is the state the step could not leave: where it lies tells a stiff region from
    /// a singularity of the problem (for the tape, `v → 0`).
    #[error("step size too small at t = {t}: h = {h:e}, y = {y:?}")]
    StepSizeTooSmall { t: f64, h: f64, y: Vec<f64> },
    #[error("maximum number of steps ({max_steps}) reached at t = {t}")]
    TooManySteps { t: f64, max_steps: u64 },
    #[error("the state left the problem's domain at t = {t}: y = {y:?}")]
    OutOfDomain { t: f64, y: Vec<f64> },
    #[error("the iteration matrix is singular at t = {t} (h = {h:e})")]
    SingularMatrix { t: f64, h: f64 },
    #[error("invalid solver setting `{field}`: {reason}")]
    InvalidConfig { field: &'static str, reason: String },
    #[error("invalid initial state: component {index} is {value}")]
    InvalidInitialState { index: usize, value: f64 },
    #[error("invalid time: {reason}")]
    InvalidTime { reason: String },
    #[error("{requested} tangent columns requested, the problem has dimension {dim}")]
    TooManyTangents { requested: usize, dim: usize },
}
