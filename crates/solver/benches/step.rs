//! What one Rodas4 step of the tape model costs, and what it is made of.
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

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BenchmarkId, Criterion, Throughput};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor as faer_factor, solve as faer_solve};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Par};
use peel_model::{Params, TapeModel};
use peel_solver::linalg::Lu;
use peel_solver::{Config, Problem, Rodas, Stats};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// `(label, I, m, V, measured interval T)`.
const POINTS: [(&str, f64, f64, f64, f64); 2] = [
    ("I1e-2_m1e-1_V1", 1e-2, 0.1, 1.0, 2.0),
    ("I1e-3_m1e-4_V1", 1e-3, 1e-4, 1.0, 0.2),
];
const T_TRANSIENT: f64 = 20.0;
const GAMMA: f64 = 0.25;
/// States kept from the trajectory (a power of two, for cheap cycling).
const POOL: usize = 1024;

fn config() -> Config {
    Config::default().with_rtol(1e-8).with_atol(1e-10)
}

/// The model, the state after the transient, and states sampled along the next `t_int`
/// seconds with the step size taken from each, plus the work counters of that interval.
struct Setup {
    label: &'static str,
    model: TapeModel,
    /// Start of the measured interval (the end of the transient).
    t0: f64,
    t_int: f64,
    y_start: [f64; 4],
    pool_y: Vec<[f64; 4]>,
    pool_h: Vec<f64>,
    stats: Stats,
}

impl Setup {
    /// `full`: the bench run; otherwise (`cargo test --benches`) a short smoke version.
    fn new((label, i, m, v, t_int): (&'static str, f64, f64, f64, f64), full: bool) -> Self {
        let (t0, t_int) = if full {
            (T_TRANSIENT, t_int)
        } else {
            (0.2, t_int / 100.0)
        };
        let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
        let mut y0 = model.fixed_point();
        y0[3] *= 1.01;
        let mut s = Rodas::new(&model, config(), 0.0, y0).unwrap();
        let y_start = s.integrate_to(t0).unwrap();
        // The measured interval once, from a fresh solver exactly as the bench does it.
        let mut s = Rodas::new(&model, config(), t0, y_start).unwrap();
        s.set_stop_time(t0 + t_int).unwrap();
        let mut ys = Vec::new();
        let mut hs = Vec::new();
        loop {
            let y = *s.y();
            let out = s.step().unwrap();
            ys.push(y);
            hs.push(s.t() - s.t_prev());
            if out == peel_solver::StepOutcome::ReachedStop {
                break;
            }
        }
        let stats = *s.stats();
        let n = ys.len();
        let pool_y: Vec<_> = (0..POOL).map(|k| ys[k * n / POOL]).collect();
        let pool_h: Vec<_> = (0..POOL).map(|k| hs[k * n / POOL]).collect();
        eprintln!(
            "[setup {label}] T = {t_int} s after {t0} s: {} accepted ({:.0} per simulated s), \
             {} attempts, {} rejected ({} domain), rhs {}, jac {}, lu {}, solve {}; h in [{:.2e}, {:.2e}]",
            stats.n_accepted,
            stats.n_accepted as f64 / t_int,
            stats.n_steps,
            stats.n_rejected,
            stats.n_domain_rejections,
            stats.n_rhs,
            stats.n_jac,
            stats.n_lu,
            stats.n_solve,
            hs.iter().cloned().fold(f64::INFINITY, f64::min),
            hs.iter().cloned().fold(0.0, f64::max),
        );
        Setup {
            label,
            model,
            t0,
            t_int,
            y_start,
            pool_y,
            pool_h,
            stats,
        }
    }

    fn integrate_interval(&self) -> u64 {
        let mut s = Rodas::new(&self.model, config(), self.t0, self.y_start).unwrap();
        black_box(s.integrate_to(self.t0 + self.t_int).unwrap());
        s.stats().n_accepted
    }

    /// A solver on the attractor that can step for ever.
    fn continuing_solver(&self) -> Rodas<'_, TapeModel, 4> {
        let mut s = Rodas::new(&self.model, config(), self.t0, self.y_start).unwrap();
        s.set_stop_time(1e15).unwrap();
        s
    }

    fn jacobians(&self) -> Vec<[[f64; 4]; 4]> {
        self.pool_y
            .iter()
            .map(|y| {
                let mut j = [[0.0; 4]; 4];
                self.model.jacobian_inplace(y, &mut j).unwrap();
                j
            })
            .collect()
    }

    /// The step's own iteration matrices `W = I/(hγ) − J`.
    fn w_matrices(&self) -> Vec<[[f64; 4]; 4]> {
        self.jacobians()
            .iter()
            .zip(&self.pool_h)
            .map(|(j, &h)| shifted(j, 1.0 / (h * GAMMA)))
            .collect()
    }

