//! Validation of the QR Lyapunov spectrum and the Floquet exponents against published
//! values and invariants. These runs need release-mode speed: CI runs them with
//! `cargo test --profile ci` (see README). Heavier convergence runs are `#[ignore]`d and run
//! by `just test-long`; the Rosenbrock run of the paper's λ1 over 1000 s is in `slow`, run by
//! `just test-slow`.

use peel_lyapunov::{floquet, spectrum, Settings, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::events::Direction;
use peel_solver::problems::{FastUnstable, LinearStiff, Lorenz, Rossler, VanDerPolMu};
use peel_solver::{Rodas, RodasConfig};

fn tight() -> RodasConfig {
    RodasConfig::default()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_tangent_tol(1e-8, 1e-8)
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3): (0.9056, 0, −14.5723) (Sprott 2003, App. A; Viswanath
/// 1998 gives λ1 = 0.905630...), within (0.02, 0, 0.05); the sum is −(σ + 1 + β). With the
/// exact zero the flow direction is the first column and the zero stands second, exactly.
#[test]
fn lorenz_spectrum_with_the_exact_zero() {
    let p = Lorenz::CLASSICAL;
    let s = Settings {
        k: 3,
        transient: 50.0,
        tangent_transient: 10.0,
        t_measure: 4000.0,
        n_blocks: 20,
        ..Settings::default()
    };
    let sp = spectrum(&p, &tight(), 0.0, p.initial(), &s, None).unwrap();
    assert_eq!(sp.zero_index, Some(1));
    assert_eq!(sp.exponents[1], 0.0);
    let want = [0.9056, 0.0, -14.5723];
    let tol = [0.02, 0.0, 0.05];
    for j in 0..3 {
        assert!(
            (sp.exponents[j] - want[j]).abs() <= tol[j],
            "λ{} = {} (±{}), want {} ± {}",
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
    assert!(
        (sp.trace_mean - exact).abs() < 1e-9,
        "trace mean {} vs {exact}",
        sp.trace_mean
    );
    assert!(sp.liouville_mismatch.unwrap() < 1e-4);
    // Kaplan–Yorke: 2 + 0.9056/14.5723 = 2.062 (Sprott).
    assert!(
        (sp.kaplan_yorke - 2.062).abs() < 0.003,
        "D_KY = {}",
        sp.kaplan_yorke
    );
    // The measured zero (every column generic) agrees on the others and finds 0 within 0.01.
    let measured = Settings {
        zero: ZeroMode::Measured,
        t_measure: 2000.0,
        ..s
    };
    let sm = spectrum(&p, &tight(), 0.0, p.initial(), &measured, None).unwrap();
    assert!(sm.zero_index.is_none());
    assert!(sm.exponents[1].abs() < 0.01, "{:?}", sm.exponents);
    assert!(
        (sm.exponents[0] - want[0]).abs() < 0.03,
        "{:?}",
        sm.exponents
    );
}

/// Rössler (a = b = 0.2, c = 5.7): λ1 ≈ 0.071 (Sprott 2003 gives 0.0714; Wolf et al. 1985
/// 0.09 — sources disagree on λ3, so the invariant is tested: Σλ = ⟨a + x − c⟩); the zero is
/// exact and second.
#[test]
fn rossler_leading_exponent_exact_zero_and_liouville() {
    let p = Rossler::CLASSICAL;
    let s = Settings {
        k: 3,
        transient: 200.0,
        tangent_transient: 50.0,
        t_measure: 20000.0,
        ..Settings::default()
    };
    let sp = spectrum(&p, &tight(), 0.0, p.initial(), &s, None).unwrap();
    assert!(
        (sp.exponents[0] - 0.071).abs() < 0.01,
        "λ1 = {} ± {}",
        sp.exponents[0],
        sp.stderr[0]
    );
    assert_eq!((sp.zero_index, sp.exponents[1]), (Some(1), 0.0));
    assert!(
        sp.liouville_mismatch.unwrap() < 1e-4,
        "mismatch {:?}",
        sp.liouville_mismatch
    );
}

/// y' = A y: the exponents are the real parts of A's eigenvalues, exactly (−1, −10, −1e3, −1e4).
/// The orbit falls into the equilibrium at the origin, so every exponent is measured.
#[test]
fn linear_system_exponents_are_eigenvalues() {
    let case = LinearStiff::default();
    let p = case.problem();
    // Once the tangents have aligned with the Schur vectors of A (the tangent transient),
    // R's diagonal over each interval is exactly exp(λ_j τ).
    let s = Settings {
        k: 4,
        zero: ZeroMode::Measured,
        transient: 0.0,
        tangent_transient: 5.0,
        t_measure: 5.0,
        n_blocks: 4,
        ..Settings::default()
    };
    let sp = spectrum(&p, &tight(), 0.0, case.initial(), &s, None).unwrap();
    let want = [-1.0, -10.0, -1000.0, -1e4];
    for j in 0..4 {
        assert!(
            (sp.exponents[j] - want[j]).abs() < 1e-5 * want[j].abs(),
            "λ{} = {}",
            j + 1,
            sp.exponents[j]
        );
    }
    assert!(sp.liouville_mismatch.unwrap() < 1e-8);
}

/// A stable fixed point of the tape model (V = 0.3, outside the unstable window): started
/// on it, the exponents are the real parts of the Jacobian's eigenvalues there (measured: at
/// an equilibrium there is no flow direction, and the exact zero is refused).
#[test]
fn tape_stable_fixed_point_exponents_are_eigenvalue_real_parts() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 0.3).unwrap()).unwrap();
    let st = m.stability().unwrap();
    assert!(st.stable);
    let exact = Settings {
        k: 4,
        transient: 0.0,
        ..Settings::default()
    };
    let e = spectrum(&m, &tight(), 0.0, m.fixed_point(), &exact, None).unwrap_err();
    assert!(
        matches!(e, peel_lyapunov::LyapunovError::NoFlow { .. }),
        "{e}"
    );
    let s = Settings {
        k: 4,
        zero: ZeroMode::Measured,
        transient: 0.0,
        tangent_transient: 2.0,
        t_measure: 20.0,
        n_blocks: 4,
        ..Settings::default()
    };
    let sp = spectrum(&m, &tight(), 0.0, m.fixed_point(), &s, None).unwrap();
    // Complex pairs give two equal real parts: compare sorted lists.
    let mut re: Vec<f64> = st.eigenvalues.iter().map(|e| e.re).collect();
    re.sort_by(|a, b| b.total_cmp(a));
    for j in 0..4 {
        // Over a finite time a complex pair's two QR exponents differ by O(1/T) from the
        // common real part; their mean is exact.
        assert!(
            (sp.exponents[j] - re[j]).abs() < 0.01 * re[j].abs(),
            "λ{} = {} vs Re = {}",
            j + 1,
            sp.exponents[j],
            re[j]
        );
    }
    let sum_re: f64 = re.iter().sum();
    let sum: f64 = sp.exponents.iter().sum();
    assert!(
        (sum - sum_re).abs() < 1e-6 * sum_re.abs(),
        "{sum} vs {sum_re}"
    );
}

/// Van der Pol (μ = 1) limit cycle: one exponent is 0 (the flow direction, exact here), the
/// other negative and equal to ⟨tr J⟩; Floquet on the same cycle agrees.
#[test]
fn van_der_pol_cycle_exact_zero_and_floquet_agree() {
    let p = VanDerPolMu::default();
    let s = Settings {
        k: 2,
        transient: 50.0,
        tangent_transient: 10.0,
        t_measure: 2000.0,
        ..Settings::default()
    };
    let sp = spectrum(&p, &tight(), 0.0, p.initial(), &s, None).unwrap();
    assert_eq!((sp.zero_index, sp.exponents[0]), (Some(0), 0.0));
    assert!(sp.exponents[1] < -0.5, "λ2 = {}", sp.exponents[1]);
    assert!(sp.liouville_mismatch.unwrap() < 1e-5);
    // Floquet: section y1 = 0 upward... (x crosses 0 with x' = y > 0).
    let mut r = Rodas::new(&p, tight(), 0.0, p.initial()).unwrap();
    let y = r.integrate_to(50.0).unwrap();
    let fl = floquet(
        &p,
        &tight(),
        50.0,
        y,
        |y: &[f64; 2]| y[0],
        Direction::Rising,
        1,
        100.0,
    )
    .unwrap();
    // Period of the μ = 1 cycle: the standard value 6.6632868593.
    assert!(
        (fl.period - 6.663_286_859).abs() < 1e-6,
        "T = {}",
        fl.period
    );
    assert!(fl.exponents[0].abs() < 1e-6, "{:?}", fl.exponents);
    assert!(
        (fl.exponents[1] - sp.exponents[1]).abs() < 0.02 * fl.exponents[1].abs(),
        "Floquet {} vs QR {}",
        fl.exponents[1],
        sp.exponents[1]
    );
}

/// The tangent columns must be the derivative of the flow: compare with central differences
/// of the state over 0.2 s from a state 5 s into the run (tape model, chaotic point), which
/// checks the coupling block ∂(JY)/∂y of the variational Rosenbrock step.
#[test]
fn tape_tangents_match_finite_differences_of_the_flow() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
    let cfg = RodasConfig::default()
        .with_rtol(1e-11)
        .with_atol(1e-13)
        .with_tangent_tol(1e-10, 1e-10);
    let mut r = Rodas::new(&m, cfg.clone(), 0.0, {
        let mut y = m.fixed_point();
        y[3] *= 1.01;
        y
    })
    .unwrap();
    let y0 = r.integrate_to(5.0).unwrap();
    let t1 = 0.2;
    let mut r = Rodas::new(&m, cfg.clone(), 0.0, y0).unwrap();
    let id: Vec<[f64; 4]> = (0..4)
        .map(|i| {
            let mut e = [0.0; 4];
            e[i] = 1.0;
            e
        })
        .collect();
    r.set_tangents(&id).unwrap();
    r.integrate_to(t1).unwrap();
    let tan = r.tangents().to_vec();
    for c in 0..4 {
        let eps = 1e-6 * y0[c].abs().max(1e-3);
        let run = |d: f64| {
            let mut y = y0;
            y[c] += d;
            let mut r = Rodas::new(&m, cfg.clone(), 0.0, y).unwrap();
            r.integrate_to(t1).unwrap()
        };
        let (p, q) = (run(eps), run(-eps));
        let scale = tan[c].iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..4 {
            let fd = (p[i] - q[i]) / (2.0 * eps);
            assert!(
                (fd - tan[c][i]).abs() < 1e-4 * scale,
                "col {c} row {i}: tangent {} vs FD {fd}",
                tan[c][i]
            );
        }
    }
}

