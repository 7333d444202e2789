//! Running a sweep: every point of a [`SweepDefinition`] classified on a dedicated rayon
//! pool, each result appended to the points file as soon as it is known.
//!
//! A run goes in four steps, one function each: `prepare` the output directory (move an
//! old one aside, check or write `sweep.json`, claim the shard), load the points already
//! done (`store::resume`), `classify_pending` ones and `finish` (the sorted file and the
//! summary). The files and the resume rules are those of [`crate::store`].
//!
//! A refined sweep ([`crate::refine`]) runs level after level: `classify_pending` the
//! run's points of the pending level, plan again from the results, until the plan is
//! complete (`refine::run_levels`); a killed run resumes in the level it was in.
//!
//! A sharded run ([`RunOptions::shard`], see [`crate::shard`]) classifies only its shard's
//! points, into `points.<I>.jsonl` (same appending, resume and final sort), records its
//! partition in `shard.<I>.json`, and writes no `summary.json`: [`crate::merge()`] combines
//! the shards.
//!
//! A run holds the lock of its points file ([`crate::store`]) from start to end, so a second
//! run on the same file is refused ([`SweepError::Busy`]) rather than computing every point
//! again. A directory holding a `sweep.json` with another fingerprint is refused
//! ([`SweepError::Changed`]) unless [`RunOptions::force_new`] is set, which moves the old
//! directory aside to `<dir>.old-N`.
//!
//! # Determinism
//!
//! Each point is classified independently by a function of its parameters and the
//! settings, so the results do not depend on which thread ran it or when; the runner only
//! fixes the order of the final file.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use peel_model::Params;
use rayon::prelude::*;

use crate::lines::{lines_of, walk_line, Seeded};
use crate::lock::{self, WriterLock};
use crate::refine::lattice::key_of;
use crate::refine::{self, Batch};
use crate::shard::{self, expected_cost, Shard};
use crate::store::{self, PointsAppender};
use crate::{classify, Class, ClassCounts, ClassifierSettings, ClassifyError, PointResult};
use crate::{SweepDefinition, SweepError, SweepSummary};

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output directory.
    pub out_dir: PathBuf,
    /// Worker threads; 0 = rayon's default (all cores, or `RAYON_NUM_THREADS`).
    pub threads: usize,
    /// Move an existing output directory aside (to `<dir>.old-N`) and start afresh.
    /// Refused for a sharded run (the other shards share the directory).
    pub force_new: bool,
    /// Classify only this shard's points, into `points.<I>.jsonl` (no `summary.json`).
    pub shard: Option<Shard>,
    /// A refined sweep's shard: classify only this level (the earlier ones must be complete
    /// in the directory), as a job array per level does. Otherwise every level in turn.
    pub level: Option<usize>,
}

impl RunOptions {
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            out_dir: out_dir.into(),
            threads: 0,
            force_new: false,
            shard: None,
            level: None,
        }
    }

    /// The points file this run writes: `points.jsonl`, or the shard's.
    fn points_name(&self) -> String {
        match self.shard {
            Some(s) => s.points_file(),
            None => store::POINTS_FILE.to_string(),
        }
    }
}

/// What the progress callback sees: once before the first point (with `last` = `None`) and
/// after each finished point. Calls are serialised (never two at once).
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Points finished, the resumed ones included.
    pub done: usize,
    pub total: usize,
    /// Points found finished in `points.jsonl` at the start.
    pub resumed: usize,
    pub counts: &'a ClassCounts,
    /// The point just finished.
    pub last: Option<&'a PointResult>,
    /// The level being classified, for a refined sweep (`total` counts the levels so far).
    pub level: Option<usize>,
    /// Where an existing directory was moved by `force_new` (first call only).
    pub moved_aside: Option<&'a Path>,
    /// Whether a torn last line was cut off `points.jsonl` (first call only).
    pub torn_line_dropped: bool,
}

