//! How far apart do section points one period apart lie, on Rodas4 and on the NDF? A cycle
//! whose section points repeat only to the integrator's noise, amplified along the orbit, is
//! a cycle to the classifier only if that noise is below `section_tol`.
//!
//! `cargo run --release -p peel-lyapunov --example section_noise -- I m V p [rtol] [T] [which]`
//! (`p` = 0: the lag, up to 3000 crossings, at which the last 200 points repeat best)
//! integrates `T` s (default 400) from the fixed point with v raised 1% (the classifier's
//! `fixed_point` start), at `rtol` (default 1e-8, atol = rtol·1e-2), on Rodas4 and the NDF
//! (`which` = `rodas`, `ndf` or `both`, the default). It collects the upward crossings of
//! v = V (located on the integrator's dense output, and again on the cubic Hermite interpolant
//! of the step's ends, which no integrator's interpolant enters) and prints the largest
//! relative distance between points `p` crossings apart, per block of 8000 crossings and over
//! the last 200, per component (α, ω, u) on the scale the classifier uses. It also prints how
//! far the steps of the second half reach into the expanding directions, `h · max(Re λ(J), 0)`.

use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector, StepView};
use peel_solver::{Bdf, Problem, Rodas, RodasConfig, StepOutcome};

/// Section points located on the dense output and on the Hermite interpolant.
struct Points {
    dense: Vec<[f64; 3]>,
    hermite: Vec<[f64; 3]>,
    /// `h · max(Re λ(J(y_prev)), 0)` of every step in the second half of the run.
    growth: Vec<f64>,
}

/// The crossing of `v = V` on the cubic Hermite interpolant of the last step's ends.
fn hermite_crossing<S: StepView<4>>(s: &S, model: &TapeModel, v: f64) -> [f64; 3] {
    let (y0, y1) = (*s.y_prev(), *s.y());
    let (mut f0, mut f1) = ([0.0; 4], [0.0; 4]);
    model.rhs_inplace(&y0, &mut f0).expect("rhs");
    model.rhs_inplace(&y1, &mut f1).expect("rhs");
    let h = s.t() - s.t_prev();
    let at = |th: f64| -> [f64; 4] {
        let h00 = (1.0 + 2.0 * th) * (1.0 - th).powi(2);
        let h10 = th * (1.0 - th).powi(2);
        let h01 = th * th * (3.0 - 2.0 * th);
        let h11 = th * th * (th - 1.0);
        std::array::from_fn(|i| h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i])
    };
    let (mut a, mut b) = (0.0, 1.0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if at(m)[3] < v {
            a = m;
        } else {
            b = m;
        }
    }
    let y = at(b);
    [y[0], y[1], y[2]]
}

fn collect<S: StepView<4>>(
    model: &TapeModel,
    mut s: S,
    mut advance: impl FnMut(&mut S) -> StepOutcome,
    v: f64,
    t_end: f64,
) -> Points {
    let mut ev = EventDetector::new(move |y: &[f64; 4]| y[3] - v, Direction::Rising);
    ev.prime(&s);
    let mut p = Points {
        dense: vec![],
        hermite: vec![],
        growth: vec![],
    };
    let mut jac = [[0.0; 4]; 4];
    loop {
        let out = advance(&mut s);
        if s.t() > 0.5 * t_end {
            model
                .jacobian_inplace(s.y_prev(), &mut jac)
                .expect("Jacobian");
            let re = peel_solver::growth::max_real_part(&jac).max(0.0);
            p.growth.push(re * (s.t() - s.t_prev()));
        }
        if let Some(c) = ev.check(&s) {
            p.dense.push([c.y[0], c.y[1], c.y[2]]);
            p.hermite.push(hermite_crossing(&s, model, v));
        }
        if out == StepOutcome::ReachedStop {
            return p;
        }
    }
}

/// The lag up to `max_lag` at which the last 200 points lie closest to their predecessors
/// (the largest scaled distance over the 200 and the components, minimised).
fn best_lag(pts: &[[f64; 3]], max_lag: usize) -> usize {
    let n = pts.len();
    let sc = scales(&pts[n - 200..]);
    let worst = |p: usize| {
        (n - 200..n)
            .flat_map(|i| lag_distance(pts, &sc, i, p))
            .fold(0.0, f64::max)
    };
    (1..=max_lag.min(n - 200))
        .min_by(|&a, &b| worst(a).total_cmp(&worst(b)))
        .expect("a lag")
}

