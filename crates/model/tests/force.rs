//! The peel force's shape: extrema at V = 1 and the window of V where the fixed point is on
//! the falling branch.

use peel_model::{peel_force, peel_force_dv, unstable_window, PeelForce};

/// A root of `g` in `[a, b]` by bisection (g changes sign there), to machine precision.
fn root(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    assert!(ga * g(b) < 0.0, "no sign change in [{a}, {b}]");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (g(m) < 0.0) == (ga < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn extrema_at_v_equal_one() {
    // Eq. (9) at V = 1, the folds of the paper's Fig. 1(b): local maximum 280.8 N at
    // v = 0.673, local minimum 198.3 N at v = 8.24. Quoted to 4 and 3 figures; checked to
    // that precision.
    let force = PeelForce::new(1.0).unwrap();
    let slope = |v: f64| force.dv(v).unwrap();
    let v_max = root(slope, 0.1, 3.0);
    let v_min = root(slope, 3.0, 20.0);
    let (f_max, f_min) = (force.value(v_max).unwrap(), force.value(v_min).unwrap());
    assert!(force.dv2(v_max).unwrap() < 0.0 && force.dv2(v_min).unwrap() > 0.0);
    assert!((v_max - 0.673).abs() < 5e-4, "v_max = {v_max}");
    assert!((f_max - 280.8).abs() < 0.05, "f_max = {f_max}");
    assert!((v_min - 8.24).abs() < 5e-3, "v_min = {v_min}");
    assert!((f_min - 198.3).abs() < 0.05, "f_min = {f_min}");
    println!("V = 1: max f({v_max:.6}) = {f_max:.4} N, min f({v_min:.6}) = {f_min:.4} N");
}

#[test]
fn slope_blows_up_at_small_v() {
    // Eq. (9): df/dv -> +infinity as v -> 0+ (the v^0.16 term's 27.36 v^-0.84 dominates).
    assert!(peel_force_dv(1e-8, 1.0).unwrap() > 1e7);
}

#[test]
fn falling_branch_disappears_near_5_57() {
    // The falling branch of Eq. (9) shrinks as V grows and is gone just above V = 5.
    // Computed here (and by an independent scan): the minimum over v of ∂f/∂v crosses 0 at
    // V ≈ 5.571; the unstable window ends earlier (4.982)
    // because it asks for the slope at v = V, which leaves the shrinking branch before it
    // vanishes.
    let has_falling_branch =
        |vv: f64| (1..4000).any(|i| peel_force_dv(0.01 * f64::from(i), vv).unwrap() < 0.0);
    assert!(has_falling_branch(1.0) && has_falling_branch(5.3) && has_falling_branch(5.55));
    assert!(!has_falling_branch(5.6) && !has_falling_branch(6.0));
}

#[test]
fn unstable_window_is_0_579_to_4_982() {
    // The fixed point is unstable where ∂f/∂v(V, V) < 0 (the paper's Hopf condition):
    // 0.579 < V < 4.982 to 3 figures (docs/commands.md: 0.5789 < V < 4.9817).
    let (lo, hi) = unstable_window();
    println!("unstable window: ({lo:.12}, {hi:.12})");
    assert!((lo - 0.579).abs() < 5e-4, "lo = {lo}");
    assert!((hi - 4.982).abs() < 5e-4, "hi = {hi}");
    // The ends are roots of ∂f/∂v(V, V) to the bisection tolerance.
    for end in [lo, hi] {
        let below = peel_force_dv(end - 1e-9, end - 1e-9).unwrap();
        let above = peel_force_dv(end + 1e-9, end + 1e-9).unwrap();
        assert!(below * above < 0.0);
    }
    assert!(peel_force_dv(1.0, 1.0).unwrap() < 0.0);
    assert!(peel_force(1.0, 1.0).unwrap() > 0.0);
}
