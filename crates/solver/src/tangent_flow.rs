//! [`TangentFlow`]: what a Lyapunov estimator needs of an integrator that carries tangent
//! columns with the state, so that the QR bookkeeping (`peel_lyapunov::Tracker`) is written
//! once for the one-step Rosenbrock methods and the multistep NDF.
//!
//! The two differ in one respect. A one-step method may restart from any columns at a step
//! boundary, so the estimator could overwrite them at will. A multistep method carries the
//! columns' history, so the trait offers only what keeps a history consistent: a linear
//! recombination `Y → Y T` applied to the history as well ([`TangentFlow::reorthonormalize`],
//! [`TangentFlow::negate_tangent`]), and the flow direction put into column 0 with its own
//! history ([`TangentFlow::set_flow_column`]: `f(y(t))` solves the variational equation).

use crate::{Bdf, JacobianDerivative, Problem, Rodas, SolverError, Stepper};

/// A QR kernel: factor the columns in place into `Q` (the columns on return) and `|R_jj|`.
pub type QrKernel<const N: usize> = fn(&mut [[f64; N]], &mut [f64]);

/// A [`Stepper`] of the state and `k` tangent columns (module docs).
pub trait TangentFlow<const N: usize>: Stepper<N> {
    /// Attach the columns at the current state.
    fn set_tangents(&mut self, cols: &[[f64; N]]) -> Result<(), SolverError>;
    /// `f(y)` at the current state.
    fn flow(&self) -> Result<[f64; N], SolverError>;
    fn tangents(&self) -> &[[f64; N]];
    /// Column 0 becomes `f` (its value [`TangentFlow::flow`], and for a multistep method
    /// `f`'s history along the trajectory).
    fn set_flow_column(&mut self) -> Result<(), SolverError>;
    /// Column `c` times −1.
    fn negate_tangent(&mut self, c: usize);
    /// Replace the columns by `Q` of their QR factorisation `Y = Q R` (by `qr`), with
    /// `r[j] = |R_jj|`.
    fn reorthonormalize(&mut self, qr: QrKernel<N>, r: &mut [f64]);
}

impl<P: JacobianDerivative<N>, const N: usize> TangentFlow<N> for Rodas<'_, P, N> {
    fn set_tangents(&mut self, cols: &[[f64; N]]) -> Result<(), SolverError> {
        Rodas::set_tangents(self, cols)
    }
    fn flow(&self) -> Result<[f64; N], SolverError> {
        Ok(*Rodas::dy(self))
    }
    fn tangents(&self) -> &[[f64; N]] {
        Rodas::tangents(self)
    }
    fn set_flow_column(&mut self) -> Result<(), SolverError> {
        let f = *Rodas::dy(self);
        Rodas::tangents_mut(self)[0] = f;
        Ok(())
    }
    fn negate_tangent(&mut self, c: usize) {
        Rodas::tangents_mut(self)[c]
            .iter_mut()
            .for_each(|x| *x = -*x);
    }
    fn reorthonormalize(&mut self, qr: QrKernel<N>, r: &mut [f64]) {
        qr(Rodas::tangents_mut(self), r)
    }
}

impl<P: Problem<N>, const N: usize> TangentFlow<N> for Bdf<'_, P, N> {
    fn set_tangents(&mut self, cols: &[[f64; N]]) -> Result<(), SolverError> {
        Bdf::set_tangents(self, cols)
    }
    /// With tangents, `f` as the formula implies it at the current step (the derivative of
    /// the discrete trajectory, the value whose history [`TangentFlow::set_flow_column`]
    /// puts in); without, a right-hand side.
    fn flow(&self) -> Result<[f64; N], SolverError> {
        if let Some(f) = Bdf::implied_flow(self) {
            return Ok(f);
        }
        let mut f = [0.0; N];
        let y = *Bdf::y(self);
        Bdf::problem(self)
            .rhs_inplace(&y, &mut f)
            .map_err(|_| SolverError::OutOfDomain {
                t: Bdf::t(self),
                y: y.to_vec(),
            })?;
        Ok(f)
    }
    fn tangents(&self) -> &[[f64; N]] {
        Bdf::tangents(self)
    }
    fn set_flow_column(&mut self) -> Result<(), SolverError> {
        Bdf::set_flow_column(self)
    }
    fn negate_tangent(&mut self, c: usize) {
        Bdf::negate_tangent(self, c)
    }
    /// `Y = Q R` gives `T = R⁻¹ = (Qᵀ Y)⁻¹`, upper triangular: applied to the whole history.
    fn reorthonormalize(&mut self, qr: QrKernel<N>, r: &mut [f64]) {
        let k = Bdf::tangents(self).len();
        let mut cols = [[0.0; N]; N];
        cols[..k].copy_from_slice(Bdf::tangents(self));
        let old = cols;
        qr(&mut cols[..k], r);
        let t = inverse_of_qt_y(&cols[..k], &old[..k]);
        Bdf::transform_tangents(self, &t, Some(&cols[..k]));
    }
}

/// `(Qᵀ Y)⁻¹` for orthonormal `q` and `y = Q R`: `R` recomputed with its signs, then inverted
/// by back substitution (upper triangular, `k × k` in the top-left of an `N × N` array).
fn inverse_of_qt_y<const N: usize>(q: &[[f64; N]], y: &[[f64; N]]) -> [[f64; N]; N] {
    let k = q.len();
    let mut r = [[0.0; N]; N];
    for i in 0..k {
        for j in i..k {
            r[i][j] = (0..N).map(|n| q[i][n] * y[j][n]).sum();
        }
    }
    // Solve R T = I column by column.
    let mut t = [[0.0; N]; N];
    for c in 0..k {
        for i in (0..=c).rev() {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for j in i + 1..=c {
                s -= r[i][j] * t[j][c];
            }
            t[i][c] = s / r[i][i];
        }
    }
    t
}