/// `|x_i − x_{i−p}|` per component, on the scales `sc`.
fn lag_distance(pts: &[[f64; 3]], sc: &[f64; 3], i: usize, p: usize) -> [f64; 3] {
    std::array::from_fn(|c| (pts[i][c] - pts[i - p][c]).abs() / sc[c])
}

/// The classifier's scales (`Section::scales`): magnitudes with floors.
fn scales(pts: &[[f64; 3]]) -> [f64; 3] {
    let mut sc = [1e-3, 1e-3, 1e-6];
    for q in pts {
        for c in 0..3 {
            sc[c] = f64::max(sc[c], q[c].abs());
        }
    }
    sc
}

fn report(name: &str, pts: &[[f64; 3]], p: usize) {
    let n = pts.len();
    // p = 0: the best lag up to 3000 crossings.
    let p = if p == 0 { best_lag(pts, 3000) } else { p };
    assert!(n > 200 + p, "{name}: only {n} crossings");
    let sc = scales(&pts[n - 200..]);
    let dist = |i: usize| lag_distance(pts, &sc, i, p);
    let blocks: Vec<String> = (p..n)
        .step_by(8000)
        .map(|b| {
            let m = (b..(b + 8000).min(n))
                .map(|i| dist(i).into_iter().fold(0.0, f64::max))
                .fold(0.0, f64::max);
            format!("{m:.1e}")
        })
        .collect();
    let mut last = [0.0f64; 3];
    for i in n - 200..n {
        let d = dist(i);
        for c in 0..3 {
            last[c] = last[c].max(d[c]);
        }
    }
    println!(
        "{name}: {n} crossings; lag-{p} distance per 8000 crossings: {}",
        blocks.join(" ")
    );
    println!(
        "{name}: over the last 200 (α, ω, u): {:.2e} {:.2e} {:.2e}",
        last[0], last[1], last[2]
    );
}

/// How far the steps reach into the expanding directions: an implicit method damps a mode
/// with `h · Re λ` beyond a few where the true solution grows, and no error estimate that
/// compares two such solutions sees it.
fn growth(name: &str, mut g: Vec<f64>) {
    g.sort_by(f64::total_cmp);
    let n = g.len();
    let above = |c: f64| g.iter().filter(|&&x| x > c).count() as f64 / n as f64;
    println!(
        "{name}: {n} steps in the second half; h·Re λ+ median {:.2e}, p99 {:.2e}, max {:.2e}; \
         fraction above 0.5 / 1 / 2: {:.1e} / {:.1e} / {:.1e}",
        g[n / 2],
        g[n * 99 / 100],
        g[n - 1],
        above(0.5),
        above(1.0),
        above(2.0)
    );
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().expect("a number"));
    let (inertia, mass, v) = (num(0, f64::NAN), num(1, f64::NAN), num(2, f64::NAN));
    let model = TapeModel::new(Params::new(inertia, mass, v).expect("parameters")).expect("model");
    let p = num(3, f64::NAN) as usize;
    let rtol = num(4, 1e-8);
    let t_end = num(5, 400.0);
    let which = a.get(6).map_or("both", String::as_str);
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    let mut y0 = model.fixed_point();
    y0[3] *= 1.01;
    if which != "ndf" {
        let mut r = Rodas::new(&model, cfg.clone(), 0.0, y0).expect("Rodas4");
        r.set_stop_time(t_end).expect("stop time");
        let pts = collect(&model, r, |s| s.step().expect("step"), v, t_end);
        growth("rodas4", pts.growth);
        report("rodas4, dense output", &pts.dense, p);
        report("rodas4, Hermite     ", &pts.hermite, p);
    }
    if which != "rodas" {
        let mut b = Bdf::ndf(&model, cfg.common, 0.0, y0).expect("NDF");
        b.set_stop_time(t_end).expect("stop time");
        let pts = collect(&model, b, |s| s.step().expect("step"), v, t_end);
        growth("ndf", pts.growth);
        report("ndf, dense output   ", &pts.dense, p);
        report("ndf, Hermite        ", &pts.hermite, p);
    }
}