    /// `A = I − 0.05 J`, the matrices of the LU comparison.
    fn lu_matrices(&self) -> Vec<[[f64; 4]; 4]> {
        self.jacobians()
            .iter()
            .map(|j| scaled_shift(j, 0.05))
            .collect()
    }

    fn rhs_vectors(&self) -> Vec<[f64; 4]> {
        self.pool_y
            .iter()
            .map(|y| {
                let mut f = [0.0; 4];
                self.model.rhs_inplace(y, &mut f).unwrap();
                f
            })
            .collect()
    }
}

/// `d I − J`.
fn shifted(j: &[[f64; 4]; 4], d: f64) -> [[f64; 4]; 4] {
    let mut w = [[0.0; 4]; 4];
    for r in 0..4 {
        for c in 0..4 {
            w[r][c] = if r == c { d } else { 0.0 } - j[r][c];
        }
    }
    w
}

/// `I − s J`.
fn scaled_shift(j: &[[f64; 4]; 4], s: f64) -> [[f64; 4]; 4] {
    let mut w = [[0.0; 4]; 4];
    for r in 0..4 {
        for c in 0..4 {
            w[r][c] = if r == c { 1.0 } else { 0.0 } - s * j[r][c];
        }
    }
    w
}

/// faer's low-level LU with everything preallocated: matrix, permutations, scratch.
struct FaerLowLevel {
    lu: Mat<f64>,
    rhs: Mat<f64>,
    perm: [usize; 4],
    perm_inv: [usize; 4],
    buf: MemBuffer,
}

impl FaerLowLevel {
    fn new() -> Self {
        let req = StackReq::any_of(&[
            faer_factor::lu_in_place_scratch::<usize, f64>(4, 4, Par::Seq, Default::default()),
            faer_solve::solve_in_place_scratch::<usize, f64>(4, 1, Par::Seq),
        ]);
        FaerLowLevel {
            lu: Mat::zeros(4, 4),
            rhs: Mat::zeros(4, 1),
            perm: [0; 4],
            perm_inv: [0; 4],
            buf: MemBuffer::new(req),
        }
    }

    /// Factor `a`, then solve for each of `bs` in turn (stage by stage, as Rodas does).
    #[inline]
    fn factor_and_solve(&mut self, a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
        for r in 0..4 {
            for c in 0..4 {
                self.lu[(r, c)] = a[r][c];
            }
        }
        let stack = MemStack::new(&mut self.buf);
        let (_, perm) = faer_factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        for b in bs.iter_mut() {
            for r in 0..4 {
                self.rhs[(r, 0)] = b[r];
            }
            // L (unit lower) and U share the factored matrix; each solve reads its triangle.
            faer_solve::solve_in_place(
                self.lu.as_ref(),
                self.lu.as_ref(),
                perm,
                self.rhs.as_mut(),
                Par::Seq,
                stack,
            );
            for r in 0..4 {
                b[r] = self.rhs[(r, 0)];
            }
        }
    }
}

/// faer's high-level API: `partial_piv_lu()` and `Solve::solve_in_place` (allocating).
#[inline]
fn faer_high_level(a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
    let plu = MatRef::from_row_major_slice(a.as_flattened(), 4, 4).partial_piv_lu();
    for b in bs.iter_mut() {
        let mut rhs = Mat::<f64>::from_fn(4, 1, |r, _| b[r]);
        plu.solve_in_place(&mut rhs);
        for r in 0..4 {
            b[r] = rhs[(r, 0)];
        }
    }
}

#[inline]
fn hand_lu(a: &[[f64; 4]; 4], bs: &mut [[f64; 4]]) {
    let mut lu = Lu::<4>::zeroed();
    assert!(lu.factor(a));
    for b in bs.iter_mut() {
        lu.solve(b);
    }
}

/// The three LU implementations agree on the benchmarked systems.
fn check_lu_agree(mats: &[[[f64; 4]; 4]], rhs: &[[f64; 4]]) {
    let mut ll = FaerLowLevel::new();
    for (a, b) in mats.iter().zip(rhs) {
        let (mut x1, mut x2, mut x3) = ([*b], [*b], [*b]);
        hand_lu(a, &mut x1);
        ll.factor_and_solve(a, &mut x2);
        faer_high_level(a, &mut x3);
        // Residual check of the hand LU, then agreement of the others with it.
        let scale = x1[0].iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        for r in 0..4 {
            let ax: f64 = (0..4).map(|c| a[r][c] * x1[0][c]).sum();
            let row: f64 = (0..4).map(|c| (a[r][c] * x1[0][c]).abs()).sum::<f64>() + b[r].abs();
            assert!((ax - b[r]).abs() <= 1e-12 * row, "hand LU residual");
            assert!(
                (x1[0][r] - x2[0][r]).abs() <= 1e-10 * scale,
                "faer low-level differs"
            );
            assert!(
                (x1[0][r] - x3[0][r]).abs() <= 1e-10 * scale,
                "faer high-level differs"
            );
        }
    }
}