mod slow {
    use super::*;

    /// Paper, Fig. 3(e): at (I, m, V) = (1e-2, 0.1, 1) the largest exponent is about 4.4 1/s.
    /// k = 1 (the flow column plus one) with the tangents inside the error control; 1000 s
    /// measured. `#[ignore]`d (`just test-slow`, which CI runs after the quick command): the
    /// quick command checks the same bound on the NDF (`tests/ndf.rs`) at a sixth of the CPU.
    #[test]
    #[ignore = "slow: about 35 s of CPU; run by `just test-slow`"]
    fn tape_chaotic_point_leading_exponent_is_the_papers() {
        let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
        let mut y0 = m.fixed_point();
        y0[3] *= 1.01;
        let s = Settings {
            k: 1,
            transient: 100.0,
            tangent_transient: 10.0,
            t_measure: 1000.0,
            ..Settings::default()
        };
        let cfg = RodasConfig::default().with_rtol(1e-8).with_atol(1e-10);
        let sp = spectrum(&m, &cfg, 0.0, y0, &s, None).unwrap();
        eprintln!("λ1 = {} ± {}", sp.exponents[0], sp.stderr[0]);
        assert!(
            (sp.exponents[0] - 4.4).abs() < 0.15,
            "λ1 = {} ± {}",
            sp.exponents[0],
            sp.stderr[0]
        );
    }
}

