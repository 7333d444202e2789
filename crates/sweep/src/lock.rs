//! One writer per points file.
//!
//! A run writing `points.jsonl` (or a shard's `points.<I>.jsonl`) holds an exclusive
//! advisory lock ([`std::fs::File::try_lock`], `flock` on Unix) on `<points file>.lock` in
//! the same directory, with its identity ([`Holder`]: pid, host, command line, start time)
//! written into it. A second run on the same points file is refused at once
//! ([`SweepError::Busy`], naming the holder) instead of computing every point a second
//! time; shards of one directory lock different files, so they still run side by side.
//! The merge takes the lock of `points.jsonl`, which it rewrites.
//!
//! The kernel drops the lock when the holder's process ends, however it ends, so a run
//! killed with SIGKILL leaves a lock file that no longer blocks anyone: the lock file is
//! never removed, only relocked. On a file system without locks (`Unsupported`) a run goes
//! on unguarded, as it did before locks existed.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use crate::SweepError;

/// The lock of a points file, held until dropped.
#[derive(Debug)]
pub(crate) struct WriterLock {
    /// Closing the file releases the lock.
    _file: Option<File>,
}

/// Who holds a lock: what the lock file says.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct Holder {
    pid: u32,
    host: String,
    /// The command line, arguments separated by spaces.
    command: String,
    /// When the lock was taken, UTC, as `YYYY-MM-DDTHH:MM:SSZ`.
    started: String,
}

impl Holder {
    /// This process.
    fn me() -> Holder {
        let args: Vec<String> = std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        Holder {
            pid: std::process::id(),
            host: host_name(),
            command: args.join(" "),
            started: utc_timestamp(SystemTime::now()),
        }
    }
}

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "pid {} on {}, started {}: {}",
            self.pid, self.host, self.started, self.command
        )
    }
}

/// The lock file of the points file `points_name` in `dir`.
pub(crate) fn lock_path(dir: &Path, points_name: &str) -> PathBuf {
    dir.join(format!("{points_name}.lock"))
}

/// Takes the lock of `dir/points_name` (the directory must exist), or says who holds it.
pub(crate) fn lock_points(dir: &Path, points_name: &str) -> Result<WriterLock, SweepError> {
    let path = lock_path(dir, points_name);
    // Not truncated on open: until the lock is ours, the content is the holder's.
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| SweepError::io("open the lock file", &path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            return Err(SweepError::Busy {
                path: dir.join(points_name),
                holder: read_holder(&mut file),
            })
        }
        Err(TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {
            return Ok(WriterLock { _file: None })
        }
        Err(TryLockError::Error(e)) => return Err(SweepError::io("lock", &path, e)),
    }
    let mut text = serde_json::to_string(&Holder::me()).expect("serialisable");
    text.push('\n');
    file.set_len(0)
        .and_then(|()| file.write_all(text.as_bytes()))
        .map_err(|e| SweepError::io("write", &path, e))?;
    Ok(WriterLock { _file: Some(file) })
}

/// Takes every lock of `dir` that some run has created, e.g. before moving the directory
/// aside, which must not happen under a running writer.
pub(crate) fn lock_all(dir: &Path) -> Result<Vec<WriterLock>, SweepError> {
    let entries = std::fs::read_dir(dir).map_err(|e| SweepError::io("list", dir, e))?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".lock").map(str::to_string))
        .collect();
    names.sort();
    names.iter().map(|n| lock_points(dir, n)).collect()
}

/// What a held lock file says about its holder, as a phrase. The holder writes it just
/// after taking the lock, so an empty file is given a moment to fill.
fn read_holder(file: &mut File) -> String {
    let mut text = String::new();
    for _ in 0..20 {
        text.clear();
        if file.read_to_string(&mut text).is_ok() && text.ends_with('\n') {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
        let _ = std::io::Seek::rewind(file);
    }
    match serde_json::from_str::<Holder>(&text) {
        Ok(h) => h.to_string(),
        Err(_) => "another process (it has not written its identity)".into(),
    }
}

/// The host name, for telling runs on machines that share a directory apart.
fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| std::fs::read_to_string(p).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "an unknown host".into())
}

/// `t` in UTC as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc_timestamp(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The proleptic Gregorian date of a day count since 1970-01-01 (Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(19_723), (2024, 1, 1));
        assert_eq!(civil_from_days(19_782), (2024, 2, 29));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        assert_eq!(
            utc_timestamp(UNIX_EPOCH + Duration::from_secs(951_782_400 + 3_723)),
            "2000-02-29T01:02:03Z"
        );
    }

    #[test]
    fn one_holder_at_a_time_and_released_on_drop() {
        let dir = std::env::temp_dir().join(format!("peel-sweep-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let held = lock_points(&dir, "points.jsonl").unwrap();
        let err = lock_points(&dir, "points.jsonl").unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, SweepError::Busy { .. })
                && msg.contains(&format!("pid {}", std::process::id())),
            "{msg}"
        );
        // Another points file of the same directory is another lock.
        let other = lock_points(&dir, "points.3.jsonl").unwrap();
        assert!(lock_all(&dir).is_err());
        drop((held, other));
        assert_eq!(lock_all(&dir).unwrap().len(), 2);
        lock_points(&dir, "points.jsonl").unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
