//! The 0–1 test for chaos (Gottwald & Melbourne, Proc. R. Soc. A 460, 603 (2004); the
//! correlation method of Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8, 129 (2009)).
//!
//! From a scalar observable `φ(j)`, `j = 1..N` (here: a coordinate of successive Poincaré
//! section points, a map, not an over-sampled flow), and a frequency `c ∈ (0, π)`:
//!
//! ```text
//! p_c(n) + i q_c(n) = Σ_{j≤n} φ(j) e^{i j c}                          (translation variables)
//! M_c(n) = 1/(N − n_cut) Σ_{j=1}^{N−n_cut} |z(j+n) − z(j)|²,  n ≤ n_cut = N/10
//! D_c(n) = M_c(n) − (E φ)² (1 − cos nc)/(1 − cos c)                   (modified MSD, Eq. 3.4)
//! K_c    = corr(ξ, Δ),  ξ = (1 … n_cut), Δ = (D_c(1) … D_c(n_cut))  (correlation method)
//! K      = median over c of K_c
//! ```
//!
//! `K ≈ 1` means the translation variables diffuse (chaotic dynamics), `K ≈ 0` that they stay
//! bounded (periodic or quasi-periodic). The median over many `c` removes the isolated
//! resonances where a regular signal gives `K_c ≈ 1`. `c` is drawn from `(π/5, 4π/5)`, as the
//! 2009 paper recommends, by a fixed low-discrepancy sequence, so the result is deterministic.
//!
//! `M_c` is evaluated by one FFT cross-correlation per `c` (`O(N log N)`, not `O(N n_cut)`):
//! `|z(j+n) − z(j)|² = |z(j+n)|² + |z(j)|² − 2 Re z(j+n) z̄(j)`.
//!
//! The test sees growth of `M_c(n)` over lags `n ≤ n_cut` only. A periodic series whose
//! period `P` is longer than that window has not repeated within it, and its translation
//! variables drift across the window like a random walk: `K ≈ 1` with a small spread, exactly
//! as for chaos (a series of `N = 30 000` points repeating every `P ≥ 3 000` gives
//! `K > 0.98`; `P ≤ 200` gives `K < 0.02`: the tests below). So the test also looks for a
//! repeat of the series itself ([`ZeroOne::period`]), and a `K` near 1 beside one says only
//! that the period is beyond the window, not that the dynamics are chaotic. The test needs
//! `N ≫ 10 P` (Gottwald & Melbourne 2009, Sect. 5, on the length a periodic signal needs).

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The outcome of the test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ZeroOne {
    /// Median of `K_c` over the frequencies.
    pub k: f64,
    /// Interquartile range of `K_c`: a spread near 1 means the test did not settle.
    pub k_iqr: f64,
    /// Series length used.
    pub n: usize,
    /// Frequencies tried.
    pub n_c: usize,
    /// The smallest lag `P ≤ N/2` at which the series' last half repeats itself within the
    /// tolerance, if any ([`repeat_period`]): the series is periodic, whatever `K` says.
    /// Absent when there is none, so records written before the search existed read back
    /// and flatten as they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<usize>,
}

/// Run the test on `phi` with `n_c` frequencies, and look for a repeat of `phi` within
/// `repeat_tol` (relative to its largest magnitude). `None` for fewer than 100 values or a
/// constant series (no dynamics to test).
pub fn zero_one_test(phi: &[f64], n_c: usize, repeat_tol: f64) -> Option<ZeroOne> {
    let n = phi.len();
    if n < 100 || n_c == 0 {
        return None;
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let var = phi.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    if !var.is_finite() || var <= 1e-300 * (1.0 + mean * mean) {
        return None;
    }
    let n_cut = n / 10;
    let len = n - n_cut;
    let fft_len = (n + len).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(fft_len);
    let inv = planner.plan_fft_inverse(fft_len);
    let mut a = vec![Complex64::new(0.0, 0.0); fft_len];
    let mut b = vec![Complex64::new(0.0, 0.0); fft_len];
    let mut scratch = vec![
        Complex64::new(0.0, 0.0);
        fwd.get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len())
    ];
    let mut z = vec![Complex64::new(0.0, 0.0); n];
    let mut prefix = vec![0.0; n + 1];
    let mut ks = Vec::with_capacity(n_c);
    let golden = 0.618_033_988_749_894_8;
    for i in 0..n_c {
        let c = std::f64::consts::PI * (0.2 + 0.6 * ((i as f64 + 0.5) * golden).fract());
        translation(phi, c, &mut z);
        let d = modified_msd(
            &z,
            c,
            mean,
            n_cut,
            &mut a,
            &mut b,
            &mut scratch,
            &mut prefix,
            &*fwd,
            &*inv,
        );
        ks.push(correlation_with_index(&d));
    }
    ks.sort_by(f64::total_cmp);
    let q = |p: f64| ks[((ks.len() - 1) as f64 * p).round() as usize];
    Some(ZeroOne {
        k: median(&ks),
        k_iqr: q(0.75) - q(0.25),
        n,
        n_c,
        period: repeat_period(phi, repeat_tol),
    })
}

