//! Running Lyapunov exponents: the panel of the exponents against time (Fig. 3(e)), and the
//! estimates from the first part of a run with their block errors, drawn as error bars.

use peel_lyapunov::HistoryPoint;
use serde::Serialize;

use crate::plot::{Plot, Series, Style, BLACK_, PALETTE, RED_};

/// Running exponents against the measured time, with `reference` (value, label) drawn as a
/// dashed line, and the final value ± its standard error as a note.
pub fn history_plot(
    title: &str,
    history: &[HistoryPoint],
    final_exponents: &[f64],
    stderr: &[f64],
    reference: Option<(f64, &str)>,
) -> Plot {
    let mut p = Plot::new(title, "t [s]", "λ [1/s]");
    let k = history.first().map(|h| h.exponents.len()).unwrap_or(0);
    for j in 0..k {
        let pts: Vec<(f64, f64)> = history.iter().map(|h| (h.t, h.exponents[j])).collect();
        let colour = if j == 0 {
            BLACK_
        } else {
            PALETTE[(j - 1) % PALETTE.len()]
        };
        p.series.push(Series::new(
            format!("λ{}", j + 1),
            colour,
            Style::Line(if j == 0 { 2 } else { 1 }),
            pts,
        ));
    }
    if let (Some((value, label)), Some(first), Some(last)) =
        (reference, history.first(), history.last())
    {
        p.series.push(Series::new(
            label,
            RED_,
            Style::Dashed(1),
            vec![(first.t, value), (last.t, value)],
        ));
    }
    for (j, (l, e)) in final_exponents.iter().zip(stderr).enumerate() {
        p.notes
            .push(format!("λ{} = {:.4} ± {:.4} 1/s", j + 1, l, e));
    }
    p
}

/// The estimate of the exponents from the first `t` seconds of a run, with block errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunningEstimate {
    /// Measured time used (s).
    pub t: f64,
    pub exponents: Vec<f64>,
    /// Standard errors from `blocks` block means over `[0, t]`.
    pub stderr: Vec<f64>,
    pub blocks: usize,
}

/// The exponents against run length: for each `t` of `lengths` (s of measured time), the
/// estimate from the first `t` seconds of `history` and its standard error from `blocks`
/// equal blocks, whose means come from differences of the running sums `λ(t)·t` (linearly
/// interpolated between history points). Lengths beyond the history are skipped.
pub fn running_estimates(
    history: &[HistoryPoint],
    lengths: &[f64],
    blocks: usize,
) -> Vec<RunningEstimate> {
    let k = history.first().map_or(0, |h| h.exponents.len());
    let t_last = history.last().map_or(0.0, |h| h.t);
    // Cumulative sums S_j(t) = λ_j(t) t, with S(0) = 0.
    let sum_at = |t: f64, j: usize| -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let i = history.partition_point(|h| h.t < t);
        let at = |i: usize| history[i].exponents[j] * history[i].t;
        if i == 0 {
            // Before the first point: interpolate from the origin.
            return at(0) * t / history[0].t;
        }
        if i >= history.len() {
            return at(history.len() - 1);
        }
        let (a, b) = (&history[i - 1], &history[i]);
        let th = (t - a.t) / (b.t - a.t);
        at(i - 1) + th * (at(i) - at(i - 1))
    };
    let blocks = blocks.max(2);
    lengths
        .iter()
        .copied()
        .filter(|&t| t > 0.0 && t <= t_last * (1.0 + 1e-9) && k > 0)
        .map(|t| {
            let mut exponents = Vec::with_capacity(k);
            let mut stderr = Vec::with_capacity(k);
            for j in 0..k {
                let means: Vec<f64> = (0..blocks)
                    .map(|b| {
                        let (a, c) = (
                            t * b as f64 / blocks as f64,
                            t * (b + 1) as f64 / blocks as f64,
                        );
                        (sum_at(c, j) - sum_at(a, j)) / (c - a)
                    })
                    .collect();
                let mean = means.iter().sum::<f64>() / blocks as f64;
                let var =
                    means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
                exponents.push(sum_at(t, j) / t);
                stderr.push((var / blocks as f64).sqrt());
            }
            RunningEstimate {
                t,
                exponents,
                stderr,
                blocks,
            }
        })
        .collect()
}

/// Error bars (±1 standard error) of the running estimates of exponent `j`, as series.
pub fn error_bars(rows: &[RunningEstimate], j: usize, colour: [u8; 3]) -> Vec<Series> {
    let mut out: Vec<Series> = rows
        .iter()
        .map(|r| {
            let (l, e) = (r.exponents[j], r.stderr[j]);
            Series::new("", colour, Style::Line(2), vec![(r.t, l - e), (r.t, l + e)])
        })
        .collect();
    out.push(Series::new(
        if j == 0 {
            "λ1 from [0, t], ± 1 s.e."
        } else {
            ""
        },
        colour,
        Style::Dots(4),
        rows.iter().map(|r| (r.t, r.exponents[j])).collect(),
    ));
    out
}
