//! # peel-figures: the paper's figures and the phase diagrams of sweeps
//!
//! Draws what peel computes, to SVG and PNG with plotters and an embedded font: the figures
//! of De & Ananthakrishna (2005) for any parameter point (the peel force, `v`–`F` phase
//! plots with `f(v, V)` over them, `v(t)`, return maps of the slips, running Lyapunov
//! exponents, the singular DAE model and where it breaks down) and the I–m phase diagram of
//! any sweep. Every figure is composed here; a front end only chooses the settings. Each
//! writes `<stem>.svg`, `<stem>.png` and the numbers behind it as `<stem>.json`.
//!
//! # Map
//! - Data: [`Sampling`] → [`sample`] / [`ode_trajectory`] → [`Trajectory`] (decimated for
//!   plotting, with slip times, the section's return map and recurrence, and ranges from the
//!   full-rate samples); [`running_estimates`] (exponents against run length). The DAE
//!   study's physics is `peel_model::dae_study`.
//! - Panels: [`Plot`] of [`Series`]; builders [`force_plot`], [`phase_plot`], [`time_plot`],
//!   [`return_map_plot`] (with [`force_curve`]), [`history_plot`] (with [`error_bars`]),
//!   [`dae_step_plot`], [`dae_slope_plot`].
//! - Layout and rendering: [`Figure`] (rows of panels, each row split evenly),
//!   [`Figure::save`] → [`FigureFiles`]; one renderer behind it and the phase diagram.
//! - Figures: [`force_figure`] / [`write_force`] (Fig. 1(b)), [`write_phase`] (Figs. 3,
//!   4 for any point), [`history_run`], [`history_from_csv`] → [`HistoryRun`] →
//!   [`write_history_figure`] (Fig. 3(e)), [`DaePlan`] → [`dae_figure`] / [`write_dae`]
//!   (Fig. 2), [`diagram`] (Fig. 5 and `phase-diagram.svg` of a results directory, as
//!   symbols or as the filled regions of a refined sweep's mesh, and the interactive
//!   `phase-diagram.html`), and
//!   [`paper`]: all of them. [`Output`]: where they go and where progress lines go.
//! - [`point_label`], [`num`]: how points and numbers are written; [`FigureError`]: the
//!   crate's one error type.
//!
//! Units on every axis: `v [m/s]`, `F [N]` and `f(v, V) [N]`, `t [s]`, `λ [1/s]`.

mod bifurcation_figure;
mod dae_figure;
pub mod diagram;
mod error;
mod figure;
mod force_figure;
mod history_figure;
mod output;
mod panel;
mod panels;
mod paper;
mod phase_figure;
mod plot;
mod render;
mod running;
mod sampling;
mod text;
mod trajectory;

pub use bifurcation_figure::bifurcation_figure;
pub use dae_figure::{dae_figure, dae_slope_plot, dae_step_plot, write_dae, DaePlan};
pub use error::FigureError;
pub use figure::{Figure, FigureFiles};
pub use force_figure::{force_figure, write_force};
pub use history_figure::{
    history_from_csv, history_run, write_csv, write_history, write_history_figure, HistoryRun,
};
pub use output::Output;
pub use panels::{force_curve, force_plot, phase_plot, return_map_plot, time_plot};
pub use paper::paper;
pub use phase_figure::write_phase;
pub use plot::{Corner, Plot, Scale, Series, Style, BLACK_, PALETTE, RED_};
pub use running::{error_bars, history_plot, running_estimates, RunningEstimate};
pub use sampling::{ode_trajectory, sample, Sampling};
pub use text::{num, point_label, LabelStyle};
pub use trajectory::Trajectory;
