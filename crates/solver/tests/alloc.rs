//! `Rodas::step()` allocates nothing: a counting global allocator (`stats_alloc`, which wraps
//! `System` and counts in `AtomicUsize`s; the workspace forbids `unsafe_code`, so no own
//! `unsafe impl GlobalAlloc` is possible) is read around thousands of steps of the tape model,
//! state only, with four tangent columns attached, and with an event detector watching; and
//! `Bdf::step()` on the state and with one or four tangent columns re-orthonormalised after
//! every step.
//!
//! Everything runs in one `#[test]`: the counters are global, and a second test thread (or
//! libtest's main thread reporting a finished test) would allocate inside the measured loop.

use peel_model::{Params, TapeModel};
use peel_solver::events::{Direction, EventDetector};
use peel_solver::{Bdf, Method, Problem, Rodas, RodasConfig, StepOutcome, TangentFlow};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;
use std::hint::black_box;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Accepted steps in each measured loop.
const STEPS: u32 = 5_000;

fn model(i: f64, m: f64, v: f64) -> TapeModel {
    TapeModel::new(Params::new(i, m, v).unwrap()).unwrap()
}

/// The fixed point with `v` raised by 1%.
fn start(model: &TapeModel) -> [f64; 4] {
    let mut y = model.fixed_point();
    y[3] *= 1.01;
    y
}

fn config(method: Method) -> RodasConfig {
    RodasConfig::default()
        .with_method(method)
        .with_rtol(1e-8)
        .with_atol(1e-10)
}

