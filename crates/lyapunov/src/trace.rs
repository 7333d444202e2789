//! `∫ trace J dt` over an accepted step, for the Liouville checks of spectra and monodromies.

use peel_solver::{Problem, SolverError, TangentFlow};

/// Two-point Gauss–Legendre nodes on [0, 1] (order 4, above the dense output's order 3).
const GAUSS: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

/// `∫ trace J dt` over the solver's last step by two-point Gauss quadrature on its dense
/// output.
pub(crate) fn over_last_step<S: TangentFlow<N>, const N: usize>(
    solver: &S,
) -> Result<f64, SolverError> {
    let (a, b) = (solver.t_prev(), solver.t());
    let h = b - a;
    let mut y = [0.0; N];
    let mut s = 0.0;
    for g in GAUSS {
        solver.dense_output_into(a + g * h, &mut y);
        // The dense output can leave the domain where the step itself did not; the step's
        // ends are in it, so fall back on them.
        let tr = match solver.problem().jacobian_trace(&y) {
            Ok(tr) => tr,
            Err(_) => {
                let y_end = if g < 0.5 {
                    *solver.y_prev()
                } else {
                    *solver.y()
                };
                solver
                    .problem()
                    .jacobian_trace(&y_end)
                    .map_err(|_| SolverError::OutOfDomain {
                        t: b,
                        y: y_end.to_vec(),
                    })?
            }
        };
        s += 0.5 * h * tr;
    }
    Ok(s)
}
