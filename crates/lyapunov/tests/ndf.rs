//! Spectra with the NDF integrator (`Settings::integrator = Ndf`): the tangent columns ride on
//! a multistep history, re-orthonormalised by recombining that history (`Bdf::
//! transform_tangents`). Against the published Lorenz spectrum, Liouville's sum rule, the
//! paper's λ1 at the tape's chaotic point, with the measured and the exact zero.
//! Release speed: CI runs these with `cargo test --profile ci`.

use peel_lyapunov::{spectrum, Integrator, Settings, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::problems::Lorenz;
use peel_solver::RodasConfig;

fn ndf(s: Settings) -> Settings {
    Settings {
        integrator: Integrator::Ndf,
        zero: ZeroMode::Measured,
        ..s
    }
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3): (0.9056, 0, −14.5723) (Sprott 2003, App. A), the
/// measured zero within 0.01, λ1 within 0.03 and λ3 within 0.05 as the Rosenbrock test of the
/// measured zero asks; the sum equals −(σ + 1 + β) = ⟨trace J⟩ (Liouville) to 1e-3, which a
/// history recombined wrongly at each QR would break.
#[test]
fn ndf_lorenz_spectrum_and_liouville() {
    let p = Lorenz::CLASSICAL;
    let cfg = RodasConfig::default()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_tangent_tol(1e-8, 1e-8);
    let s = ndf(Settings {
        k: 3,
        transient: 50.0,
        tangent_transient: 10.0,
        t_measure: 2000.0,
        ..Settings::default()
    });
    let sp = spectrum(&p, &cfg, 0.0, p.initial(), &s, None).unwrap();
    println!(
        "NDF Lorenz: {:?} ± {:?}, {:?}",
        sp.exponents, sp.stderr, sp.stats
    );
    let want = [0.9056, 0.0, -14.5723];
    let tol = [0.03, 0.01, 0.05];
    for j in 0..3 {
        assert!(
            (sp.exponents[j] - want[j]).abs() <= tol[j],
            "λ{} = {} ± {}, want {} ± {}",
            j + 1,
            sp.exponents[j],
            sp.stderr[j],
            want[j],
            tol[j]
        );
    }
    let sum: f64 = sp.exponents.iter().sum();
    let exact = -(10.0 + 1.0 + 8.0 / 3.0);
    assert!((sum - exact).abs() < 1e-3, "sum {sum} vs {exact}");
    assert!(sp.liouville_mismatch.unwrap() < 1e-4);
}

/// Paper, Fig. 3(e): λ1 ≈ 4.4 1/s at (I, m, V) = (1e-2, 0.1, 1); one column under tangent
/// error control, 1000 s measured, as the Rosenbrock test. The same bound, 0.15.
#[test]
fn ndf_tape_chaotic_point_leading_exponent_is_the_papers() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
    let mut y0 = m.fixed_point();
    y0[3] *= 1.01;
    let s = ndf(Settings {
        k: 1,
        transient: 100.0,
        tangent_transient: 10.0,
        t_measure: 1000.0,
        ..Settings::default()
    });
    let cfg = RodasConfig::default().with_rtol(1e-8).with_atol(1e-10);
    let sp = spectrum(&m, &cfg, 0.0, y0, &s, None).unwrap();
    println!(
        "NDF tape λ1 = {} ± {}, {:?}",
        sp.exponents[0], sp.stderr[0], sp.stats
    );
    assert!(
        (sp.exponents[0] - 4.4).abs() < 0.15,
        "λ1 = {} ± {}",
        sp.exponents[0],
        sp.stderr[0]
    );
}

/// The exact zero on the NDF: the flow column is put in with `f`'s history at every QR
/// (`Bdf::set_flow_column`), so the zero stands second, exactly, and the others match Sprott's
/// Lorenz values within the Rosenbrock test's bounds (0.02, 0.05); the carried flow column
/// stays within 1e-4 of `f` per QR interval (the flow-direction defect), which a history that
/// did not follow the replacement would break at once.
#[test]
fn ndf_lorenz_exact_zero() {
    let p = Lorenz::CLASSICAL;
    let cfg = RodasConfig::default()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_tangent_tol(1e-8, 1e-8);
    let s = Settings {
        k: 3,
        transient: 50.0,
        tangent_transient: 10.0,
        t_measure: 2000.0,
        integrator: Integrator::Ndf,
        ..Settings::default()
    };
    let sp = spectrum(&p, &cfg, 0.0, p.initial(), &s, None).unwrap();
    let defect = sp.flow_defect.unwrap();
    println!(
        "NDF Lorenz, exact zero: {:?} ± {:?}, defect {defect:?}",
        sp.exponents, sp.stderr
    );
    assert_eq!(sp.zero_index, Some(1));
    assert_eq!(sp.exponents[1], 0.0);
    let want = [0.9056, 0.0, -14.5723];
    let tol = [0.02, 0.0, 0.05];
    for j in [0, 2] {
        assert!(
            (sp.exponents[j] - want[j]).abs() <= tol[j],
            "λ{} = {} ± {}",
            j + 1,
            sp.exponents[j],
            sp.stderr[j]
        );
    }
    assert!(defect.max_relative < 1e-4, "{defect:?}");
    assert!(defect.rate.abs() < 1e-3, "{defect:?}");
}
