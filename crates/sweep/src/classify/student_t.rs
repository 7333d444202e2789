//! Student's t distribution: the two-sided critical value `t_{1−α/2, ν}` used to turn a
//! batch-means standard error into a confidence bound with `ν = batches − 1` degrees of
//! freedom (a normal quantile would be too small for a handful of batches).
//!
//! `P(T ≤ t) = 1 − I_{ν/(ν+t²)}(ν/2, 1/2) / 2` for `t ≥ 0`, with `I_x(a, b)` the regularized
//! incomplete beta function, evaluated by its continued fraction (modified Lentz; Press et
//! al., *Numerical Recipes*, 3rd ed., Sect. 6.4). The quantile is found by bisection, which is
//! plenty for a value computed once per decision.

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, n = 9; relative error below 1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1−x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the incomplete beta function (Numerical Recipes `betacf`).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularized incomplete beta function `I_x(a, b)`.
fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    // The continued fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise.
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// `P(|T| > t)` for Student's t with `nu` degrees of freedom, `t ≥ 0`.
pub fn two_sided_p(t: f64, nu: f64) -> f64 {
    inc_beta(0.5 * nu, 0.5, nu / (nu + t * t))
}

/// The two-sided critical value: the `t` with `P(|T| > t) = alpha`.
pub fn critical_value(alpha: f64, nu: f64) -> f64 {
    assert!(
        alpha > 0.0 && alpha < 1.0 && nu >= 1.0,
        "alpha {alpha}, nu {nu}"
    );
    let (mut lo, mut hi) = (0.0, 1.0);
    while two_sided_p(hi, nu) > alpha {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if two_sided_p(mid, nu) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values: the t table of Abramowitz & Stegun, Table 26.10, and the normal
    /// limit (`ν → ∞`: z_{0.9987} = 3.0 for the two-sided α = 0.0027).
    #[test]
    fn critical_values_match_the_table() {
        for (alpha, nu, want) in [
            (0.05, 1.0, 12.706),
            (0.05, 9.0, 2.262),
            (0.01, 4.0, 4.604),
            (0.01, 9.0, 3.250),
            (0.001, 19.0, 3.883),
            (0.10, 30.0, 1.697),
        ] {
            let t = critical_value(alpha, nu);
            assert!(
                (t - want).abs() < 1.5e-3,
                "α {alpha}, ν {nu}: {t} vs {want}"
            );
        }
        let z = critical_value(0.0026998, 1e7);
        assert!((z - 3.0).abs() < 1e-3, "{z}");
    }

    #[test]
    fn ln_gamma_of_integers_and_halves() {
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(0.25) - 3.625_609_908_221_908_f64.ln()).abs() < 1e-12);
    }
}
