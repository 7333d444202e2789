//! Running a sweep: every point of a [`SweepDefinition`] classified on a dedicated rayon
//! pool, each result appended to the points file as soon as it is known. One entry point,
//! the [`Runner`] builder, for every front end (`peel sweep`, `peel check`'s list through
//! [`classify_list`], Python, the Slurm shards):
//!
//! ```no_run
//! # use peel_sweep::{Runner, RunOptions, SweepDefinition};
//! # let def = SweepDefinition::from_file("sweeps/quick.json").unwrap();
//! let summary = Runner::new(&def, RunOptions::new("results/quick"))
//!     .progress(|p| eprintln!("{}/{}", p.done, p.total))
//!     .run()?;
//! # Ok::<(), peel_sweep::SweepError>(())
//! ```
//!
//! The classifier is the tape model's ([`TapeClassifier`]) unless [`Runner::classifier`]
//! gives another; it always receives the seed, so a continuation sweep's lines carry each
//! point's final state to the next whatever the front end.
//!
//! A run goes in four steps: `prepare` the output directory (move an old one aside, check or
//! write `sweep.json`, claim the shard), load the points already done (`store::resume`),
//! classify the pending ones (`workers`) and `finish` (the sorted file and the summary). The
//! files and the resume rules are those of [`crate::store`]; a point's classifier call is
//! guarded in one place (`guard`: a panic is a failed record, a non-finite number is caught).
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
//! settings (and, in a continuation, of its line's earlier points), so the results do not
//! depend on which thread ran it or when; the runner only fixes the order of the final file.

mod guard;
mod options;
mod prepare;
mod workers;

use std::collections::HashSet;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use peel_model::Params;

pub use guard::failed_record;
pub use options::{Progress, RunOptions};
pub(crate) use workers::worker_pool;

use crate::classifier::{Classifier, TapeClassifier};
use crate::continuation::lines::lines_of;
use crate::key::PointKey;
use crate::refine::{self, Batch};
use crate::shard::expected_cost;
use crate::{store, ClassifierSettings, PointResult};
use crate::{SweepDefinition, SweepError, SweepSummary};
use prepare::{finish, prepare, Prepared};
use workers::{classify_lines, classify_pending, State, Work};

/// A run of a sweep: the definition and options, then what to change of the defaults (the
/// tape model's classifier, no stop flag, no progress), then [`Runner::run`].
pub struct Runner<'a> {
    def: &'a SweepDefinition,
    opts: RunOptions,
    classifier: &'a dyn Classifier,
    cancel: Option<&'a AtomicBool>,
    progress: Box<dyn Fn(&Progress<'_>) + Sync + 'a>,
}

impl std::fmt::Debug for Runner<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Runner")
            .field("sweep", &self.def.name)
            .field("opts", &self.opts)
            .field("cancellable", &self.cancel.is_some())
            .finish_non_exhaustive()
    }
}

impl<'a> Runner<'a> {
    /// A run of `def` with `opts`, the tape model's classifier, no stop flag and no progress.
    pub fn new(def: &'a SweepDefinition, opts: RunOptions) -> Runner<'a> {
        Runner {
            def,
            opts,
            classifier: &TapeClassifier,
            cancel: None,
            progress: Box::new(|_: &Progress<'_>| {}),
        }
    }

    /// Classify with `c` (deterministic; it may panic: the panic is recorded as a failed
    /// point). It is given the seed of a continuation's line like the default one.
    pub fn classifier(mut self, c: &'a dyn Classifier) -> Runner<'a> {
        self.classifier = c;
        self
    }

    /// Stop when `flag` becomes true (a front end's Ctrl-C): no point starts after that, the
    /// points in flight finish and are recorded, and the run returns
    /// [`SweepError::Interrupted`] without sorting the points file or writing the summary,
    /// so that rerunning resumes it like a killed run.
    pub fn cancel(mut self, flag: &'a AtomicBool) -> Runner<'a> {
        self.cancel = Some(flag);
        self
    }

    /// Call `f` once before the first point (with `last` = `None`) and after each finished
    /// point; calls are serialised.
    pub fn progress(mut self, f: impl Fn(&Progress<'_>) + Sync + 'a) -> Runner<'a> {
        self.progress = Box::new(f);
        self
    }

    /// Runs the sweep; writes `summary.json` (except for a shard: the merge writes it).
    pub fn run(self) -> Result<SweepSummary, SweepError> {
        let start = Instant::now();
        let (def, opts) = (self.def, &self.opts);
        let prepared = prepare(def, opts)?;
        let never = AtomicBool::new(false);
        let job = Job {
            def,
            opts,
            prepared: &prepared,
            work: Work {
                classifier: self.classifier,
                settings: &def.classifier,
                progress: &*self.progress,
                cancel: self.cancel.unwrap_or(&never),
            },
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
}

/// Classifies `points` (no points file: a list of known points, say) with `classifier` on a
/// pool of `threads` (0: all cores), in their order, each call guarded as in a sweep;
/// `progress(done, total, record)` after each.
pub fn classify_list(
    points: &[Params],
    settings: &ClassifierSettings,
    classifier: &dyn Classifier,
    threads: usize,
    progress: &(dyn Fn(usize, usize, &PointResult) + Sync),
) -> Result<Vec<PointResult>, SweepError> {
    let pool = worker_pool(threads)?;
    Ok(workers::classify_list(
        &pool, points, classifier, settings, progress,
    ))
}

/// What a run needs to classify a batch of points.
struct Job<'a> {
    def: &'a SweepDefinition,
    opts: &'a RunOptions,
    prepared: &'a Prepared,
    work: Work<'a>,
}

impl Job<'_> {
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
            let keep: HashSet<PointKey> = only.iter().map(PointKey::of).collect();
            pending.retain(|p| keep.contains(&PointKey::of(p)));
        }
        if first || !pending.is_empty() {
            (self.work.progress)(&Progress {
                moved_aside: self.prepared.moved_aside.as_deref().filter(|_| first),
                torn_line_dropped: resumed.torn,
                ..state.progress(None)
            });
        }
        let pool = worker_pool(self.opts.threads)?;
        let results = match self.def.continuation {
            None => classify_pending(&pool, &pending, state, &self.work)?,
            Some(c) => {
                let lines = lines_of(all, &pending, c.axis);
                let pending: HashSet<PointKey> = pending.iter().map(|p| PointKey::of(p)).collect();
                classify_lines(&pool, &lines, &pending, state, &self.work)?
            }
        };
        Ok(Batch {
            results,
            computed: pending.len(),
            resumed: n_resumed,
            threads: pool.current_num_threads(),
        })
    }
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
