//! Cumulative sums at block boundaries, and batch-means standard errors from them.
//!
//! A [`Mark`] records, at one instant of the measurement, the running totals the exponents are
//! made of: `Σ log|R_jj|` per tangent column, `∫ trace J dt` and the flow-direction defect. A
//! block is the span between two marks, a batch a run of consecutive blocks, and the mean of a
//! quantity over a batch is the difference of its totals divided by the batch's duration:
//! weighted by time, whatever the blocks' lengths (section-aligned blocks end at crossings and
//! differ in length).
//!
//! Batch means (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): with `B` batches of a
//! stationary series long against its correlation time, the batch means are nearly
//! independent and `sd(batch means)/√B` estimates the standard error of the overall mean with
//! `B − 1` degrees of freedom. Where the log growth of a tangent norm is a bounded oscillation
//! (the zero exponents of a regular orbit), it estimates the `O(1/T)` fluctuation instead.

use serde::{Deserialize, Serialize};

/// The running totals at one instant of a measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mark<const N: usize> {
    /// Measured time since the measurement started (s).
    pub t: f64,
    /// `Σ log|R_jj|` per tangent column since the measurement started.
    #[serde(with = "serde_arrays")]
    pub log: [f64; N],
    /// `∫ trace J dt` since the measurement started.
    pub trace: f64,
    /// Summed log defect of the flow direction (see [`crate::FlowDefect`]).
    pub defect: f64,
}

impl<const N: usize> Mark<N> {
    pub fn zero() -> Self {
        Mark {
            t: 0.0,
            log: [0.0; N],
            trace: 0.0,
            defect: 0.0,
        }
    }

    /// The time average of column `j`'s log growth since the start: its exponent estimate.
    pub fn rate(&self, j: usize) -> f64 {
        self.log[j] / self.t
    }

    /// `∫ trace J − Σ_{j<cols} log|R_jj|` since the start: the log growth of the volume left
    /// to the directions the first `cols` columns do not carry (all but one when
    /// `cols = N − 1`).
    pub fn trace_rest(&self, cols: usize) -> f64 {
        self.trace - self.log[..cols].iter().sum::<f64>()
    }
}

/// `[f64; N]` through serde as a sequence (serde derives arrays only up to 32 and not for
/// const generics).
mod serde_arrays {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, const N: usize>(a: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        a.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<[f64; N], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        v.try_into().map_err(|v: Vec<f64>| {
            D::Error::invalid_length(v.len(), &"an array of the state's dimension")
        })
    }
}

/// Batch means of `value(a, b)` (the mean of a quantity between marks `a` and `b`) over the
/// blocks `marks[0..=end]`, grouped into `n_batches` batches of equal block count (the
/// earliest `blocks mod n_batches` blocks are left out). `None` with fewer blocks than batches.
pub fn batch_means<const N: usize>(
    marks: &[Mark<N>],
    end: usize,
    n_batches: usize,
    value: impl Fn(&Mark<N>, &Mark<N>) -> f64,
) -> Option<Vec<f64>> {
    let blocks = end;
    if n_batches < 2 || blocks < n_batches || end >= marks.len() {
        return None;
    }
    let per = blocks / n_batches;
    let skip = blocks - per * n_batches;
    Some(
        (0..n_batches)
            .map(|b| {
                let (i, j) = (skip + b * per, skip + (b + 1) * per);
                value(&marks[i], &marks[j])
            })
            .collect(),
    )
}

/// The standard error of the mean from batch means: `sd / √B`.
pub fn standard_error(means: &[f64]) -> f64 {
    let b = means.len() as f64;
    let m = means.iter().sum::<f64>() / b;
    let var = means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (b - 1.0);
    (var / b).sqrt()
}

/// The standard error of column `j`'s exponent over `marks[0..=end]` with `n_batches`
/// batches (NaN with too few blocks). `marks[0]` must be the start of the measurement.
pub fn exponent_stderr<const N: usize>(
    marks: &[Mark<N>],
    end: usize,
    j: usize,
    n_batches: usize,
) -> f64 {
    batch_means(marks, end, n_batches, |a, b| {
        (b.log[j] - a.log[j]) / (b.t - a.t)
    })
    .map_or(f64::NAN, |m| standard_error(&m))
}

/// The standard error of the exponent `(∫ trace J − Σ_{j<cols} log|R_jj|) / T` over
/// `marks[0..=end]` with `n_batches` batches (NaN with too few blocks).
pub fn trace_rest_stderr<const N: usize>(
    marks: &[Mark<N>],
    end: usize,
    cols: usize,
    n_batches: usize,
) -> f64 {
    batch_means(marks, end, n_batches, |a, b| {
        (b.trace_rest(cols) - a.trace_rest(cols)) / (b.t - a.t)
    })
    .map_or(f64::NAN, |m| standard_error(&m))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mark(t: f64, l: f64) -> Mark<1> {
        Mark {
            t,
            log: [l],
            trace: 0.0,
            defect: 0.0,
        }
    }

    #[test]
    fn batch_means_weight_by_time() {
        // Blocks of lengths 1, 3, 1, 3 with growth 2, 6, 1, 3: rates 2, 2, 1, 1.
        let marks = [
            mark(0.0, 0.0),
            mark(1.0, 2.0),
            mark(4.0, 8.0),
            mark(5.0, 9.0),
            mark(8.0, 12.0),
        ];
        let m = batch_means(&marks, 4, 2, |a, b| (b.log[0] - a.log[0]) / (b.t - a.t)).unwrap();
        assert_eq!(m, vec![2.0, 1.0]);
        // sd of (2, 1) is 1/√2, over √2 batches: 0.5.
        assert!((standard_error(&m) - 0.5).abs() < 1e-15);
        // The odd block out is the earliest one.
        let m = batch_means(&marks, 3, 2, |a, b| b.t - a.t).unwrap();
        assert_eq!(m, vec![3.0, 1.0]);
        assert!(batch_means(&marks, 1, 2, |_, _| 0.0).is_none());
        assert!(exponent_stderr(&marks, 1, 0, 2).is_nan());
    }

    #[test]
    fn marks_round_trip_through_json() {
        let m = Mark::<3> {
            t: 2.0,
            log: [1.0, -2.0, 0.5],
            trace: -3.0,
            defect: 1e-9,
        };
        let s = serde_json::to_string(&m).unwrap();
        assert_eq!(serde_json::from_str::<Mark<3>>(&s).unwrap(), m);
        assert!(
            serde_json::from_str::<Mark<3>>(r#"{"t":1,"log":[1],"trace":0,"defect":0}"#).is_err()
        );
        assert_eq!(m.rate(1), -1.0);
    }
}
