//! # peel-solver: adaptive stiff integrators (Rosenbrock and NDF/BDF) for small systems
//!
//! Integrates autonomous problems `M y' = f(y)` (constant mass matrix `M`, possibly singular:
//! index-1 DAEs) with one of two methods.
//!
//! **Rodas** ([`Rodas`]): **Rodas4** (Hairer & Wanner, *Solving ODEs II*, Sect. VI.4; the
//! default): six stages, order 4, L-stable and stiffly accurate, an embedded order-3 error
//! estimate, and an order-3 dense output; or **Rodas5P** (Steinebach, BIT 2023;
//! [`RodasConfig::method`]): eight stages, order 5, an embedded order-4 estimate, an order-4
//! dense output. Each step solves one linear system per stage with one LU of
//!
//! ```text
//! W = M/(hγ) − J(y0),   γ = 1/4 (Rodas4), 0.2119… (Rodas5P),
//! ```
//!
//! so it needs the exact Jacobian but no Newton iteration.
//!
//! **NDF/BDF** ([`Bdf`], `M = I` only): the variable-order (1–5) quasi-constant-step
//! formulas of Shampine & Reichelt (1997), with `∇` the backward difference, `y⁽⁰⁾` the
//! prediction, `γ_k = Σ_{j≤k} 1/j` and `κ_k` the NDF constant (0 for the BDFs):
//!
//! ```text
//! Σ_{m=1..k} (1/m) ∇^m y_{n+1} − κ_k γ_k (y_{n+1} − y⁽⁰⁾) = h f(y_{n+1}),
//! ```
//!
//! solved by a simplified Newton iteration with `I − h/((1 − κ_k) γ_k) J`, `J` reused from
//! step to step.
//!
//! Both measure the local error in the scaled RMS norm
//! `sqrt(1/n Σ (e_i / (atol_i + rtol_i |y_i|))²)` (Rodas: the larger `|y_i|` of the step's
//! two ends) and accept a step where it is `≤ 1`.
//!
//! With tangent columns attached (`set_tangents`) either integrates the variational system
//! `M Y' = J(y) Y` together with the state. Rodas takes one Rosenbrock step of the augmented
//! system, whose Jacobian is block lower triangular,
//!
//! ```text
//! J_aug = [ J        0 ]
//!         [ ∂(JY)/∂y J ],
//! ```
//!
//! so the augmented step still needs only the `N × N` LU; the coupling block uses the
//! Jacobian's derivative ([`JacobianDerivative`]). The NDF solves `Y' = J Y` by the same
//! formula after the state's corrector, exactly, with the Jacobian at the new state. The
//! tangent columns can be put inside the error control ([`Common::tangent_error_control`]),
//! which keeps fast unstable tangent directions from being damped by the method where
//! `|hλ| ≫ 1`.
//!
//! ## Map
//! - [`Problem`]: the problem trait (`rhs_inplace`, `jacobian_inplace`, domain errors);
//!   [`JacobianDerivative`] adds the Jacobian's derivative that Rodas's tangents need.
//! - Settings (`config.rs`): [`Common`], what both methods read (tolerances per component
//!   with [`Tol`], the tangent tolerances, step limits); [`RodasConfig`], that and the
//!   Rosenbrock [`Method`], the step-size [`Controller`] (Hairer's predictive controller of
//!   `rodas.f` by default, PI as an option), the tangent growth cap, a fixed step;
//!   [`BdfConfig`], that and the [`Formula`] (NDF or BDF) and the highest order.
//! - [`Stepper`] (`stepper.rs`): what a caller that steps either integrator needs (time,
//!   state, step size, [`Stats`], stop time, one accepted step with its [`StepOutcome`]);
//!   the last step and its dense output through [`events::StepView`]. [`TangentFlow`]
//!   (`tangent_flow.rs`) adds the tangent columns a Lyapunov estimator needs.
//! - [`Rodas`]: [`Rodas::step`], [`Rodas::integrate_to`], [`Rodas::dense_output`],
//!   [`Rodas::set_tangents`]. Its code is in `rodas/` (the step loop, one attempt, the
//!   step-size controller, the tangents, the dense output), the methods' coefficients and
//!   their order conditions in `tableau/`.
//! - [`Bdf`]: built by [`Bdf::ndf`], [`Bdf::bdf`] or [`Bdf::new`] from a [`BdfConfig`];
//!   with Jacobian reuse and optional tangent columns, the multistep alternative, faster
//!   than Rodas at tight tolerances (BENCHMARKS.md). Its code is in `bdf/`.
//! - [`Integrator`] (`integrator.rs`): the choice of method as settings record it;
//!   [`IntegratorConfig`], the choice with its settings, whose [`IntegratorConfig::run`] is
//!   the one place that builds the chosen integrator and hands it to a [`Task`].
//! - [`events`]: zero crossings of a function of the state, located on the dense output.
//! - [`growth`]: bounds on `max Re λ(J)` for the tangent growth cap; [`linalg`]: the small
//!   dense LU and products.
//! - [`problems`]: the standard test problems shared by tests and benches.
//! - [`SolverError`]: why an integration stopped.

pub mod bdf;
mod config;
mod error;
pub mod events;
pub mod growth;
mod integrator;
pub mod linalg;
mod outcome;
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
pub use outcome::StepOutcome;
pub use problem::{JacobianDerivative, OutOfDomain, Problem};
pub use rodas::Rodas;
pub use stats::Stats;
pub use stepper::Stepper;
pub use tableau::Method;
pub use tangent_flow::TangentFlow;
