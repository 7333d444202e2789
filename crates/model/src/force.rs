//! The peel force `f(v, V)`, Eq. (9) of the paper, and its `v`-derivatives.

use crate::{ModelError, Scalar};
use peel_solver::OutOfDomain;

// Coefficients of Eq. (9).
const C34: f64 = 402.0;
const C16: f64 = 171.0;
const CEXP: f64 = 68.0;
const VEXP: f64 = 7.7;

// Derivative coefficients, so the hot loop multiplies instead of re-deriving them.
const D34: f64 = C34 * 0.34;
const D16: f64 = C16 * 0.16;
const DEXP: f64 = CEXP / VEXP;
const DD34: f64 = D34 * (0.34 - 1.0);
const DD16: f64 = D16 * (0.16 - 1.0);
const DDEXP: f64 = DEXP / VEXP;

/// `Ok` for the domain of Eq. (9), `v > 0` and finite. Written as `v > 0` so NaN fails it.
#[inline]
pub(crate) fn check_v(v: f64) -> Result<(), OutOfDomain> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(OutOfDomain)
    }
}

/// `f(·, V)` at one pull velocity `V`, with the terms that depend on `V` only computed once:
/// the integrator evaluates `f` millions of times at a fixed `V`, and `V^1.5`, `V^0.4`,
/// `V^2.15` cost three `powf` each time otherwise.
///
/// Eq. (9): `f(v,V) = 402 v^0.34 + 171 v^0.16 + 68 exp(v/7.7) - 2 V^1.5
///                    - (415 - 45 V^0.4 - 0.35 V^2.15) v^0.5`, defined for `v > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeelForce {
    velocity: f64,
    /// `-2 V^1.5`.
    offset: f64,
    /// `-(415 - 45 V^0.4 - 0.35 V^2.15)`, the coefficient of `v^0.5`.
    sqrt_coeff: f64,
}

impl PeelForce {
    /// `f(·, V)` for the pull velocity `V` (finite, > 0).
    pub fn new(velocity: f64) -> Result<Self, ModelError> {
        if !(velocity.is_finite() && velocity > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "velocity V",
                value: velocity,
                reason: "must be finite and > 0",
            });
        }
        Ok(Self::new_unchecked(velocity))
    }

    fn new_unchecked(velocity: f64) -> Self {
        Self {
            velocity,
            offset: -2.0 * velocity.powf(1.5),
            sqrt_coeff: -(415.0 - 45.0 * velocity.powf(0.4) - 0.35 * velocity.powf(2.15)),
        }
    }

    /// The pull velocity `V` this force was built for.
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// `f(v, V)` (N).
    pub fn value(&self, v: f64) -> Result<f64, OutOfDomain> {
        check_v(v)?;
        Ok(self.value_unchecked(v))
    }

    /// `∂f/∂v (v, V)` (N s/m).
    pub fn dv(&self, v: f64) -> Result<f64, OutOfDomain> {
        check_v(v)?;
        Ok(self.value_and_slope(v).1)
    }

    /// `∂²f/∂v² (v, V)`.
    pub fn dv2(&self, v: f64) -> Result<f64, OutOfDomain> {
        Ok(self.derivatives(v)?[2])
    }

    /// `[f, ∂f/∂v, ∂²f/∂v²]` at `v`, sharing the powers of `v`.
    pub fn derivatives(&self, v: f64) -> Result<[f64; 3], OutOfDomain> {
        check_v(v)?;
        let (f, df) = self.value_and_slope(v);
        let (p34, p16, s, e) = powers(v);
        let inv_v = 1.0 / v;
        let d2f =
            (DD34 * p34 + DD16 * p16 - 0.25 * self.sqrt_coeff * s) * inv_v * inv_v + DDEXP * e;
        Ok([f, df, d2f])
    }

    /// `f` without the domain check, for callers that checked `v` already.
    #[inline]
    pub(crate) fn value_unchecked(&self, v: f64) -> f64 {
        let (p34, p16, s, e) = powers(v);
        C34 * p34 + C16 * p16 + CEXP * e + self.offset + self.sqrt_coeff * s
    }

    /// `(f, ∂f/∂v)` over any dual scalar, without the domain check. Generic so that the
    /// Jacobian's derivative (which needs `∂²f/∂v²`) comes out of the same code as the
    /// Jacobian itself; at `T = f64` it is plain float arithmetic.
    #[inline]
    pub(crate) fn value_and_slope<T: Scalar>(&self, v: T) -> (T, T) {
        let (p34, p16, s, e) = powers(v);
        let f = p34 * C34 + p16 * C16 + e * CEXP + s * self.sqrt_coeff + self.offset;
        let df = (p34 * D34 + p16 * D16 + s * (0.5 * self.sqrt_coeff)) / v + e * DEXP;
        (f, df)
    }
}

