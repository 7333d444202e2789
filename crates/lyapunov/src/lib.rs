//! # peel-lyapunov: Lyapunov spectra by QR of the tangent flow, and Floquet exponents
//!
//! Lyapunov exponents along a trajectory of a `peel_solver` problem, with honest errors and
//! the flow's zero exact; Floquet exponents of a cycle; the second indicators of chaos.
//!
//! ## Map
//! - [`Tracker`] (`tracker.rs`): incremental: state + tangents, QR, running sums, block means
//!   ([`Blocks`]; the running totals at their boundaries are [`marks`]' [`Mark`]s); used by
//!   the classifier to stop as soon as the evidence suffices. Generic over the integrator
//!   ([`peel_solver::TangentFlow`]): Rodas, or the NDF, whose columns carry a history that
//!   each QR recombines by `R⁻¹` ([`Integrator`] in the settings).
//! - [`spectrum`](crate::spectrum()) (`spectrum.rs`): a whole run (transient, tangent
//!   transient, measurement) with its [`Settings`], watched through [`Progress`] →
//!   [`Spectrum`] (`estimate.rs`: the exponents and their errors, the [`ZeroMode`], the
//!   [`FlowDefect`] of the tangent map, the [`HistoryPoint`]s of the running estimate).
//! - [`floquet`](crate::floquet()) (`floquet.rs`) → [`Floquet`], with its
//!   [`FloquetLiouville`] check.
//! - The second indicators: [`zero_one`] (the 0–1 test) and [`psd`] (Welch's power spectrum);
//!   [`birkhoff`] (weighted Birkhoff averages: the digits of convergence that certify a torus,
//!   and the rotation number of its section circle).
//! - [`shoot`] (`shooting/`): periodic orbits by Newton's method on the Poincaré map, multiple
//!   shooting across the section crossings → [`Cycle`], the orbit with its certificate.
//! - [`kaplan_yorke`] (`kaplan_yorke.rs`); [`qr::qr_in_place`]; [`LyapunovError`], the
//!   crate's one error type (`error.rs`, below every file that can fail).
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
//! ([`peel_solver::Common::tangent_error_control`], on by default): with `|hλ| ≫ 1` an
//! L-stable method damps fast directions, unstable ones included, that the state's error
//! estimate never sees.
//!
//! For a periodic orbit the Floquet exponents `log|μ_i|/T`, with `μ_i` the eigenvalues of
//! the monodromy matrix `Y(T)`, `Y(0) = I`, are exact and far cheaper ([`floquet`]).
//!
//! Everything that integrates tangents on Rodas needs the Jacobian's derivative
//! ([`peel_solver::JacobianDerivative`]; the coupling of its stages); the NDF's staggered
//! corrector needs only the Jacobian.

pub mod birkhoff;
mod error;
mod estimate;
mod floquet;
mod flow_defect;
mod kaplan_yorke;
pub mod marks;
mod monodromy;
pub mod psd;
pub mod qr;
mod shooting;
mod spectrum;
mod trace;
mod tracker;
pub mod zero_one;

pub use birkhoff::{birkhoff, Birkhoff, Convergence};
pub use error::LyapunovError;
pub use estimate::{HistoryPoint, Spectrum, ZeroMode};
pub use floquet::{floquet, Floquet, FloquetLiouville};
pub use flow_defect::FlowDefect;
pub use kaplan_yorke::kaplan_yorke;
pub use marks::Mark;
pub use shooting::{seed_condition, shoot, CoordinateSection, Cycle, ShootingSettings};
pub use spectrum::{spectrum, Integrator, Progress, Settings};
pub use tracker::{initial_tangents, Blocks, Tracker};
