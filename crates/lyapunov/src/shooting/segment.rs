//! One shooting segment: the return map from a point of the section over a fixed number of
//! crossings, with its Jacobian.
//!
//! The landing point comes from a run without tangents, whose crossing is located on the
//! dense output (`peel_solver::events`). The flow's Jacobian `M = ∂φ_T/∂y` comes from a second
//! run with the tangent columns inside the error control, stopped exactly at the landing time
//! `T`. The two runs take different steps, so the distance between their end states measures
//! the integration's own error on the segment (`mismatch`). The return map's Jacobian on the
//! section is `M` projected along the flow (the landing time depends on the start):
//!
//! ```text
//! DP = (I − f(y_T) e_kᵀ / f_k(y_T)) M        (e.g. Seydel, Practical Bifurcation and
//!                                              Stability Analysis, 3rd ed., Sect. 7.4)
//! ```
//!
//! whose row `k` vanishes; a perturbation of the start keeps `y_k = c`, so column `k` is not
//! used either.

use peel_solver::events::Direction;
use peel_solver::{JacobianDerivative, Problem, Rodas, RodasConfig, Stats, StepOutcome};

use super::nodes::Track;
use super::CoordinateSection;
use crate::monodromy::section_crossings;
use crate::{trace, LyapunovError};

/// One segment's map from a start `x` on the section.
#[derive(Debug, Clone)]
pub(crate) struct SegmentMap<const N: usize> {
    /// Time to the last of the segment's crossings.
    pub duration: f64,
    /// The state at that crossing.
    pub landing: [f64; N],
    /// Row-major flow Jacobian over the segment.
    pub m: [[f64; N]; N],
    /// `f` at the start and at the landing.
    pub f_start: [f64; N],
    pub f_end: [f64; N],
    /// `∫ trace J dt` over the segment.
    pub trace_integral: f64,
    /// `|y_tangent_run(T) − landing|_∞`, componentwise scaled by the caller's scale.
    pub mismatch: [f64; N],
    pub stats: Stats,
}

impl<const N: usize> SegmentMap<N> {
    /// The return map's Jacobian on the section (module docs), full `N × N`.
    pub fn section_jacobian(&self, k: usize) -> [[f64; N]; N] {
        let fk = self.f_end[k];
        let mut dp = self.m;
        for (i, row) in dp.iter_mut().enumerate() {
            let c = self.f_end[i] / fk;
            for (j, x) in row.iter_mut().enumerate() {
                *x -= c * self.m[k][j];
            }
        }
        dp
    }
}

/// The map from `x` (with `x[k] = c`) over `crossings` crossings of the section, within
/// `t_max`; with `track`, the run's accepted steps up to the landing are recorded in it
/// (`nodes.rs`), which changes nothing in the run.
pub(crate) fn segment<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    section: &CoordinateSection,
    x: [f64; N],
    crossings: usize,
    t_max: f64,
    track: Option<&mut Track<N>>,
) -> Result<SegmentMap<N>, LyapunovError> {
    let (k, c) = (section.index, section.value);
    let g = move |y: &[f64; N]| y[k] - c;
    let mut s = Rodas::new(problem, cfg.clone(), 0.0, x)?;
    s.set_stop_time(t_max)?;
    let mut track = track;
    let seen = |t: f64, y: &[f64; N]| {
        if let Some(tr) = track.as_deref_mut() {
            tr.push(t, *y);
        }
    };
    let found = section_crossings(&mut s, g, section.direction, crossings, seen)?
        .ok_or(LyapunovError::NoCrossing { t: 0.0, t_max })?;
    let end = found[crossings - 1];
    let mut stats = *s.stats();
    let run = tangent_run(problem, cfg, x, end.t)?;
    stats += run.stats;
    Ok(SegmentMap {
        duration: end.t,
        landing: end.y,
        m: run.m,
        f_start: run.f_start,
        f_end: rhs_at(problem, end.t, &end.y)?,
        trace_integral: run.trace_integral,
        mismatch: std::array::from_fn(|i| (run.y[i] - end.y[i]).abs()),
        stats,
    })
}

/// The flow map over the fixed time `duration` from `x` (an interior node, `nodes.rs`):
/// one run with the tangents, whose end is the landing (no crossing to locate, so no
/// mismatch).
pub(crate) fn timed<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    x: [f64; N],
    duration: f64,
) -> Result<SegmentMap<N>, LyapunovError> {
    let run = tangent_run(problem, cfg, x, duration)?;
    Ok(SegmentMap {
        duration,
        landing: run.y,
        m: run.m,
        f_start: run.f_start,
        f_end: rhs_at(problem, duration, &run.y)?,
        trace_integral: run.trace_integral,
        mismatch: [0.0; N],
        stats: run.stats,
    })
}

/// What a run with the tangent columns gives at its end.
struct TangentRun<const N: usize> {
    y: [f64; N],
    m: [[f64; N]; N],
    f_start: [f64; N],
    trace_integral: f64,
    stats: Stats,
}

/// From `x` at time 0 to exactly `t_end`, the tangents from the identity, inside the error
/// control.
fn tangent_run<P: JacobianDerivative<N>, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    x: [f64; N],
    t_end: f64,
) -> Result<TangentRun<N>, LyapunovError> {
    let mut m = Rodas::new(problem, cfg.clone(), 0.0, x)?;
    let f_start = *m.dy();
    let id: Vec<[f64; N]> = (0..N)
        .map(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
        .collect();
    m.set_tangents(&id)?;
    m.set_stop_time(t_end)?;
    let mut trace_integral = 0.0;
    loop {
        let out = m.step()?;
        trace_integral += trace::over_last_step(&m)?;
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    Ok(TangentRun {
        y: *m.y(),
        m: jacobian_of(m.tangents()),
        f_start,
        trace_integral,
        stats: *m.stats(),
    })
}

/// The row-major matrix whose columns are `cols`.
fn jacobian_of<const N: usize>(cols: &[[f64; N]]) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
}

fn rhs_at<P: Problem<N>, const N: usize>(
    problem: &P,
    t: f64,
    y: &[f64; N],
) -> Result<[f64; N], LyapunovError> {
    let mut f = [0.0; N];
    problem
        .rhs_inplace(y, &mut f)
        .map_err(|_| peel_solver::SolverError::OutOfDomain { t, y: y.to_vec() })?;
    Ok(f)
}

/// Whether the section is crossed in the wanted direction by the flow at `y`.
pub(crate) fn crosses<P: Problem<N>, const N: usize>(
    problem: &P,
    section: &CoordinateSection,
    y: &[f64; N],
) -> bool {
    let mut f = [0.0; N];
    if problem.rhs_inplace(y, &mut f).is_err() {
        return false;
    }
    let fk = f[section.index];
    match section.direction {
        Direction::Rising => fk > 0.0,
        Direction::Falling => fk < 0.0,
        Direction::Either => fk != 0.0,
    }
}