/// Stage right-hand sides for the "+ 6 solves" variants: six different vectors.
fn six(rhs: &[[f64; 4]], i: usize) -> [[f64; 4]; 6] {
    std::array::from_fn(|k| rhs[(i + 97 * k) % POOL])
}

fn bench_point(c: &mut Criterion<CpuTime>, su: &Setup) {
    let label = su.label;

    // Whole intervals: throughput = accepted steps per wall second.
    let mut g = c.benchmark_group(format!("integrate/{label}"));
    g.throughput(Throughput::Elements(su.stats.n_accepted));
    g.bench_function(BenchmarkId::from_parameter(format!("{}s", su.t_int)), |b| {
        b.iter(|| su.integrate_interval())
    });
    g.finish();

    // A step against its parts.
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

    // Hand LU against faer on A = I − 0.05 J.
    let mats = su.lu_matrices();
    check_lu_agree(&mats, &rhs);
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

/// Criterion measurement: on-CPU time of the benchmarking thread
/// (`CLOCK_THREAD_CPUTIME_ID`), so that time spent waiting for a core on the shared,
/// oversubscribed machine is not counted. Formatted like wall time.
struct CpuTime {
    wall: WallTime,
}

impl Measurement for CpuTime {
    type Intermediate = ThreadTime;
    type Value = Duration;
    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }
    fn end(&self, i: ThreadTime) -> Duration {
        i.elapsed()
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.wall.formatter()
    }
}

