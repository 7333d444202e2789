//! The smallest exponent from the trace (`Settings::last_from_trace`): `N − 1` tangent columns
//! and `λ_N = (∫ trace J − Σ log|R_jj|) / T`. Checked on Lorenz against published values, on
//! the tape's chaotic point against the full four-column run, and at the stiff point for its
//! cost in steps. Release-mode speed: `cargo test --profile ci`.

use peel_lyapunov::{spectrum, LyapunovError, Settings, Spectrum, ZeroMode};
use peel_model::{Params, TapeModel};
use peel_solver::problems::Lorenz;
use peel_solver::{Problem, Rodas, RodasConfig};

fn tape(i: f64, m: f64, v: f64) -> (TapeModel, [f64; 4]) {
    let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
    let mut y0 = model.fixed_point();
    y0[3] *= 1.01;
    (model, y0)
}

/// Accepted steps of the state alone over a spectrum run's state-only transient, and over
/// the rest of its span (where the spectrum run carries tangents).
fn state_steps<P: Problem<N>, const N: usize>(
    p: &P,
    cfg: &RodasConfig,
    y0: [f64; N],
    s: &Settings,
) -> (u64, u64) {
    let mut r = Rodas::new(p, cfg.clone(), 0.0, y0).unwrap();
    r.integrate_to(s.transient).unwrap();
    let transient = r.stats().n_accepted;
    r.integrate_to(s.transient + s.tangent_transient + s.t_measure)
        .unwrap();
    (transient, r.stats().n_accepted - transient)
}

fn show(what: &str, sp: &Spectrum) {
    eprintln!(
        "{what}: {:?} ± {:?}, trace mean {}, from trace {:?}, mismatch {:?}, {} steps",
        sp.exponents,
        sp.stderr,
        sp.trace_mean,
        sp.from_trace,
        sp.liouville_mismatch,
        sp.stats.n_accepted
    );
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3) with two columns (the flow and one generic): λ1 = 0.9056,
/// λ3 = −14.5723 from the trace (Sprott 2003, App. A), within 0.02 and 0.05; the trace is the
/// constant −(σ + 1 + β), so λ3's error is λ1's, and the sum of the reported exponents equals
/// the trace mean up to the flow direction's finite-time growth (O(1/T)).
#[test]
fn lorenz_third_exponent_from_the_trace() {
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
        last_from_trace: true,
        ..Settings::default()
    };
    assert_eq!(s.columns(3), 2);
    let sp = spectrum(&p, &cfg, 0.0, p.initial(), &s, None).unwrap();
    show("Lorenz", &sp);
    assert_eq!((sp.zero_index, sp.from_trace), (Some(1), Some(2)));
    assert!(sp.liouville_mismatch.is_none(), "not a check any more");
    assert!(
        (sp.exponents[0] - 0.9056).abs() < 0.02,
        "{:?}",
        sp.exponents
    );
    assert!(
        (sp.exponents[2] + 14.5723).abs() < 0.05,
        "{:?}",
        sp.exponents
    );
    let exact = -(10.0 + 1.0 + 8.0 / 3.0);
    let sum: f64 = sp.exponents.iter().sum();
    assert!((sum - exact).abs() < 1e-3, "sum {sum} vs {exact}");
    assert!(sp.stderr[2].is_finite() && sp.stderr[2] > 0.0);
}

