//! The interleaved summary of a `--bench` run: every item timed in turn over many rounds, so
//! that ratios compare figures taken under the same machine load, and the figures derived
//! from them.

use crate::lu::{faer_high_level, hand_lu, six, FaerLowLevel};
use crate::setup::{Setup, POOL};
use cpu_time::ThreadTime;
use peel_solver::linalg::Lu;
use peel_solver::Method;
use peel_solver::{Problem, Stats};
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 41;

/// One timed item: its name, calls per round, and the call (given the call's index).
struct Item<'a> {
    name: &'static str,
    calls: u32,
    run: Box<dyn FnMut(usize) + 'a>,
}

impl<'a> Item<'a> {
    fn new(name: &'static str, calls: u32, run: impl FnMut(usize) + 'a) -> Self {
        Item {
            name,
            calls,
            run: Box::new(run),
        }
    }
}

/// The inputs the items cycle through, taken from the trajectory.
struct Inputs {
    /// The step's own `W = I/(hγ) − J`.
    mats_w: Vec<[[f64; 4]; 4]>,
    /// `I − 0.05 J`, the LU comparison's matrices.
    mats: Vec<[[f64; 4]; 4]>,
    rhs: Vec<[f64; 4]>,
}

pub fn summary(su: &Setup) {
    let inp = Inputs {
        mats_w: su.w_matrices(),
        mats: su.lu_matrices(),
        rhs: su.rhs_vectors(),
    };
    let mut s = su.continuing_solver();
    let st0 = *s.stats();
    let mut s5 = su.continuing_solver_with(Method::Rodas5p);
    let st5_0 = *s5.stats();
    let mut items = vec![
        Item::new("integrate interval (per call)", 1, |_| {
            black_box(su.integrate_interval());
        }),
        Item::new("step (continuing)", 2_000, |_| {
            black_box(s.step().unwrap());
        }),
    ];
    items.extend(part_items(su, &inp));
    items.extend(lu_items(&inp));
    items.push(Item::new("2 powf (controller)", 20_000, |j| {
        // The controller's two powers per accepted step (err^-β1 · err_prev^β2).
        let e = black_box(0.01 + (j & 1023) as f64 * 1e-3);
        black_box(black_box(e).powf(-0.175) * black_box(e * 0.5).powf(0.1));
    }));
    items.extend(latency_items(su, &inp));
    // Rodas5P's continuing step, last so that the indices above stay.
    items.push(Item::new("step rodas5p (continuing)", 2_000, |_| {
        black_box(s5.step().unwrap());
    }));
    let (wall, med) = interleaved(&mut items, ROUNDS);
    let names: Vec<&str> = items.iter().map(|i| i.name).collect();
    drop(items);
    let st = *s.stats();
    report(su, &names, &wall, &med, &st0, &st);
    rodas5p_breakdown(&med, &st5_0, s5.stats());
}

/// Rodas5P's continuing step against the latency sum of its parts: 8 rhs (7 stages and the
/// new state's), 1 Jacobian, 1 LU, 8 solves per attempt.
fn rodas5p_breakdown(med: &[f64], st0: &Stats, st: &Stats) {
    let attempts = (st.n_steps - st0.n_steps) as f64 / (st.n_accepted - st0.n_accepted) as f64;
    let m = &med[1..];
    let (rhs_l, jac_l, sol_l) = (m[10], m[11], m[12]);
    let fac_l = m[13] - sol_l;
    let step = *med.last().unwrap();
    let parts = attempts * (8.0 * rhs_l + fac_l + 8.0 * sol_l) + jac_l;
    println!(
        "step rodas5p (continuing) {step:.1} ns on-CPU ({attempts:.3} attempts per accepted \
         step), {:.2}x the Rodas4 step; sum of its parts by latency (8 rhs + 1 jac + 1 LU + \
         8 solves) {parts:.1} ns = {:.0}% of the step",
        step / m[0],
        100.0 * parts / step
    );
}

/// The parts of a step on states of the trajectory, each call independent of the last.
fn part_items<'a>(su: &'a Setup, inp: &'a Inputs) -> Vec<Item<'a>> {
    let (model, pool) = (&su.model, &su.pool_y);
    let mut lu = Lu::<4>::zeroed();
    let mut lu_s = Lu::<4>::zeroed();
    assert!(lu_s.factor(&inp.mats_w[0]));
    vec![
        Item::new("rhs_inplace", 20_000, move |j| {
            let mut f = [0.0; 4];
            model
                .rhs_inplace(black_box(&pool[j & (POOL - 1)]), &mut f)
                .unwrap();
            black_box(f);
        }),
        Item::new("jacobian_inplace", 20_000, move |j| {
            let mut m = [[0.0; 4]; 4];
            model
                .jacobian_inplace(black_box(&pool[j & (POOL - 1)]), &mut m)
                .unwrap();
            black_box(m);
        }),
        Item::new("jacobian_derivative_inplace", 5_000, move |j| {
            let mut d = [[[0.0; 4]; 4]; 4];
            model
                .jacobian_derivative_inplace(black_box(&pool[j & (POOL - 1)]), &mut d)
                .unwrap();
            black_box(d);
        }),
        Item::new("Lu::factor (W)", 20_000, move |j| {
            black_box(lu.factor(black_box(&inp.mats_w[j & (POOL - 1)])));
            black_box(&lu);
        }),
        Item::new("Lu::solve", 20_000, move |j| {
            let mut x = inp.rhs[j & (POOL - 1)];
            black_box(&lu_s).solve(black_box(&mut x));
            black_box(x);
        }),
    ]
}

