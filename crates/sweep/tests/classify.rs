//! The classifier on points whose class is known from the paper or from linear stability, with
//! the evidence a verdict must carry. Release-mode speed needed: `cargo test --profile ci`.
//! The two costly runs, the chaotic point's evidence (about 25 s of CPU) and the spiral at the
//! paper's point (about 280 s), are in `slow` and `#[ignore]`d: `just test-slow` runs them, and
//! CI runs it after the quick command (whose `peel check` still classifies the chaotic point).
//! The full runs at (1e-2, 1e-4, 4) are `#[ignore]`d too (`just test-long`).

mod common;

use peel_model::Params;
use peel_sweep::{classify, Class, ClassifierSettings, ExponentKind, PointResult};

fn run_with(i: f64, m: f64, v: f64, s: &ClassifierSettings) -> PointResult {
    let r = classify(&Params::new(i, m, v).unwrap(), s);
    eprintln!("{}", serde_json::to_string(&r.without_timing()).unwrap());
    for l in &r.evidence.chain {
        eprintln!("  {l}");
    }
    r
}

fn run(i: f64, m: f64, v: f64) -> PointResult {
    run_with(i, m, v, &ClassifierSettings::default())
}

/// At a stable fixed point the slip, stick and steady-roll starts are skipped (a slip start would
/// bring this heavy roll's front to rest in 0.17 s at V = 0.3): the fixed point is the one
/// outcome, and the chain says why the other starts were not run.
fn assert_fixed_point_alone(r: &PointResult) {
    assert_eq!(r.class, Class::FixedPoint, "{r:?}");
    assert_eq!(r.attractors.len(), 1, "{r:?}");
    let said = r.evidence.chain.last().unwrap();
    assert!(
        said.contains("`slip`, `stick`, `slip_steady_roll` skipped"),
        "{said}"
    );
}

/// Linear stability: V = 0.3 is below the Hopf window (0.579, 4.982), so steady peeling is
/// the attractor; the exponents are the real parts of the Jacobian's eigenvalues.
#[test]
fn stable_velocity_is_a_fixed_point_with_eigenvalue_exponents() {
    let r = run(1e-2, 0.1, 0.3);
    assert_fixed_point_alone(&r);
    assert!(r.exponents.iter().all(|&l| l < 0.0));
    assert!(r
        .exponent_kinds
        .iter()
        .all(|&k| k == ExponentKind::Eigenvalue));
    assert!(r.evidence.stability.as_ref().unwrap().returned);
}

/// Just outside the unstable window (V = 0.56, max Re λ ≈ −0.17 1/s) the focus decays slowly:
/// the stage follows the decay against the eigenvalues instead of giving up after a fixed
/// 50 s, and still finds the fixed point.
#[test]
fn slowly_decaying_focus_is_followed_to_the_fixed_point() {
    let st = peel_model::TapeModel::new(Params::new(1e-2, 0.1, 0.56).unwrap())
        .unwrap()
        .stability()
        .unwrap();
    assert!(
        st.stable && st.max_real_part() > -0.5,
        "{:?}",
        st.eigenvalues
    );
    let r = run(1e-2, 0.1, 0.56);
    assert_fixed_point_alone(&r);
    let ev = r.evidence.stability.unwrap();
    assert!(ev.t_allowed > 50.0, "{ev:?}");
    let rate = ev.envelope_rate.expect("an envelope rate");
    assert!(
        (rate / st.max_real_part() - 1.0).abs() < 0.25,
        "rate {rate} vs {}",
        st.max_real_part()
    );
}

/// Paper, Fig. 4(b),(d): (1e-2, 0.1, 4) is a simple limit cycle. A periodic verdict carries a
/// trivial multiplier at 1 (here to 1e-6), every other multiplier below 1 − error, Abel's
/// identity, and a trajectory that stays at the certified cycle.
#[test]
fn paper_periodic_point_has_a_trivial_multiplier_at_one() {
    let r = run(1e-2, 0.1, 4.0);
    assert_eq!(r.class, Class::Periodic, "{r:?}");
    let p = r.evidence.period.as_ref().unwrap();
    assert!(
        p.accepted && p.floquet_error < 1e-6 && p.trivial_alignment > 0.999,
        "{p:?}"
    );
    assert!(p.max_nontrivial_modulus < 1.0 - p.floquet_error);
    assert!(p.liouville.consistent);
    // The amplitude is not drifting: the Newton certificate's trajectory stays at the cycle
    // (it ended the transient before five windows could pass the trend test).
    let c = p.certificate.as_ref().expect("a Newton certificate");
    assert!(c.approach.iter().all(|&d| d < 1e-6), "{c:?}");
    assert_eq!(r.exponents[0], 0.0);
    assert_eq!(r.exponent_kinds[0], ExponentKind::ExactZero);
    // The fastest multiplier (exponent ≈ −165 1/s over T = 0.03 s, |μ| ≈ 7e-3) is resolved
    // at the tangent tolerance 1e-6.
    assert!(p.resolved.iter().all(|&x| x), "{p:?}");
}

