//! The integrator on a linear problem with a closed-form solution.

use super::*;
use crate::problems::DampedRotation;
use crate::{RodasConfig, SolverError, StepOutcome};

/// `y' = A y` with eigenvalues −1 ± 2i in a non-normal basis, solved in closed form.
const SPIRAL: DampedRotation = DampedRotation {
    alpha: -1.0,
    omega: 2.0,
};

fn spiral_exact(t: f64, y0: [f64; 2]) -> [f64; 2] {
    SPIRAL.exact_from(t, &y0)
}

#[test]
fn fixed_step_error_falls_at_order_four() {
    let spiral = SPIRAL.problem();
    let y0 = [1.0, 0.5];
    let exact = spiral_exact(2.0, y0);
    let err = |h: f64| {
        let mut s =
            Rodas::new(&spiral, RodasConfig::default().with_fixed_step(h), 0.0, y0).unwrap();
        let y = s.integrate_to(2.0).unwrap();
        ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt()
    };
    let (e1, e2, e3) = (err(0.04), err(0.02), err(0.01));
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e3).log2();
    assert!(
        (3.7..4.4).contains(&p1) && (3.7..4.4).contains(&p2),
        "orders {p1} {p2} (errors {e1:e} {e2:e} {e3:e})"
    );
}

#[test]
fn tangents_of_a_linear_problem_are_the_flow_matrix() {
    let spiral = SPIRAL.problem();
    // For y' = A y, Y(t) = exp(A t) exactly; each tangent column must equal the state
    // solution started from the unit vector, to the tolerance.
    let cfg = RodasConfig::default()
        .with_rtol(1e-10)
        .with_atol(1e-12)
        .with_tangent_tol(1e-10, 1e-12);
    let mut s = Rodas::new(&spiral, cfg, 0.0, [1.0, 0.5]).unwrap();
    s.set_tangents(&[[1.0, 0.0], [0.0, 1.0]]).unwrap();
    s.integrate_to(1.5).unwrap();
    for (c, e) in [[1.0, 0.0], [0.0, 1.0]].iter().enumerate() {
        let ex = spiral_exact(1.5, *e);
        for i in 0..2 {
            assert!(
                (s.tangents()[c][i] - ex[i]).abs() < 1e-8,
                "col {c}: {:?} vs {ex:?}",
                s.tangents()[c]
            );
        }
    }
}

#[test]
fn dense_output_matches_step_ends_and_interior() {
    let spiral = SPIRAL.problem();
    let y0 = [1.0, 0.5];
    let mut s = Rodas::new(
        &spiral,
        RodasConfig::default().with_rtol(1e-9).with_atol(1e-12),
        0.0,
        y0,
    )
    .unwrap();
    s.set_stop_time(3.0).unwrap();
    let mut worst: f64 = 0.0;
    while s.step().unwrap() == StepOutcome::Stepped {
        assert_eq!(s.dense_output(s.t()), *s.y());
        assert_eq!(s.dense_output(s.t_prev()), *s.y_prev());
        for th in [0.25, 0.5, 0.75] {
            let t = s.t_prev() + th * (s.t() - s.t_prev());
            let y = s.dense_output(t);
            let ex = spiral_exact(t, y0);
            worst = worst.max((y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()));
        }
    }
    assert!(worst < 1e-7, "dense output error {worst:e}");
}

#[test]
fn stops_exactly_and_counts_work() {
    let spiral = SPIRAL.problem();
    let mut s = Rodas::new(&spiral, RodasConfig::default(), 0.0, [1.0, 0.0]).unwrap();
    s.integrate_to(1.0).unwrap();
    assert_eq!(s.t(), 1.0);
    let st = s.stats();
    assert_eq!(st.n_steps, st.n_accepted + st.n_rejected);
    assert_eq!(st.n_lu, st.n_steps);
    assert!(st.n_accepted > 5);
}

#[test]
fn rejects_bad_configuration() {
    let spiral = SPIRAL.problem();
    let e = Rodas::new(
        &spiral,
        RodasConfig::default().with_rtol(-1.0),
        0.0,
        [1.0, 0.0],
    )
    .unwrap_err();
    assert!(
        matches!(e, SolverError::InvalidConfig { field: "rtol", .. }),
        "{e}"
    );
    let e = Rodas::new(
        &spiral,
        RodasConfig::default().with_atol_vec(vec![1.0]),
        0.0,
        [1.0, 0.0],
    )
    .unwrap_err();
    assert!(
        matches!(e, SolverError::InvalidConfig { field: "atol", .. }),
        "{e}"
    );
    let e = Rodas::new(&spiral, RodasConfig::default(), 0.0, [f64::NAN, 0.0]).unwrap_err();
    assert!(
        matches!(e, SolverError::InvalidInitialState { index: 0, .. }),
        "{e}"
    );
}
