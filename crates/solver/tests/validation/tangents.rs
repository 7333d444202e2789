//! Tangent (variational) integration with the exact Jacobian derivative.

use super::common::against_flow_derivative;
use peel_solver::problems::{Lorenz, VanDerPolMu};
use peel_solver::{JacobianDerivative, Method, Rodas, RodasConfig};

/// The tangent columns integrated with the state (`set_tangents`; they need the Jacobian
/// derivative the catalogue provides) equal the derivative of the flow,
/// `Y(t) = ∂φ_t(y0)/∂y0`, computed here by central differences of two state integrations at
/// `rtol = 1e-12` with `δ = 1e-5`. Problems: Lorenz over `[0, 1]` (chaotic: the flow derivative
/// grows to `O(10)`) and van der Pol `μ = 5` over `[0, 3]`. Measured: agreement to `1e-5`
/// relative to the largest entry, for both methods.
#[test]
fn tangents_equal_the_flow_derivative() {
    fn check<P: JacobianDerivative<N>, const N: usize>(
        name: &str,
        method: Method,
        p: &P,
        y0: [f64; N],
        t_end: f64,
    ) {
        let tight = || {
            RodasConfig::default()
                .with_method(method)
                .with_rtol(1e-12)
                .with_atol(1e-12)
        };
        let mut s = Rodas::new(p, tight().with_tangent_tol(1e-12, 1e-12), 0.0, y0).unwrap();
        let mut eye = [[0.0; N]; N];
        for (i, row) in eye.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        s.set_tangents(&eye).unwrap();
        s.integrate_to(t_end).unwrap();
        let (worst, scale) = against_flow_derivative(p, tight, y0, t_end, 1e-5, s.tangents());
        let name = format!("{name} ({})", method.name());
        println!("{name}: max |Y - dφ/dy0| = {worst:.2e}, max |dφ/dy0| = {scale:.2e}");
        assert!(
            worst <= 1e-5 * scale,
            "{name}: tangent error {worst:e} (scale {scale:e})"
        );
    }
    for method in Method::ALL {
        let lorenz = Lorenz::CLASSICAL;
        check("Lorenz", method, &lorenz, lorenz.initial(), 1.0);
        check(
            "VanDerPolMu(5)",
            method,
            &VanDerPolMu::new(5.0),
            VanDerPolMu::Y0,
            3.0,
        );
    }
}
