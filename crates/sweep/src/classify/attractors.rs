//! Telling attractors apart: a [`Fingerprint`] of the trajectory once its transient is over,
//! and a [`Survey`] that sorts the runs from several starts into the attractors they reached.
//!
//! Two runs reached the same attractor when every statistic of their fingerprints agrees
//! within `rel` times the statistic's scale (the signal's amplitude) plus `z` times the
//! combined standard error of the two means, `|a − b| ≤ rel·max(sₐ, s_b) + z·√(σₐ² + σ_b²)`.
//! For a cycle the statistics are exact up to the integration error and the first term
//! decides; on a chaotic attractor the window-to-window scatter widens the allowance by the
//! second. Two different attractors closer than that in every statistic would be taken for
//! one: the test errs towards fewer attractors, never towards a spurious one. Fixed points
//! are told apart by their state.
//!
//! Nothing here is specific to the tape: the classifier builds fingerprints from its
//! transient windows (`windows::fingerprint`), the tests from planar flows whose basins are
//! known in closed form.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// What a run's attractor looks like, in numbers that do not depend on where on it the run
/// is: time averages and envelopes over windows long against its time scales.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Fingerprint {
    /// The run came to rest at a fixed point; `values` is then the state.
    pub fixed_point: bool,
    /// The statistics (for a fixed point, the state).
    pub values: Vec<f64>,
    /// Standard errors of `values` (from their scatter over windows).
    pub noise: Vec<f64>,
    /// The scale each statistic is compared on (its signal's amplitude).
    pub scale: Vec<f64>,
}

impl Fingerprint {
    /// A fixed point at state `y`, compared on the scale `|y_i|` (at least `floor`).
    pub fn fixed_point(y: &[f64], floor: f64) -> Self {
        Fingerprint {
            fixed_point: true,
            values: y.to_vec(),
            noise: vec![0.0; y.len()],
            scale: y.iter().map(|v| v.abs().max(floor)).collect(),
        }
    }

    /// The mean of each statistic over `windows` (one slice of statistics per window) with
    /// its standard error, compared on `scale`.
    pub fn from_windows(windows: &[Vec<f64>], scale: Vec<f64>) -> Self {
        let n = windows.len().max(1) as f64;
        let k = scale.len();
        let mean: Vec<f64> = (0..k)
            .map(|i| windows.iter().map(|w| w[i]).sum::<f64>() / n)
            .collect();
        let noise = (0..k)
            .map(|i| {
                let ss: f64 = windows.iter().map(|w| (w[i] - mean[i]).powi(2)).sum();
                if n > 1.0 {
                    (ss / (n - 1.0) / n).sqrt()
                } else {
                    0.0
                }
            })
            .collect();
        Fingerprint {
            fixed_point: false,
            values: mean,
            noise,
            scale,
        }
    }

    /// Whether `self` and `other` are the same attractor (see the module docs).
    pub fn same_attractor(&self, other: &Fingerprint, rel: f64, z: f64) -> bool {
        self.fixed_point == other.fixed_point
            && self.values.len() == other.values.len()
            && (0..self.values.len()).all(|i| {
                let allowed = rel * self.scale[i].max(other.scale[i])
                    + z * self.noise[i].hypot(other.noise[i]);
                (self.values[i] - other.values[i]).abs() <= allowed
            })
    }
}

/// Where a run's fingerprint was placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placed {
    /// The attractor of this index, already seen.
    Known(usize),
    /// A new attractor, given this index.
    New(usize),
}

/// The attractors found so far, each with its first fingerprint and the starts that reached
/// it, in the order they were found.
#[derive(Debug, Clone)]
pub struct Survey {
    rel: f64,
    z: f64,
    found: Vec<(Fingerprint, Vec<usize>)>,
}

impl Survey {
    pub fn new(rel: f64, z: f64) -> Self {
        Survey {
            rel,
            z,
            found: vec![],
        }
    }

    /// Place the run of start `start` by its fingerprint: the first known attractor it
    /// matches, or a new one.
    pub fn place(&mut self, fp: Fingerprint, start: usize) -> Placed {
        let (rel, z) = (self.rel, self.z);
        match self
            .found
            .iter()
            .position(|(f, _)| f.same_attractor(&fp, rel, z))
        {
            Some(i) => {
                self.found[i].1.push(start);
                Placed::Known(i)
            }
            None => {
                self.found.push((fp, vec![start]));
                Placed::New(self.found.len() - 1)
            }
        }
    }

    /// Count start `start` for attractor `i` after all (a later test merged them).
    pub fn merge_into(&mut self, i: usize, start: usize) {
        self.found[i].1.push(start);
    }

    /// Forget the most recently found attractor (it was merged into another).
    pub fn drop_last(&mut self) {
        self.found.pop();
    }

    pub fn len(&self) -> usize {
        self.found.len()
    }

    pub fn is_empty(&self) -> bool {
        self.found.is_empty()
    }

    /// The starts that reached attractor `i`.
    pub fn starts(&self, i: usize) -> &[usize] {
        &self.found[i].1
    }

    pub fn fingerprint(&self, i: usize) -> &Fingerprint {
        &self.found[i].0
    }

    /// The fraction of all placed starts that reached each attractor.
    pub fn fractions(&self) -> Vec<f64> {
        let total: usize = self.found.iter().map(|f| f.1.len()).sum();
        self.found
            .iter()
            .map(|f| f.1.len() as f64 / total.max(1) as f64)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_widens_the_allowance_and_scale_sets_its_floor() {
        let a = Fingerprint::from_windows(&[vec![1.0], vec![1.0]], vec![1.0]);
        let b = Fingerprint::from_windows(&[vec![1.02], vec![1.02]], vec![1.0]);
        assert!(!a.same_attractor(&b, 0.01, 5.0), "2 % apart, no noise");
        assert!(a.same_attractor(&b, 0.03, 5.0));
        let noisy = Fingerprint::from_windows(&[vec![0.98], vec![1.06]], vec![1.0]);
        assert!((noisy.noise[0] - 0.04).abs() < 1e-12);
        assert!(a.same_attractor(&noisy, 0.01, 1.0));
        let rest = Fingerprint::fixed_point(&[1.0], 1e-3);
        assert!(
            !a.same_attractor(&rest, 1.0, 1.0),
            "a fixed point is not a cycle"
        );
    }
}
