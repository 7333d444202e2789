//! What the ODE and the DAE form share: the validated parameters with every constant
//! combination the inner loop needs precomputed, the fixed point, the observables, and the
//! plumbing between `f64` states and vector duals.

use crate::force::check_v;
use crate::geometry::GeometryCoeffs;
use crate::{geometry, Geometry, ModelError, Params, PeelForce};
use num_dual::DualSVec64;
use peel_solver::OutOfDomain;
use serde::{Deserialize, Serialize};

/// Index of `α` (rad) in the state vector.
pub const ALPHA: usize = 0;
/// Index of `ω` (1/s) in the state vector.
pub const OMEGA: usize = 1;
/// Index of `u` (m) in the state vector.
pub const U: usize = 2;
/// Index of `v` (m/s) in the state vector.
pub const V: usize = 3;

/// What the paper plots besides the state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    /// Pull force `F = k u` (N).
    pub force: f64,
    /// Peeled length `L` (m).
    pub length: f64,
    /// Angle `θ` between `PO'` and the tangent at `P` (rad).
    pub theta: f64,
}

#[derive(Clone, Debug)]
pub(crate) struct Core {
    pub params: Params,
    pub force: PeelForce,
    pub geo: GeometryCoeffs,
    pub r: f64,
    pub l: f64,
    pub k: f64,
    pub inv_r: f64,
    /// `R / I`.
    pub r_over_i: f64,
    /// `R² / I`.
    pub r2_over_i: f64,
    /// `k / m`.
    pub k_over_m: f64,
    /// `1 / m`.
    pub inv_m: f64,
    pub velocity: f64,
}

impl Core {
    pub fn new(params: Params) -> Result<Self, ModelError> {
        params.validate()?;
        let Params {
            inertia,
            mass,
            velocity,
            constants,
        } = params;
        let r = constants.r;
        Ok(Self {
            params,
            force: PeelForce::new(velocity)?,
            geo: GeometryCoeffs::new(&constants),
            r,
            l: constants.l,
            k: constants.k,
            inv_r: 1.0 / r,
            r_over_i: r / inertia,
            r2_over_i: r * r / inertia,
            k_over_m: constants.k / mass,
            inv_m: 1.0 / mass,
            velocity,
        })
    }

    /// `(0, V/R, f(V,V)/k, V)`: `α = 0` makes `cos θ = 0`, so `ω̇ = 0`; `v = V` with `α̇ = 0`
    /// makes `u̇ = 0`; and `k u = f` balances the force terms of `v̇` (and the DAE's
    /// constraint).
    pub fn fixed_point(&self) -> [f64; 4] {
        let v = self.velocity;
        // V > 0 is validated, so f(V, V) exists.
        let f = self.force.value_unchecked(v);
        [0.0, v * self.inv_r, f / self.k, v]
    }

    pub fn observables(&self, x: &[f64; 4]) -> Observables {
        let g = geometry(x[ALPHA], &self.params.constants);
        Observables {
            force: self.k * x[U],
            length: g.length,
            theta: g.theta(),
        }
    }

    pub fn geometry(&self, alpha: f64) -> Geometry {
        geometry(alpha, &self.params.constants)
    }
}

/// The state must have `v > 0` and finite components before anything is evaluated.
#[inline]
pub(crate) fn check_state(y: &[f64; 4]) -> Result<(), OutOfDomain> {
    check_v(y[V])?;
    if y[ALPHA].is_finite() && y[OMEGA].is_finite() && y[U].is_finite() {
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}

#[inline]
pub(crate) fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}

pub(crate) type Dual4 = DualSVec64<4>;

/// The state as vector duals seeded with the unit directions, so that one evaluation of a
/// function of `y` carries its full gradient.
pub(crate) fn seeded(y: &[f64; 4]) -> [Dual4; 4] {
    std::array::from_fn(|i| Dual4::from_re(y[i]).derivative(i))
}

/// `jac = j(y)` when `y` is in the domain and every entry is finite; otherwise `jac` is left
/// untouched, so a rejected step never leaves a NaN behind. The ODE and the DAE share this
/// around their own hand-derived Jacobians.
#[inline]
pub(crate) fn write_jacobian(
    y: &[f64; 4],
    j: impl FnOnce(&[f64; 4]) -> [[f64; 4]; 4],
    jac: &mut [[f64; 4]; 4],
) -> Result<(), OutOfDomain> {
    check_state(y)?;
    let out = j(y);
    if out.iter().all(all_finite) {
        *jac = out;
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}

/// `dj[k][i][j] = ∂J_ij/∂y_k` from the generic Jacobian `j` evaluated on [`seeded`] duals,
/// with [`write_jacobian`]'s contract.
pub(crate) fn write_jacobian_derivative(
    y: &[f64; 4],
    j: impl FnOnce(&[Dual4; 4]) -> [[Dual4; 4]; 4],
    dj: &mut [[[f64; 4]; 4]; 4],
) -> Result<(), OutOfDomain> {
    check_state(y)?;
    let out = j(&seeded(y));
    let mut tmp = [[[0.0; 4]; 4]; 4];
    if unpack_derivative(&out, &mut tmp) {
        *dj = tmp;
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}

/// Unpacks a Jacobian evaluated on [`seeded`] duals into `dj[k][i][j] = ∂J_ij/∂y_k`.
/// Returns `false` if any entry is not finite.
fn unpack_derivative(jac: &[[Dual4; 4]; 4], dj: &mut [[[f64; 4]; 4]; 4]) -> bool {
    let mut finite = true;
    for i in 0..4 {
        for j in 0..4 {
            // A constant entry carries no derivative part at all (`None`).
            match &jac[i][j].eps.0 {
                Some(eps) => {
                    for k in 0..4 {
                        dj[k][i][j] = eps[k];
                        finite &= eps[k].is_finite();
                    }
                }
                None => {
                    for k in 0..4 {
                        dj[k][i][j] = 0.0;
                    }
                }
            }
        }
    }
    finite
}
