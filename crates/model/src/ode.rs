//! The ODE of the 2005 paper, Eqs. (4)–(6) and (8).

use crate::core::{all_finite, check_state, write_jacobian, write_jacobian_derivative, Core};
use crate::stability::{stability_of, Stability};
use crate::{Geometry, ModelError, Observables, Params, PeelForce, Scalar};
use peel_solver::{JacobianDerivative, OutOfDomain, Problem};

/// The tape model as an ODE in `x = (α, ω, u, v)`, for one parameter point.
///
/// With `c = cos θ` and `α̇ = ω - v/R`:
///
/// ```text
/// dα/dt = α̇                                                              (4)
/// dω/dt = (R/I) c/(1-c) f(v,V)                                            (5)
/// du/dt = V - v - R c α̇                                                  (6)
/// dv/dt = 1/(1-c) [ k u/m - f/(m(1-c)) - (R c)² f/(I(1-c))
///                   + (R/L) α̇² (l cos α - R c²) ]                        (8)
/// ```
///
/// The domain is `v > 0` (where `f` exists) and `cos θ < 1` (where `1/(1-c)` exists; it fails
/// only near `α = -acos(R/l)`, far from any trajectory of interest). Every method of
/// [`Problem`] answers a state outside it, or a non-finite result, with `Err(OutOfDomain)`.
#[derive(Clone, Debug)]
pub struct TapeModel {
    core: Core,
}

impl TapeModel {
    /// The model at `params` (validated again here, since [`Params`]' fields are public).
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

    /// The steady-peeling fixed point `(0, V/R, f(V,V)/k, V)`.
    pub fn fixed_point(&self) -> [f64; 4] {
        self.core.fixed_point()
    }

    /// The usual start on the attractor: the fixed point with `v` raised by `perturb`
    /// (relative).
    pub fn perturbed_start(&self, perturb: f64) -> [f64; 4] {
        let mut y = self.fixed_point();
        y[3] *= 1.0 + perturb;
        y
    }

    /// Eigenvalues of the Jacobian at the fixed point and whether they all have negative real
    /// part. The paper: the fixed point loses stability by a Hopf bifurcation where
    /// `∂f/∂v (V, V) < 0` (see [`crate::unstable_window`]).
    pub fn stability(&self) -> Result<Stability, ModelError> {
        let x = self.fixed_point();
        let mut jac = [[0.0; 4]; 4];
        // The fixed point has v = V > 0 and a finite Jacobian for valid parameters.
        self.jacobian_inplace(&x, &mut jac)
            .map_err(|e| ModelError::Eigen(e.to_string()))?;
        stability_of(x, &jac)
    }

    /// Pull force `F = k u` (N), what the paper plots against `v`.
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

    /// The derivative of the Jacobian, `dj[k][i][j] = ∂J_ij/∂y_k` (the [`JacobianDerivative`]
    /// method, here also callable without that trait in scope).
    pub fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 4],
        dj: &mut [[[f64; 4]; 4]; 4],
    ) -> Result<(), OutOfDomain> {
        write_jacobian_derivative(y, |y| self.jacobian_generic(y), dj)
    }

    /// The hand-derived Jacobian of (4)–(6), (8), over any dual scalar: at `f64` it is the fast
    /// path, at a vector dual seeded with the state's unit directions it carries the
    /// derivative of the Jacobian, so the two cannot drift apart.
    ///
    /// Derivation notes, with `G = l cos α - R c²`, `D = 1 - c`:
    /// `∂c/∂α = -G/L` (differentiate `c = -l sin α / L` using `∂L/∂α = -R c`),
    /// `∂G/∂α = -l sin α + 2 R c G / L`, and `∂(G/L)/∂α = (∂G/∂α + R c G / L) / L`.
    #[inline]
    fn jacobian_generic<T: Scalar>(&self, y: &[T; 4]) -> [[T; 4]; 4] {
        let co = &self.core;
        let (r, l) = (co.r, co.l);
        let [alpha, omega, u, v] = *y;
        let a = co.geo.angles(alpha);
        let c = a.c;
        let inv_len = a.inv_len;
        let inv_d = (-c + 1.0).recip();
        let inv_d2 = inv_d * inv_d;
        let (f, fp) = co.force.value_and_slope(v);
        let adot = omega - v * co.inv_r;
        let c2 = c * c;
        let g = a.cos_a * l - c2 * r;
        let c_a = -g * inv_len;
        let g_a = a.sin_a * (-l) + c * g * inv_len * (2.0 * r);
        let zero = T::from(0.0);

        // Row 1, ω̇ = (R/I) f c/D: ∂(c/D)/∂c = 1/D².
        let j10 = f * c_a * inv_d2 * co.r_over_i;
        let j13 = fp * c * inv_d * co.r_over_i;

        // Row 2, u̇ = V - v - R c α̇.
        let j20 = c_a * adot * (-r);
        let j21 = c * (-r);
        let j23 = c - 1.0;

        // Row 3, v̇ = B/D with B = k u/m - f/(m D) - (R²/I) f c²/D + (R/L) α̇² G.
        // Damping-like coefficient of f in B: 1/(m D) + (R²/I) c²/D.
        let fcoef = (c2 * co.r2_over_i + co.inv_m) * inv_d;
        let adot2 = adot * adot;
        let b = u * co.k_over_m - f * fcoef + adot2 * g * inv_len * r;
        // ∂(1/D)/∂α = c_a/D², ∂(c²/D)/∂α = (2c - c²) c_a/D².
        let db_da = -(f * c_a * inv_d2) * ((c * 2.0 - c2) * co.r2_over_i + co.inv_m)
            + adot2 * (g_a + c * g * inv_len * r) * inv_len * r;
        let j30 = b * c_a * inv_d2 + db_da * inv_d;
        let j31 = adot * g * inv_len * inv_d * (2.0 * r);
        let j32 = inv_d * co.k_over_m;
        let j33 = -(fp * fcoef + adot * g * inv_len * 2.0) * inv_d;

        [
            [zero, T::from(1.0), zero, T::from(-co.inv_r)],
            [j10, zero, zero, j13],
            [j20, j21, zero, j23],
            [j30, j31, j32, j33],
        ]
    }
}