/// One step's linear algebra (LU + 6 solves), hand-written against faer.
fn lu_items(inp: &Inputs) -> Vec<Item<'_>> {
    let mut ll = FaerLowLevel::new();
    vec![
        Item::new("hand LU + 6 solves", 20_000, |j| {
            let mut bs = six(&inp.rhs, j & (POOL - 1));
            hand_lu(black_box(&inp.mats[j & (POOL - 1)]), &mut bs);
            black_box(bs);
        }),
        Item::new("faer low-level LU + 6 solves", 5_000, move |j| {
            let mut bs = six(&inp.rhs, j & (POOL - 1));
            ll.factor_and_solve(black_box(&inp.mats[j & (POOL - 1)]), &mut bs);
            black_box(bs);
        }),
        Item::new("faer high-level LU + 6 solves", 2_000, |j| {
            let mut bs = six(&inp.rhs, j & (POOL - 1));
            faer_high_level(black_box(&inp.mats[j & (POOL - 1)]), &mut bs);
            black_box(bs);
        }),
    ]
}

/// Latency variants of the parts: each call's input depends on the previous call's output
/// (through `z = 0`, which the compiler cannot fold), as the stages of a step do, so the core
/// cannot overlap consecutive calls as it does in the throughput loops.
fn latency_items<'a>(su: &'a Setup, inp: &'a Inputs) -> Vec<Item<'a>> {
    let (model, pool) = (&su.model, &su.pool_y);
    let z = black_box(0.0);
    let mut lu_s = Lu::<4>::zeroed();
    assert!(lu_s.factor(&inp.mats_w[0]));
    let mut lu_c = Lu::<4>::zeroed();
    let (mut carry, mut carry_j, mut carry_s, mut carry_fs) =
        ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
    vec![
        Item::new("rhs_inplace (latency chain)", 20_000, move |j| {
            let mut y = pool[j & (POOL - 1)];
            for n in 0..4 {
                y[n] += z * carry[n];
            }
            model.rhs_inplace(&y, &mut carry).unwrap();
        }),
        Item::new("jacobian_inplace (latency chain)", 20_000, move |j| {
            let mut y = pool[j & (POOL - 1)];
            for n in 0..4 {
                y[n] += z * carry_j[n];
            }
            let mut m = [[0.0; 4]; 4];
            model.jacobian_inplace(&y, &mut m).unwrap();
            carry_j = m[3];
        }),
        Item::new("Lu::solve (latency chain)", 20_000, move |j| {
            let mut x = inp.rhs[j & (POOL - 1)];
            for n in 0..4 {
                x[n] += z * carry_s[n];
            }
            lu_s.solve(&mut x);
            carry_s = x;
        }),
        Item::new("Lu::factor + solve (latency chain)", 20_000, move |j| {
            let mut w = inp.mats_w[j & (POOL - 1)];
            w[0][0] += z * carry_fs[0];
            w[3][3] += z * carry_fs[3];
            assert!(lu_c.factor(&w));
            let mut x = inp.rhs[j & (POOL - 1)];
            lu_c.solve(&mut x);
            carry_fs = x;
        }),
    ]
}

/// Median ns per call of each item, items timed in turn (round robin) so they share the load:
/// `(wall, on-CPU)`. On-CPU time (`CLOCK_THREAD_CPUTIME_ID`) leaves out the time spent
/// waiting for a core on the oversubscribed machine; wall time of a long batch includes it.
fn interleaved(items: &mut [Item<'_>], rounds: usize) -> (Vec<f64>, Vec<f64>) {
    let mut wall = vec![Vec::with_capacity(rounds); items.len()];
    let mut cpu = vec![Vec::with_capacity(rounds); items.len()];
    for r in 0..rounds + 1 {
        for (k, item) in items.iter_mut().enumerate() {
            let n = item.calls;
            let c = ThreadTime::now();
            let t = Instant::now();
            for j in 0..n as usize {
                (item.run)(j);
            }
            let ns = t.elapsed().as_nanos() as f64 / f64::from(n);
            let cpu_ns = c.elapsed().as_nanos() as f64 / f64::from(n);
            if r > 0 {
                // Round 0 is warm-up.
                wall[k].push(ns);
                cpu[k].push(cpu_ns);
            }
        }
    }
    let med = |v: Vec<Vec<f64>>| -> Vec<f64> {
        v.into_iter()
            .map(|mut v| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            })
            .collect()
    };
    (med(wall), med(cpu))
}

