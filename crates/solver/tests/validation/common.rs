//! What the validation tests share: error measures and a plain integration.

use peel_solver::{Problem, Rodas, RodasConfig, Stats};

/// Relative error `|a - b| / |b|`, per component.
pub fn rel_err<const N: usize>(y: &[f64; N], reference: &[f64; N]) -> [f64; N] {
    let mut e = [0.0; N];
    for i in 0..N {
        e[i] = (y[i] - reference[i]).abs() / reference[i].abs();
    }
    e
}

/// `[1.23e-7, …]`.
pub fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", parts.join(", "))
}

pub fn max_of(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(*x))
}

/// Significant correct digits, the Test Set's measure: `min_i -log10(|y_i - ref_i| / |ref_i|)`.
pub fn scd<const N: usize>(y: &[f64; N], reference: &[f64; N]) -> f64 {
    -max_of(&rel_err(y, reference)).log10()
}

/// Integrate `p` from `(0, y0)` to `t_end` with `cfg`; the end state and the work counters.
pub fn solve<P: Problem<N>, const N: usize>(
    p: &P,
    cfg: RodasConfig,
    y0: [f64; N],
    t_end: f64,
) -> ([f64; N], Stats) {
    let mut s = Rodas::new(p, cfg, 0.0, y0).expect("setup");
    let y = s.integrate_to(t_end).expect("integration");
    assert_eq!(s.t(), t_end, "integrate_to must stop exactly on t_end");
    (y, *s.stats())
}

/// Least-squares slope of `log10(b)` against `log10(a)`.
pub fn log_log_slope(a: &[f64], b: &[f64]) -> f64 {
    let x: Vec<f64> = a.iter().map(|v| v.log10()).collect();
    let y: Vec<f64> = b.iter().map(|v| v.log10()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// The derivative of the flow `∂φ_t(y0)/∂y0` by central differences (`δ`) of two state
/// integrations with `cfg` per column, and its largest deviation from `tangents` (columns)
/// with the largest entry: `(max |Y − dφ/dy0|, max |dφ/dy0|)`.
pub fn against_flow_derivative<P: Problem<N>, const N: usize>(
    p: &P,
    cfg: impl Fn() -> RodasConfig,
    y0: [f64; N],
    t_end: f64,
    delta: f64,
    tangents: &[[f64; N]],
) -> (f64, f64) {
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    for j in 0..N {
        let (mut yp, mut ym) = (y0, y0);
        yp[j] += delta;
        ym[j] -= delta;
        let (fp, _) = solve(p, cfg(), yp, t_end);
        let (fm, _) = solve(p, cfg(), ym, t_end);
        for i in 0..N {
            let fd = (fp[i] - fm[i]) / (2.0 * delta);
            worst = worst.max((tangents[j][i] - fd).abs());
            scale = scale.max(fd.abs());
        }
    }
    (worst, scale)
}