/// λ1 at (1e-2, 0.1, 1) and its error, from an independent run at a tighter tolerance:
/// `peel lyapunov -I 1e-2 -m 0.1 -V 1 -k 2 --rtol 1e-10 --atol 1e-12 --tangent-tol 1e-9
/// --t-end 1000` (the zero exact, 20 blocks) gave λ1 = 4.3885 ± 0.0458 1/s
/// (results/paper/convergence/E-zero-k2-rtol10.lyapunov.json; 2000 s at rtol 1e-8 gave
/// 4.3778 ± 0.0360, within 0.3σ).
const CHAOTIC_LAMBDA1: (f64, f64) = (4.3885, 0.0458);

/// The standard error of a `t`-second estimate of λ1 at the chaotic point: the reference's,
/// scaled by sqrt(1000 / t) (the error of a chaotic average falls as T^(-1/2); the committed
/// running estimates fall as T^(-0.51), results/paper/REPRODUCTION.md, claim 1).
fn chaotic_stderr(t: f64) -> f64 {
    CHAOTIC_LAMBDA1.1 * (1000.0 / t).sqrt()
}

/// Full spectrum at the chaotic point with the zero exact: the flow direction's exponent is
/// 0 exactly, and it stands where the sorted measured exponents put it; the tangent map
/// carries the flow direction onto itself to the tolerance's level (the flow defect, the
/// rate the zero would have if it were measured); Liouville holds to 1e-5; λ1 is the
/// reference's within 4 standard errors of a 20-s estimate (below). The fourth (fast, ≈ −2e4
/// 1/s) column is what makes this expensive: it takes about 1e5 steps per second of orbit,
/// so only 20 s are measured.
#[test]
fn tape_chaotic_point_full_spectrum_invariants() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
    let mut y0 = m.fixed_point();
    y0[3] *= 1.01;
    let s = Settings {
        k: 4,
        transient: 50.0,
        tangent_transient: 5.0,
        t_measure: 20.0,
        n_blocks: 10,
        ..Settings::default()
    };
    let sp = spectrum(&m, &RodasConfig::default(), 0.0, y0, &s, None).unwrap();
    eprintln!(
        "{:?} ± {:?}, zero at {:?}, mismatch {:?}, defect {:?}",
        sp.exponents, sp.stderr, sp.zero_index, sp.liouville_mismatch, sp.flow_defect
    );
    // Σ log|R_jj| = ∫ trace J dt holds for the computed tangent map up to the tangent
    // columns' error (tolerance 1e-6); measured: 9.1e-7, over 20 s as over 60 s.
    assert!(
        sp.liouville_mismatch.unwrap() < 1e-5,
        "{:?}",
        sp.liouville_mismatch
    );
    // The zero is inserted after the positive measured exponents: λ1 > 0 always, and λ2
    // (+0.17 ± 0.04 over 2000 s, claim 1' of REPRODUCTION.md) may come out of either sign
    // over 20 s, so the zero is second or third; the others are measured, never 0.
    let z = sp.zero_index.expect("the exact zero");
    assert!(z == 1 || z == 2, "zero at {z}: {:?}", sp.exponents);
    assert_eq!((sp.exponents[z], sp.stderr[z]), (0.0, 0.0));
    assert!(
        sp.exponents[..z].iter().all(|&l| l > 0.0),
        "{:?}",
        sp.exponents
    );
    assert!(
        sp.exponents[z + 1..].iter().all(|&l| l < 0.0),
        "{:?}",
        sp.exponents
    );
    // The zero's honesty: the computed tangent map must carry f(y) onto f(y(t)). At rtol
    // 1e-8 its rate over 2000 s was 1.7e-6 1/s (E-zero-k2.lyapunov.json) and 3.3e-8 at rtol
    // 1e-10; 1e-4 1/s is a hundredth of the 0.01 1/s the classifier calls zero.
    let d = sp.flow_defect.expect("a flow defect with the zero exact");
    assert!(d.rate.abs() < 1e-4 && d.max_relative < 1e-4, "{d:?}");
    // 4 standard errors of the difference: ±1.31 1/s over 20 s.
    let (want, se_ref) = CHAOTIC_LAMBDA1;
    let tol = 4.0 * chaotic_stderr(sp.t_measured).hypot(se_ref);
    assert!(
        (sp.exponents[0] - want).abs() < tol,
        "λ1 = {} ± {}, want {want} ± {tol}",
        sp.exponents[0],
        sp.stderr[0]
    );
}

