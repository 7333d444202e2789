//! Finite-difference helpers shared by the integration tests (included with `mod common;`).
#![allow(dead_code)]

/// Fourth-order central difference of `g` at `x` with step `h`: truncation O(h⁴), so a step
/// of ~1e-3 of the variable's scale keeps both truncation and rounding near 1e-12 relative.
pub fn fd4<const M: usize>(g: impl Fn(f64) -> [f64; M], x: f64, h: f64) -> [f64; M] {
    let (p1, m1, p2, m2) = (g(x + h), g(x - h), g(x + 2.0 * h), g(x - 2.0 * h));
    std::array::from_fn(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h))
}

/// A typical magnitude of each state component, for steps and tolerances: the step in `v`
/// must stay relative (the domain ends at 0), the others have a natural floor.
pub fn typical(y: &[f64; 4]) -> [f64; 4] {
    [
        y[0].abs().max(0.1),
        y[1].abs().max(1.0),
        y[2].abs().max(0.01),
        y[3].abs(),
    ]
}

pub const REL_STEP: f64 = 1e-3;

pub fn log_uniform(lo: f64, hi: f64, t: f64) -> f64 {
    (lo.ln() + t * (hi.ln() - lo.ln())).exp()
}
