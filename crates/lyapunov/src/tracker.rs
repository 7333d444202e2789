//! [`Tracker`]: the state and its tangent columns integrated together, re-orthonormalised by
//! QR every `τ`, with the running totals of `log|R_jj|`, `∫ trace J` and the flow-direction
//! defect, recorded at block boundaries as [`Mark`]s (fixed-time blocks, and blocks ended by
//! the caller, e.g. at Poincaré-section crossings).

use crate::estimate::{derived, ordered};
use crate::flow_defect::{norm, DefectSums};
use crate::marks::{exponent_stderr, trace_rest_stderr, Mark};
use crate::{qr, LyapunovError, Spectrum, ZeroMode};
use peel_solver::{StepOutcome, TangentFlow};

/// Which series of block boundaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blocks {
    /// Every `time_block` seconds of measured time (at the first QR after).
    Time,
    /// Where the caller ended them ([`Tracker::close_block`]).
    Closed,
}

/// State + tangent integration with QR re-orthonormalisation and running totals, over any
/// [`TangentFlow`] integrator (`S`: [`peel_solver::Rodas`] or [`peel_solver::Bdf`]).
pub struct Tracker<S: TangentFlow<N>, const N: usize> {
    solver: S,
    cols: usize,
    zero: ZeroMode,
    tau: f64,
    t_last_qr: f64,
    measuring: bool,
    t_measure_start: f64,
    /// The totals at the last QR (`t` is the measured time then).
    total: Mark<N>,
    /// `∫ trace J` up to the current step, ahead of `total.trace` between QRs.
    trace_running: f64,
    /// `|f|` at the last QR, and `ln(|f| / |f at the start|)` (exact-zero mode).
    f_norm_prev: f64,
    defect: DefectSums,
    time_block: f64,
    next_time_mark: f64,
    time_marks: Vec<Mark<N>>,
    closed_marks: Vec<Mark<N>>,
    /// The smallest exponent from the trace (`cols = N − 1`): see [`Tracker::last_from_trace`].
    trace_last: bool,
}

impl<S: TangentFlow<N> + std::fmt::Debug, const N: usize> std::fmt::Debug for Tracker<S, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tracker")
            .field("solver", &self.solver)
            .field("cols", &self.cols)
            .field("zero", &self.zero)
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

fn invalid(field: &'static str, reason: String) -> LyapunovError {
    LyapunovError::InvalidSettings { field, reason }
}

impl<S: TangentFlow<N>, const N: usize> Tracker<S, N> {
    /// Start from the solver's current state with `cols` tangent columns (with
    /// [`ZeroMode::Exact`] the first is the flow direction, so `cols ≥ 2`) and time blocks of
    /// `time_block` seconds (`INFINITY`: only the caller's).
    pub fn new(
        mut solver: S,
        cols: usize,
        tau: f64,
        zero: ZeroMode,
        time_block: f64,
    ) -> Result<Self, LyapunovError> {
        let min = if zero == ZeroMode::Exact { 2 } else { 1 };
        if cols < min || cols > N {
            return Err(invalid(
                "columns",
                format!("must be in {min}..={N}, got {cols}"),
            ));
        }
        if time_block.is_nan() || time_block <= 0.0 {
            return Err(invalid(
                "time_block",
                format!("must be > 0 (or infinite), got {time_block}"),
            ));
        }
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(invalid(
                "tau",
                format!("must be finite and >= 0, got {tau}"),
            ));
        }
        let mut start = initial_tangents::<N>(cols);
        let f = solver.flow()?;
        if zero == ZeroMode::Exact {
            start[0] = f;
            let mut r = vec![0.0; cols];
            qr::qr_in_place(&mut start, &mut r);
        }
        solver.set_tangents(&start)?;
        let t = solver.t();
        let f_norm_prev = norm(&f);
        let tr = Tracker {
            solver,
            cols,
            zero,
            tau,
            t_last_qr: t,
            measuring: false,
            t_measure_start: t,
            total: Mark::zero(),
            trace_running: 0.0,
            f_norm_prev,
            defect: DefectSums::default(),
            time_block,
            next_time_mark: time_block,
            time_marks: vec![Mark::zero()],
            closed_marks: vec![Mark::zero()],
            trace_last: false,
        };
        tr.check_flow(t)?;
        Ok(tr)
    }
}

