//! The singular (`m → 0`) model of De & Ananthakrishna (2004) as an index-1 DAE.

use crate::core::{all_finite, check_state, write_jacobian, write_jacobian_derivative, Core};
use crate::{Geometry, ModelError, Observables, Params, PeelForce, Scalar};
use peel_solver::{JacobianDerivative, OutOfDomain, Problem};

/// The earlier, singular model: the tape's kinetic energy is dropped, so Eq. (3)'s left side
/// `m ü` vanishes and what was the equation of motion for `v` becomes the algebraic
/// constraint `0 = f(v, V) - k u (1 - cos θ)`. As `m → 0` the ODE's dynamics approach this
/// singular model; the 2005 paper compares the ODE at `m = 1e-4` with it (its Fig. 2).
///
/// In `M y' = F(y)` form with `M = diag(1, 1, 1, 0)`, `c = cos θ`, `α̇ = ω - v/R`:
///
/// ```text
/// dα/dt = α̇
/// dω/dt = (R/I) c/(1-c) f(v,V)
/// du/dt = V - v - R c α̇
///     0 = f(v,V) - k u (1-c)
/// ```
///
/// The mass `m` of [`Params`] is ignored. The DAE is of index 1 only where `∂f/∂v ≠ 0`: at the
/// maximum and minimum of `f` the constraint cannot be solved for `v`, which is where the
/// singular model's trajectories reach the ends of a stable branch and (in the 2004 paper)
/// jump. The initial state must satisfy the constraint; the fixed point does.
#[derive(Clone, Debug)]
pub struct TapeDae {
    core: Core,
}

impl TapeDae {
    /// The DAE at `params` (`params.mass` must still be valid, though it is not used).
    pub fn new(params: Params) -> Result<Self, ModelError> {
        Ok(Self {
            core: Core::new(params)?,
        })
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &Params {
        &self.core.params
    }

    /// The peel force `f(·, V)` at this model's `V`.
    pub fn force(&self) -> &PeelForce {
        &self.core.force
    }

    /// The steady state, the same point as the ODE's: `(0, V/R, f(V,V)/k, V)`.
    pub fn fixed_point(&self) -> [f64; 4] {
        self.core.fixed_point()
    }

    /// Pull force `F = k u` (N).
    pub fn pull_force(&self, u: f64) -> f64 {
        self.core.k * u
    }

    /// `F`, `L`, `θ` at state `x`.
    pub fn observables(&self, x: &[f64; 4]) -> Observables {
        self.core.observables(x)
    }

    /// `L` and `θ` at contact angle `alpha`.
    pub fn geometry(&self, alpha: f64) -> Geometry {
        self.core.geometry(alpha)
    }

    /// The residual of the constraint, `f(v,V) - k u (1 - cos θ)` (N).
    pub fn constraint(&self, y: &[f64; 4]) -> Result<f64, OutOfDomain> {
        let mut dy = [0.0; 4];
        self.rhs_inplace(y, &mut dy)?;
        Ok(dy[3])
    }

    /// Hand-derived Jacobian over any dual scalar (see `TapeModel`'s for why generic);
    /// `∂c/∂α = -(l cos α - R c²)/L`.
    #[inline]
    fn jacobian_generic<T: Scalar>(&self, y: &[T; 4]) -> [[T; 4]; 4] {
        let co = &self.core;
        let (r, l) = (co.r, co.l);
        let [alpha, omega, u, v] = *y;
        let a = co.geo.angles(alpha);
        let c = a.c;
        let d = -c + 1.0;
        let inv_d = d.recip();
        let (f, fp) = co.force.value_and_slope(v);
        let adot = omega - v * co.inv_r;
        let c_a = -(a.cos_a * l - c * c * r) * a.inv_len;
        let zero = T::from(0.0);
        [
            [zero, T::from(1.0), zero, T::from(-co.inv_r)],
            [
                f * c_a * inv_d * inv_d * co.r_over_i,
                zero,
                zero,
                fp * c * inv_d * co.r_over_i,
            ],
            [c_a * adot * (-r), c * (-r), zero, c - 1.0],
            [u * c_a * co.k, zero, d * (-co.k), fp],
        ]
    }
}

impl Problem<4> for TapeDae {
    #[inline]
    fn rhs_inplace(&self, y: &[f64; 4], dy: &mut [f64; 4]) -> Result<(), OutOfDomain> {
        check_state(y)?;
        let co = &self.core;
        let [alpha, omega, u, v] = *y;
        let c = co.geo.angles(alpha).c;
        let d = 1.0 - c;
        let f = co.force.value_unchecked(v);
        let adot = omega - v * co.inv_r;
        let out = [
            adot,
            co.r_over_i * c / d * f,
            co.velocity - v - co.r * c * adot,
            f - co.k * u * d,
        ];
        if all_finite(&out) {
            *dy = out;
            Ok(())
        } else {
            Err(OutOfDomain)
        }
    }

    #[inline]
    fn jacobian_inplace(&self, y: &[f64; 4], jac: &mut [[f64; 4]; 4]) -> Result<(), OutOfDomain> {
        write_jacobian(y, |y| self.jacobian_generic(y), jac)
    }

    /// `diag(1, 1, 1, 0)`: the last equation is the algebraic constraint.
    fn mass_matrix(&self) -> Option<[[f64; 4]; 4]> {
        let mut m = [[0.0; 4]; 4];
        for i in 0..3 {
            m[i][i] = 1.0;
        }
        Some(m)
    }
}

impl JacobianDerivative<4> for TapeDae {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 4],
        dj: &mut [[[f64; 4]; 4]; 4],
    ) -> Result<(), OutOfDomain> {
        write_jacobian_derivative(y, |y| self.jacobian_generic(y), dj)
    }
}