/// The table of medians, the interval's throughput, and the step's breakdown into its parts.
fn report(su: &Setup, names: &[&str], wall: &[f64], med: &[f64], st0: &Stats, st: &Stats) {
    println!(
        "\n== interleaved summary {} ({ROUNDS} rounds, median ns per call; derived figures from CPU time) ==",
        su.label
    );
    println!("{:<36} {:>14} {:>14}", "item", "on-CPU ns", "wall ns");
    for ((name, m), w) in names.iter().zip(med).zip(wall) {
        println!("{name:<36} {m:>14.1} {w:>14.1}");
    }
    let n_int = su.stats.n_accepted as f64;
    for (what, t) in [("on-CPU", med[0]), ("wall", wall[0])] {
        println!(
            "interval {} s ({what}): {} accepted steps ({:.0} per simulated s), {:.1} ns per step, \
             {:.0} steps per second, {:.3} s per simulated s",
            su.t_int,
            su.stats.n_accepted,
            n_int / su.t_int,
            t / n_int,
            n_int / (t * 1e-9),
            t * 1e-9 / su.t_int
        );
    }
    breakdown(su, med, st0, st);
}

/// The step against the sum of its parts, by throughput and by latency, and its counters.
fn breakdown(su: &Setup, med: &[f64], st0: &Stats, st: &Stats) {
    let attempts_per_step =
        (st.n_steps - st0.n_steps) as f64 / (st.n_accepted - st0.n_accepted) as f64;
    let n_int = su.stats.n_accepted as f64;
    let interval_step_ns = med[0] / n_int;
    let med = &med[1..];
    let (step_ns, rhs_ns, jac_ns, fac_ns, sol_ns) = (med[0], med[1], med[2], med[4], med[5]);
    let parts = 6.0 * rhs_ns + jac_ns + fac_ns + 6.0 * sol_ns;
    let parts_att = attempts_per_step * (6.0 * rhs_ns + fac_ns + 6.0 * sol_ns) + jac_ns;
    println!(
        "sum of parts (6 rhs + 1 jac + 1 LU + 6 solves) {parts:.1} ns = {:.0}% of the step; \
         with {attempts_per_step:.3} attempts per accepted step {parts_att:.1} ns = {:.0}%; \
         rest (controller, stage sums, error norm) {:.1} ns",
        100.0 * parts / step_ns,
        100.0 * parts_att / step_ns,
        step_ns - parts_att
    );
    println!(
        "6 rhs {:.0}%, jac {:.0}%, LU {:.0}%, 6 solves {:.0}% of the step",
        100.0 * 6.0 * rhs_ns / step_ns,
        100.0 * jac_ns / step_ns,
        100.0 * fac_ns / step_ns,
        100.0 * 6.0 * sol_ns / step_ns
    );
    println!(
        "LU + 6 solves: faer low-level / hand = {:.1}x, faer high-level / hand = {:.1}x",
        med[7] / med[6],
        med[8] / med[6]
    );
    println!(
        "controller's 2 powf: {:.0}% of the step",
        100.0 * med[9] / step_ns
    );
    let (rhs_l, jac_l, sol_l) = (med[10], med[11], med[12]);
    let fac_l = med[13] - sol_l;
    let parts_l = attempts_per_step * (6.0 * rhs_l + fac_l + 6.0 * sol_l) + jac_l;
    println!(
        "step (continuing) {step_ns:.1} ns on-CPU; step within integrate_to over the interval \
         {interval_step_ns:.1} ns on-CPU (ratio {:.2})",
        interval_step_ns / step_ns
    );
    println!(
        "latency: rhs {rhs_l:.1}, jac {jac_l:.1}, LU factor {fac_l:.1}, solve {sol_l:.1} ns; \
         sum of parts by latency {parts_l:.1} ns = {:.0}% of the step \
         (6 rhs {:.0}%, jac {:.0}%, LU {:.0}%, 6 solves {:.0}%)",
        100.0 * parts_l / step_ns,
        100.0 * 6.0 * rhs_l / step_ns,
        100.0 * jac_l / step_ns,
        100.0 * fac_l / step_ns,
        100.0 * 6.0 * sol_l / step_ns
    );
    println!(
        "continuing-step counters: {} accepted, {} attempts, {} rejected ({} domain)",
        st.n_accepted - st0.n_accepted,
        st.n_steps - st0.n_steps,
        st.n_rejected - st0.n_rejected,
        st.n_domain_rejections - st0.n_domain_rejections
    );
}
