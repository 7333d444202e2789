//! What one Rodas4 step of the tape model costs, and what it is made of (and, in the
//! interleaved summary, Rodas5P's step against the latency sum of its parts).
//!
//! `cargo bench -p peel-solver --bench step` (criterion; `-- <filter>` selects benches).
//!
//! For `(I, m, V)` = `(1e-2, 0.1, 1)` and `(1e-3, 1e-4, 1)`, `rtol = 1e-8`, `atol = 1e-10`,
//! from the fixed point with `v` raised by 1% and after a 20 s transient:
//!
//! - `integrate/<point>/<T>`: a fresh solver from the post-transient state integrated over
//!   `T` simulated seconds (2 s and 0.2 s): criterion's throughput is accepted steps per (on-CPU)
//!   second; the setup prints the work counters of that interval (steps per simulated second).
//! - `parts/<point>/*`: one continuing `Rodas::step()` on the attractor, and its parts on
//!   states of the same trajectory: `rhs_inplace`, `jacobian_inplace`,
//!   `jacobian_derivative_inplace`, `Lu::factor` of the step's own `W = I/(hγ) − J`, one
//!   `Lu::solve`.
//! - `lu4x4/<point>/*`: `peel_solver::linalg::Lu` against faer 0.24's low-level in-place LU
//!   (`lu_in_place` + `solve_in_place`, preallocated `MemStack`, `Par::Seq`) and its
//!   high-level `partial_piv_lu()`, factor alone and factor + 6 solves (one step's linear
//!   algebra), on `A = I − 0.05 J` with `J` the tape Jacobian at states along the trajectory.
//!
//! Criterion measures on-CPU time of the thread (`CLOCK_THREAD_CPUTIME_ID`, see [`CpuTime`]):
//! the machine is shared and oversubscribed, and wall time includes waiting for a core.
//!
//! After criterion, a `--bench` run also prints an interleaved summary: every item timed in
//! turn over many rounds, median on-CPU and wall ns per item, so that ratios compare figures
//! taken under the same machine load. It adds latency variants of the parts (each call's input
//! depends on the previous output, as the stages of a step do): the throughput loops let the
//! core overlap independent calls, which a step cannot.

mod cpu_time;
mod lu;
mod setup;
mod summary;

use cpu_time::CpuTime;
use criterion::measurement::WallTime;
use criterion::{BenchmarkId, Criterion, Throughput};
use faer::MatRef;
use lu::{check_lu_agree, faer_high_level, hand_lu, six, FaerLowLevel};
use peel_solver::linalg::Lu;
use peel_solver::Problem;
use setup::{Setup, POINTS, POOL};
use std::hint::black_box;
use std::time::Duration;
use summary::summary;

/// Whole intervals: throughput = accepted steps per (on-CPU) second.
fn bench_integrate(c: &mut Criterion<CpuTime>, su: &Setup) {
    let label = su.label;
    let mut g = c.benchmark_group(format!("integrate/{label}"));
    g.throughput(Throughput::Elements(su.stats.n_accepted));
    g.bench_function(BenchmarkId::from_parameter(format!("{}s", su.t_int)), |b| {
        b.iter(|| su.integrate_interval())
    });
    g.finish();
}

/// A continuing step against its parts on states of the same trajectory.
fn bench_parts(c: &mut Criterion<CpuTime>, su: &Setup) {
    let label = su.label;
    let mats_w = su.w_matrices();
    let rhs = su.rhs_vectors();
    let mut g = c.benchmark_group(format!("parts/{label}"));
    {
        let mut s = su.continuing_solver();
        g.bench_function("step", |b| b.iter(|| black_box(s.step().unwrap())));
    }
    let mut i = 0usize;
    g.bench_function("rhs_inplace", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut f = [0.0; 4];
            su.model
                .rhs_inplace(black_box(&su.pool_y[i]), &mut f)
                .unwrap();
            black_box(f)
        })
    });
    g.bench_function("jacobian_inplace", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut j = [[0.0; 4]; 4];
            su.model
                .jacobian_inplace(black_box(&su.pool_y[i]), &mut j)
                .unwrap();
            black_box(j)
        })
    });
    g.bench_function("jacobian_derivative_inplace", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut d = [[[0.0; 4]; 4]; 4];
            su.model
                .jacobian_derivative_inplace(black_box(&su.pool_y[i]), &mut d)
                .unwrap();
            black_box(d)
        })
    });
    g.bench_function("lu_factor", |b| {
        let mut lu = Lu::<4>::zeroed();
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            black_box(lu.factor(black_box(&mats_w[i])));
            black_box(&lu);
        })
    });
    g.bench_function("lu_solve", |b| {
        let mut lu = Lu::<4>::zeroed();
        assert!(lu.factor(&mats_w[0]));
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut x = rhs[i];
            black_box(&lu).solve(black_box(&mut x));
            black_box(x)
        })
    });
    g.finish();
}

/// The hand LU against faer on `A = I − 0.05 J`, factor alone and with a step's six solves.
fn bench_lu(c: &mut Criterion<CpuTime>, su: &Setup) {
    let label = su.label;
    let mats = su.lu_matrices();
    let rhs = su.rhs_vectors();
    check_lu_agree(&mats, &rhs);
    let mut i = 0usize;
    let mut g = c.benchmark_group(format!("lu4x4/{label}"));
    g.bench_function("hand_factor", |b| {
        let mut lu = Lu::<4>::zeroed();
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            black_box(lu.factor(black_box(&mats[i])));
            black_box(&lu);
        })
    });
    g.bench_function("faer_lowlevel_factor", |b| {
        let mut ll = FaerLowLevel::new();
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            ll.factor_and_solve(black_box(&mats[i]), &mut []);
            black_box(&ll.lu);
        })
    });
    g.bench_function("faer_highlevel_factor", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            black_box(
                MatRef::from_row_major_slice(black_box(&mats[i]).as_flattened(), 4, 4)
                    .partial_piv_lu(),
            )
        })
    });
    g.bench_function("hand_factor_6solves", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut bs = six(&rhs, i);
            hand_lu(black_box(&mats[i]), &mut bs);
            black_box(bs)
        })
    });
    g.bench_function("faer_lowlevel_factor_6solves", |b| {
        let mut ll = FaerLowLevel::new();
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut bs = six(&rhs, i);
            ll.factor_and_solve(black_box(&mats[i]), &mut bs);
            black_box(bs)
        })
    });
    g.bench_function("faer_highlevel_factor_6solves", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let mut bs = six(&rhs, i);
            faer_high_level(black_box(&mats[i]), &mut bs);
            black_box(bs)
        })
    });
    g.finish();
}

fn main() {
    // A real bench run (`cargo bench`) passes `--bench`; `cargo test --benches` does not.
    let full = std::env::args().any(|a| a == "--bench");
    let setups: Vec<Setup> = POINTS.into_iter().map(|p| Setup::new(p, full)).collect();
    let mut c = Criterion::default()
        .with_measurement(CpuTime { wall: WallTime })
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30)
        .configure_from_args();
    for su in &setups {
        bench_integrate(&mut c, su);
        bench_parts(&mut c, su);
        bench_lu(&mut c, su);
    }
    c.final_summary();
    // The interleaved summary only in a real bench run.
    if full {
        for su in &setups {
            summary(su);
        }
    }
}