/// Runs a sweep with the real classifier ([`crate::classify()`]) and writes the summary.
pub fn run<P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    progress: P,
) -> Result<SweepSummary, SweepError>
where
    P: Fn(&Progress<'_>) + Sync,
{
    let settings = def.classifier.clone();
    let seeded = |p: &Params, s: &ClassifierSettings, seed: Option<[f64; 4]>| {
        classify::classify_seeded(p, s, seed)
    };
    let cancel = AtomicBool::new(false);
    run_job(
        def,
        opts,
        move |p: &Params| classify(p, &settings),
        Some(&seeded),
        progress,
        &cancel,
    )
}

/// [`run_with`] for a continuation sweep with a classifier that takes a seed (the
/// neighbour's final state): `seeded(point, settings, seed)`, deterministic.
pub fn run_seeded<P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    seeded: &Seeded<'_>,
    progress: P,
) -> Result<SweepSummary, SweepError>
where
    P: Fn(&Progress<'_>) + Sync,
{
    let settings = def.classifier.clone();
    run_job(
        def,
        opts,
        move |p: &Params| seeded(p, &settings, None),
        Some(seeded),
        progress,
        &AtomicBool::new(false),
    )
}

/// [`run`] with the classifier given: `classify_fn` must be a deterministic function of the
/// point (it may panic; the panic is recorded as a failed point).
pub fn run_with<F, P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    classify_fn: F,
    progress: P,
) -> Result<SweepSummary, SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    run_until(def, opts, classify_fn, progress, &AtomicBool::new(false))
}

/// [`run_with`] that stops when `cancel` becomes true (a front end's Ctrl-C): no point starts
/// after that, the points in flight finish and are recorded, and the run returns
/// [`SweepError::Interrupted`] without sorting the points file or writing the summary, so
/// that rerunning resumes it like a killed run.
pub fn run_until<F, P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    classify_fn: F,
    progress: P,
    cancel: &AtomicBool,
) -> Result<SweepSummary, SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    run_job(def, opts, classify_fn, None, progress, cancel)
}

/// The run, with a seeded classifier for a continuation sweep (without one, such a sweep's
/// points are classified by `classify_fn`, seeds ignored: the synthetic classifiers).
fn run_job<F, P>(
    def: &SweepDefinition,
    opts: &RunOptions,
    classify_fn: F,
    seeded: Option<&Seeded<'_>>,
    progress: P,
    cancel: &AtomicBool,
) -> Result<SweepSummary, SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    let start = Instant::now();
    let prepared = prepare(def, opts)?;
    let unseeded = |p: &Params, _: &ClassifierSettings, _: Option<[f64; 4]>| classify_fn(p);
    let job = Job {
        def,
        opts,
        prepared: &prepared,
        classify_fn: &classify_fn,
        seeded: seeded.unwrap_or(&unseeded),
        progress: &progress,
        cancel,
    };
    let (ran, refine) = match def.refine {
        None => (job.run(&prepared.all, None, None, true)?, None),
        Some(_) => {
            let run = |all: &[Params], only: &[Params], level, first| {
                job.run(all, Some(only), Some(level), first)
            };
            let (ran, plan) = refine::run_levels(
                def,
                &opts.out_dir,
                &prepared.points_path,
                opts.shard,
                opts.level,
                run,
            )?;
            (ran, Some(plan))
        }
    };
    let mut summary = finish(def, opts, &prepared, ran.results)?;
    summary.computed = ran.computed;
    summary.resumed = ran.resumed;
    summary.threads = ran.threads;
    summary.refine = refine;
    summary.wall_s_run = start.elapsed().as_secs_f64();
    if opts.shard.is_none() {
        store::write_summary(&opts.out_dir, &summary)?;
    }
    Ok(summary)
}

/// What a run needs to classify a batch of points: the definition, the options, the
/// prepared directory, the classifier, the progress callback and the stop flag.
struct Job<'a, F, P> {
    def: &'a SweepDefinition,
    opts: &'a RunOptions,
    prepared: &'a Prepared,
    classify_fn: &'a F,
    /// The classifier of a continuation sweep's lines.
    seeded: &'a Seeded<'a>,
    progress: &'a P,
    /// Set by a front end to stop the run (no new point starts).
    cancel: &'a AtomicBool,
}

