//! Fig. 1(b): the peel force `f(v, V)` for several pull velocities, its folds marked.

use peel_model::folds;
use serde_json::json;

use crate::text::num;
use crate::{force_plot, Figure, FigureError, Output};

/// The figure of `f(v, V)` for each of `velocities` over `v` in `(0, v_max]`.
pub fn force_figure(velocities: &[f64], v_max: f64) -> Result<Figure, FigureError> {
    let list: Vec<String> = velocities.iter().map(|v| num(*v)).collect();
    let plot = force_plot(
        &format!("(b) peel force f(v, V), V = {} m/s", list.join(", ")),
        velocities,
        v_max,
    )?;
    let mut fig = Figure::new(
        "Fig. 1(b): the peel force f(v, V) of the paper",
        vec![vec![plot]],
    );
    fig.width = 900;
    fig.row_height = 520;
    Ok(fig)
}

/// `peel plot force`: [`force_figure`] as `<stem>.svg|png`, the folds of each `V` as
/// `<stem>.json`.
pub fn write_force(
    out: &Output,
    stem: &str,
    velocities: &[f64],
    v_max: f64,
) -> Result<(), FigureError> {
    out.figure(&force_figure(velocities, v_max)?, stem)?;
    let folds: Vec<serde_json::Value> = velocities
        .iter()
        .map(|&v| Ok(json!({"velocity": v, "folds": folds(v)?})))
        .collect::<Result<_, FigureError>>()?;
    out.json(stem, &json!({ "folds": folds }))
}