/// A cycle whose fastest multiplier lies below the monodromy's resolution reports that
/// exponent as an upper bound, and Abel's identity gives its value.
#[test]
fn unresolved_floquet_exponents_are_bounds() {
    let r = run(1e-2, 1e-2, 1.0);
    assert_eq!(r.class, Class::Periodic, "{r:?}");
    let p = r.evidence.period.as_ref().unwrap();
    let k = r
        .exponent_kinds
        .iter()
        .position(|&k| k == ExponentKind::UpperBound);
    let k = k.expect("an unresolved multiplier");
    assert!(!p.resolved[k]);
    let rest = p
        .liouville
        .unresolved_sum
        .expect("Liouville gives the unresolved sum");
    assert!(
        rest <= r.exponents[k] + 1e-9,
        "{rest} above the bound {}",
        r.exponents[k]
    );
    assert!(p.liouville.consistent);
}

/// Settings out of range are a recorded failure, not a panic.
#[test]
fn bad_settings_fail_with_their_name() {
    let s = ClassifierSettings {
        n_batches: 1,
        ..ClassifierSettings::default()
    };
    let r = run_with(1e-2, 0.1, 4.0, &s);
    assert_eq!(r.class, Class::Failed);
    assert!(r.error.unwrap().message.contains("n_batches"));
}

/// The slow end-to-end runs: `#[ignore]`d, and run by `just test-slow` (the name filter
/// `slow::`), which CI runs after the quick command.
mod slow {
    use super::*;

    /// Paper, Fig. 3(b),(e): (1e-2, 0.1, 1) is chaotic with λ1 ≈ 4.4 1/s (here: the reference
    /// of a run at rtol 1e-10 within 4 standard errors of the classifier's 200-s estimate, ±0.45
    /// 1/s, see `common`); the zero is exact, the 0–1 test and the spectrum agree, the tangent
    /// map's defect is at the tolerance's level and the re-check at rtol/10 gives the same class.
    #[test]
    #[ignore = "slow: about 25 s of CPU; run by `just test-slow`"]
    fn paper_chaotic_point_with_its_evidence() {
        let r = run(1e-2, 0.1, 1.0);
        assert_eq!(r.class, Class::Chaotic, "{r:?}");
        common::chaotic_lambda1_agrees(r.exponents[0], r.t_measured).unwrap();
        let z = r
            .exponent_kinds
            .iter()
            .position(|&k| k == ExponentKind::ExactZero)
            .unwrap();
        assert_eq!(r.exponents[z], 0.0);
        let ev = &r.evidence;
        assert!(
            ev.zero_one.as_ref().unwrap().value.k > 0.9,
            "{:?}",
            ev.zero_one
        );
        assert!(ev.spectrum.as_ref().unwrap().value.broadband_fraction > 0.03);
        assert!(ev.recheck.as_ref().unwrap().agrees);
        let d = r.flow_tangent_defect.unwrap();
        assert!(d.rate.abs() < 1e-4 && d.max_relative < 1e-4, "{d:?}");
        let e = ev.exponents.as_ref().unwrap();
        assert!(
            e.z > 4.0,
            "Bonferroni over {} looks with {} batches: z = {}",
            e.looks_planned,
            e.n_batches,
            e.z
        );
    }

    /// The paper's named point (1e-2, 1e-4, 4), CI's shorter check: the first 150 s spiral out
    /// (the amplitude of α grows by about 6 % per 20 s window), and no five consecutive windows
    /// pass the trend test there. About 280 s of CPU, on one core (measured 2026-12-22).
    #[test]
    #[ignore = "slow: about 5 minutes of CPU; run by `just test-slow`"]
    fn slow_spiral_at_the_papers_point_is_not_stationary() {
        let s = ClassifierSettings {
            t_transient_max: 150.0,
            // Stop after the transient: no measurement.
            lyap_min_s: 1.0,
            lyap_max_s: 1.0,
            recheck_factor: 0.0,
            max_restarts: 0,
            ..ClassifierSettings::default()
        };
        let r = run_with(1e-2, 1e-4, 4.0, &s);
        let t = r.evidence.transient.as_ref().unwrap();
        assert!(!t.stationary, "{t:?}");
        assert!(t.windows >= 6, "{t:?}");
    }