/// Paper, Fig. 4(b),(d): at (1e-2, 0.1, 4) a simple limit cycle. QR with the measured zero: λ1
/// within 0.01 of 0, the others negative; Floquet exponents agree with QR.
#[test]
fn tape_periodic_point_qr_and_floquet_agree() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 4.0).unwrap()).unwrap();
    let mut y0 = m.fixed_point();
    y0[3] *= 1.01;
    let cfg = RodasConfig::default().with_tangent_tol(1e-8, 1e-8);
    let mut r = Rodas::new(&m, cfg.clone(), 0.0, y0).unwrap();
    let y = r.integrate_to(200.0).unwrap();
    // The flow-direction exponent converges like log(max|f|/min|f|)/T on a cycle: 400 s
    // brings it within 0.01 of 0 (measured: −3.6e-3 ± 1.3e-2 with k = 3).
    let s = Settings {
        k: 2,
        transient: 0.0,
        tangent_transient: 5.0,
        t_measure: 400.0,
        zero: ZeroMode::Measured,
        ..Settings::default()
    };
    let sp = spectrum(&m, &cfg, 200.0, y, &s, None).unwrap();
    assert!(sp.exponents[0].abs() < 0.01, "λ1 = {}", sp.exponents[0]);
    assert!(sp.exponents[1] < 0.0, "{:?}", sp.exponents);
    let v = 4.0;
    let fl = floquet(
        &m,
        &cfg,
        200.0,
        y,
        move |x: &[f64; 4]| x[3] - v,
        Direction::Rising,
        1,
        100.0,
    )
    .unwrap();
    assert!(fl.closure < 1e-6, "orbit does not close: {}", fl.closure);
    assert!(fl.exponents[0].abs() < 1e-4, "{:?}", fl.exponents);
    assert!(
        (fl.exponents[1] - sp.exponents[1]).abs() < 0.02 * fl.exponents[1].abs() + 0.01,
        "Floquet {:?} vs QR {:?}",
        fl.exponents,
        sp.exponents
    );
    // Paper's claim is "simple limit cycle": every non-trivial multiplier inside the unit circle.
    assert!(
        fl.exponents[1..].iter().all(|&l| l < -0.1),
        "{:?}",
        fl.exponents
    );
}