impl Problem<4> for TapeModel {
    #[inline]
    fn rhs_inplace(&self, y: &[f64; 4], dy: &mut [f64; 4]) -> Result<(), OutOfDomain> {
        check_state(y)?;
        let co = &self.core;
        let (r, l) = (co.r, co.l);
        let [alpha, omega, u, v] = *y;
        let a = co.geo.angles(alpha);
        let c = a.c;
        let inv_d = 1.0 / (1.0 - c);
        let f = co.force.value_unchecked(v);
        let adot = omega - v * co.inv_r;
        let c2 = c * c;
        let g = l * a.cos_a - r * c2;
        let out = [
            adot,
            co.r_over_i * c * inv_d * f,
            co.velocity - v - r * c * adot,
            inv_d
                * (co.k_over_m * u - f * inv_d * (co.inv_m + co.r2_over_i * c2)
                    + r * a.inv_len * adot * adot * g),
        ];
        // Written only when valid, so a rejected step never leaves NaN behind.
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

    /// Only `∂v̇/∂v` is on the diagonal (`∂α̇/∂α = ∂ω̇/∂ω = ∂u̇/∂u = 0`), so the trace costs
    /// about as much as the right-hand side, not the whole Jacobian.
    fn jacobian_trace(&self, y: &[f64; 4]) -> Result<f64, OutOfDomain> {
        check_state(y)?;
        let co = &self.core;
        let [alpha, omega, _, v] = *y;
        let a = co.geo.angles(alpha);
        let c = a.c;
        let inv_d = 1.0 / (1.0 - c);
        let (_, fp) = co.force.value_and_slope(v);
        let adot = omega - v * co.inv_r;
        let c2 = c * c;
        let g = co.l * a.cos_a - co.r * c2;
        let fcoef = (co.inv_m + co.r2_over_i * c2) * inv_d;
        let trace = -(fp * fcoef + 2.0 * adot * g * a.inv_len) * inv_d;
        if trace.is_finite() {
            Ok(trace)
        } else {
            Err(OutOfDomain)
        }
    }
}

impl JacobianDerivative<4> for TapeModel {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; 4],
        dj: &mut [[[f64; 4]; 4]; 4],
    ) -> Result<(), OutOfDomain> {
        TapeModel::jacobian_derivative_inplace(self, y, dj)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::{seeded, Dual4};

    #[test]
    fn dual_jacobian_real_part_is_the_f64_jacobian() {
        let model = TapeModel::new(Params::new(1e-3, 1e-2, 2.0).unwrap()).unwrap();
        let y = [0.12, 17.0, 0.25, 3.3];
        let jf = model.jacobian_generic(&y);
        let jd = model.jacobian_generic::<Dual4>(&seeded(&y));
        for i in 0..4 {
            for j in 0..4 {
                // Equal up to rounding: dual arithmetic orders some operations differently.
                let (a, b) = (jf[i][j], jd[i][j].re);
                assert!(
                    (a - b).abs() <= 1e-14 * a.abs(),
                    "entry ({i},{j}): {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn trace_is_the_jacobians_diagonal() {
        let model = TapeModel::new(Params::new(2e-4, 3e-3, 1.2).unwrap()).unwrap();
        for y in [
            [0.12, 17.0, 0.25, 3.3],
            [-0.2, 0.0, 0.1, 0.02],
            [0.0, 10.0, 0.3, 1.0],
        ] {
            let mut j = [[0.0; 4]; 4];
            model.jacobian_inplace(&y, &mut j).unwrap();
            let want: f64 = (0..4).map(|i| j[i][i]).sum();
            let got = model.jacobian_trace(&y).unwrap();
            assert!((got - want).abs() <= 1e-13 * want.abs(), "{got} vs {want}");
        }
        assert_eq!(
            model.jacobian_trace(&[0.0, 1.0, 0.1, 0.0]),
            Err(OutOfDomain)
        );
    }

    #[test]
    fn rhs_leaves_output_untouched_on_error() {
        let model = TapeModel::new(Params::new(1e-3, 1e-2, 2.0).unwrap()).unwrap();
        let mut dy = [7.0; 4];
        assert_eq!(
            model.rhs_inplace(&[0.0, 10.0, 0.2, -1.0], &mut dy),
            Err(OutOfDomain)
        );
        assert_eq!(dy, [7.0; 4]);
    }
}
