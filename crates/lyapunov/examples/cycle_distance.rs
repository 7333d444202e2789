//! How close does a trajectory stay to the Newton-certified long cycle of (1e-2, 1e-4, 4)
//! (the golden file `tests/data/tape-cycle-1e-2-1e-4-4.json`, 34 crossings, T ≈ 0.2342 s,
//! leading Poincaré multiplier 0.185)? Started on the cycle's first section point, the
//! integrator runs `T` s; each upward crossing of v = V is compared with the nearest of the
//! cycle's 34 points (largest component relative to the golden file's scales), and the
//! median, 90th percentile and largest distance are printed per tenth of the run.
//!
//! A lag-p repeat distance measures whether an integrator's errors repeat with the orbit; the
//! distance to the certified cycle measures how far the computed trajectory is from the
//! orbit it approximates, which is what a convergent integrator must shrink with `rtol`.
//!
//! `cargo run --profile ci -p peel-lyapunov --example cycle_distance -- [T] [rodas|ndf] rtol...`
//! (defaults 20 s, ndf, rtol 1e-8 1e-10 1e-12; atol = rtol · 1e-2).

use peel_lyapunov::{shoot, CoordinateSection, ShootingSettings};
use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector, StepView};
use peel_solver::{Bdf, Problem, Rodas, RodasConfig, StepOutcome};

const GOLDEN: &str = include_str!("../tests/data/tape-cycle-1e-2-1e-4-4.json");