impl<F, P> Job<'_, F, P>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    /// Resumes the points file against `all` (the records it may hold) and classifies those
    /// of `only` (all of `all` if `None`) not finished yet. `first`: the first batch of the
    /// run, whose progress call reports what the start found.
    fn run(
        &self,
        all: &[Params],
        only: Option<&[Params]>,
        level: Option<usize>,
        first: bool,
    ) -> Result<Batch, SweepError> {
        let whose = self
            .opts
            .shard
            .map(|s| format!(" (shard {s})"))
            .unwrap_or_default();
        let resumed = store::resume(&self.prepared.points_path, all, &whose)?;
        let n_resumed = resumed.results.len();
        let mut state = State::new(resumed.results, resumed.appender, all.len());
        state.level = level;
        let mut pending = pending_points(all, &resumed.done);
        if let Some(only) = only {
            let keep: std::collections::HashSet<_> = only.iter().map(key_of).collect();
            pending.retain(|p| keep.contains(&key_of(p)));
        }
        if first || !pending.is_empty() {
            (self.progress)(&Progress {
                moved_aside: self.prepared.moved_aside.as_deref().filter(|_| first),
                torn_line_dropped: resumed.torn,
                ..state.progress(None)
            });
        }
        let (results, threads) = match self.def.continuation {
            None => classify_pending(
                &pending,
                state,
                self.opts.threads,
                &self.def.classifier,
                self.classify_fn,
                self.progress,
                self.cancel,
            )?,
            Some(c) => {
                let lines = lines_of(all, &pending, c.axis);
                let pending: std::collections::HashSet<_> =
                    pending.iter().map(|p| key_of(p)).collect();
                classify_lines(&lines, &pending, state, self, self.opts.threads)?
            }
        };
        Ok(Batch {
            results,
            computed: pending.len(),
            resumed: n_resumed,
            threads,
        })
    }
}

/// The output directory made ready for a run.
struct Prepared {
    points_path: PathBuf,
    /// The run's points (the shard's, for a sharded run), in the definition's order.
    all: Vec<Params>,
    moved_aside: Option<PathBuf>,
    /// Held until the run ends: one writer per points file.
    _lock: WriterLock,
}

/// Moves an old directory aside (`force_new`, refused while a run writes in it) or checks
/// that it holds this sweep, takes the lock of the points file, writes `sweep.json`, and
/// claims the shard.
fn prepare(def: &SweepDefinition, opts: &RunOptions) -> Result<Prepared, SweepError> {
    let dir = opts.out_dir.as_path();
    let fingerprint = def.fingerprint();
    let points_name = opts.points_name();
    if def.continuation.is_some() && opts.shard.is_some() {
        return Err(SweepError::ShardConflict {
            path: dir.to_path_buf(),
            message: "a continuation sweep runs its lines whole; it cannot be sharded".into(),
        });
    }
    if opts.force_new && opts.shard.is_some() {
        return Err(SweepError::ShardConflict {
            path: dir.to_path_buf(),
            message: "a sharded run cannot start afresh (force_new): the other shards share \
                      the directory; move it aside before starting the shards"
                .into(),
        });
    }
    let moved_aside = if opts.force_new && dir.is_dir() && store::is_results_dir(dir) {
        let _writers = lock::lock_all(dir)?;
        Some(store::move_aside(dir)?)
    } else {
        store::check_out_dir(dir, &fingerprint, &points_name)?;
        None
    };
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
    let lock = lock::lock_points(dir, &points_name)?;
    store::ensure_sweep_file(dir, def, &fingerprint)?;
    let all = match opts.shard {
        Some(s) => {
            let mine = shard::shard_points(def, s);
            shard::claim(dir, def, s, mine.len())?;
            mine
        }
        None => def.points(),
    };
    Ok(Prepared {
        points_path: dir.join(points_name),
        all,
        moved_aside,
        _lock: lock,
    })
}

/// The points not done yet, most expensive first: the workers take the next point as they
/// come free (greedy list scheduling in LPT order, Graham 1969), so a long m = 1e-4 point
/// does not start last and leave the other threads idle at the end. The order changes only
/// when points finish, never what they are: the file is sorted.
fn pending_points<'a>(all: &'a [Params], done: &[bool]) -> Vec<&'a Params> {
    let mut pending: Vec<&Params> = all
        .iter()
        .zip(done)
        .filter(|(_, &d)| !d)
        .map(|(p, _)| p)
        .collect();
    pending.sort_by(|a, b| expected_cost(b).total_cmp(&expected_cost(a)));
    pending
}

/// What the workers share: the points file and the results so far.
struct State {
    appender: PointsAppender,
    results: Vec<PointResult>,
    counts: ClassCounts,
    resumed: usize,
    total: usize,
    level: Option<usize>,
    /// The first failure to record a result, which stops the run.
    error: Option<SweepError>,
}

impl State {
    fn new(results: Vec<PointResult>, appender: PointsAppender, total: usize) -> State {
        let mut counts = ClassCounts::default();
        for r in &results {
            counts.add(r.class);
        }
        State {
            appender,
            resumed: results.len(),
            results,
            counts,
            total,
            level: None,
            error: None,
        }
    }

