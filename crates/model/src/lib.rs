//! The equations of motion of De & Ananthakrishna, "Missing physics in stick-slip dynamics of
//! a model for peeling of an adhesive tape", Phys. Rev. E (2005), for the integrator in
//! `peel-solver`.
//!
//! # Map of the crate
//!
//! - [`Params`], [`Constants`]: one validated parameter point; [`ModelError`] what can be
//!   wrong with it.
//! - [`PeelForce`]: `f(·, V)` with the `V`-only terms precomputed; [`peel_force`],
//!   [`peel_force_dv`], [`peel_force_dv2`] for one-off evaluation.
//! - [`Geometry`], [`geometry`]: `L` and `θ` at a contact angle.
//! - [`TapeModel`]: the ODE (4)–(6), (8) as a [`peel_solver::Problem<4>`] with exact
//!   Jacobian and its derivative ([`peel_solver::JacobianDerivative<4>`]); its fixed point,
//!   its [`Stability`] (the [`Eigenvalue`]s; the [`unstable_window`] of `V`), and
//!   [`Observables`].
//! - [`TapeDae`]: the singular `m → 0` model of the 2004 paper, as an index-1 DAE with mass
//!   matrix `diag(1,1,1,0)`.
//! - [`dae_study`]: the study of the paper's Fig. 2, without plotting: the [`folds`] of `f`,
//!   runs sampled on a time grid, the DAE from a consistent start to its breakdown at a fold,
//!   and the ODE from the same start; [`StudyError`] its errors.
//! - [`ALPHA`], [`OMEGA`], [`U`], [`V`]: indices into the state vector.
//!
//! # The model
//!
//! A roll of radius `R` turns about `O`; the tape is pulled at constant speed `V` by a motor at
//! `O'`, a distance `l` away, and leaves the roll at the contact point `P`, at angle `α` from
//! `OO'`. The state is `x = (α, ω, u, v)`: contact angle, angular velocity of the roll,
//! elastic stretch of the tape, and speed of the peel front. Swept parameters: the roll's
//! moment of inertia `I`, the mass `m` of the stretched tape, and `V`; constants `k`, `R`,
//! `l` (defaults 1000 N/m, 0.1 m, 1 m).
//!
//! Geometry (`L = |PO'|`, `θ` the angle of `PO'` to the tangent at `P`):
//!
//! ```text
//! L = sqrt(l² - 2 l R cos α + R²),   cos θ = -l sin α / L,   sin θ = (l cos α - R) / L
//! ```
//!
//! Equations of motion, Eqs. (4)–(6) and (8), with `c = cos θ` and `α̇ = ω - v/R`. Eq. (8) is
//! Eq. (7), `v̇ = -ü + R sin θ θ̇ α̇ - R c α̈`, with the Lagrange equations (2), (3) substituted
//! and `R sin θ θ̇ α̇` rewritten through the geometry:
//!
//! ```text
//! dα/dt = α̇                                                              (4)
//! dω/dt = (R/I) c/(1-c) f(v,V)                                            (5)
//! du/dt = V - v - R c α̇                                                  (6)
//! dv/dt = 1/(1-c) [ k u/m - f/(m(1-c)) - (R c)² f/(I(1-c))
//!                   + (R/L) α̇² (l cos α - R c²) ]                        (8)
//! ```
//!
//! Peel force, Eq. (9), defined for `v > 0` only:
//!
//! ```text
//! f(v,V) = 402 v^0.34 + 171 v^0.16 + 68 exp(v/7.7) - 2 V^1.5
//!          - (415 - 45 V^0.4 - 0.35 V^2.15) v^0.5
//! ```
//!
//! Its falling branch (`∂f/∂v < 0`) makes the steady state `(0, V/R, f(V,V)/k, V)` unstable
//! for `V` in [`unstable_window`], about `(0.579, 4.982)`.
//!
//! Equation numbers are those of De & Ananthakrishna (2005), counting each row of its
//! equation arrays that carries a number: the written-out `v̇` is Eq. (8) and the peel force
//! Eq. (9).
//!
//! Outside the domain (`v <= 0`, non-finite numbers) every [`peel_solver::Problem`] method
//! returns [`peel_solver::OutOfDomain`] and leaves its output untouched; the integrator
//! takes that as "shrink the step", so nothing here ever hands it a NaN.
//!
//! The Jacobians are derived by hand and written once, generically over a `num-dual` scalar:
//! at `f64` that is the fast path, and evaluated on a vector dual it yields the derivative of
//! the Jacobian that the variational (Lyapunov) equations need, from the same source.

mod core;
mod dae;
pub mod dae_study;
mod error;
mod force;
mod geometry;
mod ode;
mod params;
mod scalar;
mod stability;

pub use crate::core::{Observables, ALPHA, OMEGA, U, V};
pub use dae::TapeDae;
pub use dae_study::{folds, Fold};
pub use error::{ModelError, StudyError};
pub use force::{peel_force, peel_force_dv, peel_force_dv2, PeelForce};
pub use geometry::{geometry, Geometry};
pub use ode::TapeModel;
pub use params::{Constants, Params};
pub use peel_solver::{JacobianDerivative, OutOfDomain, Problem};
pub(crate) use scalar::Scalar;
pub use stability::{unstable_window, Eigenvalue, Stability};
