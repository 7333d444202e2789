//! The classifier on points whose class is known from the paper or from linear stability.
//! Release-mode speed needed: `cargo test --profile ci`.

use peel_model::Params;
use peel_sweep::{classify, Class, ClassifierSettings};

fn run(i: f64, m: f64, v: f64) -> peel_sweep::PointResult {
    let r = classify(
        &Params::new(i, m, v).unwrap(),
        &ClassifierSettings::default(),
    );
    eprintln!("{}", serde_json::to_string(&r.without_timing()).unwrap());
    r
}

/// Linear stability: V = 0.3 is below the Hopf window (0.579, 4.982), so steady peeling is
/// the attractor; the exponents are the real parts of the Jacobian's eigenvalues.
#[test]
fn stable_velocity_is_a_fixed_point() {
    let r = run(1e-2, 0.1, 0.3);
    assert_eq!(r.class, Class::FixedPoint, "{r:?}");
    assert!(r.exponents.iter().all(|&l| l < 0.0));
}

/// Paper, Fig. 4(b),(d): (1e-2, 0.1, 4) is a simple limit cycle.
#[test]
fn paper_periodic_point() {
    let r = run(1e-2, 0.1, 4.0);
    assert_eq!(r.class, Class::Periodic, "{r:?}");
    assert!(r.period.unwrap() > 0.0);
    assert!(r.exponents[0].abs() < 1e-3, "{:?}", r.exponents);
}

/// Paper, Fig. 3(b),(e): (1e-2, 0.1, 1) is chaotic with λ1 ≈ 4.4 1/s.
#[test]
fn paper_chaotic_point() {
    let r = run(1e-2, 0.1, 1.0);
    assert_eq!(r.class, Class::Chaotic, "{r:?}");
    assert!((r.exponents[0] - 4.4).abs() < 0.5, "{:?}", r.exponents);
}
