//! Running a bifurcation diagram into a directory: `bifurcation.json` (the definition),
//! `bifurcation.jsonl` (one [`BifurcationPoint`] per line, appended as each is known).
//!
//! The legs run in parallel (one thread each). A rerun reads the points file, drops a torn
//! last line, and resumes each leg after its last recorded point from that point's
//! `final_state` (JSON numbers read back to the same bits), so an interrupted run ends with
//! the same file as an uninterrupted one. At the end the file is rewritten in walk order
//! (the up leg, then the down leg).

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use super::{point, BifurcationDef, BifurcationPoint};
use crate::continuation::{legs, walk, Leg, Step};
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
    prepare(def, dir, force_new)?;
    let path = dir.join(BIFURCATION_FILE);
    let done = read_points(&path)?;
    rewrite(&path, &done)?;
    let legs = legs(&def.values(), def.both_ways);
    let total: usize = legs.iter().map(Vec::len).sum();
    let file = OpenOptions::new()
        .append(true)
        .create(true)
        .open(&path)
        .map_err(|e| SweepError::io("open", &path, e))?;
    let out = Mutex::new((file, done.len()));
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
    let mut all = read_points(&path)?;
    if all.len() < total {
        return Err(SweepError::Interrupted {
            path,
            done: all.len(),
            total,
        });
    }
    sort(&mut all);
    rewrite(&path, &all)?;
    Ok(all)
}

#[allow(clippy::too_many_arguments)]
fn run_leg(
    def: &BifurcationDef,
    steps: &[Step],
    done: &[BifurcationPoint],
    out: &Mutex<(File, usize)>,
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
        let line = serde_json::to_string(&p).expect("a point serialises");
        let mut g = out.lock().unwrap_or_else(|e| e.into_inner());
        writeln!(g.0, "{line}")
            .and_then(|_| g.0.flush())
            .map_err(|e| SweepError::io("append to", path, e))?;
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

/// Check or write the definition.
fn prepare(def: &BifurcationDef, dir: &Path, force_new: bool) -> Result<(), SweepError> {
    if let Some(message) = def.invalid() {
        return Err(SweepError::Field {
            path: dir.join(DEFINITION_FILE),
            field: "bifurcation".into(),
            message,
        });
    }
    let file = dir.join(DEFINITION_FILE);
    let text = serde_json::to_string_pretty(def).expect("a definition serialises");
    if let Ok(old) = fs::read_to_string(&file) {
        let same = serde_json::from_str::<BifurcationDef>(&old).is_ok_and(|o| &o == def);
        if same && !force_new {
            return Ok(());
        }
        if !force_new {
            return Err(SweepError::Changed {
                dir: dir.to_path_buf(),
                found: "another bifurcation.json".into(),
                expected: "this line".into(),
            });
        }
        let aside = (1..)
            .map(|n| dir.with_extension(format!("old-{n}")))
            .find(|p| !p.exists())
            .expect("a free name");
        fs::rename(dir, &aside).map_err(|e| SweepError::io("move aside", dir, e))?;
    }
    fs::create_dir_all(dir).map_err(|e| SweepError::io("create", dir, e))?;
    fs::write(&file, text + "\n").map_err(|e| SweepError::io("write", &file, e))
}

/// The points of a `bifurcation.jsonl`; a torn last line (a run killed mid-write) is left
/// out, any other unreadable line is an error. A missing file has none.
pub fn read_points(path: &Path) -> Result<Vec<BifurcationPoint>, SweepError> {
    let Ok(f) = File::open(path) else {
        return Ok(vec![]);
    };
    let lines: Vec<String> = BufReader::new(f)
        .lines()
        .collect::<Result<_, _>>()
        .map_err(|e| SweepError::io("read", path, e))?;
    let n = lines.len();
    let mut out = vec![];
    for (i, l) in lines.iter().enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        match serde_json::from_str(l) {
            Ok(p) => out.push(p),
            Err(_) if i + 1 == n => break,
            Err(e) => {
                return Err(SweepError::Corrupt {
                    path: path.to_path_buf(),
                    line: i + 1,
                    message: e.to_string(),
                })
            }
        }
    }
    Ok(out)
}

/// Walk order: the up leg by ascending index, then the down leg by descending index.
fn sort(points: &mut [BifurcationPoint]) {
    points.sort_by_key(|p| match p.leg {
        Leg::Up => (0, p.index as i64),
        Leg::Down => (1, -(p.index as i64)),
    });
}

/// Replace the file by these points, atomically (a temporary file renamed over it).
fn rewrite(path: &Path, points: &[BifurcationPoint]) -> Result<(), SweepError> {
    let tmp = path.with_extension("jsonl.tmp");
    let mut text = String::new();
    for p in points {
        text.push_str(&serde_json::to_string(p).expect("a point serialises"));
        text.push('\n');
    }
    fs::write(&tmp, text).map_err(|e| SweepError::io("write", &tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| SweepError::io("rename", &tmp, e))
}
