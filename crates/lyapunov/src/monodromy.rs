//! The monodromy matrix of a periodic orbit: `Y(T)` from `Y(0) = I` along one period, with
//! what the Floquet analysis checks it against (the flow direction at both ends, `∫ trace J`).

use crate::{trace, LyapunovError};
use peel_solver::events::{Crossing, Direction, EventDetector};
use peel_solver::{
    JacobianDerivative, Problem, Rodas, RodasConfig, SolverError, Stats, StepOutcome,
};

/// One period's monodromy and its context.
#[derive(Debug, Clone)]
pub(crate) struct Monodromy<const N: usize> {
    pub period: f64,
    /// Row-major `M`: column `c` is the tangent started from `e_c`.
    pub m: [[f64; N]; N],
    /// `f` at the start and at the end of the period.
    pub f0: [f64; N],
    pub f_end: [f64; N],
    /// `∫_0^T trace J dt`.
    pub trace_integral: f64,
    /// `|y(T) − y(0)|_∞ / max(1, |y(0)|_∞)`.
    pub closure: f64,
    pub stats: Stats,
}

/// The first `n` crossings of `g(y) = 0` in `direction` as `s` steps on; `None` if its stop
/// time comes first. `seen` is shown the start and every accepted step before the `n`-th
/// crossing's (it cannot change the run).
pub(crate) fn section_crossings<
    P: Problem<N>,
    G: Fn(&[f64; N]) -> f64,
    S: FnMut(f64, &[f64; N]),
    const N: usize,
>(
    s: &mut Rodas<'_, P, N>,
    g: G,
    direction: Direction,
    n: usize,
    mut seen: S,
) -> Result<Option<Vec<Crossing<N>>>, SolverError> {
    let mut ev = EventDetector::new(g, direction);
    ev.prime(s);
    seen(s.t(), s.y());
    let mut found = Vec::with_capacity(n);
    while found.len() < n {
        let out = s.step()?;
        if let Some(c) = ev.check(s) {
            found.push(c);
        }
        if found.len() < n {
            seen(s.t(), s.y());
        }
        if out == StepOutcome::ReachedStop && found.len() < n {
            return Ok(None);
        }
    }
    Ok(Some(found))
}

/// From `(t0, y0)` on the attractor: to the next crossing of the section, then over
/// `crossings` more, which fixes the period; then the monodromy matrix over that period.
#[allow(clippy::too_many_arguments)]
pub(crate) fn monodromy<
    P: JacobianDerivative<N>,
    G: Fn(&[f64; N]) -> f64 + Copy,
    const N: usize,
>(
    problem: &P,
    cfg: &RodasConfig,
    t0: f64,
    y0: [f64; N],
    g: G,
    direction: Direction,
    crossings: usize,
    t_max: f64,
) -> Result<Monodromy<N>, LyapunovError> {
    if crossings == 0 {
        return Err(LyapunovError::InvalidSettings {
            field: "crossings",
            reason: "must be >= 1".into(),
        });
    }
    let mut s = Rodas::new(problem, cfg.clone(), t0, y0)?;
    s.set_stop_time(t0 + t_max)?;
    let found = section_crossings(&mut s, g, direction, crossings + 1, |_, _| {})?
        .ok_or(LyapunovError::NoCrossing { t: t0, t_max })?;
    let start = found[0];
    let period = found[crossings].t - start.t;
    let mut stats = *s.stats();
    let mut m = Rodas::new(problem, cfg.clone(), start.t, start.y)?;
    let f0 = *m.dy();
    let mut id = vec![[0.0; N]; N];
    for (i, c) in id.iter_mut().enumerate() {
        c[i] = 1.0;
    }
    m.set_tangents(&id)?;
    m.set_stop_time(start.t + period)?;
    let mut trace_integral = 0.0;
    loop {
        let out = m.step()?;
        trace_integral += trace::over_last_step(&m)?;
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    stats += *m.stats();
    let scale = start.y.iter().fold(1.0f64, |a, x| a.max(x.abs()));
    let closure = m
        .y()
        .iter()
        .zip(start.y.iter())
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
        / scale;
    let cols = m.tangents();
    let mut mat = [[0.0; N]; N];
    for (i, row) in mat.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = cols[j][i];
        }
    }
    Ok(Monodromy {
        period,
        m: mat,
        f0,
        f_end: *m.dy(),
        trace_integral,
        closure,
        stats,
    })
}