/// `(v^0.34, v^0.16, v^0.5, exp(v/7.7))` with one `ln`, two `exp` and one `sqrt`: the two
/// fractional powers are the expensive part of the right-hand side, and since
/// 0.34 = 0.5 - 0.16, `v^0.34 = sqrt(v) / v^0.16` costs only a division.
#[inline]
fn powers<T: Scalar>(v: T) -> (T, T, T, T) {
    let s = v.sqrt();
    let p16 = (v.ln() * 0.16).exp();
    let p34 = s / p16;
    let e = (v * (1.0 / VEXP)).exp();
    (p34, p16, s, e)
}

fn force_at(velocity: f64) -> Result<PeelForce, OutOfDomain> {
    if velocity.is_finite() && velocity > 0.0 {
        Ok(PeelForce::new_unchecked(velocity))
    } else {
        Err(OutOfDomain)
    }
}

/// `f(v, V)`, Eq. (9) (N). `Err(OutOfDomain)` unless `v > 0` and `V > 0`, both finite.
/// For one-off use (plots, tests); a model keeps a [`PeelForce`] instead.
pub fn peel_force(v: f64, velocity: f64) -> Result<f64, OutOfDomain> {
    force_at(velocity)?.value(v)
}

/// `∂f/∂v (v, V)`, same domain as [`peel_force`].
pub fn peel_force_dv(v: f64, velocity: f64) -> Result<f64, OutOfDomain> {
    force_at(velocity)?.dv(v)
}

/// `∂²f/∂v² (v, V)`, same domain as [`peel_force`].
pub fn peel_force_dv2(v: f64, velocity: f64) -> Result<f64, OutOfDomain> {
    force_at(velocity)?.dv2(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_powers_match_powf() {
        for &v in &[1e-6_f64, 0.01, 0.5, 1.0, 3.7, 20.0, 150.0] {
            let (p34, p16, s, _) = powers(v);
            assert!((p34 / v.powf(0.34) - 1.0).abs() < 1e-14, "v = {v}");
            assert!((p16 / v.powf(0.16) - 1.0).abs() < 1e-14, "v = {v}");
            assert_eq!(s, v.sqrt());
        }
    }

    #[test]
    fn value_matches_eq9_written_out() {
        // Eq. (9) of the paper, term by term with powf, as the reference.
        let reference = |v: f64, vv: f64| {
            402.0 * v.powf(0.34) + 171.0 * v.powf(0.16) + 68.0 * (v / 7.7).exp()
                - 2.0 * vv.powf(1.5)
                - (415.0 - 45.0 * vv.powf(0.4) - 0.35 * vv.powf(2.15)) * v.powf(0.5)
        };
        for &vv in &[0.3, 1.0, 4.0, 6.0] {
            for &v in &[0.01, 0.673, 1.0, 8.24, 20.0] {
                let got = peel_force(v, vv).unwrap();
                let want = reference(v, vv);
                assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
                let [f, df, _] = PeelForce::new(vv).unwrap().derivatives(v).unwrap();
                assert!((f - got).abs() <= 1e-14 * got.abs());
                assert_eq!(df, PeelForce::new(vv).unwrap().value_and_slope(v).1);
            }
        }
    }

    #[test]
    fn v_independent_terms_at_v_equal_one() {
        // f(1,1) = 402 + 171 + 68 e^(1/7.7) - 2 - (415 - 45 - 0.35), by hand.
        let want = 402.0 + 171.0 + 68.0 * (1.0_f64 / 7.7).exp() - 2.0 - 369.65;
        assert!((peel_force(1.0, 1.0).unwrap() - want).abs() < 1e-10);
    }

    #[test]
    fn outside_domain() {
        for v in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(peel_force(v, 1.0), Err(OutOfDomain));
            assert_eq!(peel_force_dv(v, 1.0), Err(OutOfDomain));
            assert_eq!(peel_force_dv2(v, 1.0), Err(OutOfDomain));
        }
        for vv in [0.0, -1.0, f64::NAN] {
            assert_eq!(peel_force(1.0, vv), Err(OutOfDomain));
            assert!(PeelForce::new(vv).is_err());
        }
    }
}
