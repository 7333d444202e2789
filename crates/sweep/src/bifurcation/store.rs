//! Running a bifurcation diagram into a directory: `bifurcation.json` (the definition),
//! `bifurcation.jsonl` (one [`BifurcationPoint`] per line, appended as each is known).
//!
//! The legs run in parallel (one thread each). A rerun reads the points file, drops a torn
//! last line, and resumes each leg after its last recorded point from that point's
//! `final_state` (JSON numbers read back to the same bits), so an interrupted run ends with
//! the same file as an uninterrupted one. At the end the file is rewritten in walk order
//! (the up leg, then the down leg).
//!
//! The file is the crate's one JSON-lines store ([`crate::jsonl`]: torn line, appends,
//! sync, atomic rewrite, move-aside), and a run holds its lock (`bifurcation.jsonl.lock`)
//! from start to end, as a sweep's run holds its points file's.

use std::fs;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use super::{point, BifurcationDef, BifurcationPoint};
use crate::continuation::{legs, walk, Leg, Step};
use crate::jsonl::{self, Appender};
use crate::lock::{self, WriterLock};
use crate::SweepError;

pub const DEFINITION_FILE: &str = "bifurcation.json";
pub const BIFURCATION_FILE: &str = "bifurcation.jsonl";

/// Run `def` into `dir` (resuming what is there), calling `progress(done, total)` after each
/// point; stop early, with [`SweepError::Interrupted`], when `stop` is set. A directory
/// holding another definition is refused; `force_new` moves any existing one aside
/// (`<dir>.old-N`) and starts afresh.
pub fn run(
    def: &BifurcationDef,
    dir: &Path,
    force_new: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
    stop: &AtomicBool,
) -> Result<Vec<BifurcationPoint>, SweepError> {
    let _lock = prepare(def, dir, force_new)?;
    let path = dir.join(BIFURCATION_FILE);
    let mut loaded = jsonl::load::<BifurcationPoint>(&path)?;
    let done = std::mem::take(&mut loaded.records);
    let legs = legs(&def.values(), def.both_ways);
    let total: usize = legs.iter().map(Vec::len).sum();
    let out = Mutex::new((Appender::open(&path, &loaded)?, done.len()));
    progress(done.len(), total);
    let results: Vec<Result<(), SweepError>> = std::thread::scope(|sc| {
        let handles: Vec<_> = legs
            .iter()
            .map(|steps| {
                let (done, out, path) = (&done, &out, &path);
                sc.spawn(move || run_leg(def, steps, done, out, path, progress, total, stop))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a leg panicked"))
            .collect()
    });
    results.into_iter().collect::<Result<Vec<()>, _>>()?;
    let (appender, _) = out.into_inner().unwrap_or_else(|e| e.into_inner());
    appender.finish()?;
    let mut all = read_points(&path)?;
    if all.len() < total {
        return Err(SweepError::Interrupted {
            path,
            done: all.len(),
            total,
        });
    }
    sort(&mut all);
    jsonl::rewrite(&path, "bifurcation.jsonl.tmp", &all)?;
    Ok(all)
}

#[allow(clippy::too_many_arguments)]
fn run_leg(
    def: &BifurcationDef,
    steps: &[Step],
    done: &[BifurcationPoint],
    out: &Mutex<(Appender, usize)>,
    path: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
    total: usize,
    stop: &AtomicBool,
) -> Result<(), SweepError> {
    let Some(leg) = steps.first().map(|s| s.leg) else {
        return Ok(());
    };
    let mine: Vec<&BifurcationPoint> = done.iter().filter(|p| p.leg == leg).collect();
    for (p, s) in mine.iter().zip(steps) {
        if p.index != s.index {
            return Err(SweepError::Corrupt {
                path: path.to_path_buf(),
                line: 0,
                message: format!(
                    "the {} leg's points are not the walk's prefix (index {} where {} belongs)",
                    leg.as_str(),
                    p.index,
                    s.index
                ),
            });
        }
    }
    let seed = mine.last().map(|p| p.final_state);
    walk(steps, mine.len(), seed, |st, seed| {
        if stop.load(Ordering::Relaxed) {
            return Err(SweepError::Interrupted {
                path: path.to_path_buf(),
                done: 0,
                total,
            });
        }
        let p = point(def, st, seed.copied());
        let mut g = out.lock().unwrap_or_else(|e| e.into_inner());
        g.0.append_record(&p)?;
        g.1 += 1;
        progress(g.1, total);
        Ok(p.final_state)
    })
    .map(|_| ())
    .or_else(|e| match e {
        // The interruption is reported once, from the counts, by `run`.
        SweepError::Interrupted { .. } => Ok(()),
        e => Err(e),
    })
}

/// Checks or writes the definition (moving another one's directory aside with
/// `force_new`) and takes the lock of the points file.
fn prepare(def: &BifurcationDef, dir: &Path, force_new: bool) -> Result<WriterLock, SweepError> {
    if let Some(message) = def.invalid() {
        return Err(SweepError::Field {
            path: dir.join(DEFINITION_FILE),
            field: "bifurcation".into(),
            message,
        });
    }
    let file = dir.join(DEFINITION_FILE);
    let text = serde_json::to_string_pretty(def).expect("a definition serialises") + "\n";
    if let Ok(old) = fs::read_to_string(&file) {
        let same = serde_json::from_str::<BifurcationDef>(&old).is_ok_and(|o| &o == def);
        if same && !force_new {
            return lock::lock_points(dir, BIFURCATION_FILE);
        }
        if !force_new {
            return Err(SweepError::Changed {
                dir: dir.to_path_buf(),
                found: "another bifurcation.json".into(),
                expected: "this line".into(),
            });
        }
        // Not under a running writer.
        let _writers = lock::lock_all(dir)?;
        jsonl::move_aside(dir)?;
    }
    fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
    let lock = lock::lock_points(dir, BIFURCATION_FILE)?;
    jsonl::write_atomic(&file, "bifurcation.json.tmp", text.as_bytes())?;
    Ok(lock)
}

/// The points of a `bifurcation.jsonl`; a torn last line (a run killed mid-write) is left
/// out, any other unreadable line is an error. A missing file has none.
pub fn read_points(path: &Path) -> Result<Vec<BifurcationPoint>, SweepError> {
    Ok(jsonl::load(path)?.records)
}

/// Walk order: the up leg by ascending index, then the down leg by descending index.
fn sort(points: &mut [BifurcationPoint]) {
    points.sort_by_key(|p| match p.leg {
        Leg::Up => (0, p.index as i64),
        Leg::Down => (1, -(p.index as i64)),
    });
}
