//! [`Scalar`]: what the equations are written over once, so that at `f64` they are the fast
//! path and on `num-dual`'s vector duals they give the Jacobian's derivative.

/// The scalars the generic code runs on: `f64` for the fast path and `num-dual`'s vector
/// duals for derivatives.
pub(crate) trait Scalar: num_dual::DualNum<Primitive = f64> + Copy {}
impl<T: num_dual::DualNum<Primitive = f64> + Copy> Scalar for T {}
