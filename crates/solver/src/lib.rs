//! # peel-solver: an adaptive L-stable Rosenbrock integrator for small stiff systems
//!
//! Integrates autonomous problems `M y' = f(y)` (constant mass matrix `M`, possibly singular:
//! index-1 DAEs) with **Rodas4** (Hairer & Wanner, *Solving ODEs II*, Sect. VI.4; the
//! default): six stages, order 4, L-stable and stiffly accurate, an embedded order-3 error
//! estimate, and an order-3 dense output; or with **Rodas5P** (Steinebach, BIT 2023;
//! [`Config::method`]): eight stages, order 5, an embedded order-4 estimate, an order-4 dense
//! output. Each step solves one linear system per stage with one LU of
//!
//! ```text
//! W = M/(hγ) − J(y0),   γ = 1/4 (Rodas4), 0.2119… (Rodas5P),
//! ```
//!
//! so it needs the exact Jacobian but no Newton iteration.
//!
//! With tangent columns attached ([`Rodas::set_tangents`]) it integrates the variational
//! system `M Y' = J(y) Y` together with the state, as one Rosenbrock step of the augmented
//! system whose Jacobian is block lower triangular,
//!
//! ```text
//! J_aug = [ J        0 ]
//!         [ ∂(JY)/∂y J ],
//! ```
//!
//! so the augmented step still needs only the `N × N` LU. The coupling block uses the
//! Jacobian's derivative ([`JacobianDerivative`]); the tangent columns can be
//! put inside the error control ([`Config::tangent_error_control`]), which keeps fast unstable
//! tangent directions from being damped by the method where `|hλ| ≫ 1`.
//!
//! ## Map
//! - [`Problem`]: the problem trait (`rhs_inplace`, `jacobian_inplace`, domain errors);
//!   [`JacobianDerivative`] adds the Jacobian's derivative that tangent integration needs.
//! - [`Config`]: tolerances (per component), step limits, the step-size [`Controller`]
//!   (Hairer's predictive controller of `rodas.f` by default, PI as an option); [`Tol`].
//! - [`Rodas`]: the integrator: [`Rodas::step`], [`Rodas::integrate_to`],
//!   [`Rodas::dense_output`], [`Rodas::set_tangents`]; [`Stats`] counts the work. Its code is
//!   in `rodas/` (the step loop, one attempt, the step-size controller, the tangents, the
//!   dense output), the methods' coefficients ([`Method`]: Rodas4, Rodas5P) and their order
//!   conditions in `tableau/`.
//! - [`Bdf`]: a variable-order NDF/BDF (orders 1–5, Shampine & Reichelt 1997) with Jacobian
//!   reuse, optionally with tangent columns (the staggered corrector: `Y' = J Y` by the same
//!   formula, solved exactly with the Jacobian at the new state): the multistep alternative,
//!   faster than Rodas at tight tolerances (BENCHMARKS.md).
//! - [`TangentFlow`] (`tangent_flow.rs`): what a Lyapunov estimator needs of either
//!   integrator with tangents.
//! - [`events`]: zero crossings of a function of the state, located on the dense output.
//! - [`problems`]: the standard test problems shared by tests and benches.
//! - [`SolverError`]: why an integration stopped.

pub mod bdf;
mod config;
mod error;
pub mod events;
pub mod growth;
mod integrator;
pub mod linalg;
mod problem;
pub mod problems;
mod rodas;
mod stats;
mod stepper;
mod tableau;
pub mod tangent_flow;

pub use bdf::Bdf;
pub use config::{BdfConfig, Common, Controller, Formula, RodasConfig, Tol};
pub use error::SolverError;
pub use integrator::{Integrator, IntegratorConfig, Task};
pub use problem::{JacobianDerivative, OutOfDomain, Problem};
pub use rodas::Rodas;
pub use stats::Stats;
pub use stepper::{StepOutcome, Stepper};
pub use tableau::Method;
pub use tangent_flow::TangentFlow;