fn crossings<S: StepView<4>>(
    mut s: S,
    mut adv: impl FnMut(&mut S) -> StepOutcome,
) -> Vec<[f64; 3]> {
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    ev.prime(&s);
    let mut pts = vec![];
    loop {
        let out = adv(&mut s);
        if let Some(c) = ev.check(&s) {
            pts.push([c.y[0], c.y[1], c.y[2]]);
        }
        if out == StepOutcome::ReachedStop {
            return pts;
        }
    }
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let t_end: f64 = a.first().map_or(20.0, |s| s.parse().expect("T"));
    let which = a.get(1).map_or("ndf", String::as_str).to_owned();
    let mut rtols: Vec<f64> = a.iter().skip(2).map(|s| s.parse().expect("rtol")).collect();
    if rtols.is_empty() {
        rtols = vec![1e-8, 1e-10, 1e-12];
    }
    let g: serde_json::Value = serde_json::from_str(GOLDEN).expect("golden file");
    let cycle: Vec<[f64; 3]> = g["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| std::array::from_fn(|c| p[c].as_f64().expect("number")))
        .collect();
    let scale: [f64; 3] = std::array::from_fn(|c| g["scale"][c].as_f64().expect("scale"));
    let start = [cycle[0][0], cycle[0][1], cycle[0][2], 4.0];
    let model = TapeModel::new(Params::new(1e-2, 1e-4, 4.0).expect("parameters")).expect("model");
    if which == "minv" {
        // The smallest v between consecutive crossings over one period, Rodas4 at rtol[0].
        let cfg = RodasConfig::default()
            .with_rtol(rtols[0])
            .with_atol(rtols[0] * 1e-2)
            .with_max_steps(u64::MAX);
        let mut r = Rodas::new(&model, cfg, 0.0, start).expect("Rodas4");
        r.set_stop_time(t_end).expect("stop");
        let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
        ev.prime(&r);
        let (mut vmin, mut tmin, mut steps) = (f64::INFINITY, 0.0, 0u64);
        loop {
            let out = r.step().expect("step");
            steps += 1;
            if r.y()[3] < vmin {
                (vmin, tmin) = (r.y()[3], r.t());
            }
            if let Some(c) = ev.check(&r) {
                println!(
                    "crossing at {:.6} s: min v {vmin:.3e} at {tmin:.6} s, {steps} steps",
                    c.t
                );
                (vmin, steps) = (f64::INFINITY, 0);
            }
            if out == StepOutcome::ReachedStop {
                return;
            }
        }
    }
    if which == "ndfseed" {
        // Newton from the NDF's last 34 crossings after `t_end` s at rtol[0], shot at rtol[1].
        let cfg = RodasConfig::default()
            .with_rtol(rtols[0])
            .with_atol(rtols[0] * 1e-2)
            .with_max_steps(u64::MAX);
        let mut b = Bdf::ndf(&model, cfg.common.clone(), 0.0, start).expect("NDF");
        b.set_stop_time(t_end).expect("stop");
        let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
        ev.prime(&b);
        let mut pts: Vec<(f64, [f64; 4])> = vec![];
        loop {
            let out = b.step().expect("step");
            if let Some(c) = ev.check(&b) {
                pts.push((c.t, c.y));
            }
            if out == StepOutcome::ReachedStop {
                break;
            }
        }
        let n = pts.len();
        let seeds: Vec<[f64; 4]> = pts[n - 35..n - 1].iter().map(|p| p.1).collect();
        let durations: Vec<f64> = pts[n - 35..n].windows(2).map(|w| w[1].0 - w[0].0).collect();
        let sc4 = [scale[0], scale[1], scale[2], 4.0];
        let sec = CoordinateSection {
            index: 3,
            value: 4.0,
            direction: Direction::Rising,
        };
        let rtol = rtols[1];
        let c = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(rtol * 1e-2)
            .with_tangent_tol(rtol, rtol * 1e-2);
        let settings = ShootingSettings {
            tol: 1e-6,
            ..ShootingSettings::default()
        };
        match shoot(&model, &c, &sec, &seeds, &durations, &sc4, &settings) {
            Ok(c) => println!(
                "converged {} residuals {:?} crossings {} T {:.7} mu {:.4}",
                c.converged,
                c.residuals,
                c.crossings,
                c.period,
                c.leading_modulus()
            ),
            Err(e) => println!("{e}"),
        }
        return;
    }
    if which == "eigen" {
        eigen_along(&model, &cycle, rtols[0]);
        return;
    }
    if which == "amplify" {
        amplify(&model, &cycle, &scale, rtols[0]);
        return;
    }
    if which == "shoot" {
        let durations: Vec<f64> = g["durations"]
            .as_array()
            .expect("durations")
            .iter()
            .map(|d| d.as_f64().expect("number"))
            .collect();
        shoot_at(&model, &cycle, &durations, &scale, &rtols);
        return;
    }
    println!("| integrator, rtol | crossings | per tenth of {t_end} s: median / p90 / max distance to the cycle |");
    println!("|---|---|---|");
    for rtol in rtols {
        let cfg = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(rtol * 1e-2)
            .with_max_steps(u64::MAX);
        let pts = if which == "rodas" {
            let mut r = Rodas::new(&model, cfg, 0.0, start).expect("Rodas4");
            r.set_stop_time(t_end).expect("stop");
            crossings(r, |s| s.step().expect("step"))
        } else {
            let mut b = Bdf::ndf(&model, cfg.common.clone(), 0.0, start).expect("NDF");
            b.set_stop_time(t_end).expect("stop");
            crossings(b, |s| s.step().expect("step"))
        };
        let d: Vec<f64> = pts
            .iter()
            .map(|p| {
                cycle
                    .iter()
                    .map(|q| {
                        (0..3)
                            .map(|c| (p[c] - q[c]).abs() / scale[c])
                            .fold(0.0, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let n = d.len();
        let tenths: Vec<String> = (0..10)
            .map(|k| {
                let mut b = d[k * n / 10..(k + 1) * n / 10].to_vec();
                b.sort_by(f64::total_cmp);
                format!(
                    "{:.0e}/{:.0e}/{:.0e}",
                    quantile(&b, 0.5),
                    quantile(&b, 0.9),
                    b[b.len() - 1]
                )
            })
            .collect();
        println!("| {which} {rtol:.0e} | {n} | {} |", tenths.join(" "));
    }
}

/// Newton's method from the golden points at each `rtol` (Rodas4, the shooting's own
/// integrator): whether the converged points agree across tolerances, and the trajectories'
/// distance to each.
fn shoot_at(
    model: &TapeModel,
    cycle: &[[f64; 3]],
    durations: &[f64],
    scale: &[f64; 3],
    rtols: &[f64],
) {
    let sec = CoordinateSection {
        index: 3,
        value: 4.0,
        direction: Direction::Rising,
    };
    let seeds: Vec<[f64; 4]> = cycle.iter().map(|p| [p[0], p[1], p[2], 4.0]).collect();
    let sc4 = [scale[0], scale[1], scale[2], 4.0];
    let mut prev: Option<Vec<[f64; 4]>> = None;
    // Per-point distances, sorted: the largest, the second largest and the median.
    let dist = |a: &[[f64; 4]], b: &[[f64; 4]]| {
        let mut d: Vec<f64> = a
            .iter()
            .zip(b)
            .map(|(p, q)| {
                (0..3)
                    .map(|c| (p[c] - q[c]).abs() / scale[c])
                    .fold(0.0, f64::max)
            })
            .collect();
        d.sort_by(f64::total_cmp);
        let n = d.len();
        if n < 2 {
            return String::from("-");
        }
        format!("{:.1e}/{:.1e}/{:.1e}", d[n - 1], d[n - 2], d[n / 2])
    };
    for &rtol in rtols {
        let cfg = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(rtol * 1e-2)
            .with_tangent_tol(rtol, rtol * 1e-2);
        let settings = ShootingSettings {
            tol: 1e3 * rtol,
            ..ShootingSettings::default()
        };
        match shoot(model, &cfg, &sec, &seeds, durations, &sc4, &settings) {
            Ok(c) => {
                let to_golden = dist(&c.points, &seeds);
                let to_prev = prev
                    .as_ref()
                    .map_or(String::from("-"), |p| dist(&c.points, p));
                println!(
                    "shoot rtol {rtol:.0e}: converged {} residual {:.1e}, crossings {}, T = {:.10} s, \
                     |mu| {:.6}, points (largest/second/median) vs golden {to_golden}, vs previous rtol {to_prev}",
                    c.converged,
                    c.residuals.last().copied().unwrap_or(f64::NAN),
                    c.crossings,
                    c.period,
                    c.leading_modulus()
                );
                prev = Some(c.points.clone());
            }
            Err(e) => println!("shoot rtol {rtol:.0e}: {e}"),
        }
    }
}

/// The next upward crossing of v = V from `y0` (on the section), Rodas4 at `rtol`.
fn next_crossing(model: &TapeModel, rtol: f64, y0: [f64; 4]) -> [f64; 3] {
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    let mut r = Rodas::new(model, cfg, 0.0, y0).expect("Rodas4");
    r.set_stop_time(1.0).expect("stop");
    let mut ev = EventDetector::new(|y: &[f64; 4]| y[3] - 4.0, Direction::Rising);
    ev.prime(&r);
    loop {
        let out = r.step().expect("step");
        if let Some(c) = ev.check(&r) {
            if c.t > 1e-6 {
                return [c.y[0], c.y[1], c.y[2]];
            }
        }
        assert!(out != StepOutcome::ReachedStop, "no crossing");
    }
}

/// How much each segment of the cycle (crossing to crossing) amplifies a perturbation of its
/// start: finite differences of the Poincaré segment maps in the classifier's scaled
/// coordinates, at relative perturbations 1e-8 and 1e-6 of the scales.
fn amplify(model: &TapeModel, cycle: &[[f64; 3]], scale: &[f64; 3], rtol: f64) {
    for (j, p) in cycle.iter().enumerate() {
        let y0 = [p[0], p[1], p[2], 4.0];
        let base = next_crossing(model, rtol, y0);
        let eps_list: &[f64] = if j == 20 {
            &[1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6]
        } else {
            &[1e-8, 1e-6]
        };
        let gains: Vec<String> = eps_list
            .iter()
            .map(|&eps| {
                let g = (0..3)
                    .map(|k| {
                        let mut y = y0;
                        y[k] += eps * scale[k];
                        let e = next_crossing(model, rtol, y);
                        (0..3)
                            .map(|c| (e[c] - base[c]).abs() / scale[c])
                            .fold(0.0, f64::max)
                            / eps
                    })
                    .fold(0.0, f64::max);
                format!("{g:.1e}")
            })
            .collect();
        println!("segment {j:2}: gain {}", gains.join(" / "));
    }
}

/// Along segment 20 (the long one after the burst): the Jacobian's eigenvalues every 2 ms
/// and the running integral of the largest real part, `∫ max Re λ dt`, whose size says how
/// much errors made at one time are amplified later.
fn eigen_along(model: &TapeModel, cycle: &[[f64; 3]], rtol: f64) {
    let p = cycle[20];
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2)
        .with_max_steps(u64::MAX);
    let mut r = Rodas::new(model, cfg, 0.0, [p[0], p[1], p[2], 4.0]).expect("Rodas4");
    r.set_stop_time(0.0834).expect("stop");
    let (mut integral, mut next) = (0.0, 0.0);
    let mut jac = [[0.0; 4]; 4];
    loop {
        let out = r.step().expect("step");
        model.jacobian_inplace(r.y(), &mut jac).expect("J");
        let m = faer::Mat::<f64>::from_fn(4, 4, |i, j| jac[i][j]);
        let mut ev: Vec<(f64, f64)> = m
            .eigenvalues()
            .expect("eigenvalues")
            .into_iter()
            .map(|z| (z.re, z.im))
            .collect();
        ev.sort_by(|a, b| b.0.total_cmp(&a.0));
        integral += ev[0].0 * (r.t() - r.t_prev());
        if r.t() >= next || out == StepOutcome::ReachedStop {
            next += 0.002;
            let e: Vec<String> = ev
                .iter()
                .map(|(a, b)| format!("{a:.3e}{b:+.2e}i"))
                .collect();
            println!(
                "t {:.4} v {:.4e} int {integral:+.2} eig {}",
                r.t(),
                r.y()[3],
                e.join(" ")
            );
        }
        if out == StepOutcome::ReachedStop {
            return;
        }
    }
}