impl<S: TangentFlow<N>, const N: usize> Tracker<S, N> {
    /// With `N − 1` columns, report the `N`-th exponent too, from Liouville's formula
    /// `Σ_j λ_j = ⟨trace J⟩` applied to the computed tangent map:
    /// `λ_N = (∫ trace J − Σ_{j<N−1} log|R_jj|) / T`, with its batch-means standard error.
    /// The most contracting direction, which under tangent error control forces the steps
    /// to resolve its decay at a stiff point, is then never integrated. The sum rule is exact
    /// for the finite-time map, so `λ_N` is right when the columns span the leading
    /// `N − 1`-dimensional Oseledets subspace (after the tangent transient), and it carries
    /// the errors of all the others; it is not an independent check any more, so
    /// [`Spectrum::liouville_mismatch`] is `None` and [`Spectrum::from_trace`] says which
    /// exponent it is.
    pub fn last_from_trace(mut self) -> Result<Self, LyapunovError> {
        if self.cols + 1 != N {
            return Err(invalid(
                "last_from_trace",
                format!("needs N - 1 = {} columns, got {}", N - 1, self.cols),
            ));
        }
        self.trace_last = true;
        Ok(self)
    }
}

impl<S: TangentFlow<N>, const N: usize> Tracker<S, N> {
    pub fn solver(&self) -> &S {
        &self.solver
    }

    pub fn zero_mode(&self) -> ZeroMode {
        self.zero
    }

    pub fn set_stop_time(&mut self, t: f64) -> Result<(), LyapunovError> {
        Ok(self.solver.set_stop_time(t)?)
    }

    /// Re-orthonormalise now and start counting from here.
    pub fn start_measuring(&mut self) -> Result<(), LyapunovError> {
        self.qr_now()?;
        self.measuring = true;
        self.t_measure_start = self.solver.t();
        self.total = Mark::zero();
        self.trace_running = 0.0;
        self.defect = DefectSums::default();
        self.next_time_mark = self.time_block;
        self.time_marks = vec![Mark::zero()];
        self.closed_marks = vec![Mark::zero()];
        Ok(())
    }

    pub fn is_measuring(&self) -> bool {
        self.measuring
    }

    /// Measured time up to the last QR.
    pub fn t_measured(&self) -> f64 {
        if self.measuring {
            self.total.t
        } else {
            0.0
        }
    }

    /// One solver step, the trace quadrature on it, and a QR when due.
    pub fn step(&mut self) -> Result<StepOutcome, LyapunovError> {
        let out = self.solver.step()?;
        if self.measuring {
            self.trace_running += crate::trace::over_last_step(&self.solver)?;
        }
        if self.solver.t() - self.t_last_qr >= self.tau || out == StepOutcome::ReachedStop {
            self.qr_now()?;
        }
        Ok(out)
    }

    /// The flow direction must exist where the exact zero is used.
    fn check_flow(&self, t: f64) -> Result<(), LyapunovError> {
        if self.zero != ZeroMode::Exact {
            return Ok(());
        }
        let nf = norm(&self.solver.flow()?);
        if !(nf > 0.0 && nf.is_finite()) {
            return Err(LyapunovError::NoFlow { t });
        }
        Ok(())
    }

    /// With the exact zero, compare the carried first column with `f` (the defect), then put
    /// `f` itself there, so the QR makes the other columns orthogonal to the flow. Returns the
    /// growth of `|f|` since the last QR and `f`.
    fn replace_flow_column(&mut self) -> Result<(f64, [f64; N]), LyapunovError> {
        let t = self.solver.t();
        self.check_flow(t)?;
        let f = self.solver.flow()?;
        let nf = norm(&f);
        if self.measuring {
            let carried = self.solver.tangents()[0];
            self.defect.add(&carried, &f, self.f_norm_prev);
        }
        let growth = (nf / self.f_norm_prev).ln();
        self.f_norm_prev = nf;
        self.solver.set_flow_column()?;
        Ok((growth, f))
    }

