//! The workers of a run: a dedicated rayon pool classifying points (or walking a
//! continuation's lines), each record appended to the points file as soon as it is known,
//! the progress callback called after each, the stop flag looked at before each new task.

use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use peel_model::Params;
use rayon::prelude::*;

use super::guard::{classify_point, json_safe};
use super::options::Progress;
use crate::classifier::Classifier;
use crate::continuation::lines::walk_line;
use crate::jsonl::{line_of, Appender};
use crate::key::PointKey;
use crate::{ClassCounts, ClassifierSettings, PointResult, SweepError};

/// What the workers share: the points file and the results so far.
pub(super) struct State {
    appender: Appender,
    results: Vec<PointResult>,
    counts: ClassCounts,
    resumed: usize,
    total: usize,
    pub(super) level: Option<usize>,
    /// The first failure to record a result, which stops the run.
    error: Option<SweepError>,
}

impl State {
    pub(super) fn new(results: Vec<PointResult>, appender: Appender, total: usize) -> State {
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

    pub(super) fn progress<'a>(&'a self, last: Option<&'a PointResult>) -> Progress<'a> {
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

    /// Appends `r` to the points file and counts it. A failure is kept, the first one
    /// only: the workers still running fail after it, with errors that only repeat it.
    fn record(&mut self, r: PointResult) -> Result<(), ()> {
        match line_of(&r, self.appender.path()).and_then(|l| self.appender.append(&l)) {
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

    /// Records the interruption (once) and stops the worker.
    fn interrupted(&mut self) -> Result<(), ()> {
        let (done, total) = (self.results.len(), self.total);
        let path = self.appender.path().to_path_buf();
        self.error
            .get_or_insert(SweepError::Interrupted { path, done, total });
        Err(())
    }

    /// Every result (the resumed ones included), once the workers are done.
    fn finish(self) -> Result<Vec<PointResult>, SweepError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        self.appender.finish()?;
        Ok(self.results)
    }
}

/// The sweep's own pool of `threads` workers (0: rayon's default), with big stacks for
/// deep classifier frames.
pub(crate) fn worker_pool(threads: usize) -> Result<rayon::ThreadPool, SweepError> {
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

/// What every worker task needs: the classifier and its settings, the progress callback
/// and the stop flag.
pub(super) struct Work<'a> {
    pub classifier: &'a dyn Classifier,
    pub settings: &'a ClassifierSettings,
    pub progress: &'a (dyn Fn(&Progress<'_>) + Sync),
    pub cancel: &'a AtomicBool,
}

/// Runs `task` over `items` on `pool` with the shared state; returns every result. The
/// items are handed out in their order as workers come free (greedy list scheduling: in
/// LPT order, Graham 1969, a long point does not start last and leave the others idle).
fn for_each_task<T: Sync>(
    pool: &rayon::ThreadPool,
    items: &[T],
    state: State,
    cancel: &AtomicBool,
    task: impl Fn(&T, &Mutex<State>) -> Result<(), ()> + Sync,
) -> Result<Vec<PointResult>, SweepError> {
    let shared = Mutex::new(state);
    // A failure stops the run; the error itself is kept in the state.
    let _ = pool.install(|| {
        items.iter().par_bridge().try_for_each(|item| {
            if cancel.load(Ordering::Relaxed) {
                return lock(&shared).interrupted();
            }
            task(item, &shared)
        })
    });
    shared
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .finish()
}

fn lock(m: &Mutex<State>) -> std::sync::MutexGuard<'_, State> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Classifies `pending` (most expensive first: the workers take the next one as they come
/// free), appending each result to the points file as it comes.
pub(super) fn classify_pending(
    pool: &rayon::ThreadPool,
    pending: &[&Params],
    state: State,
    w: &Work<'_>,
) -> Result<Vec<PointResult>, SweepError> {
    for_each_task(pool, pending, state, w.cancel, |&p, shared| {
        let r = classify_point(w.classifier, p, w.settings, None);
        let mut g = lock(shared);
        g.record(r)?;
        (w.progress)(&g.progress(g.results.last()));
        Ok(())
    })
}

/// Walks `lines`, one line per task, appending the records of each line's `pending`
/// points when the line is done.
pub(super) fn classify_lines(
    pool: &rayon::ThreadPool,
    lines: &[Vec<Params>],
    pending: &HashSet<PointKey>,
    state: State,
    w: &Work<'_>,
) -> Result<Vec<PointResult>, SweepError> {
    for_each_task(pool, lines, state, w.cancel, |line, shared| {
        let guarded = |p: &Params, s: &ClassifierSettings, seed: Option<[f64; 4]>| {
            classify_point(w.classifier, p, s, seed)
        };
        let records = walk_line(line, w.settings, &guarded);
        let mut g = lock(shared);
        for (p, r) in line.iter().zip(records) {
            if pending.contains(&PointKey::of(p)) {
                g.record(json_safe(r))?;
                (w.progress)(&g.progress(g.results.last()));
            }
        }
        Ok(())
    })
}

/// Classifies `points` on `pool` without a points file (a list of known points, say), in
/// their order; `progress(done, total, record)` after each.
pub(crate) fn classify_list(
    pool: &rayon::ThreadPool,
    points: &[Params],
    classifier: &dyn Classifier,
    settings: &ClassifierSettings,
    progress: &(dyn Fn(usize, usize, &PointResult) + Sync),
) -> Vec<PointResult> {
    let done = Mutex::new(0usize);
    pool.install(|| {
        points
            .par_iter()
            .with_max_len(1)
            .map(|p| {
                let r = classify_point(classifier, p, settings, None);
                let mut d = done.lock().unwrap_or_else(|e| e.into_inner());
                *d += 1;
                progress(*d, points.len(), &r);
                r
            })
            .collect()
    })
}