/// The tape's chaotic point (1e-2, 0.1, 1), 20 s measured: λ4 from the trace with three
/// columns agrees with the four-column run under tangent control (λ4 ≈ −2e4 1/s there) within
/// three combined standard errors and 1%, and so do λ1 and λ3. Over the span with tangents
/// the four-column run takes more than 5× the steps of the state alone (its fourth column's
/// decay must be resolved; measured 8.1×), the trace run at most 1.2× (measured 1.02×).
#[test]
fn tape_chaotic_point_last_exponent_matches_the_full_run() {
    let (m, y0) = tape(1e-2, 0.1, 1.0);
    let cfg = RodasConfig::default();
    let full = Settings {
        k: 4,
        transient: 50.0,
        tangent_transient: 5.0,
        t_measure: 20.0,
        n_blocks: 10,
        ..Settings::default()
    };
    let trace = Settings {
        last_from_trace: true,
        ..full.clone()
    };
    let a = spectrum(&m, &cfg, 0.0, y0, &full, None).unwrap();
    let b = spectrum(&m, &cfg, 0.0, y0, &trace, None).unwrap();
    show("four columns", &a);
    show("three columns + trace", &b);
    assert_eq!(b.from_trace, Some(3));
    for j in [0, 2, 3] {
        let tol = 3.0 * a.stderr[j].hypot(b.stderr[j]) + 0.01 * a.exponents[j].abs();
        assert!(
            (a.exponents[j] - b.exponents[j]).abs() <= tol,
            "λ{}: {} ± {} vs {} ± {}",
            j + 1,
            a.exponents[j],
            a.stderr[j],
            b.exponents[j],
            b.stderr[j]
        );
    }
    // The state-only transient is the same integration in all three runs.
    let (transient, alone) = state_steps(&m, &cfg, y0, &full);
    let window = |sp: &Spectrum| (sp.stats.n_accepted - transient) as f64 / alone as f64;
    let (ra, rb) = (window(&a), window(&b));
    eprintln!("steps with tangents / state alone: four columns {ra:.2}, three + trace {rb:.3}");
    assert!(ra > 5.0, "four columns: {ra}× the state's steps");
    assert!(rb < 1.2, "three + trace: {rb}× the state's steps");
}

/// The stiff point (1e-3, 1e-4, 1), where four columns under tangent control take about 300×
/// the state's steps (BENCHMARKS.md section 3): with the trace, at most 1.2× the state's
/// steps over the span with tangents (measured 1.02×), the exponents descending with the
/// trace-derived one last and the most negative (λ4 ≈ −7e6 1/s), and the reported sum equal to
/// the trace mean up to the flow direction's finite-time growth.
#[test]
fn tape_stiff_point_full_spectrum_at_the_cost_of_three_columns() {
    let (m, y0) = tape(1e-3, 1e-4, 1.0);
    let cfg = RodasConfig::default();
    let s = Settings {
        k: 4,
        transient: 20.0,
        tangent_transient: 1.0,
        t_measure: 5.0,
        n_blocks: 10,
        last_from_trace: true,
        ..Settings::default()
    };
    let sp = spectrum(&m, &cfg, 0.0, y0, &s, None).unwrap();
    show("stiff, three columns + trace", &sp);
    assert_eq!(sp.from_trace, Some(3));
    assert!(
        sp.exponents.windows(2).all(|w| w[0] >= w[1]),
        "{:?}",
        sp.exponents
    );
    let sum: f64 = sp.exponents.iter().sum();
    assert!(
        (sum - sp.trace_mean).abs() < 1e-3 * sp.trace_mean.abs(),
        "sum {sum} vs trace mean {}",
        sp.trace_mean
    );
    let (transient, alone) = state_steps(&m, &cfg, y0, &s);
    let ratio = (sp.stats.n_accepted - transient) as f64 / alone as f64;
    eprintln!("steps with tangents / state alone: {ratio:.3}");
    assert!(ratio < 1.2, "{ratio}× the state's steps");
}

/// `last_from_trace` asks for the whole spectrum: with k < N it is refused by name.
#[test]
fn last_from_trace_needs_the_whole_spectrum() {
    let p = Lorenz::CLASSICAL;
    let s = Settings {
        k: 2,
        last_from_trace: true,
        zero: ZeroMode::Measured,
        t_measure: 1.0,
        ..Settings::default()
    };
    match spectrum(&p, &RodasConfig::default(), 0.0, p.initial(), &s, None) {
        Err(LyapunovError::InvalidSettings { field, .. }) => assert_eq!(field, "last_from_trace"),
        other => panic!("{other:?}"),
    }
}