/// Median ns per call of each item, items timed in turn (round robin) so they share the load:
/// `(wall, on-CPU)`. On-CPU time (`CLOCK_THREAD_CPUTIME_ID`) leaves out the time spent
/// waiting for a core on the oversubscribed machine; wall time of a long batch includes it.
fn interleaved(items: &mut [(u32, &mut dyn FnMut(usize))], rounds: usize) -> (Vec<f64>, Vec<f64>) {
    let mut wall = vec![Vec::with_capacity(rounds); items.len()];
    let mut cpu = vec![Vec::with_capacity(rounds); items.len()];
    for r in 0..rounds + 1 {
        for (k, (n, f)) in items.iter_mut().enumerate() {
            let c = ThreadTime::now();
            let t = Instant::now();
            for j in 0..*n as usize {
                f(j);
            }
            let ns = t.elapsed().as_nanos() as f64 / f64::from(*n);
            let cpu_ns = c.elapsed().as_nanos() as f64 / f64::from(*n);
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

fn summary(su: &Setup) {
    const ROUNDS: usize = 41;
    let mats_w = su.w_matrices();
    let mats = su.lu_matrices();
    let rhs = su.rhs_vectors();
    let model = &su.model;
    let pool = &su.pool_y;
    let mut s = su.continuing_solver();
    let mut lu = Lu::<4>::zeroed();
    let mut lu_s = Lu::<4>::zeroed();
    assert!(lu_s.factor(&mats_w[0]));
    let mut ll = FaerLowLevel::new();
    let st0 = *s.stats();
    let mut interval = |_j: usize| {
        black_box(su.integrate_interval());
    };
    let mut powf_f = |j: usize| {
        // The controller's two powers per accepted step (err^-β1 · err_prev^β2).
        let e = black_box(0.01 + (j & 1023) as f64 * 1e-3);
        black_box(black_box(e).powf(-0.175) * black_box(e * 0.5).powf(0.1));
    };
    let mut step = |_j: usize| {
        black_box(s.step().unwrap());
    };
    let mut rhs_f = |j: usize| {
        let mut f = [0.0; 4];
        model
            .rhs_inplace(black_box(&pool[j & (POOL - 1)]), &mut f)
            .unwrap();
        black_box(f);
    };
    let mut jac_f = |j: usize| {
        let mut m = [[0.0; 4]; 4];
        model
            .jacobian_inplace(black_box(&pool[j & (POOL - 1)]), &mut m)
            .unwrap();
        black_box(m);
    };
    let mut dj_f = |j: usize| {
        let mut d = [[[0.0; 4]; 4]; 4];
        model
            .jacobian_derivative_inplace(black_box(&pool[j & (POOL - 1)]), &mut d)
            .unwrap();
        black_box(d);
    };
    let mut fac_f = |j: usize| {
        black_box(lu.factor(black_box(&mats_w[j & (POOL - 1)])));
        black_box(&lu);
    };
    let mut sol_f = |j: usize| {
        let mut x = rhs[j & (POOL - 1)];
        black_box(&lu_s).solve(black_box(&mut x));
        black_box(x);
    };
    // Latency variants: each call's input depends on the previous call's output (through
    // `z = 0`, which the compiler cannot fold), as the stages of a step do, so the core cannot
    // overlap consecutive calls as it does in the throughput loops above.
    let z = black_box(0.0);
    let mut carry = [0.0; 4];
    let mut rhs_chain = |j: usize| {
        let mut y = pool[j & (POOL - 1)];
        for n in 0..4 {
            y[n] += z * carry[n];
        }
        model.rhs_inplace(&y, &mut carry).unwrap();
    };
    let mut carry_j = [0.0; 4];
    let mut jac_chain = |j: usize| {
        let mut y = pool[j & (POOL - 1)];
        for n in 0..4 {
            y[n] += z * carry_j[n];
        }
        let mut m = [[0.0; 4]; 4];
        model.jacobian_inplace(&y, &mut m).unwrap();
        carry_j = m[3];
    };
    let mut carry_s = [0.0; 4];
    let mut sol_chain = |j: usize| {
        let mut x = rhs[j & (POOL - 1)];
        for n in 0..4 {
            x[n] += z * carry_s[n];
        }
        lu_s.solve(&mut x);
        carry_s = x;
    };
    let mut lu_c = Lu::<4>::zeroed();
    let mut carry_fs = [0.0; 4];
    let mut fac_sol_chain = |j: usize| {
        let mut w = mats_w[j & (POOL - 1)];
        w[0][0] += z * carry_fs[0];
        w[3][3] += z * carry_fs[3];
        assert!(lu_c.factor(&w));
        let mut x = rhs[j & (POOL - 1)];
        lu_c.solve(&mut x);
        carry_fs = x;
    };
    let mut hand_f = |j: usize| {
        let mut bs = six(&rhs, j & (POOL - 1));
        hand_lu(black_box(&mats[j & (POOL - 1)]), &mut bs);
        black_box(bs);
    };
    let mut faer_ll_f = |j: usize| {
        let mut bs = six(&rhs, j & (POOL - 1));
        ll.factor_and_solve(black_box(&mats[j & (POOL - 1)]), &mut bs);
        black_box(bs);
    };
    let mut faer_hl_f = |j: usize| {
        let mut bs = six(&rhs, j & (POOL - 1));
        faer_high_level(black_box(&mats[j & (POOL - 1)]), &mut bs);
        black_box(bs);
    };
    let names = [
        "integrate interval (per call)",
        "step (continuing)",
        "rhs_inplace",
        "jacobian_inplace",
        "jacobian_derivative_inplace",
        "Lu::factor (W)",
        "Lu::solve",
        "hand LU + 6 solves",
        "faer low-level LU + 6 solves",
        "faer high-level LU + 6 solves",
        "2 powf (controller)",
        "rhs_inplace (latency chain)",
        "jacobian_inplace (latency chain)",
        "Lu::solve (latency chain)",
        "Lu::factor + solve (latency chain)",
    ];
    let mut items: Vec<(u32, &mut dyn FnMut(usize))> = vec![
        (1, &mut interval),
        (2_000, &mut step),
        (20_000, &mut rhs_f),
        (20_000, &mut jac_f),
        (5_000, &mut dj_f),
        (20_000, &mut fac_f),
        (20_000, &mut sol_f),
        (20_000, &mut hand_f),
        (5_000, &mut faer_ll_f),
        (2_000, &mut faer_hl_f),
        (20_000, &mut powf_f),
        (20_000, &mut rhs_chain),
        (20_000, &mut jac_chain),
        (20_000, &mut sol_chain),
        (20_000, &mut fac_sol_chain),
    ];
    let (wall, med) = interleaved(&mut items, ROUNDS);
    drop(items);
    let st = *s.stats();
    let attempts_per_step =
        (st.n_steps - st0.n_steps) as f64 / (st.n_accepted - st0.n_accepted) as f64;
    println!(
        "\n== interleaved summary {} ({ROUNDS} rounds, median ns per call; derived figures from CPU time) ==",
        su.label
    );
    println!("{:<36} {:>14} {:>14}", "item", "on-CPU ns", "wall ns");
    for ((name, m), w) in names.iter().zip(&med).zip(&wall) {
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
        bench_point(&mut c, su);
    }
    c.final_summary();
    // The interleaved summary only in a real bench run.
    if full {
        for su in &setups {
            summary(su);
        }
    }
}
