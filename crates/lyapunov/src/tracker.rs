//! [`Tracker`]: the state and `k` tangent columns integrated together, re-orthonormalised by
//! QR every `τ`, with the running sums of `log|R_jj|` and of `∫ trace J`, and block means for
//! the standard errors.

use crate::kaplan_yorke::kaplan_yorke;
use crate::{qr, LyapunovError, Spectrum};
use peel_solver::{JacobianDerivative, Problem, Rodas, SolverError, StepOutcome};

/// Two-point Gauss–Legendre nodes on [0, 1] (order 4, above the dense output's order 3).
const GAUSS: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

/// State + tangent integration with QR re-orthonormalisation and running sums.
pub struct Tracker<'a, P: Problem<N>, const N: usize> {
    solver: Rodas<'a, P, N>,
    k: usize,
    tau: f64,
    t_last_qr: f64,
    measuring: bool,
    t_measure_start: f64,
    /// Σ log|R_jj| since measuring started.
    log_sum: [f64; N],
    /// ∫ trace J dt since measuring started, up to the last QR (so it covers the same window).
    trace_at_qr: f64,
    trace_running: f64,
    block_len: f64,
    block_start: f64,
    block_log: [f64; N],
    blocks: Vec<[f64; N]>,
    /// Σ log|R_jj|, measured time and ∫ trace J at the last block boundary.
    log_at_block: [f64; N],
    t_at_block: f64,
    trace_at_block: f64,
}

impl<P: Problem<N>, const N: usize> std::fmt::Debug for Tracker<'_, P, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tracker")
            .field("solver", &self.solver)
            .field("k", &self.k)
            .field("measuring", &self.measuring)
            .finish()
    }
}

/// Deterministic, well-spread initial tangent directions: QR of a fixed matrix with
/// irrational entries, so no column starts in an invariant subspace of a symmetric problem.
pub fn initial_tangents<const N: usize>(k: usize) -> Vec<[f64; N]> {
    let mut cols = vec![[0.0; N]; k];
    for (c, col) in cols.iter_mut().enumerate() {
        for (i, x) in col.iter_mut().enumerate() {
            let s = ((i * 7 + c * 13 + 1) as f64 * 0.618_033_988_749_895).fract();
            *x = s - 0.5 + if i == c { 1.0 } else { 0.0 };
        }
    }
    let mut r = vec![0.0; k];
    qr::qr_in_place(&mut cols, &mut r);
    cols
}

impl<'a, P: JacobianDerivative<N>, const N: usize> Tracker<'a, P, N> {
    /// Start from the solver's current state with `k` tangent columns; `block_len` is the
    /// duration of one block for the standard errors.
    pub fn new(
        mut solver: Rodas<'a, P, N>,
        k: usize,
        tau: f64,
        block_len: f64,
    ) -> Result<Self, LyapunovError> {
        if k == 0 || k > N {
            return Err(LyapunovError::InvalidSettings {
                field: "k",
                reason: format!("must be in 1..={N}, got {k}"),
            });
        }
        // INFINITY: blocks only end on `close_block` (e.g. at Poincaré-section crossings).
        if block_len.is_nan() || block_len <= 0.0 {
            return Err(LyapunovError::InvalidSettings {
                field: "block_len",
                reason: format!("must be > 0 (or infinite), got {block_len}"),
            });
        }
        solver.set_tangents(&initial_tangents::<N>(k))?;
        let t = solver.t();
        Ok(Tracker {
            solver,
            k,
            tau,
            t_last_qr: t,
            measuring: false,
            t_measure_start: t,
            log_sum: [0.0; N],
            trace_at_qr: 0.0,
            trace_running: 0.0,
            block_len,
            block_start: t,
            block_log: [0.0; N],
            blocks: Vec::new(),
            log_at_block: [0.0; N],
            t_at_block: 0.0,
            trace_at_block: 0.0,
        })
    }
}

