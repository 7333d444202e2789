//! Long convergence runs of the QR spectrum against published values. They take minutes, so
//! they are `#[ignore]`d: `just test-long` (`cargo test --workspace --profile ci --
//! --ignored`) runs them; the shorter versions in `validation.rs` run in CI.
//!
//! Every comparison has a tolerance built from the run's own error: `|λ − λ_ref| ≤ Z σ + δ`,
//! with `σ` the standard error of the 20 block means of the run, `Z = 4` (with 19 degrees of
//! freedom a correct run exceeds 4σ with probability below 1e-3) and `δ` half a unit in the
//! last digit the source gives. `σ` itself must be below a bound, so that a noisy run cannot
//! pass by widening its own tolerance: the bound is what the run length was chosen for.

use peel_lyapunov::{spectrum, Settings, Spectrum};
use peel_model::{Params, TapeModel};
use peel_solver::problems::Lorenz;
use peel_solver::RodasConfig;

const Z: f64 = 4.0;

/// `k` exponents over `t_measure` seconds after a state-only `transient` and a 10-s tangent
/// transient, with errors from 20 block means.
fn settings(k: usize, transient: f64, t_measure: f64) -> Settings {
    Settings {
        k,
        transient,
        tangent_transient: 10.0,
        t_measure,
        n_blocks: 20,
        ..Settings::default()
    }
}

/// Asserts that exponent `j` of `sp` agrees with `reference` (given to `half_digit`) within
/// `Z` of its standard errors, and that its standard error is at most `stderr_max`.
fn assert_converged_to(sp: &Spectrum, j: usize, reference: f64, half_digit: f64, stderr_max: f64) {
    let (est, se) = (sp.exponents[j], sp.stderr[j]);
    eprintln!("λ{} = {est:.6} ± {se:.6} (reference {reference})", j + 1);
    assert!(
        se <= stderr_max,
        "λ{} = {est} ± {se}: the error is above the {stderr_max} the run length was chosen for",
        j + 1
    );
    let tol = Z * se + half_digit;
    assert!(
        (est - reference).abs() <= tol,
        "λ{} = {est} ± {se}, reference {reference}: off by {}, more than {Z}σ + {half_digit} = {tol}",
        j + 1,
        (est - reference).abs()
    );
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3) over 100 000 s: (0.9056, 0, −14.5723) 1/s (J. C. Sprott,
/// *Chaos and Time-Series Analysis*, Oxford 2003, Appendix A, the Lorenz attractor). The block
/// errors were (0.0043, 0.0010, 0.0038) over 4000 s and (0.00038, 0.00003, 0.00037) over
/// 100 000 s, which tests the leading exponent to ≈ 0.0016; the bounds below are about twice
/// the latter. The sum is the constant trace of the Jacobian, −(σ + 1 + β), at any run
/// length. Runs about 50 s on-CPU (ci profile; 85 s wall on the loaded 2-core machine).
#[test]
#[ignore = "long: about a minute; run by `just test-long`"]
fn lorenz_spectrum_over_100000_s_matches_sprott() {
    let p = Lorenz::CLASSICAL;
    let s = settings(3, 50.0, 100_000.0);
    let cfg = RodasConfig::default()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_tangent_tol(1e-8, 1e-8);
    let sp = spectrum(&p, &cfg, 0.0, p.initial(), &s, None).unwrap();
    assert_converged_to(&sp, 0, 0.9056, 5e-5, 0.001);
    assert_converged_to(&sp, 1, 0.0, 0.0, 1e-4);
    assert_converged_to(&sp, 2, -14.5723, 5e-5, 0.001);
    let sum: f64 = sp.exponents.iter().sum();
    let exact = -(10.0 + 1.0 + 8.0 / 3.0);
    assert!((sum - exact).abs() < 1e-4, "Σλ = {sum}, trace J = {exact}");
}

/// The tape at (I, m, V) = (1e-2, 0.1, 1) over 10 000 s: λ1 ≈ 4.4 1/s (De & Ananthakrishna
/// 2005, Fig. 3(e); two figures, so δ = 0.05). The block error was 0.078 over 500 s and 0.011
/// over 10 000 s, so the test asks for λ1 within ≈ 0.1 of 4.4, with an error bar it has
/// earned (bound 0.025). Default solver settings (rtol 1e-8, tangent tolerance 1e-6 inside
/// the error control), peel's default start (the fixed point with v raised 1%), 100 s
/// transient. Runs about 2.5 minutes on-CPU (ci profile).
#[test]
#[ignore = "long: about 3 minutes; run by `just test-long`"]
fn tape_leading_exponent_over_10000_s_matches_the_paper() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
    let y0 = {
        let mut x = m.fixed_point();
        x[3] *= 1.01;
        x
    };
    let s = settings(1, 100.0, 10_000.0);
    let sp = spectrum(&m, &RodasConfig::default(), 0.0, y0, &s, None).unwrap();
    assert_converged_to(&sp, 0, 4.4, 0.05, 0.025);
}