/// Runs `STEPS` steps of `s` (plus `each` after every one) with the counters read right around
/// the loop, and fails on any allocation, deallocation or reallocation inside it.
fn assert_steps_allocate_nothing<P: Problem<4>>(
    what: &str,
    s: &mut Rodas<'_, P, 4>,
    mut each: impl FnMut(&Rodas<'_, P, 4>),
) {
    // Far stop time: the loop below must never see `ReachedStop`.
    let accepted_before = s.stats().n_accepted;
    let region = Region::new(GLOBAL);
    for _ in 0..STEPS {
        let out = s.step();
        assert!(
            matches!(out, Ok(StepOutcome::Stepped)),
            "{what}: step failed"
        );
        each(s);
    }
    let change = region.change();
    let accepted = s.stats().n_accepted - accepted_before;
    assert_eq!(accepted, u64::from(STEPS), "{what}");
    assert_no_heap(&format!("{what}: {STEPS} steps touched the heap"), &change);
}

#[test]
fn steps_do_not_allocate() {
    for method in Method::ALL {
        steps_do_not_allocate_with(method);
    }
    bdf_steps_do_not_allocate();
}

/// The NDF/BDF's steps (state only), at both points, after a transient.
fn bdf_steps_do_not_allocate() {
    for (i, m, v) in [(1e-2, 0.1, 1.0), (1e-3, 1e-4, 1.0)] {
        let p = model(i, m, v);
        let mut s = Bdf::ndf(&p, config(Method::Rodas4).common, 0.0, start(&p)).unwrap();
        s.integrate_to(1.0).unwrap();
        let before = s.stats().n_accepted;
        let region = Region::new(GLOBAL);
        for _ in 0..STEPS {
            s.step_until(1e9).unwrap();
        }
        let change = region.change();
        assert_eq!(s.stats().n_accepted - before, u64::from(STEPS));
        assert_no_heap(
            &format!("BDF at ({i}, {m}, {v}): {STEPS} steps touched the heap"),
            &change,
        );
        bdf_tangent_steps_do_not_allocate(&p, (i, m, v));
    }
}

/// Fails when the counted region allocated, reallocated or freed anything.
fn assert_no_heap(what: &str, change: &stats_alloc::Stats) {
    assert_eq!(
        (
            change.allocations,
            change.reallocations,
            change.deallocations
        ),
        (0, 0, 0),
        "{what}: {change:?}"
    );
}

/// Modified Gram–Schmidt, enough of a QR kernel for the allocation count.
fn gram_schmidt(cols: &mut [[f64; 4]], r: &mut [f64]) {
    for j in 0..cols.len() {
        for i in 0..j {
            let d: f64 = (0..4).map(|n| cols[i][n] * cols[j][n]).sum();
            for n in 0..4 {
                cols[j][n] -= d * cols[i][n];
            }
        }
        let norm = cols[j].iter().map(|x| x * x).sum::<f64>().sqrt();
        r[j] = norm;
        cols[j].iter_mut().for_each(|x| *x /= norm);
    }
}

/// The NDF with one and four tangent columns, re-orthonormalised after every step through
/// `TangentFlow::reorthonormalize` (the recombination of the columns' history), as a
/// Lyapunov run does with `tau = 0`.
fn bdf_tangent_steps_do_not_allocate(p: &TapeModel, (i, m, v): (f64, f64, f64)) {
    for k in [1usize, 4] {
        let mut s = Bdf::ndf(p, config(Method::Rodas4).common, 0.0, start(p)).unwrap();
        s.integrate_to(1.0).unwrap();
        let mut cols = [[0.0; 4]; 4];
        for (c, col) in cols.iter_mut().enumerate() {
            col[c] = 1.0;
        }
        s.set_tangents(&cols[..k]).unwrap();
        s.integrate_to(1.1).unwrap();
        s.set_stop_time(1e9).unwrap();
        let before = s.stats().n_accepted;
        let mut r = [0.0; 4];
        let region = Region::new(GLOBAL);
        for _ in 0..STEPS {
            assert_eq!(s.step().unwrap(), StepOutcome::Stepped);
            TangentFlow::reorthonormalize(&mut s, gram_schmidt, &mut r[..k]);
            black_box(&r);
        }
        let change = region.change();
        assert_eq!(s.stats().n_accepted - before, u64::from(STEPS));
        assert_no_heap(
            &format!("BDF, k = {k} tangents at ({i}, {m}, {v}): {STEPS} steps touched the heap"),
            &change,
        );
    }
}

fn steps_do_not_allocate_with(method: Method) {
    let config = || config(method);
    for (i, m, v) in [(1e-2, 0.1, 1.0), (1e-3, 1e-4, 1.0)] {
        let p = model(i, m, v);
        let y0 = start(&p);

        // State only, after a short transient (the first steps may differ in path).
        let mut s = Rodas::new(&p, config(), 0.0, y0).unwrap();
        s.integrate_to(1.0).unwrap();
        s.set_stop_time(1e9).unwrap();
        assert_steps_allocate_nothing(
            &format!("{method:?}, state only at ({i}, {m}, {v})"),
            &mut s,
            |_| {},
        );

        // Four tangent columns, tangent error control on (the default) and off. Attaching the
        // tangents allocates (one Box); only the steps after it are counted.
        for tangent_control in [true, false] {
            let cfg = config().with_tangent_error_control(tangent_control);
            let mut s = Rodas::new(&p, cfg, 0.0, y0).unwrap();
            s.integrate_to(1.0).unwrap();
            let mut id = [[0.0; 4]; 4];
            for (c, col) in id.iter_mut().enumerate() {
                col[c] = 1.0;
            }
            s.set_tangents(&id).unwrap();
            s.set_stop_time(1e9).unwrap();
            let what = format!(
                "{method:?}, k = 4 tangents (control {tangent_control}) at ({i}, {m}, {v})"
            );
            assert_steps_allocate_nothing(&what, &mut s, |s| {
                black_box(s.tangents());
            });
            assert_eq!(s.tangents().len(), 4);
        }

        // The event detector: crossings of v = V located on the dense output after each step.
        let mut s = Rodas::new(&p, config(), 0.0, y0).unwrap();
        s.integrate_to(1.0).unwrap();
        s.set_stop_time(1e9).unwrap();
        let mut ev = EventDetector::new(move |y: &[f64; 4]| y[3] - v, Direction::Either);
        ev.prime(&s);
        let mut crossings = 0u32;
        let mut last_t = f64::NEG_INFINITY;
        let what = format!("{method:?}, event detector at ({i}, {m}, {v})");
        assert_steps_allocate_nothing(&what, &mut s, |s| {
            if let Some(c) = ev.check(s) {
                crossings += 1;
                last_t = black_box(c.t);
            }
        });
        // The check is only meaningful if refinement actually ran.
        assert!(
            crossings > 0,
            "{what}: no crossing of v = V in {STEPS} steps"
        );
        assert!(last_t.is_finite());
    }
}