    /// (0.1, 1.77e-4, 4), on the V = 4 plane next to a Neimark–Sacker point: a period-1 cycle
    /// (T = 2.6408 ms) whose leading multiplier pair 0.99973 ± 0.02314i lies 6.7e-6 inside the
    /// unit circle (Floquet exponent −2.5e-3 1/s), onto which the trajectory spirals over
    /// hundreds of seconds. Recorded `undecided` by a classifier without the spiral's test
    /// (results/overnight-v4 at d89fbae: "the attractor changed 4 times"). Measured here:
    /// the largest distance over a turn falls as the multiplier predicts to 0.2 %, and the
    /// point is periodic by t ≈ 323 s (26 s of CPU). The assertion allows the 10 % band the
    /// classifier uses, so it fails if the test accepts a spiral that does not match.
    #[test]
    #[ignore = "slow: about 30 s of CPU; run by `just test-slow`"]
    fn slow_spiral_onto_a_weakly_stable_cycle_is_periodic() {
        let s = ClassifierSettings {
            starts: vec![peel_sweep::classify::StartKind::FixedPoint],
            ..ClassifierSettings::default()
        };
        let r = run_with(0.1, 1.77160053967e-4, 4.0, &s);
        assert_eq!(r.class, Class::Periodic, "{r:?}");
        let p = r.evidence.period.as_ref().unwrap();
        assert!(p.accepted && p.crossings == 1, "{p:?}");
        assert!((p.period - 2.6408e-3).abs() < 1e-7, "{p:?}");
        let c = p.certificate.as_ref().unwrap();
        let sp = c.spiral.as_ref().expect("accepted along its spiral");
        let modulus = c.confirm_leading_modulus;
        assert!((0.99999..1.0).contains(&modulus), "{c:?}");
        assert!((sp.rate - modulus.ln() / p.period).abs() < 1e-9, "{sp:?}");
        assert!(sp.predicted_log <= -(s.spiral_shrink.ln()), "{sp:?}");
        let mismatch = (sp.observed_log / sp.predicted_log - 1.0).abs();
        assert!(mismatch < s.spiral_rel, "{sp:?}");
        assert!(r.t_transient < 600.0, "{}", r.t_transient);
    }

    /// (1.33e-2, 1e-4, 4) on the V = 4 plane, a long cycle with the delayed Hopf exit of
    /// docs/long-cycle.md: the trajectory's best near-repeat is at lag 40, from which
    /// Newton's residual does not converge (1.8e-2 after 3 iterations); the cycle has 41
    /// crossings, T = 0.27391 s (Rodas4's trajectory seeds the same cycle: 0.27386 s at
    /// rtol 1e-9, 0.27391 s at 1e-10, `examples/shoot_tape`), and is certified from the
    /// next lag up. Before the neighbouring lags were tried the point ended `undecided`
    /// (results/overnight-v4 at 0bd25d3). About 90 s of CPU.
    #[test]
    #[ignore = "slow: about 90 s of CPU; run by `just test-slow`"]
    fn slow_long_cycle_one_crossing_past_its_best_repeat_is_certified() {
        let s = ClassifierSettings {
            starts: vec![peel_sweep::classify::StartKind::FixedPoint],
            ..ClassifierSettings::default()
        };
        let r = run_with(1.33352143216e-2, 1e-4, 4.0, &s);
        assert_eq!(r.class, Class::LongPeriodic, "{r:?}");
        let p = r.evidence.period.as_ref().unwrap();
        assert!(p.accepted && p.crossings == 41, "{p:?}");
        assert!((p.period - 0.27391).abs() < 2e-4, "{p:?}");
        let c = p.certificate.as_ref().expect("a Newton certificate");
        assert!(
            c.confirm_crossings == 41 && c.confirm_residual <= s.shoot_tol,
            "{c:?}"
        );
        let chain = &r.evidence.chain;
        let failed = chain
            .iter()
            .position(|l| l.contains("every 40 crossings") && l.contains("did not converge"));
        let found = chain
            .iter()
            .position(|l| l.contains("every 41 crossings") && l.contains("converges"));
        assert!(
            matches!((failed, found), (Some(a), Some(b)) if a < b),
            "{chain:#?}"
        );
    }
}