    fn progress<'a>(&'a self, last: Option<&'a PointResult>) -> Progress<'a> {
        Progress {
            done: self.results.len(),
            total: self.total,
            resumed: self.resumed,
            counts: &self.counts,
            last,
            level: self.level,
            moved_aside: None,
            torn_line_dropped: false,
        }
    }

    /// Appends `r` (serialised as `line`) to the points file and counts it. A failure is
    /// kept, the first one only: the workers still running fail after it, with errors
    /// that only repeat it.
    fn record(&mut self, r: PointResult, line: Result<String, SweepError>) -> Result<(), ()> {
        match line.and_then(|l| self.appender.append(&l)) {
            Ok(()) => {
                self.counts.add(r.class);
                self.results.push(r);
                Ok(())
            }
            Err(e) => {
                self.error.get_or_insert(e);
                Err(())
            }
        }
    }
}

/// The sweep's own pool of `threads` workers (big stacks for deep classifier frames).
fn worker_pool(threads: usize) -> Result<rayon::ThreadPool, SweepError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("peel-sweep-{i}"))
        .stack_size(16 << 20)
        .build()
        .map_err(|e| SweepError::ThreadPool {
            threads,
            message: e.to_string(),
        })
}

/// Records the interruption (once) and stops the worker.
fn interrupted(shared: &Mutex<State>, path: &Path) -> Result<(), ()> {
    let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
    let (done, total) = (g.results.len(), g.total);
    g.error.get_or_insert(SweepError::Interrupted {
        path: path.to_path_buf(),
        done,
        total,
    });
    Err(())
}

/// Classifies `pending` on a dedicated pool of `threads`, appending each result to the
/// points file as it comes; returns every result (the resumed ones included) and the
/// number of threads used.
fn classify_pending<F, P>(
    pending: &[&Params],
    state: State,
    threads: usize,
    settings: &ClassifierSettings,
    classify_fn: &F,
    progress: &P,
    cancel: &AtomicBool,
) -> Result<(Vec<PointResult>, usize), SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    let pool = worker_pool(threads)?;
    let path = state.appender.path().to_path_buf();
    let shared = Mutex::new(state);
    // A failure stops the run; the error itself is kept in the state.
    let _ = pool.install(|| {
        pending.iter().par_bridge().try_for_each(|&p| {
            if cancel.load(Ordering::Relaxed) {
                return interrupted(&shared, &path);
            }
            let r = run_point(p, settings, classify_fn);
            let line = store::record_line(&r, &path);
            let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
            g.record(r, line)?;
            progress(&g.progress(g.results.last()));
            Ok::<(), ()>(())
        })
    });
    let state = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = state.error {
        return Err(e);
    }
    state.appender.finish()?;
    Ok((state.results, pool.current_num_threads()))
}

