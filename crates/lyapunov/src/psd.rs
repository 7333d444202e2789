//! Power spectrum of a uniformly sampled signal by Welch's method (Welch, IEEE Trans. Audio
//! Electroacoust. 15, 70 (1967)): Hann-windowed segments of `L` samples overlapping by half,
//! periodograms averaged. Streaming: samples are pushed one at a time and memory stays at a
//! few segments, however long the run.
//!
//! The summary the classifier uses is the **broadband fraction**
//!
//! ```text
//! B = 1 − (power in the strongest ⌈q · L/2⌉ bins) / (total power),   DC bin excluded
//! ```
//!
//! A periodic or quasi-periodic signal has a line spectrum: with the Hann window each line
//! spreads over about four bins, so a few percent of the bins hold nearly all the power and
//! `B` is small (how small depends on how many harmonics carry power: a stick-slip cycle's
//! sharp slips have dozens). A chaotic signal has a continuous part that spreads its power
//! over all bins, and `B` stays of order 0.1 or more. Measured with `q = 0.02` and segments of
//! 4096 samples, ~16 per slip: the tape's cycles 1e-5 (one slip per period) to 6e-3 (four),
//! its chaotic point (1e-2, 0.1, 1) 0.085–0.2, Lorenz 0.7 (`tests/indicators.rs`).

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Welch's averaged periodogram, built sample by sample.
pub struct Welch {
    len: usize,
    window: Vec<f64>,
    /// The last `len` samples (a ring, `filled` of them valid).
    buf: Vec<f64>,
    head: usize,
    filled: usize,
    /// Samples since the last segment was taken.
    since: usize,
    power: Vec<f64>,
    segments: usize,
    fft: Arc<dyn Fft<f64>>,
    work: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("len", &self.len)
            .field("segments", &self.segments)
            .finish()
    }
}

/// What the spectrum says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SpectrumSummary {
    /// `B` of the module docs.
    pub broadband_fraction: f64,
    /// Segments averaged.
    pub segments: usize,
    /// Samples per segment.
    pub segment_len: usize,
    /// Frequency of the strongest bin, in cycles per sample.
    pub peak_frequency: f64,
}

impl Welch {
    /// Segments of `len` samples (a power of two ≥ 16).
    pub fn new(len: usize) -> Self {
        assert!(len >= 16 && len.is_power_of_two(), "segment length {len}");
        let window = (0..len)
            .map(|i| {
                let s = (std::f64::consts::PI * i as f64 / len as f64).sin();
                s * s
            })
            .collect();
        let fft = FftPlanner::<f64>::new().plan_fft_forward(len);
        let scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        Welch {
            len,
            window,
            buf: vec![0.0; len],
            head: 0,
            filled: 0,
            since: 0,
            power: vec![0.0; len / 2 + 1],
            segments: 0,
            fft,
            work: vec![Complex64::new(0.0, 0.0); len],
            scratch,
        }
    }

    pub fn push(&mut self, x: f64) {
        self.buf[self.head] = x;
        self.head = (self.head + 1) % self.len;
        self.filled = (self.filled + 1).min(self.len);
        self.since += 1;
        if self.filled == self.len && self.since >= self.len / 2 {
            self.segment();
            self.since = 0;
        }
    }

    fn segment(&mut self) {
        let n = self.len;
        let mean = self.buf.iter().sum::<f64>() / n as f64;
        for i in 0..n {
            let x = self.buf[(self.head + i) % n] - mean;
            self.work[i] = Complex64::new(x * self.window[i], 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.work, &mut self.scratch);
        for (k, p) in self.power.iter_mut().enumerate() {
            *p += self.work[k].norm_sqr();
        }
        self.segments += 1;
    }

    pub fn segments(&self) -> usize {
        self.segments
    }

    /// The summary with the strongest fraction `q` of the bins counted as lines; `None`
    /// before the first segment or for a constant signal.
    pub fn summary(&self, q: f64) -> Option<SpectrumSummary> {
        if self.segments == 0 {
            return None;
        }
        let mut p: Vec<(usize, f64)> = self.power.iter().copied().enumerate().skip(1).collect();
        let total: f64 = p.iter().map(|x| x.1).sum();
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        p.sort_by(|a, b| b.1.total_cmp(&a.1));
        let top = ((q * p.len() as f64).ceil() as usize).clamp(1, p.len());
        let lines: f64 = p[..top].iter().map(|x| x.1).sum();
        Some(SpectrumSummary {
            broadband_fraction: (1.0 - lines / total).max(0.0),
            segments: self.segments,
            segment_len: self.len,
            peak_frequency: p[0].0 as f64 / self.len as f64,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary_of(x: impl Iterator<Item = f64>, len: usize) -> SpectrumSummary {
        let mut w = Welch::new(len);
        for v in x {
            w.push(v);
        }
        w.summary(0.02).unwrap()
    }

    #[test]
    fn lines_are_not_broadband() {
        // Two incommensurate tones with harmonics: a quasi-periodic line spectrum.
        let f1 = 0.0317;
        let f2 = f1 * 2f64.sqrt();
        let s = summary_of(
            (0..65536).map(|i| {
                let t = i as f64 * 2.0 * std::f64::consts::PI;
                (f1 * t).sin() + 0.3 * (2.0 * f1 * t).cos() + 0.5 * (f2 * t).sin()
            }),
            4096,
        );
        assert!(s.broadband_fraction < 1e-3, "{s:?}");
        assert!((s.peak_frequency - f1).abs() < 1.0 / 4096.0, "{s:?}");
    }

    #[test]
    fn chaos_and_noise_are_broadband() {
        // The logistic map at r = 4 has a flat spectrum (its autocorrelation vanishes).
        let mut x: f64 = 0.2;
        let s = summary_of(
            (0..65536).map(|_| {
                x = 4.0 * x * (1.0 - x);
                x
            }),
            1024,
        );
        assert!(s.broadband_fraction > 0.8, "{s:?}");
    }

    #[test]
    fn summary_needs_a_segment() {
        let mut w = Welch::new(64);
        for i in 0..40 {
            w.push(i as f64);
        }
        assert!(w.summary(0.02).is_none());
        for i in 0..40 {
            w.push(i as f64);
        }
        assert_eq!(w.segments(), 1);
    }
}