/// The smallest `P ≤ N/2` with `|φ(j) − φ(j−P)| ≤ tol · max|φ|` for every `j` of the last
/// half of the series (so at least one whole period is confirmed), if any. Each lag is
/// refuted at its first mismatch, from the newest point back, so a chaotic series costs
/// `O(N)` in all.
pub fn repeat_period(phi: &[f64], tol: f64) -> Option<usize> {
    let n = phi.len();
    let scale = phi.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let eps = tol * scale;
    if eps.is_nan() || eps <= 0.0 {
        return None;
    }
    (1..=n / 2).find(|&p| (n / 2..n).rev().all(|j| (phi[j] - phi[j - p]).abs() <= eps))
}

fn median(sorted: &[f64]) -> f64 {
    let m = sorted.len();
    if m % 2 == 1 {
        sorted[m / 2]
    } else {
        0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
    }
}

/// `z(j) = Σ_{i≤j} φ(i) e^{i i c}` (0-based `j` stands for the paper's `j + 1`).
fn translation(phi: &[f64], c: f64, z: &mut [Complex64]) {
    let step = Complex64::from_polar(1.0, c);
    let mut rot = step;
    let mut acc = Complex64::new(0.0, 0.0);
    for (j, &x) in phi.iter().enumerate() {
        acc += rot * x;
        z[j] = acc;
        rot *= step;
        // Re-normalise the rotation now and then so rounding does not make it drift.
        if j % 1024 == 1023 {
            rot /= rot.norm();
        }
    }
}

/// `D_c(n)` for `n = 1 … n_cut` (Gottwald & Melbourne 2009, Eq. 3.4).
#[allow(clippy::too_many_arguments)]
fn modified_msd(
    z: &[Complex64],
    c: f64,
    mean: f64,
    n_cut: usize,
    a: &mut [Complex64],
    b: &mut [Complex64],
    scratch: &mut [Complex64],
    prefix: &mut [f64],
    fwd: &dyn rustfft::Fft<f64>,
    inv: &dyn rustfft::Fft<f64>,
) -> Vec<f64> {
    let n = z.len();
    let len = n - n_cut;
    let zero = Complex64::new(0.0, 0.0);
    a.fill(zero);
    b.fill(zero);
    a[..n].copy_from_slice(z);
    b[..len].copy_from_slice(&z[..len]);
    fwd.process_with_scratch(a, scratch);
    fwd.process_with_scratch(b, scratch);
    for (x, y) in a.iter_mut().zip(b.iter()) {
        *x *= y.conj();
    }
    inv.process_with_scratch(a, scratch);
    let scale = 1.0 / a.len() as f64;
    prefix[0] = 0.0;
    for j in 0..n {
        prefix[j + 1] = prefix[j] + z[j].norm_sqr();
    }
    let s_low = prefix[len];
    let osc0 = mean * mean / (1.0 - c.cos());
    (1..=n_cut)
        .map(|k| {
            let s_high = prefix[k + len] - prefix[k];
            let cross = a[k].re * scale;
            let m = (s_high + s_low - 2.0 * cross) / len as f64;
            m - osc0 * (1.0 - (k as f64 * c).cos())
        })
        .collect()
}

