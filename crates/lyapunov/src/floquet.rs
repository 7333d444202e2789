//! Floquet multipliers and exponents of a periodic orbit from its monodromy matrix.

use crate::LyapunovError;
use peel_solver::events::{Crossing, Direction, EventDetector};
use peel_solver::{Config, JacobianDerivative, Problem, Rodas, SolverError, Stats, StepOutcome};
use serde::{Deserialize, Serialize};

/// Floquet multipliers and exponents of a periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Floquet {
    pub period: f64,
    /// Eigenvalues of the monodromy matrix as `(re, im)`, by descending modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// `log|μ_i| / T`, descending.
    pub exponents: Vec<f64>,
    /// `|y(T) − y(0)|_∞ / max(1, |y(0)|_∞)`: how closely the orbit closes.
    pub closure: f64,
    pub stats: Stats,
}

/// Floquet analysis of the periodic orbit through the attractor reached from `y0`.
///
/// From `(t0, y0)` (already on the attractor) the state runs to a crossing of the section
/// `g(y) = 0` in `direction`, then on over `crossings` further crossings, which fixes the
/// period `T`. The monodromy matrix is then `Y(T)` from `Y(0) = I`, integrated with the
/// tangent columns inside the error control, its eigenvalues the multipliers (faer).
pub fn floquet<P: JacobianDerivative<N>, G: Fn(&[f64; N]) -> f64 + Copy, const N: usize>(
    problem: &P,
    cfg: &Config,
    t0: f64,
    y0: [f64; N],
    g: G,
    direction: Direction,
    crossings: usize,
    t_max: f64,
) -> Result<Floquet, LyapunovError> {
    if crossings == 0 {
        return Err(LyapunovError::InvalidSettings {
            field: "crossings",
            reason: "must be >= 1".into(),
        });
    }
    let mut s = Rodas::new(problem, cfg.clone(), t0, y0)?;
    s.set_stop_time(t0 + t_max)?;
    let found = section_crossings(&mut s, g, direction, crossings + 1)?
        .ok_or(LyapunovError::NoCrossing { t: t0, t_max })?;
    let start = found[0];
    let period = found[crossings].t - start.t;
    let mut stats = *s.stats();
    let mut m = Rodas::new(problem, cfg.clone(), start.t, start.y)?;
    let mut id = vec![[0.0; N]; N];
    for (i, c) in id.iter_mut().enumerate() {
        c[i] = 1.0;
    }
    m.set_tangents(&id)?;
    let y_t = m.integrate_to(start.t + period)?;
    stats += *m.stats();
    let scale = start.y.iter().fold(1.0f64, |a, x| a.max(x.abs()));
    let closure = y_t
        .iter()
        .zip(start.y.iter())
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
        / scale;
    let mult = multipliers(m.tangents())?;
    let exponents = mult
        .iter()
        .map(|&(re, im)| re.hypot(im).ln() / period)
        .collect();
    Ok(Floquet {
        period,
        multipliers: mult,
        exponents,
        closure,
        stats,
    })
}

/// The first `n` crossings of `g(y) = 0` in `direction` as `s` steps on; `None` if its stop
/// time comes first.
fn section_crossings<P: Problem<N>, G: Fn(&[f64; N]) -> f64, const N: usize>(
    s: &mut Rodas<'_, P, N>,
    g: G,
    direction: Direction,
    n: usize,
) -> Result<Option<Vec<Crossing<N>>>, SolverError> {
    let mut ev = EventDetector::new(g, direction);
    ev.prime(s);
    let mut found = Vec::with_capacity(n);
    while found.len() < n {
        let out = s.step()?;
        if let Some(c) = ev.check(s) {
            found.push(c);
        }
        if out == StepOutcome::ReachedStop && found.len() < n {
            return Ok(None);
        }
    }
    Ok(Some(found))
}

/// Eigenvalues of the monodromy matrix (column `c` the tangent started from `e_c`) as
/// `(re, im)`, by descending modulus.
fn multipliers<const N: usize>(cols: &[[f64; N]]) -> Result<Vec<(f64, f64)>, LyapunovError> {
    let mono = faer::Mat::<f64>::from_fn(N, N, |i, j| cols[j][i]);
    let ev = mono
        .eigenvalues()
        .map_err(|e| LyapunovError::InvalidSettings {
            field: "monodromy",
            reason: format!("eigenvalues failed: {e:?}"),
        })?;
    let mut mult: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
    mult.sort_by(|a, b| {
        b.0.hypot(b.1)
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    });
    Ok(mult)
}
