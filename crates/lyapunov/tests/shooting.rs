//! Newton shooting of periodic orbits ([`peel_lyapunov::shoot`]) against published values
//! and invariants.

use peel_lyapunov::{shoot, CoordinateSection, ShootingSettings};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::problems::VanDerPolMu;
use peel_solver::{Rodas, RodasConfig, StepOutcome};

fn cfg(rtol: f64) -> RodasConfig {
    RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_tangent_tol(rtol, rtol * 1e-2)
}

/// The first `n` upward crossings of `x = 0` from `y0` after `t0`, with the times between
/// them.
fn crossings(p: &VanDerPolMu, y0: [f64; 2], t0: f64, n: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut s = Rodas::new(p, cfg(1e-6), 0.0, y0).unwrap();
    s.set_stop_time(t0 + 10.0 * n as f64 + 20.0).unwrap();
    let mut ev = EventDetector::new(|y: &[f64; 2]| y[0], Direction::Rising);
    ev.prime(&s);
    let mut found = vec![];
    while found.len() < n + 1 {
        let out = s.step().unwrap();
        if let Some(c) = ev.check(&s) {
            if c.t > t0 {
                found.push(c);
            }
        }
        assert_ne!(out, StepOutcome::ReachedStop);
    }
    let d = found.windows(2).map(|w| w[1].t - w[0].t).collect();
    (found[..n].iter().map(|c| c.y).collect(), d)
}

const SECTION: CoordinateSection = CoordinateSection {
    index: 0,
    value: 0.0,
    direction: Direction::Rising,
};

/// The period of the μ = 1 cycle, T = 6.663 286 859 323 130 (Amore, Boyd & Fernández,
/// J. Math. Phys. 59 (2018) 012702, and Amore, arXiv 2111.12198, to many more digits), to
/// 1e-10 from a seed 0.3 off the cycle after the first crossing; the residual falls
/// quadratically (each iterate's at most a few times the square of the one before, in the
/// residual's units, until the floor); the non-trivial multiplier equals Abel's identity
/// `exp ∫ μ(1 − x²) dt` over the period, and the trivial one is 1 to the tangent tolerance.
#[test]
fn van_der_pol_period_and_multiplier() {
    let p = VanDerPolMu::default();
    let (seeds, d) = crossings(&p, [0.0, 0.3], 0.0, 1);
    let c = shoot(
        &p,
        &cfg(1e-12),
        &SECTION,
        &seeds,
        &d,
        &[1.0, 1.0],
        &ShootingSettings::default(),
    )
    .unwrap();
    assert!(c.converged, "{:?}", c.residuals);
    assert_eq!(c.crossings, 1);
    assert!(
        (c.period - 6.663_286_859_323_13).abs() < 1e-10,
        "T = {:.15}",
        c.period
    );
    // The amplitude, the largest x on the cycle (where y = x' falls through 0), is
    // 2.008 619 860 874 843 (same sources).
    let mut r = Rodas::new(&p, cfg(1e-12), 0.0, c.points[0]).unwrap();
    r.set_stop_time(c.period).unwrap();
    let mut top = EventDetector::new(|y: &[f64; 2]| y[1], Direction::Falling);
    top.prime(&r);
    let amplitude = loop {
        r.step().unwrap();
        if let Some(t) = top.check(&r) {
            break t.y[0];
        }
    };
    assert!(
        (amplitude - 2.008_619_860_874_843).abs() < 1e-9,
        "A = {amplitude:.15}"
    );
    assert!(
        c.residuals[0] > 1e-2,
        "the seed is off the cycle: {:?}",
        c.residuals
    );
    for w in c.residuals.windows(2) {
        if w[0] > 1e-6 {
            assert!(w[1] < 10.0 * w[0] * w[0].max(1e-3), "{:?}", c.residuals);
        }
    }
    assert_eq!(c.multipliers.len(), 1);
    let (mu, im) = c.multipliers[0];
    assert_eq!(im, 0.0);
    let abel = (c.floquet.liouville.trace_mean * c.period).exp();
    assert!((mu / abel - 1.0).abs() < 1e-7, "μ = {mu:e}, Abel {abel:e}");
    assert!(
        c.floquet.floquet_error < 1e-8,
        "{}",
        c.floquet.floquet_error
    );
    assert!(c.is_stable(c.floquet.floquet_error));
    // The exponents: the exact zero, then Abel's ln μ / T = mean trace of J.
    let ex = c.exponents();
    assert_eq!(ex[0], (0.0, true));
    let tr = c.floquet.liouville.trace_mean;
    assert!(
        ex[1].1 && (ex[1].0 / tr - 1.0).abs() < 1e-7,
        "{ex:?} vs {tr}"
    );
}

