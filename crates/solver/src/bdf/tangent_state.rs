//! The tangent columns' storage ([`Tangents`]), apart from the integrator's methods that
//! carry them through a step (`tangents`).

use super::differences::ROWS;

/// The tangent columns' backward differences and the current attempt's corrections.
pub(super) struct Tangents<const N: usize> {
    pub k: usize,
    /// `d[j][c] = ∇^j Y_c` at the current step (row 0 holds the columns themselves).
    pub d: [[[f64; N]; N]; ROWS],
    /// The corrector's `d_Y` of the attempt being judged, per column.
    pub corr: [[f64; N]; N],
    /// The backward differences of `f` along the computed trajectory (row 0: `f(y_n)` as the
    /// formula implies it, see `accept_tangents`): the history of the flow direction, which
    /// solves the variational equation, for [`Bdf::set_flow_column`].
    pub flow: [[f64; N]; ROWS],
}
