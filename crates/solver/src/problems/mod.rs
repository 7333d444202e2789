//! A catalogue of standard test problems, used by the tests and the benches.
//!
//! Every problem implements [`Problem`](crate::Problem) with its exact Jacobian and the exact
//! derivative of the Jacobian ([`JacobianDerivative`](crate::JacobianDerivative)), so each one can also drive the tangent
//! (variational) integration used for Lyapunov exponents. Each problem carries its standard
//! initial value (`Y0` / `initial()`), its standard time span, and, where one exists, a reference
//! solution (published, or closed form through `exact`).
//!
//! Sources:
//! - E. Hairer and G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
//!   Differential-Algebraic Problems*, 2nd ed., Springer 1996 (cited as "Hairer & Wanner II").
//! - F. Mazzia and C. Magherini, *Test Set for IVP Solvers*, release 2.4, University of Bari,
//!   2008 (cited as "Mazzia & Magherini, Test Set"). Its reference values were computed with
//!   RADAU5 / RADAU in extended precision (`rtol = atol = h0 = 1.1e-18`).
//!
//! ## Map
//! - Stiff: [`Robertson`] (ROBER), [`VanDerPol`] and [`VanDerPolMu`] (VDPOL, scaled and
//!   unscaled), [`Hires`] (HIRES).
//! - Linear: [`Linear`], `M y' = A y` for any matrix, and the cases built on it so that their
//!   solutions are known in closed form, each handing out its problem with `problem()`:
//!   [`LinearStiff`] (real eigenvalues over four decades), [`DampedRotation`] (complex pair,
//!   non-normal), [`LinearDae`] (index-1 DAE with a singular mass matrix), [`FastUnstable`]
//!   (an expansion at 1e5 1/s the state never sees: the tangent growth cap's test).
//! - Chaotic flows for the Lyapunov code: [`Lorenz`], [`Rossler`].
//! - Coexisting attractors for the multi-start and continuation code: [`Bautin`] (a stable
//!   focus beside a stable cycle, the radii and the hysteresis interval in closed form).

mod bautin;
mod damped_rotation;
mod domain;
mod fast_unstable;
mod hires;
mod linear;
mod linear_dae;
mod linear_stiff;
mod lorenz;
mod robertson;
mod rossler;
#[cfg(test)]
mod tests;
mod van_der_pol;

pub use bautin::Bautin;
pub use damped_rotation::DampedRotation;
pub use fast_unstable::FastUnstable;
pub use hires::Hires;
pub use linear::Linear;
pub use linear_dae::LinearDae;
pub use linear_stiff::LinearStiff;
pub use lorenz::Lorenz;
pub use robertson::Robertson;
pub use rossler::Rossler;
pub use van_der_pol::{VanDerPol, VanDerPolMu};