/// Multiple shooting over three consecutive crossings (three segments, one period each)
/// finds the same cycle, reports its least period (one crossing) and the same period and
/// multiplier as single shooting.
#[test]
fn multiple_shooting_finds_the_least_period() {
    let p = VanDerPolMu::default();
    let (one, d1) = crossings(&p, [0.0, 0.3], 0.0, 1);
    let (three, d3) = crossings(&p, [0.0, 0.3], 0.0, 3);
    let s = ShootingSettings::default();
    let a = shoot(&p, &cfg(1e-12), &SECTION, &one, &d1, &[1.0, 1.0], &s).unwrap();
    let b = shoot(&p, &cfg(1e-12), &SECTION, &three, &d3, &[1.0, 1.0], &s).unwrap();
    assert!(b.converged, "{:?}", b.residuals);
    assert_eq!(b.crossings, 1);
    assert!(
        (a.period - b.period).abs() < 1e-10,
        "{} {}",
        a.period,
        b.period
    );
    let (ma, mb) = (a.multipliers[0].0, b.multipliers[0].0);
    assert!((ma / mb - 1.0).abs() < 1e-7, "{ma:e} {mb:e}");
}

/// The tape's long cycle at (I, m, V) = (1e-2, 1e-4, 4): 34 crossings of `v = V` per
/// 0.234 s (a burst of slips on one swing of the roll), multiple shooting across all 34. The
/// golden cycle (`data/tape-cycle-1e-2-1e-4-4.json`, written by the `shoot_tape` example
/// with the command in its `source` field's terms: `cargo run --release -p peel-lyapunov
/// --example shoot_tape -- 1e-2 1e-4 4 400 40 <file>`, Rodas4 at rtol 1e-9) is perturbed by
/// 1e-4 of each coordinate's scale; Newton's method must come back to it at the same
/// tolerance: the same 34 crossings, the period to 1e-6 relative, the leading multiplier to
/// 1e-3, the residual falling below 1e-6 (scaled).
#[test]
fn multiple_shooting_recovers_the_tapes_long_cycle() {
    use peel_model::{Params, TapeModel};
    #[derive(serde::Deserialize)]
    struct Golden {
        scale: [f64; 4],
        points: Vec<[f64; 4]>,
        durations: Vec<f64>,
        period: f64,
        crossings: usize,
        multipliers: Vec<(f64, f64)>,
    }
    let text = include_str!("data/tape-cycle-1e-2-1e-4-4.json");
    let g: Golden = serde_json::from_str(text).unwrap();
    assert_eq!((g.crossings, g.points.len()), (34, 34));
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).unwrap()).unwrap();
    let seeds: Vec<[f64; 4]> = g
        .points
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            [
                p[0] + sign * 1e-4 * g.scale[0],
                p[1] - sign * 1e-4 * g.scale[1],
                p[2] + sign * 1e-4 * g.scale[2],
                p[3],
            ]
        })
        .collect();
    let section = CoordinateSection {
        index: 3,
        value: 4.0,
        direction: Direction::Rising,
    };
    let s = ShootingSettings {
        tol: 1e-6,
        ..ShootingSettings::default()
    };
    let c = shoot(
        &model,
        &cfg(1e-9),
        &section,
        &seeds,
        &g.durations,
        &g.scale,
        &s,
    )
    .unwrap();
    assert!(c.converged, "{:?}", c.residuals);
    assert!(
        c.residuals[0] > 1e-5,
        "the seed is off the cycle: {:?}",
        c.residuals
    );
    assert_eq!(c.crossings, 34);
    assert!(
        (c.period / g.period - 1.0).abs() < 1e-6,
        "T = {} vs {}",
        c.period,
        g.period
    );
    let lead = |m: &[(f64, f64)]| m[0].0.hypot(m[0].1);
    assert!(
        (c.leading_modulus() - lead(&g.multipliers)).abs() < 1e-3,
        "{:?} vs {:?}",
        c.multipliers,
        g.multipliers
    );
    assert!(c.is_stable(1e-3));
}

/// Interior nodes (forced into every segment, one wherever `∫ max(0, Re λ) dt` reaches 0.2,
/// in the unstable part of the cycle, |x| < 1) change the unknowns but not the cycle: the
/// same period to 1e-10 (Amore, Boyd & Fernández, as above), the same multiplier, a
/// converged residual.
#[test]
fn interior_nodes_give_the_same_cycle() {
    let p = VanDerPolMu::default();
    let (seeds, d) = crossings(&p, [0.0, 0.3], 0.0, 1);
    let settings = ShootingSettings {
        max_growth: 0.2,
        split_mismatch: Some(0.0),
        ..ShootingSettings::default()
    };
    let c = shoot(
        &p,
        &cfg(1e-12),
        &SECTION,
        &seeds,
        &d,
        &[1.0, 1.0],
        &settings,
    )
    .unwrap();
    let plain = shoot(
        &p,
        &cfg(1e-12),
        &SECTION,
        &seeds,
        &d,
        &[1.0, 1.0],
        &ShootingSettings::default(),
    )
    .unwrap();
    println!("nodes {}, residuals {:?}", c.interior_nodes, c.residuals);
    assert!(c.interior_nodes >= 3, "{}", c.interior_nodes);
    assert_eq!(plain.interior_nodes, 0);
    assert!(c.converged, "{:?}", c.residuals);
    assert_eq!((c.crossings, c.points.len(), c.durations.len()), (1, 1, 1));
    assert!(
        (c.period - 6.663_286_859_323_13).abs() < 1e-10,
        "T = {:.15}",
        c.period
    );
    assert!((c.durations[0] - c.period).abs() < 1e-12);
    let (mu, _) = c.multipliers[0];
    assert!((mu / plain.multipliers[0].0 - 1.0).abs() < 1e-7, "{mu:e}");
}