impl<'a, P: Problem<N>, const N: usize> Tracker<'a, P, N> {
    pub fn solver(&self) -> &Rodas<'a, P, N> {
        &self.solver
    }

    pub fn set_stop_time(&mut self, t: f64) -> Result<(), LyapunovError> {
        Ok(self.solver.set_stop_time(t)?)
    }

    /// Re-orthonormalise now and start counting from here.
    pub fn start_measuring(&mut self) {
        self.qr_now();
        self.measuring = true;
        self.t_measure_start = self.solver.t();
        self.log_sum = [0.0; N];
        self.trace_at_qr = 0.0;
        self.trace_running = 0.0;
        self.block_start = self.solver.t();
        self.block_log = [0.0; N];
        self.blocks.clear();
        self.log_at_block = [0.0; N];
        self.t_at_block = 0.0;
        self.trace_at_block = 0.0;
    }

    pub fn is_measuring(&self) -> bool {
        self.measuring
    }

    /// Measured time up to the last QR.
    pub fn t_measured(&self) -> f64 {
        if self.measuring {
            self.t_last_qr - self.t_measure_start
        } else {
            0.0
        }
    }

    /// One solver step, the trace quadrature on it, and a QR when due.
    pub fn step(&mut self) -> Result<StepOutcome, LyapunovError> {
        let out = self.solver.step()?;
        if self.measuring {
            self.trace_running += self.trace_integral()?;
        }
        if self.solver.t() - self.t_last_qr >= self.tau || out == StepOutcome::ReachedStop {
            self.qr_now();
        }
        Ok(out)
    }

    /// `∫ trace J dt` over the last step by two-point Gauss quadrature on the dense output.
    fn trace_integral(&self) -> Result<f64, SolverError> {
        let (a, b) = (self.solver.t_prev(), self.solver.t());
        let h = b - a;
        let mut y = [0.0; N];
        let mut s = 0.0;
        for g in GAUSS {
            self.solver.dense_output_into(a + g * h, &mut y);
            // The dense output can leave the domain where the step itself did not; the
            // step's ends are in it, so fall back on them.
            let tr = match self.solver.problem().jacobian_trace(&y) {
                Ok(tr) => tr,
                Err(_) => {
                    let y_end = if g < 0.5 {
                        *self.solver.y_prev()
                    } else {
                        *self.solver.y()
                    };
                    self.solver.problem().jacobian_trace(&y_end).map_err(|_| {
                        SolverError::OutOfDomain {
                            t: b,
                            y: y_end.to_vec(),
                        }
                    })?
                }
            };
            s += 0.5 * h * tr;
        }
        Ok(s)
    }

    fn qr_now(&mut self) {
        let mut r = [0.0; N];
        let k = self.k;
        qr::qr_in_place(self.solver.tangents_mut(), &mut r[..k]);
        let t = self.solver.t();
        self.t_last_qr = t;
        if self.measuring {
            for j in 0..k {
                let l = r[j].ln();
                self.log_sum[j] += l;
                self.block_log[j] += l;
            }
            self.trace_at_qr = self.trace_running;
            if t - self.block_start >= self.block_len {
                self.push_block();
            }
        }
    }

    fn push_block(&mut self) {
        let t = self.solver.t();
        let d = t - self.block_start;
        if d <= 0.0 {
            return;
        }
        let mut m = [0.0; N];
        for j in 0..self.k {
            m[j] = self.block_log[j] / d;
        }
        self.blocks.push(m);
        self.block_start = t;
        self.block_log = [0.0; N];
        self.log_at_block = self.log_sum;
        self.t_at_block = t - self.t_measure_start;
        self.trace_at_block = self.trace_running;
    }

    /// End the current block here (after a QR). With blocks ending at the same phase of a
    /// Poincaré section, the bounded oscillation of the tangent norms along a regular orbit
    /// no longer shows up as noise in the block means: the standard errors then measure the
    /// dynamics, not where the blocks happened to end.
    pub fn close_block(&mut self) {
        if !self.measuring {
            return;
        }
        self.qr_now();
        self.push_block();
    }

    /// The spectrum over the completed blocks only (their ends chosen by `close_block`),
    /// with standard errors from `n_batches` batches of blocks (see [`Tracker::stderr_batched`]).
    pub fn estimate_at_blocks(&self, n_batches: usize) -> Spectrum {
        let mut s = self.estimate();
        if self.t_at_block <= 0.0 {
            return s;
        }
        let mut pairs: Vec<(f64, f64)> = (0..self.k)
            .map(|j| {
                (
                    self.log_at_block[j] / self.t_at_block,
                    self.stderr_batched(j, n_batches),
                )
            })
            .collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        s.exponents = pairs.iter().map(|p| p.0).collect();
        s.stderr = pairs.iter().map(|p| p.1).collect();
        s.trace_mean = self.trace_at_block / self.t_at_block;
        s.t_measured = self.t_at_block;
        s.kaplan_yorke = kaplan_yorke(&s.exponents);
        s.liouville_mismatch = self.liouville_mismatch(&s.exponents, s.trace_mean);
        s
    }

    /// Running exponents (in QR order, which is descending once the tangents have aligned).
    pub fn running(&self, out: &mut [f64]) {
        let t = self.t_measured();
        for j in 0..self.k {
            out[j] = if t > 0.0 {
                self.log_sum[j] / t
            } else {
                f64::NAN
            };
        }
    }

    /// Number of completed blocks.
    pub fn n_blocks(&self) -> usize {
        self.blocks.len()
    }

    /// Standard error of exponent `j` from the completed blocks (NaN with fewer than 2).
    pub fn stderr(&self, j: usize) -> f64 {
        let nb = self.blocks.len();
        if nb < 2 {
            return f64::NAN;
        }
        let mean = self.blocks.iter().map(|b| b[j]).sum::<f64>() / nb as f64;
        let var = self
            .blocks
            .iter()
            .map(|b| (b[j] - mean).powi(2))
            .sum::<f64>()
            / (nb - 1) as f64;
        (var / nb as f64).sqrt()
    }

    /// Standard error of exponent `j` from `n_batches` batches of consecutive blocks
    /// (batch means; Flyvbjerg & Petersen 1989). Where the log growth of a tangent norm is a
    /// bounded oscillation (the zero exponent of a regular orbit), neighbouring blocks are
    /// anti-correlated and the block-level error is too large by about √(blocks per batch);
    /// batches remove most of that, and for independent blocks they give the same answer
    /// with fewer degrees of freedom. NaN with fewer than `2 · n_batches` blocks.
    pub fn stderr_batched(&self, j: usize, n_batches: usize) -> f64 {
        let nb = self.blocks.len();
        if n_batches < 2 || nb < 2 * n_batches {
            return f64::NAN;
        }
        let per = nb / n_batches;
        let skip = nb - per * n_batches;
        let means: Vec<f64> = (0..n_batches)
            .map(|b| {
                let r = skip + b * per..skip + (b + 1) * per;
                self.blocks[r].iter().map(|m| m[j]).sum::<f64>() / per as f64
            })
            .collect();
        let mean = means.iter().sum::<f64>() / n_batches as f64;
        let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (n_batches - 1) as f64;
        (var / n_batches as f64).sqrt()
    }

    /// Time average of trace J over the measured window.
    pub fn trace_mean(&self) -> f64 {
        let t = self.t_measured();
        if t > 0.0 {
            self.trace_at_qr / t
        } else {
            f64::NAN
        }
    }

    /// The spectrum so far.
    pub fn estimate(&self) -> Spectrum {
        let mut ex = vec![0.0; self.k];
        self.running(&mut ex);
        let mut pairs: Vec<(f64, f64)> = (0..self.k).map(|j| (ex[j], self.stderr(j))).collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let exponents: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        let stderr: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        let trace_mean = self.trace_mean();
        let liouville_mismatch = self.liouville_mismatch(&exponents, trace_mean);
        Spectrum {
            kaplan_yorke: kaplan_yorke(&exponents),
            exponents,
            stderr,
            trace_mean,
            liouville_mismatch,
            t_measured: self.t_measured(),
            stats: *self.solver.stats(),
            history: Vec::new(),
            final_state: self.solver.y().to_vec(),
            final_t: self.solver.t(),
        }
    }

    /// `|Σλ − ⟨tr J⟩| / |⟨tr J⟩|` when the full spectrum was computed.
    fn liouville_mismatch(&self, exponents: &[f64], trace_mean: f64) -> Option<f64> {
        (self.k == N).then(|| {
            let sum: f64 = exponents.iter().sum();
            (sum - trace_mean).abs() / trace_mean.abs().max(f64::MIN_POSITIVE)
        })
    }
}
