//! The generic linear problem `M y' = A y`, which the closed-form cases build.

use crate::linalg::mat_vec;
use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

use super::domain::finite;

/// The linear constant-coefficient problem `M y' = A y` for any `N × N` matrix `A` (row-major)
/// and an optional constant mass matrix `M` (the identity by default; a singular one makes it
/// a DAE). The Jacobian is `A` and its derivative zero. [`super::LinearStiff`],
/// [`super::DampedRotation`] and [`super::LinearDae`] build matrices whose solutions are known
/// in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear<const N: usize> {
    a: [[f64; N]; N],
    mass: Option<[[f64; N]; N]>,
}

impl<const N: usize> Linear<N> {
    /// `y' = A y`.
    pub const fn new(a: [[f64; N]; N]) -> Self {
        Self { a, mass: None }
    }

    /// The same `A` with the mass matrix `M`.
    pub const fn with_mass(self, mass: [[f64; N]; N]) -> Self {
        Self {
            a: self.a,
            mass: Some(mass),
        }
    }

    /// The matrix `A`.
    pub fn matrix(&self) -> [[f64; N]; N] {
        self.a
    }
}

impl<const N: usize> Problem<N> for Linear<N> {
    fn rhs_inplace(&self, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), OutOfDomain> {
        *dy = mat_vec(&self.a, y);
        finite(dy)
    }

    fn jacobian_inplace(&self, _y: &[f64; N], jac: &mut [[f64; N]; N]) -> Result<(), OutOfDomain> {
        *jac = self.a;
        Ok(())
    }

    fn mass_matrix(&self) -> Option<[[f64; N]; N]> {
        self.mass
    }
}

impl<const N: usize> JacobianDerivative<N> for Linear<N> {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; N],
        dj: &mut [[[f64; N]; N]; N],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; N]; N]; N];
        Ok(())
    }
}