/// The full run: the transient lasts past the spiral's end (≥ 250 s) and the attractor after
/// it is a stable cycle of 34 slips per 0.2343 s (the roll's oscillation with a burst of
/// slips), its non-trivial exponent about −7 1/s, decided by its Newton certificate at two
/// shooting tolerances. See results/paper/REPRODUCTION.md, claim 3. The exponent's band is
/// that of the cycle as solved at rtol 1e-9 … 1e-12 (leading multiplier 0.170 … 0.186 per
/// 0.2343 s: −7.6 … −7.2), widened by 0.6 below: the cycle's slow passage through a Hopf
/// bifurcation makes it depend on the integrator's error (docs/long-cycle.md).
fn long_cycle_at_the_papers_point(s: &ClassifierSettings) {
    let r = run_with(1e-2, 1e-4, 4.0, s);
    assert!(r.t_transient >= 250.0, "transient {}", r.t_transient);
    assert_eq!(r.class, Class::LongPeriodic, "{r:?}");
    let p = r.evidence.period.as_ref().unwrap();
    assert_eq!(p.crossings, 34);
    assert!((p.period - 0.2343).abs() < 5e-4, "{p:?}");
    let c = p.certificate.as_ref().expect("a Newton certificate");
    assert!(p.accepted && c.confirm_crossings == 34, "{c:?}");
    assert!(c.confirm_residual <= s.shoot_tol, "{c:?}");
    let second = r.exponents[1];
    assert!((-7.8..-6.6).contains(&second), "{:?}", r.exponents);
}

#[test]
#[ignore = "long: several minutes; run by `just test-long`"]
fn papers_point_1e2_1e4_4_after_its_long_transient() {
    long_cycle_at_the_papers_point(&ClassifierSettings::default());
}

/// The default (the NDF) is the run above, whose section there scatters about the cycle (its
/// error does not repeat with the orbit, docs/long-cycle.md): the exponents say
/// `long_periodic`, the 0–1 test alone says chaos, and the cycle is certified from the median
/// repeat (measured: T = 0.2343053 s, second exponent −7.23 1/s, 191 s of wall on 2 cores).
/// On Rodas4 the section repeats the integrator's own errors and the best repeat seeds the
/// certificate.
#[test]
#[ignore = "long: several minutes; run by `just test-long`"]
fn papers_point_1e2_1e4_4_on_rodas4() {
    long_cycle_at_the_papers_point(&ClassifierSettings {
        integrator: peel_solver::Integrator::Rosenbrock,
        ..ClassifierSettings::default()
    });
}

/// The same verdict with the trajectory at rtol 1e-10 (the cycle then shot at 1e-11 and
/// 1e-12): the certificate does not rest on a repeat tolerance met once. On Rodas4, where it
/// was measured; the NDF at rtol 1e-10 is not run here.
#[test]
#[ignore = "long: tens of minutes; run by `just test-long`"]
fn papers_point_1e2_1e4_4_at_rtol_1e_10() {
    long_cycle_at_the_papers_point(&ClassifierSettings {
        integrator: peel_solver::Integrator::Rosenbrock,
        rtol: 1e-10,
        atol: 1e-12,
        starts: vec![peel_sweep::classify::StartKind::FixedPoint],
        ..ClassifierSettings::default()
    });
}

/// The classifier with Rodas5P (`"method": "rodas5p"`) at the paper's cycle (1e-2, 0.1, 4):
/// the same class, the period to 1e-7 relative and the Floquet exponents to 1e-3 1/s of the
/// Rodas4 run (measured: periods 0.03002276809 and 0.03002276806 s, exponents −1.18086278 and
/// −165.28168 from both); the setting is recorded only when it is not the default, and an
/// unknown method is refused.
#[test]
fn rodas5p_classifies_the_papers_cycle_as_rodas4_does() {
    let rosenbrock = |text: &str| ClassifierSettings::from_json_str(text, "s.json").unwrap();
    let r4 = run_with(
        1e-2,
        0.1,
        4.0,
        &rosenbrock(r#"{"integrator": "rosenbrock"}"#),
    );
    let s5 = rosenbrock(r#"{"integrator": "rosenbrock", "method": "rodas5p"}"#);
    let r5 = run_with(1e-2, 0.1, 4.0, &s5);
    assert_eq!(r5.class, Class::Periodic, "{r5:?}");
    let (t4, t5) = (r4.period.unwrap(), r5.period.unwrap());
    assert!((t5 / t4 - 1.0).abs() < 1e-7, "periods {t4} vs {t5}");
    for (a, b) in r4.exponents.iter().zip(&r5.exponents) {
        assert!(
            (a - b).abs() < 1e-3,
            "{:?} vs {:?}",
            r4.exponents,
            r5.exponents
        );
    }
    let recorded = serde_json::to_value(&s5).unwrap();
    assert_eq!(recorded["method"], "rodas5p");
    let default = serde_json::to_value(ClassifierSettings::default()).unwrap();
    assert!(default.get("method").is_none(), "{default}");
    let bad = serde_json::from_str::<ClassifierSettings>(r#"{"method": "rk4"}"#).unwrap_err();
    assert!(bad.to_string().contains("rk4"), "{bad}");
}
