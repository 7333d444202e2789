//! The multi-start survey and the continuation walk on a flow whose attractors, basins and
//! hysteresis interval are known in closed form: the Bautin normal form of the solver's
//! test-problem catalogue (a stable focus beside a stable cycle, separated by an unstable
//! cycle at `r− = √s−`, `s− = (1 − √(1 + 4μ))/2`; Kuznetsov, Elements of Applied Bifurcation
//! Theory, Sect. 8.3).
//!
//! Each run settles as the classifier's runs do (a transient, then windows of statistics),
//! and its fingerprint is placed by the same [`Survey`] the classifier uses, with the
//! default `attractor_rel` and `attractor_z`.

use peel_solver::problems::Bautin;
use peel_solver::{Rodas, RodasConfig};
use peel_sweep::classify::{Fingerprint, Survey};
use peel_sweep::continuation::{legs, walk, Leg};
use peel_sweep::ClassifierSettings;

const OMEGA: f64 = 2.0;

/// Settle from `y0`: 150 s of transient, then four windows of 10 s of the radius' mean, min
/// and max; a radius below `1e-3` at the end is the focus. The slowest approaches on the
/// grids below: to the focus at μ = −0.025 from a nudge of 2e-4 (decay at |μ|, 5e-6 left
/// after 150 s), away from beside the unstable cycle at μ = −0.16 (rate 2 s− g′(s−) = 0.24
/// 1/s from 0.03 off it: over in about 40 s).
fn settle(p: &Bautin, y0: [f64; 2]) -> (Fingerprint, [f64; 2]) {
    let cfg = RodasConfig::default().with_rtol(1e-9).with_atol(1e-12);
    let mut s = Rodas::new(p, cfg, 0.0, y0).unwrap();
    s.integrate_to(150.0).unwrap();
    let mut windows = vec![];
    for w in 1..=4 {
        let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, 0.0f64, 0.0, 0.0);
        s.set_stop_time(150.0 + 10.0 * w as f64).unwrap();
        loop {
            let out = s.step().unwrap();
            let r = s.y()[0].hypot(s.y()[1]);
            (lo, hi, sum, n) = (lo.min(r), hi.max(r), sum + r, n + 1.0);
            if out == peel_solver::StepOutcome::ReachedStop {
                break;
            }
        }
        windows.push(vec![sum / n, lo, hi]);
    }
    let y = *s.y();
    if y[0].hypot(y[1]) < 1e-3 {
        return (Fingerprint::fixed_point(&[0.0, 0.0], 1e-6), y);
    }
    (Fingerprint::from_windows(&windows, vec![1.0; 3]), y)
}

#[test]
fn both_attractors_are_found_with_the_fractions_of_their_basins() {
    let p = Bautin::new(-0.16, OMEGA);
    let (r_lo, r_hi) = p.cycle_radii();
    let (r_lo, r_hi) = (r_lo.unwrap(), r_hi.unwrap());
    assert!((r_lo - 0.2f64.sqrt()).abs() < 1e-15);
    // Starts at radii R (i + 1/2)/N, at golden-angle directions: those inside r− belong to
    // the focus, so its predicted fraction is #{i : R (i + 1/2)/N < r−} / N.
    let (n, big_r) = (40usize, 1.2);
    let radii: Vec<f64> = (0..n)
        .map(|i| big_r * (i as f64 + 0.5) / n as f64)
        .collect();
    let predicted_focus = radii.iter().filter(|&&r| r < r_lo).count();
    assert_eq!(predicted_focus, 15);
    let d = ClassifierSettings::default();
    let mut survey = Survey::new(d.attractor_rel, d.attractor_z);
    for (i, r) in radii.iter().enumerate() {
        let a = i as f64 * 2.399_963_229_728_653;
        let (fp, _) = settle(&p, [r * a.cos(), r * a.sin()]);
        survey.place(fp, i);
    }
    assert_eq!(survey.len(), 2, "the focus and the outer cycle");
    let focus = (0..2).find(|&i| survey.fingerprint(i).fixed_point).unwrap();
    let cycle = 1 - focus;
    assert_eq!(survey.starts(focus).len(), predicted_focus);
    assert!(survey.starts(focus).iter().all(|&i| radii[i] < r_lo));
    assert!((survey.fractions()[cycle] - 25.0 / 40.0).abs() < 1e-12);
    // The cycle's fingerprint is its radius, r+ = √s+.
    let f = survey.fingerprint(cycle);
    assert!(
        (f.values[0] - r_hi).abs() < 1e-6,
        "{} vs {r_hi}",
        f.values[0]
    );
}

#[test]
fn continuation_up_and_down_shows_the_hysteresis_interval() {
    // μ on a grid offset from both ends of the bistable interval [−1/4, 0].
    let mus: Vec<f64> = (0..20).map(|i| -0.475 + 0.05 * i as f64).collect();
    let mut at_focus = vec![];
    // Each leg starts beside the focus; every step is seeded from the previous end state,
    // nudged by 1e-4 so that the origin's loss of stability shows (the tape's fixed point
    // moves with the parameters and needs no nudge).
    for leg in legs(&mus, true) {
        walk(&leg, 0, Some([1e-4, 0.0]), |st, seed| {
            let y = seed.copied().unwrap();
            let (fp, end) = settle(&Bautin::new(st.value, OMEGA), [y[0] + 1e-4, y[1]]);
            at_focus.push((st.leg, st.value, fp.fixed_point));
            Ok::<_, ()>(end)
        })
        .unwrap();
    }
    let (lo, hi) = Bautin::BISTABLE;
    for &(leg, mu, focus) in &at_focus {
        // Up from the focus: the focus while it is stable (μ < 0). Down from the cycle: the
        // cycle while it exists (μ > −1/4).
        let expect_focus = match leg {
            Leg::Up => mu < hi,
            Leg::Down => mu < lo,
        };
        assert_eq!(focus, expect_focus, "{leg:?} at μ = {mu}");
    }
    let differ: Vec<f64> = mus
        .iter()
        .copied()
        .filter(|&m| {
            let on = |l| at_focus.iter().find(|a| a.0 == l && a.1 == m).unwrap().2;
            on(Leg::Up) != on(Leg::Down)
        })
        .collect();
    // The legs differ exactly at the grid values inside (−1/4, 0): −0.225 … −0.025.
    assert_eq!(differ.len(), 5);
    assert!(differ.iter().all(|&m| m > lo && m < hi));
}
