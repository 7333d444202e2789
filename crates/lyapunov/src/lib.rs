//! # peel-lyapunov: Lyapunov spectra by QR of the tangent flow, and Floquet exponents
//!
//! Along a trajectory of `y' = f(y)` the tangent columns `Y = (δ_1 … δ_k)` obey the
//! variational equation `Y' = J(y) Y`. Every `τ` (down to every step) they are
//! re-orthonormalised, `Y = Q R` (Householder), and
//!
//! ```text
//! λ_j = lim_{T→∞} (1/T) Σ_intervals log |R_jj|          (Benettin et al. 1980;
//!                                                        Eckmann & Ruelle 1985, Sect. V.B)
//! ```
//!
//! gives the `k` leading exponents. Checks that hold for the full spectrum (`k = N`):
//! `Σ_j λ_j = ⟨trace J⟩` (Liouville), computed independently here by Gauss quadrature of
//! `trace J` on the dense output; one exponent is 0 on any bounded non-stationary orbit.
//!
//! Where the problem is stiff the tangent columns must be inside the solver's error control
//! ([`peel_solver::Config::tangent_error_control`], on by default): with `|hλ| ≫ 1` an
//! L-stable method damps fast directions, unstable ones included, that the state's error
//! estimate never sees.
//!
//! For a periodic orbit the Floquet exponents `log|μ_i|/T`, with `μ_i` the eigenvalues of
//! the monodromy matrix `Y(T)`, `Y(0) = I`, are exact and far cheaper ([`floquet`]).
//!
//! ## Map
//! - [`Tracker`] (`tracker.rs`): incremental: state + tangents, QR, running sums, block means;
//!   used by the classifier to stop as soon as the evidence suffices. Generic over the
//!   integrator ([`peel_solver::TangentFlow`]): Rodas, or the NDF, whose columns carry a
//!   history that each QR recombines by `R⁻¹` ([`Integrator`] in the settings).
//! - [`spectrum`](crate::spectrum()) (`spectrum.rs`): a whole run (transient, tangent
//!   transient, measurement) with its [`Settings`] → [`Spectrum`].
//! - [`floquet`](crate::floquet()) (`floquet.rs`) → [`Floquet`].
//! - [`kaplan_yorke`] (`kaplan_yorke.rs`); [`qr::qr_in_place`]; [`LyapunovError`].
//!
//! Everything that integrates tangents on Rodas needs the Jacobian's derivative
//! ([`peel_solver::JacobianDerivative`]; the coupling of its stages); the NDF's staggered
//! corrector needs only the Jacobian.

mod estimate;
mod floquet;
mod flow_defect;
mod kaplan_yorke;
pub mod marks;
mod monodromy;
pub mod psd;
pub mod qr;
mod spectrum;
mod trace;
mod tracker;
pub mod zero_one;

pub use estimate::{Spectrum, ZeroMode};
pub use floquet::{floquet, Floquet, FloquetLiouville};
pub use flow_defect::FlowDefect;
pub use kaplan_yorke::kaplan_yorke;
pub use marks::Mark;
pub use spectrum::{spectrum, HistoryPoint, Integrator, Progress, Settings};
pub use tracker::{initial_tangents, Blocks, Tracker};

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