/// Pearson correlation of `d` with `1, 2, …, len`.
fn correlation_with_index(d: &[f64]) -> f64 {
    let m = d.len() as f64;
    let xm = (m + 1.0) / 2.0;
    let dm = d.iter().sum::<f64>() / m;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, &y) in d.iter().enumerate() {
        let x = i as f64 + 1.0 - xm;
        let yy = y - dm;
        sxy += x * yy;
        sxx += x * x;
        syy += yy * yy;
    }
    if syy <= 0.0 {
        return 0.0;
    }
    sxy / (sxx * syy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn logistic(r: f64, n: usize) -> Vec<f64> {
        let mut x = 0.3;
        for _ in 0..10_000 {
            x = r * x * (1.0 - x);
        }
        (0..n)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .collect()
    }

    /// Gottwald & Melbourne (2009), Sect. 4: the logistic map is chaotic at r = 3.97
    /// (K close to 1) and has an attracting period-8 orbit at r = 3.55 and period 3 at 3.83.
    #[test]
    fn logistic_map_chaotic_and_periodic() {
        let k = zero_one_test(&logistic(3.97, 5000), 100, 1e-5).unwrap();
        assert!(k.k > 0.95, "r = 3.97: K = {}", k.k);
        for r in [3.55, 3.83, 3.5] {
            let k = zero_one_test(&logistic(r, 5000), 100, 1e-5).unwrap();
            assert!(k.k < 0.05, "r = {r}: K = {}", k.k);
        }
    }

    /// Two incommensurate frequencies: quasi-periodic, regular: K near 0.
    #[test]
    fn quasi_periodic_signal_is_regular() {
        let w1 = 2.0 * std::f64::consts::PI * 0.1 * (5f64.sqrt() - 1.0) / 2.0;
        let w2 = 2.0 * std::f64::consts::PI * 0.1 * 2f64.sqrt();
        let phi: Vec<f64> = (0..5000)
            .map(|j| (w1 * j as f64).cos() + 0.5 * (w2 * j as f64).sin())
            .collect();
        let k = zero_one_test(&phi, 100, 1e-5).unwrap();
        assert!(k.k < 0.1, "K = {}", k.k);
    }

    #[test]
    fn fft_msd_equals_direct_sum() {
        let phi = logistic(3.9, 600);
        let n = phi.len();
        let n_cut = n / 10;
        let c = 1.3;
        let mut z = vec![Complex64::new(0.0, 0.0); n];
        translation(&phi, c, &mut z);
        let mean = phi.iter().sum::<f64>() / n as f64;
        let fft_len = (n + n - n_cut).next_power_of_two();
        let mut planner = FftPlanner::<f64>::new();
        let (f, i) = (
            planner.plan_fft_forward(fft_len),
            planner.plan_fft_inverse(fft_len),
        );
        let zero = Complex64::new(0.0, 0.0);
        let (mut a, mut b) = (vec![zero; fft_len], vec![zero; fft_len]);
        let mut s = vec![zero; f.get_inplace_scratch_len().max(i.get_inplace_scratch_len())];
        let mut pre = vec![0.0; n + 1];
        let d = modified_msd(
            &z, c, mean, n_cut, &mut a, &mut b, &mut s, &mut pre, &*f, &*i,
        );
        for k in [1usize, 7, n_cut] {
            let m: f64 = (0..n - n_cut)
                .map(|j| (z[j + k] - z[j]).norm_sqr())
                .sum::<f64>()
                / (n - n_cut) as f64;
            let want = m - mean * mean * (1.0 - (k as f64 * c).cos()) / (1.0 - c.cos());
            assert!(
                (d[k - 1] - want).abs() <= 1e-9 * want.abs().max(1.0),
                "n = {k}: {} vs {want}",
                d[k - 1]
            );
        }
    }

    #[test]
    fn short_or_constant_series_give_none() {
        assert!(zero_one_test(&[1.0; 50], 10, 1e-5).is_none());
        assert!(zero_one_test(&[2.5; 500], 10, 1e-5).is_none());
    }

    /// A cycle of random values (mean 300, spread 1, like the tape's section force): with
    /// `N = 30 000` points, `K` is near 0 for `P ≤ 200` and near 1 with a small spread for
    /// `P ≥ 3 000 = n_cut`, where the test cannot see the repeat; the repeat itself is found
    /// at every `P ≤ N/2`, and none in a chaotic series.
    #[test]
    fn a_period_beyond_the_window_looks_chaotic_and_its_repeat_is_found() {
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for (p, k_lo, k_hi) in [(49, -1.0, 0.02), (200, -1.0, 0.05), (3000, 0.95, 1.0)] {
            let cycle: Vec<f64> = (0..p).map(|_| 300.0 + next()).collect();
            let phi: Vec<f64> = (0..30_000).map(|j| cycle[j % p]).collect();
            let z = zero_one_test(&phi, 100, 1e-5).unwrap();
            assert!(z.k >= k_lo && z.k <= k_hi, "P = {p}: K = {}", z.k);
            assert_eq!(z.period, Some(p), "P = {p}");
        }
        let chaos = zero_one_test(&logistic(3.97, 30_000), 100, 1e-5).unwrap();
        assert_eq!(chaos.period, None);
        // A near repeat (one value off by 10 tolerances) is no repeat.
        let mut phi: Vec<f64> = (0..1000).map(|j| (j % 7) as f64).collect();
        phi[900] += 6.0 * 1e-4;
        assert_eq!(repeat_period(&phi, 1e-5), None);
        phi[900] -= 6.0 * 1e-4;
        assert_eq!(repeat_period(&phi, 1e-5), Some(7));
    }
}
