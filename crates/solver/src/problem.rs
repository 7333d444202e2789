//! The ODE problem trait the integrator works on.

/// The state left the problem's domain (for the tape model: `v <= 0`, where the peel force
/// `f(v, V)` has no value, or a non-finite number). The integrator answers it by rejecting
/// the step and retrying with a smaller one, never by passing the value on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutOfDomain;

impl std::fmt::Display for OutOfDomain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("state outside the problem's domain")
    }
}

impl std::error::Error for OutOfDomain {}

/// An autonomous problem `M y' = f(y)` of fixed dimension `N` (diffsol-style: a small trait,
/// solver settings kept apart in [`crate::Config`]).
///
/// Matrices are row-major `[[f64; N]; N]`: `jac[i][j] = ∂f_i/∂y_j`.
pub trait Problem<const N: usize> {
    /// `dy = f(y)`. Must return `Err(OutOfDomain)` instead of producing a non-finite value.
    fn rhs_inplace(&self, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), OutOfDomain>;

    /// The exact Jacobian `∂f/∂y` at `y`.
    fn jacobian_inplace(&self, y: &[f64; N], jac: &mut [[f64; N]; N]) -> Result<(), OutOfDomain>;

    /// `trace(∂f/∂y)`: the local rate of phase-space volume change, whose time average equals
    /// the sum of all Lyapunov exponents (Liouville). Override when cheaper than the Jacobian.
    fn jacobian_trace(&self, y: &[f64; N]) -> Result<f64, OutOfDomain> {
        let mut j = [[0.0; N]; N];
        self.jacobian_inplace(y, &mut j)?;
        Ok((0..N).map(|i| j[i][i]).sum())
    }

    /// A constant mass matrix `M` (`None`: the identity). A singular `M` makes the problem a
    /// DAE of index 1, which Rodas integrates (Hairer & Wanner II, Sect. VI.4).
    fn mass_matrix(&self) -> Option<[[f64; N]; N]> {
        None
    }
}

/// A [`Problem`] that also provides the derivative of its Jacobian, which integrating tangent
/// vectors with a Rosenbrock method needs: the Jacobian of the variational system
/// `(y, Y) ↦ (f(y), J(y) Y)` has the block `∂(J(y) Y)/∂y`, and Rosenbrock methods keep their
/// order only with the exact Jacobian (Hairer & Wanner II, Sect. IV.7). A separate trait, so
/// that asking for tangents of a problem without it is a compile error
/// ([`crate::Rodas::set_tangents`]).
pub trait JacobianDerivative<const N: usize>: Problem<N> {
    /// `dj[k][i][j] = ∂²f_i/∂y_j∂y_k`.
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; N],
        dj: &mut [[[f64; N]; N]; N],
    ) -> Result<(), OutOfDomain>;
}
