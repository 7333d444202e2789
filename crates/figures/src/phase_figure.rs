//! `peel plot phase`: for each mass at one `(I, V)`, the `v`–`F` phase plot with `f(v, V)`
//! over it, `v(t)`, and the return map of the slips, one column per mass.

use peel_model::Params;
use peel_solver::RodasConfig;
use serde_json::json;

use crate::text::num;
use crate::{phase_plot, return_map_plot, time_plot, Figure, FigureError, Output, Sampling};

/// Most points of a return map.
pub(crate) const RETURN_MAP_POINTS: usize = 10_000;

/// Panel letters: `a`, `b`, … (cycling after `z`).
pub(crate) fn letter(i: usize) -> char {
    b"abcdefghijklmnopqrstuvwxyz"[i % 26] as char
}

/// The phase figure of `points` (one `I` and `V`, several `m`), each run from the perturbed
/// fixed point with `sampling`; its `v(t)` panels show the last `sampling.window` seconds.
/// Writes `<stem>.svg|png` and the runs' summaries as `<stem>.json`.
pub fn write_phase(
    out: &Output,
    stem: &str,
    points: &[Params],
    cfg: &RodasConfig,
    perturb: f64,
    sampling: &Sampling,
) -> Result<(), FigureError> {
    let Some(first) = points.first() else {
        return Err(FigureError::Invalid {
            field: "masses",
            reason: "need at least one".into(),
        });
    };
    let mut runs = Vec::new();
    for &p in points {
        runs.push((p, out.ode(p, cfg, perturb, sampling)?));
    }
    let n = runs.len();
    let window = sampling
        .window
        .map(|w| (sampling.t_end - w, sampling.t_end));
    let (mut top, mut bottom, mut third) = (Vec::new(), Vec::new(), Vec::new());
    for (j, (p, tr)) in runs.iter().enumerate() {
        let m = num(p.mass);
        top.push(phase_plot(
            &format!("({}) v–F, m = {m} kg", letter(j)),
            "trajectory",
            tr,
            p.velocity,
        )?);
        bottom.push(time_plot(
            &format!("({}) v(t), m = {m} kg", letter(n + j)),
            tr,
            window,
        ));
        third.push(return_map_plot(
            &format!(
                "({}) return map of the slips, m = {m} kg",
                letter(2 * n + j)
            ),
            tr,
            RETURN_MAP_POINTS,
        ));
    }
    let fig = Figure::new(
        format!(
            "v–F phase plots with f(v, V) (red) and v(t): I = {} kg m², V = {} m/s",
            num(first.inertia),
            num(first.velocity)
        ),
        vec![top, bottom, third],
    );
    out.figure(&fig, stem)?;
    let runs_json: Vec<_> = runs
        .iter()
        .map(|(p, tr)| tr.summary(p, sampling.transient, sampling.t_end, cfg))
        .collect();
    out.json(stem, &json!({ "runs": runs_json }))
}