/// Walks `lines` on a dedicated pool of `threads`, one line per task, appending the
/// records of each line's `pending` points when the line is done.
fn classify_lines<F, P>(
    lines: &[Vec<Params>],
    pending: &std::collections::HashSet<crate::refine::lattice::Key>,
    state: State,
    job: &Job<'_, F, P>,
    threads: usize,
) -> Result<(Vec<PointResult>, usize), SweepError>
where
    F: Fn(&Params) -> PointResult + Sync,
    P: Fn(&Progress<'_>) + Sync,
{
    let pool = worker_pool(threads)?;
    let path = state.appender.path().to_path_buf();
    let shared = Mutex::new(state);
    let settings = &job.def.classifier;
    let _ = pool.install(|| {
        lines.par_iter().try_for_each(|line| {
            if job.cancel.load(Ordering::Relaxed) {
                return interrupted(&shared, &path);
            }
            let seeded = |p: &Params, s: &ClassifierSettings, seed: Option<[f64; 4]>| {
                let start = Instant::now();
                let mut r = catch_unwind(AssertUnwindSafe(|| (job.seeded)(p, s, seed)))
                    .unwrap_or_else(|e| failed_record(p, s, ClassifyError::from_panic(&*e)));
                (r.inertia, r.mass, r.velocity) = (p.inertia, p.mass, p.velocity);
                r.wall_s = start.elapsed().as_secs_f64();
                r
            };
            let records = walk_line(line, settings, &seeded);
            let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
            for (p, r) in line.iter().zip(records) {
                if !pending.contains(&key_of(p)) {
                    continue;
                }
                let r = json_safe(r);
                let line = store::record_line(&r, &path);
                g.record(r, line)?;
                (job.progress)(&g.progress(g.results.last()));
            }
            Ok::<(), ()>(())
        })
    });
    let state = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = state.error {
        return Err(e);
    }
    state.appender.finish()?;
    Ok((state.results, pool.current_num_threads()))
}

/// Rewrites the points file sorted and returns the summary of the results (written to
/// `summary.json` by the caller, except for a shard: the merge writes it).
fn finish(
    def: &SweepDefinition,
    opts: &RunOptions,
    prepared: &Prepared,
    mut results: Vec<PointResult>,
) -> Result<SweepSummary, SweepError> {
    store::write_sorted_points(&prepared.points_path, &mut results)?;
    if opts.shard.is_none() {
        crate::parquet::write_parquet(&opts.out_dir, &results)?;
    }
    let mut summary = SweepSummary::from_points(&def.name, &def.fingerprint(), &results);
    summary.out_dir = opts.out_dir.clone();
    summary.moved_aside = prepared.moved_aside.clone();
    Ok(summary)
}

/// The record of a point that could not be classified.
pub fn failed_record(
    params: &Params,
    settings: &ClassifierSettings,
    error: ClassifyError,
) -> PointResult {
    PointResult {
        class: Class::Failed,
        error: Some(error.into()),
        ..PointResult::empty(params, settings)
    }
}

/// JSON writes a non-finite number as `null`, which would not read back into an `f64`: such
/// a result is recorded as failed, with the offending fields named and cleared.
fn json_safe(mut r: PointResult) -> PointResult {
    let mut bad: Vec<&'static str> = Vec::new();
    let vec_ok = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !vec_ok(&r.exponents) {
        bad.push("exponents");
        r.exponents.clear();
    }
    if !vec_ok(&r.stderr) {
        bad.push("stderr");
        r.stderr.clear();
    }
    for (name, x) in [
        ("t_transient", &mut r.t_transient),
        ("t_measured", &mut r.t_measured),
        ("wall_s", &mut r.wall_s),
    ] {
        if !x.is_finite() {
            bad.push(name);
            *x = 0.0;
        }
    }
    for (name, x) in [
        ("period", &mut r.period),
        ("liouville_mismatch", &mut r.liouville_mismatch),
    ] {
        if x.is_some_and(|v| !v.is_finite()) {
            bad.push(name);
            *x = None;
        }
    }
    if r.flow_tangent_defect.is_some_and(|d| {
        ![d.rate, d.max_relative, d.rms_relative, d.flow_norm_rate]
            .iter()
            .all(|x| x.is_finite())
    }) {
        bad.push("flow_tangent_defect");
        r.flow_tangent_defect = None;
    }
    // The evidence is detail: a number in it that JSON cannot hold drops its numbers (the
    // chain of evidence in words stays) rather than the point.
    let round_trips = serde_json::to_value(&r.evidence)
        .ok()
        .and_then(|v| serde_json::from_value::<crate::classify::Evidence>(v).ok())
        .is_some();
    if !round_trips {
        let mut chain = std::mem::take(&mut r.evidence.chain);
        chain.push("(the evidence held non-finite numbers; they were dropped)".into());
        r.evidence = crate::classify::Evidence {
            chain,
            ..Default::default()
        };
    }
    if bad.is_empty() {
        return r;
    }
    let error = ClassifyError::NonFinite {
        fields: bad,
        class: r.class,
        earlier: r.error.take().map(|e| e.message),
    };
    r.class = Class::Failed;
    r.error = Some(error.into());
    r
}

/// Classifies one point: panics become failed records, the parameters are the point's bit
/// for bit, `wall_s` is the time the call took.
fn run_point<F>(params: &Params, settings: &ClassifierSettings, classify_fn: &F) -> PointResult
where
    F: Fn(&Params) -> PointResult + Sync,
{
    let start = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(|| classify_fn(params)));
    let wall = start.elapsed().as_secs_f64();
    let mut r = match out {
        Ok(r) => r,
        Err(payload) => failed_record(params, settings, ClassifyError::from_panic(&*payload)),
    };
    r.inertia = params.inertia;
    r.mass = params.mass;
    r.velocity = params.velocity;
    r.wall_s = wall;
    json_safe(r)
}
