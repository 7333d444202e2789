//! Geometry of the set-up: the peeled length `L = |PO'|` and the angle `θ` between the
//! pull direction `PO'` and the tangent to the roll at the contact point `P`.

use crate::{Constants, Scalar};
use serde::{Deserialize, Serialize};

/// `L` and `θ` at one contact angle `α`.
///
/// `L = sqrt(l² - 2 l R cos α + R²)`, `cos θ = -l sin α / L`, `sin θ = (l cos α - R) / L`
/// (the paper's `L cos θ = -l sin α`, `L sin θ = l cos α - R`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// `L` (m).
    pub length: f64,
    /// `cos θ`.
    pub cos_theta: f64,
    /// `sin θ`.
    pub sin_theta: f64,
}

impl Geometry {
    /// `θ` itself, in `(-π, π]`.
    pub fn theta(&self) -> f64 {
        self.sin_theta.atan2(self.cos_theta)
    }
}

/// The geometry at contact angle `alpha` (rad). Since `R < l` (checked by
/// [`Constants::validate`]), `L >= l - R > 0` and the result is finite for finite `alpha`.
pub fn geometry(alpha: f64, constants: &Constants) -> Geometry {
    let (sin_a, cos_a) = alpha.sin_cos();
    let Constants { r, l, .. } = *constants;
    let length = (l * l - 2.0 * l * r * cos_a + r * r).sqrt();
    Geometry {
        length,
        cos_theta: -l * sin_a / length,
        sin_theta: (l * cos_a - r) / length,
    }
}

/// The pieces of the geometry the equations of motion need, over any dual scalar, with the
/// `α`-independent constants folded in once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GeometryCoeffs {
    pub r: f64,
    pub l: f64,
    /// `l² + R²`.
    pub l2_r2: f64,
    /// `-2 l R`.
    pub m2lr: f64,
}

/// `(sin α, cos α, 1/L, cos θ)` at `alpha`.
pub(crate) struct Angles<T> {
    pub sin_a: T,
    pub cos_a: T,
    pub inv_len: T,
    pub c: T,
}

impl GeometryCoeffs {
    pub fn new(constants: &Constants) -> Self {
        let Constants { r, l, .. } = *constants;
        Self {
            r,
            l,
            l2_r2: l * l + r * r,
            m2lr: -2.0 * l * r,
        }
    }

    #[inline]
    pub fn angles<T: Scalar>(&self, alpha: T) -> Angles<T> {
        let (sin_a, cos_a) = alpha.sin_cos();
        let inv_len = (cos_a * self.m2lr + self.l2_r2).sqrt().recip();
        let c = sin_a * inv_len * (-self.l);
        Angles {
            sin_a,
            cos_a,
            inv_len,
            c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theta_is_a_right_angle_at_alpha_zero() {
        let g = geometry(0.0, &Constants::default());
        assert!((g.theta() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn coeffs_agree_with_public_geometry() {
        let consts = Constants::default();
        let co = GeometryCoeffs::new(&consts);
        for &alpha in &[-0.3, -0.01, 0.0, 0.2, 1.0] {
            let g = geometry(alpha, &consts);
            let a = co.angles(alpha);
            assert!((a.inv_len * g.length - 1.0).abs() < 1e-15);
            assert!((a.c - g.cos_theta).abs() < 1e-15);
            assert!((g.cos_theta.powi(2) + g.sin_theta.powi(2) - 1.0).abs() < 1e-15);
        }
    }
}
