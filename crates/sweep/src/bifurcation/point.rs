//! The work of one step of a bifurcation leg: transient, record at the section, `λ1`, band.

use peel_lyapunov::{spectrum, Settings, ZeroMode};
use peel_model::TapeModel;
use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Rodas, RodasConfig, StepOutcome};

use super::format::{Band, BifurcationDef, BifurcationPoint};
use crate::continuation::Step;

/// The largest number of distinct section values told apart; more is `distinct: null`.
const MAX_DISTINCT: usize = 16;
/// Below this `λ1` (1/s) an exponent is not called positive (the classifier's `zero_tol`).
const ZERO_TOL: f64 = 0.01;

/// The point of `step`, started at `seed` (the previous point's final state) or, for a
/// leg's first point, at the perturbed fixed point. Never fails: an error is recorded, the
/// band `failed` and the final state the start, so the leg goes on from there.
pub fn point(def: &BifurcationDef, step: &Step, seed: Option<[f64; 4]>) -> BifurcationPoint {
    let mut p = BifurcationPoint {
        leg: step.leg,
        index: step.index,
        value: step.value,
        band: Band::Failed,
        section: vec![],
        crossings: 0,
        distinct: None,
        lambda1: None,
        lambda1_stderr: None,
        final_state: seed.unwrap_or([0.0; 4]),
        error: None,
        steps: 0,
    };
    if let Err(e) = fill(def, step, seed, &mut p) {
        p.band = Band::Failed;
        p.error = Some(e);
    }
    p
}

fn fill(
    def: &BifurcationDef,
    step: &Step,
    seed: Option<[f64; 4]>,
    p: &mut BifurcationPoint,
) -> Result<(), String> {
    let params = def.params_at(step.value).map_err(|e| e.to_string())?;
    let model = TapeModel::new(params).map_err(|e| e.to_string())?;
    let (start, first) = match seed {
        Some(y) if y[3] > 0.0 && y.iter().all(|x| x.is_finite()) => (y, false),
        _ => (model.perturbed_start(def.perturb), true),
    };
    p.final_state = start;
    let cfg = RodasConfig::default()
        .with_rtol(def.rtol)
        .with_atol(def.atol)
        .with_tangent_tol(def.tangent_tol, def.tangent_tol)
        .with_max_steps(u64::MAX);
    let (v_span, end) = record(def, &model, &cfg, start, first, p)?;
    p.final_state = end;
    if v_span < 1e-5 * params.velocity {
        let st = model.stability().map_err(|e| e.to_string())?;
        p.band = Band::FixedPoint;
        p.lambda1 = Some(st.max_real_part());
        p.lambda1_stderr = Some(0.0);
        return Ok(());
    }
    if def.lyapunov > 0.0 {
        // The two largest exponents: the exact zero and the largest non-trivial one.
        let settings = Settings {
            k: 2,
            zero: ZeroMode::Exact,
            transient: 0.0,
            tangent_transient: 10.0f64.min(def.lyapunov),
            t_measure: def.lyapunov,
            tau: 0.0,
            n_blocks: 10,
            history_dt: 0.0,
            last_from_trace: false,
            ..Settings::default()
        };
        let sp = spectrum(&model, &cfg, 0.0, end, &settings, None).map_err(|e| e.to_string())?;
        p.steps += sp.stats.n_steps;
        let j = (0..sp.exponents.len())
            .find(|&j| Some(j) != sp.zero_index)
            .ok_or("no non-trivial exponent")?;
        p.lambda1 = Some(sp.exponents[j]);
        p.lambda1_stderr = Some(sp.stderr[j]);
    }
    p.band = band(p);
    Ok(())
}

/// Transient (`first_transient` for a leg's `first` point), then the section over
/// `def.record`: the span of `v` over the record and the end state.
fn record(
    def: &BifurcationDef,
    model: &TapeModel,
    cfg: &RodasConfig,
    start: [f64; 4],
    first: bool,
    p: &mut BifurcationPoint,
) -> Result<(f64, [f64; 4]), String> {
    let err = |e: peel_solver::SolverError| e.to_string();
    let k = model.params().constants.k;
    let v_sec = model.params().velocity;
    let mut s = Rodas::new(model, cfg.clone(), 0.0, start).map_err(err)?;
    let transient = if first {
        def.first_transient
    } else {
        def.transient
    };
    if transient > 0.0 {
        s.integrate_to(transient).map_err(err)?;
    }
    s.set_stop_time(transient + def.record).map_err(err)?;
    let mut ev = EventDetector::new(move |y: &[f64; 4]| y[3] - v_sec, Direction::Rising);
    ev.prime(&s);
    let (mut lo, mut hi) = (s.y()[3], s.y()[3]);
    let mut values = std::collections::VecDeque::with_capacity(def.max_points);
    loop {
        let out = s.step().map_err(err)?;
        (lo, hi) = (lo.min(s.y()[3]), hi.max(s.y()[3]));
        if let Some(c) = ev.check(&s) {
            let x = def.variable.of(&c.y, k);
            p.crossings += 1;
            if values.len() == def.max_points {
                values.pop_front();
            }
            values.push_back(x);
        }
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    p.steps += s.stats().n_steps;
    p.section = values.into_iter().collect();
    p.distinct = distinct(&p.section);
    Ok((hi - lo, *s.y()))
}

/// The number of distinct values of `x` (clusters more than `1e-4` of their range apart, or
/// `1e-9` relative for a single value), if at most [`MAX_DISTINCT`] and each seen twice.
fn distinct(x: &[f64]) -> Option<usize> {
    if x.len() < 2 {
        return None;
    }
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let range = s[s.len() - 1] - s[0];
    let gap = (1e-4 * range).max(1e-9 * s[0].abs().max(1e-300));
    let mut clusters = vec![1usize];
    for w in s.windows(2) {
        if w[1] - w[0] > gap {
            clusters.push(1);
        } else {
            *clusters.last_mut().unwrap() += 1;
        }
    }
    (clusters.len() <= MAX_DISTINCT && clusters.iter().all(|&c| c >= 2)).then_some(clusters.len())
}

fn band(p: &BifurcationPoint) -> Band {
    let positive = match (p.lambda1, p.lambda1_stderr) {
        (Some(l), Some(se)) => l > ZERO_TOL.max(3.0 * se),
        _ => false,
    };
    match (p.distinct, positive) {
        (_, true) => Band::Chaotic,
        (Some(_), false) => Band::Periodic,
        (None, false) => Band::Aperiodic,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distinct_values_are_clusters_seen_twice() {
        assert_eq!(distinct(&[1.0, 2.0, 1.0, 2.0, 1.0 + 1e-7]), Some(2));
        assert_eq!(distinct(&[1.0, 2.0, 3.0]), None, "each seen once");
        let spread: Vec<f64> = (0..100).map(|i| (i as f64 * 0.618).fract()).collect();
        assert_eq!(distinct(&spread), None);
        assert_eq!(distinct(&[5.0, 5.0]), Some(1));
    }
}