    fn qr_now(&mut self) -> Result<(), LyapunovError> {
        let flow_growth = match self.zero {
            ZeroMode::Exact => Some(self.replace_flow_column()?),
            ZeroMode::Measured => None,
        };
        let mut r = [0.0; N];
        let k = self.cols;
        self.solver
            .reorthonormalize(qr::qr_in_place::<N>, &mut r[..k]);
        if let Some((_, f)) = flow_growth {
            // Householder leaves each column's sign free; carry +f/|f|, so the defect compares
            // like with like.
            let q0 = &self.solver.tangents()[0];
            if q0.iter().zip(&f).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
                self.solver.negate_tangent(0);
            }
        }
        self.t_last_qr = self.solver.t();
        if !self.measuring {
            return Ok(());
        }
        // Column 0 of the exact mode holds ln(|f| / |f at the start|), not an exponent.
        if let Some((g, _)) = flow_growth {
            r[0] = g.exp();
        }
        for j in 0..k {
            self.total.log[j] += r[j].ln();
        }
        self.total.t = self.t_last_qr - self.t_measure_start;
        self.total.trace = self.trace_running;
        self.total.defect = self.defect.log;
        if self.total.t >= self.next_time_mark * (1.0 - 1e-12) {
            self.time_marks.push(self.total);
            while self.next_time_mark <= self.total.t * (1.0 + 1e-12) {
                self.next_time_mark += self.time_block;
            }
        }
        Ok(())
    }

    /// End a block here (after a QR): with blocks ending at the same phase of a Poincaré
    /// section, the bounded oscillation of the tangent norms along a regular orbit no longer
    /// shows up as noise in the block means.
    pub fn close_block(&mut self) -> Result<(), LyapunovError> {
        if !self.measuring {
            return Ok(());
        }
        self.qr_now()?;
        if self.total.t > self.closed_marks.last().map_or(0.0, |m| m.t) {
            self.closed_marks.push(self.total);
        }
        Ok(())
    }

    /// The block boundaries of one series; `[0]` is the start of the measurement.
    pub fn marks(&self, blocks: Blocks) -> &[Mark<N>] {
        match blocks {
            Blocks::Time => &self.time_marks,
            Blocks::Closed => &self.closed_marks,
        }
    }

    /// The totals at the last QR.
    pub fn total(&self) -> &Mark<N> {
        &self.total
    }

    /// The columns that carry measured exponents (all but the flow column of the exact mode).
    fn measured_columns(&self) -> std::ops::Range<usize> {
        match self.zero {
            ZeroMode::Exact => 1..self.cols,
            ZeroMode::Measured => 0..self.cols,
        }
    }

    /// The spectrum at `marks(blocks)[end]`, with standard errors from `n_batches` batches of
    /// that series' blocks up to it.
    pub fn estimate_at(&self, blocks: Blocks, end: usize, n_batches: usize) -> Spectrum {
        let marks = self.marks(blocks);
        let m = marks[end];
        let mut rates: Vec<(f64, f64)> = self
            .measured_columns()
            .map(|j| (m.rate(j), exponent_stderr(marks, end, j, n_batches)))
            .collect();
        if self.trace_last {
            let e = trace_rest_stderr(marks, end, self.cols, n_batches);
            rates.push((m.trace_rest(self.cols) / m.t, e));
        }
        self.spectrum_of(&rates, &m)
    }

    /// The spectrum at the last QR, with standard errors from `n_batches` batches of the time
    /// blocks completed by then.
    pub fn estimate(&self, n_batches: usize) -> Spectrum {
        let end = self.time_marks.len() - 1;
        let mut rates: Vec<(f64, f64)> = self
            .measured_columns()
            .map(|j| {
                let rate = if self.total.t > 0.0 {
                    self.total.rate(j)
                } else {
                    f64::NAN
                };
                (rate, exponent_stderr(&self.time_marks, end, j, n_batches))
            })
            .collect();
        if self.trace_last {
            let t = &self.total;
            let rate = if t.t > 0.0 {
                t.trace_rest(self.cols) / t.t
            } else {
                f64::NAN
            };
            let e = trace_rest_stderr(&self.time_marks, end, self.cols, n_batches);
            rates.push((rate, e));
        }
        self.spectrum_of(&rates, &self.total)
    }

    fn spectrum_of(&self, rates: &[(f64, f64)], m: &Mark<N>) -> Spectrum {
        let (exponents, stderr, zero_index) = ordered(rates, self.zero);
        // The trace-derived rate is the last of `rates`; where it stands after ordering.
        let from_trace = self.trace_last.then(|| {
            let r = rates[rates.len() - 1].0;
            exponents
                .iter()
                .rposition(|&x| x == r)
                .unwrap_or(exponents.len() - 1)
        });
        let trace_mean = if m.t > 0.0 { m.trace / m.t } else { f64::NAN };
        let flow_rate = match self.zero {
            ZeroMode::Exact if m.t > 0.0 => m.log[0] / m.t,
            _ => 0.0,
        };
        let d = derived(
            &exponents,
            trace_mean,
            self.cols == N && !self.trace_last,
            flow_rate,
        );
        let flow_defect = (self.zero == ZeroMode::Exact && m.t > 0.0).then(|| {
            let mut r = self.defect.result(m.t, m.log[0]);
            r.rate = m.defect / m.t;
            r
        });
        Spectrum {
            kaplan_yorke: d.kaplan_yorke,
            liouville_mismatch: d.liouville_mismatch,
            from_trace,
            exponents,
            stderr,
            zero_index,
            trace_mean,
            t_measured: m.t,
            flow_defect,
            stats: *self.solver.stats(),
            history: Vec::new(),
            final_state: self.solver.y().to_vec(),
            final_t: self.solver.t(),
        }
    }

    /// The running exponents, ordered as a [`Spectrum`] reports them.
    pub fn running(&self) -> Vec<f64> {
        let rates: Vec<(f64, f64)> = self
            .measured_columns()
            .map(|j| (self.total.rate(j), 0.0))
            .collect();
        ordered(&rates, self.zero).0
    }
}
