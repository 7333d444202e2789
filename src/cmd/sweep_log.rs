//! What `peel sweep` says while it runs: a progress bar on a terminal, one line per point
//! otherwise (with an ETA from the points computed so far), and the start's news (an old
//! directory moved aside, a torn line dropped, a resumed run, a refined sweep's level).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use peel_sweep::{PointResult, Progress};

use crate::report::{fmt_duration, point_label, LabelStyle};

/// The log of one run.
#[derive(Debug)]
pub struct SweepLog {
    bar: Option<ProgressBar>,
    out_dir: PathBuf,
    /// When the current batch of points started, for the ETA.
    started: Mutex<Instant>,
}

impl SweepLog {
    /// A bar for `total` points on a terminal unless `quiet`, lines otherwise.
    pub fn new(quiet: bool, total: usize, out_dir: PathBuf) -> SweepLog {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let pb = ProgressBar::new(total as u64);
            pb.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} points, ETA {eta} {wide_msg}",
                )
                .expect("valid template"),
            );
            pb.enable_steady_tick(Duration::from_millis(200));
            pb
        });
        SweepLog {
            bar,
            out_dir,
            started: Mutex::new(Instant::now()),
        }
    }

    /// A line above the bar (or on stderr).
    pub fn line(&self, msg: String) {
        match &self.bar {
            Some(pb) => pb.println(msg),
            None => eprintln!("{msg}"),
        }
    }

    /// The runner's progress callback.
    pub fn on_progress(&self, p: &Progress<'_>) {
        match p.last {
            None => self.on_start(p),
            Some(r) => self.on_point(p, r),
        }
    }

    fn on_start(&self, p: &Progress<'_>) {
        if let Some(old) = p.moved_aside {
            self.line(format!(
                "peel sweep: moved the old {} aside to {}",
                self.out_dir.display(),
                old.display()
            ));
        }
        if p.torn_line_dropped {
            self.line(
                "peel sweep: dropped a torn last line of points.jsonl (its point is recomputed)"
                    .into(),
            );
        }
        if let Some(k) = p.level {
            self.line(format!(
                "peel sweep: level {k}: {} points to classify ({} of {} planned so far done)",
                p.total - p.done,
                p.done,
                p.total
            ));
        } else if p.resumed > 0 {
            self.line(format!(
                "peel sweep: resuming, {} of {} points already done",
                p.resumed, p.total
            ));
        }
        *self.started.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
        if let Some(pb) = &self.bar {
            pb.set_length(p.total as u64);
            pb.set_position(p.done as u64);
            pb.reset_eta();
            pb.set_message(p.counts.brief());
        }
    }

    fn on_point(&self, p: &Progress<'_>, r: &PointResult) {
        if let Some(pb) = &self.bar {
            pb.set_position(p.done as u64);
            pb.set_message(p.counts.brief());
            return;
        }
        let elapsed = self
            .started
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .elapsed()
            .as_secs_f64();
        let computed = p.done.saturating_sub(p.resumed);
        let eta = elapsed / computed.max(1) as f64 * (p.total - p.done) as f64;
        eprintln!(
            "peel sweep: [{}/{}] {}: {} ({:.1} s); ETA {}; {}",
            p.done,
            p.total,
            point_label(r.inertia, r.mass, r.velocity, LabelStyle::Exact),
            r.class,
            r.wall_s,
            fmt_duration(eta),
            p.counts.brief()
        );
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(pb) = &self.bar {
            pb.finish_and_clear();
        }
    }
}