/// A tangent direction expanding at 1e5 1/s that the state (at rest at the origin) never
/// sees, over a 2-ms window ([`FastUnstable`]): the exponents are the eigenvalues exactly
/// (1e5, −1, −1e5). Tangents outside the error control with the growth cap (`h λ+ ≤ 0.5`) get
/// them; without the cap the steps grow until Rodas4's stability function at `h λ+ ≫ 1` is
/// nowhere near `e^{h λ+}` and λ1 comes out wrong; tangents inside the error control are
/// right too (the embedded estimate rejects the large steps).
#[test]
fn fast_unstable_direction_needs_the_growth_cap_or_tangent_control() {
    let case = FastUnstable::default();
    let p = case.problem();
    let want = case.exponents();
    let s = Settings {
        k: 3,
        zero: ZeroMode::Measured,
        transient: 0.0,
        tangent_transient: 2e-4,
        t_measure: 2e-3,
        n_blocks: 4,
        ..Settings::default()
    };
    let run = |cfg: RodasConfig| spectrum(&p, &cfg, 0.0, FastUnstable::Y0, &s, None).unwrap();
    let uncontrolled = RodasConfig::default().with_tangent_error_control(false);
    let capped = run(uncontrolled.clone().with_tangent_growth_cap(Some(0.5)));
    let uncapped = run(uncontrolled.with_tangent_growth_cap(None));
    let controlled = run(RodasConfig::default().with_tangent_growth_cap(None));
    for (name, sp) in [("capped", &capped), ("controlled", &controlled)] {
        for j in 0..3 {
            assert!(
                (sp.exponents[j] - want[j]).abs() < 1e-4 * want[j].abs().max(1e3),
                "{name}: λ{} = {} vs {}",
                j + 1,
                sp.exponents[j],
                want[j]
            );
        }
    }
    assert!(capped.stats.n_growth_capped > 0, "{:?}", capped.stats);
    assert!(
        (uncapped.exponents[0] - want[0]).abs() > 0.3 * want[0],
        "without the cap λ1 = {} should be far from {}",
        uncapped.exponents[0],
        want[0]
    );
    eprintln!(
        "λ1: capped {} ({} steps), uncapped {} ({} steps), controlled {} ({} steps)",
        capped.exponents[0],
        capped.stats.n_steps,
        uncapped.exponents[0],
        uncapped.stats.n_steps,
        controlled.exponents[0],
        controlled.stats.n_steps
    );
}
