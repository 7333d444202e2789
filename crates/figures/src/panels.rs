//! The panels of the paper's figures that show the peel force and trajectories: `f(v, V)`
//! with its folds, the `v`–`F` phase plot with `f(v, V)` over it, `v(t)`, and the return
//! map of the slips.

use peel_model::{folds, PeelForce};

use crate::plot::{Corner, Plot, Series, Style, BLACK_, PALETTE, RED_};
use crate::text::num;
use crate::{FigureError, Trajectory};

/// `n` points `(v, f(v, V))` for `v` in `[lo, hi]` (`lo > 0`), denser towards `lo`, where `f`
/// rises steeply.
pub fn force_curve(
    velocity: f64,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Vec<(f64, f64)>, FigureError> {
    let force = PeelForce::new(velocity)?;
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(FigureError::Invalid {
            field: "v range",
            reason: format!("need 0 < lo < hi, got [{lo}, {hi}]"),
        });
    }
    let n = n.max(2);
    Ok((0..n)
        .filter_map(|i| {
            let s = i as f64 / (n - 1) as f64;
            let v = lo + (hi - lo) * s * s;
            force.value(v).ok().map(|f| (v, f))
        })
        .collect())
}

/// Fig. 1(b): `f(v, V)` for each `V` over `v` in `(0, v_max]`, the first solid, the others
/// dashed, with the folds marked and listed.
pub fn force_plot(title: &str, velocities: &[f64], v_max: f64) -> Result<Plot, FigureError> {
    let mut p = Plot::new(title, "v [m/s]", "f(v, V) [N]");
    p.x_range = Some((0.0, v_max));
    p.legend = Corner::LowerRight;
    let mut fold_pts = Vec::new();
    for (j, &vel) in velocities.iter().enumerate() {
        let curve = force_curve(vel, v_max * 1e-6, v_max, 1200)?;
        let (colour, style) = if j == 0 {
            (BLACK_, Style::Line(2))
        } else {
            (PALETTE[(j - 1) % PALETTE.len()], Style::Dashed(2))
        };
        p.series.push(Series::new(
            format!("V = {} m/s", num(vel)),
            colour,
            style,
            curve,
        ));
        let fl = folds(vel)?;
        if fl.is_empty() {
            p.notes
                .push(format!("V = {}: no fold (f rises monotonically)", num(vel)));
        }
        for f in fl.iter().filter(|f| f.v <= v_max) {
            fold_pts.push((f.v, f.force));
            p.notes.push(format!(
                "V = {}: local {} {:.1} N at v = {:.3} m/s",
                num(vel),
                if f.maximum { "max" } else { "min" },
                f.force,
                f.v
            ));
        }
    }
    if !fold_pts.is_empty() {
        p.series.push(Series::new(
            "folds (∂f/∂v = 0)",
            RED_,
            Style::Dots(4),
            fold_pts,
        ));
    }
    Ok(p)
}

/// The `v`–`F` phase plot of `traj` with `f(v, V)` drawn over it.
pub fn phase_plot(
    title: &str,
    label: &str,
    traj: &Trajectory,
    velocity: f64,
) -> Result<Plot, FigureError> {
    let mut p = Plot::new(title, "v [m/s]", "F [N]");
    p.series.push(Series::new(
        label,
        BLACK_,
        Style::Line(1),
        traj.phase_points(),
    ));
    // Over the trajectory, as in the paper.
    let (lo, hi) = traj.v_range;
    if lo.is_finite() && hi > lo {
        let curve = force_curve(velocity, lo.max(hi * 1e-6).max(1e-9), hi, 800)?;
        p.series.push(Series::new(
            format!("f(v, {})", num(velocity)),
            RED_,
            Style::Line(2),
            curve,
        ));
    }
    Ok(p)
}

/// `v(t)` of `traj`, over `window` (all when `None`).
pub fn time_plot(title: &str, traj: &Trajectory, window: Option<(f64, f64)>) -> Plot {
    let mut p = Plot::new(title, "t [s]", "v [m/s]");
    p.series.push(Series::new(
        "",
        BLACK_,
        Style::Line(1),
        traj.time_points(window),
    ));
    p
}

/// The return map of the slips (section `v = V`, upward): `F_{n+1}` against `F_n`.
pub fn return_map_plot(title: &str, traj: &Trajectory, max: usize) -> Plot {
    let mut p = Plot::new(title, "F at slip n [N]", "F at slip n+1 [N]");
    let pts = traj.return_map(max);
    p.notes.push(format!("{} slips", traj.slips.len()));
    p.series.push(Series::new("", BLACK_, Style::Dots(1), pts));
    p
}
