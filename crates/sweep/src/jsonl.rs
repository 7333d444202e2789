//! A file of JSON records, one per line, written so that a killed writer loses only the
//! record it was writing: the one store behind `points.jsonl` (and a shard's points file,
//! [`crate::store`]) and `bifurcation.jsonl` ([`crate::bifurcation`]).
//!
//! - [`load`]: the records of a file. A torn last line (a writer killed mid-write) is left
//!   out and reported; an unreadable line before the last is [`SweepError::Corrupt`], since
//!   it cannot be the trace of a kill.
//! - [`Appender`]: appends records, one `write` and flush each, to a file opened after
//!   [`load`] (the torn line cut off first); a failed append cuts the file back to its last
//!   whole record and refuses every later one, so the file stays loadable. `finish` syncs.
//! - [`rewrite`]: replaces a file by a list of records atomically (a temporary file in the
//!   same directory, synced, then renamed over it), so a reader sees the old file or the
//!   new one, never half of either. [`write_atomic`] does the same for any bytes.
//! - [`move_aside`]: a directory moved to `<dir>.old-N`, the first N free.
//!
//! One writer per file is the caller's to ensure, with the crate's lock (`lock.rs`), taken
//! before the file is loaded for appending.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::fields::one_line;
use crate::SweepError;

/// The records of a file, and what was found at its end.
#[derive(Debug)]
pub(crate) struct Loaded<T> {
    pub records: Vec<T>,
    /// Bytes of the file up to the end of the last good record.
    good_len: u64,
    /// A torn (unreadable and last) line followed the good records.
    pub torn: bool,
    /// The last good record had no newline after it.
    needs_newline: bool,
}

impl<T> Default for Loaded<T> {
    fn default() -> Self {
        Loaded {
            records: Vec::new(),
            good_len: 0,
            torn: false,
            needs_newline: false,
        }
    }
}

/// One line: where it ends, where the next starts, whether a newline ends it.
fn next_line(bytes: &[u8], pos: usize) -> (usize, usize, bool) {
    match bytes[pos..].iter().position(|&b| b == b'\n') {
        Some(k) => (pos + k, pos + k + 1, true),
        None => (bytes.len(), bytes.len(), false),
    }
}

/// The records of the file at `path` (none if it does not exist); blank lines are skipped.
pub(crate) fn load<T: DeserializeOwned>(path: &Path) -> Result<Loaded<T>, SweepError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Loaded::default()),
        Err(e) => return Err(SweepError::io("read", path, e)),
    };
    let mut out = Loaded::default();
    let (mut pos, mut line_no) = (0usize, 0usize);
    while pos < bytes.len() {
        line_no += 1;
        let (end, next, terminated) = next_line(&bytes, pos);
        let line = &bytes[pos..end];
        if line.iter().all(|b| b.is_ascii_whitespace()) {
            if terminated {
                out.good_len = next as u64;
            }
        } else {
            match serde_json::from_slice::<T>(line) {
                Ok(r) => {
                    out.records.push(r);
                    out.good_len = next as u64;
                    out.needs_newline = !terminated;
                }
                // A writer killed while writing its last line.
                Err(_) if next >= bytes.len() => {
                    out.torn = true;
                    out.needs_newline = false;
                    return Ok(out);
                }
                Err(e) => {
                    return Err(SweepError::Corrupt {
                        path: path.to_path_buf(),
                        line: line_no,
                        message: format!(
                            "unreadable record ({}); only a torn last line is tolerated",
                            one_line(&e.to_string())
                        ),
                    })
                }
            }
        }
        pos = next;
    }
    Ok(out)
}

/// One record as a line (with its newline).
pub(crate) fn line_of<T: Serialize>(r: &T, path: &Path) -> Result<String, SweepError> {
    let mut s = serde_json::to_string(r)
        .map_err(|e| SweepError::io("serialise a record for", path, std::io::Error::other(e)))?;
    s.push('\n');
    Ok(s)
}

/// Appends records to a file, one `write` and flush per record.
#[derive(Debug)]
pub(crate) struct Appender {
    file: File,
    path: PathBuf,
    /// The length of the file up to its last whole record.
    len: u64,
    failed: bool,
}

impl Appender {
    /// Opens `path` for appending after [`load`] read it: a torn last line is cut off, a
    /// last record without its newline gets one.
    pub(crate) fn open<T>(path: &Path, loaded: &Loaded<T>) -> Result<Self, SweepError> {
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| SweepError::io("open", path, e))?;
        if loaded.torn {
            file.set_len(loaded.good_len)
                .map_err(|e| SweepError::io("truncate the torn last line of", path, e))?;
        }
        if loaded.needs_newline {
            file.write_all(b"\n")
                .map_err(|e| SweepError::io("write", path, e))?;
        }
        let len = file
            .metadata()
            .map_err(|e| SweepError::io("read the length of", path, e))?
            .len();
        Ok(Appender {
            file,
            path: path.to_path_buf(),
            len,
            failed: false,
        })
    }

    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one line (from [`line_of`]). After a failure nothing more is written: the
    /// error says so, and the first failure is the one to report.
    pub(crate) fn append(&mut self, line: &str) -> Result<(), SweepError> {
        if self.failed {
            return Err(SweepError::io(
                "append to",
                &self.path,
                std::io::Error::other("an earlier append failed"),
            ));
        }
        match self
            .file
            .write_all(line.as_bytes())
            .and_then(|_| self.file.flush())
        {
            Ok(()) => {
                self.len += line.len() as u64;
                Ok(())
            }
            Err(e) => {
                self.failed = true;
                // Best effort: if even this fails, the torn line is the last one, which
                // the next load leaves out.
                let _ = self.file.set_len(self.len);
                Err(SweepError::io("append to", &self.path, e))
            }
        }
    }

    /// Serialises `r` and appends it.
    pub(crate) fn append_record<T: Serialize>(&mut self, r: &T) -> Result<(), SweepError> {
        let line = line_of(r, &self.path)?;
        self.append(&line)
    }

    /// Syncs the appended records to the disk.
    pub(crate) fn finish(self) -> Result<(), SweepError> {
        self.file
            .sync_data()
            .map_err(|e| SweepError::io("sync", &self.path, e))
    }
}

/// Replaces the file at `path` by `records`, one line each, atomically; the temporary file
/// is `tmp_name` in the same directory. The bytes depend only on the records.
pub(crate) fn rewrite<T: Serialize>(
    path: &Path,
    tmp_name: &str,
    records: &[T],
) -> Result<(), SweepError> {
    let mut text = String::with_capacity(records.len() * 600);
    for r in records {
        text.push_str(&line_of(r, path)?);
    }
    write_atomic(path, tmp_name, text.as_bytes())
}

/// Creates `path` with `bytes`, synced to the disk; on failure (a full disk) removes what
/// it created, so that no partial temporary file is left behind.
pub(crate) fn write_new_file(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    let mut f = File::create(path).map_err(|e| SweepError::io("create", path, e))?;
    let written = f
        .write_all(bytes)
        .map_err(|e| SweepError::io("write", path, e))
        .and_then(|()| f.sync_all().map_err(|e| SweepError::io("sync", path, e)));
    if written.is_err() {
        drop(f);
        let _ = std::fs::remove_file(path);
    }
    written
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename;
/// on failure neither the temporary file nor a changed `path` is left behind.
pub(crate) fn write_atomic(path: &Path, tmp_name: &str, bytes: &[u8]) -> Result<(), SweepError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let tmp = dir.join(tmp_name);
    write_new_file(&tmp, bytes)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        SweepError::io("rename into place", path, e)
    })
}

/// Moves `dir` aside to `<dir>.old-N` (the first N free) and returns where it went.
pub(crate) fn move_aside(dir: &Path) -> Result<PathBuf, SweepError> {
    let base = dir
        .as_os_str()
        .to_string_lossy()
        .trim_end_matches('/')
        .to_string();
    let aside = (1..)
        .map(|n| PathBuf::from(format!("{base}.old-{n}")))
        .find(|p| !p.exists())
        .expect("some name is free");
    std::fs::rename(dir, &aside).map_err(|e| SweepError::io("move aside", dir, e))?;
    Ok(aside)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("peel-jsonl-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_torn_last_line_is_cut_and_appending_goes_on() {
        let d = tmp("torn");
        let f = d.join("x.jsonl");
        std::fs::write(&f, "[1]\n\n[2]\n[3").unwrap();
        let l: Loaded<Vec<u32>> = load(&f).unwrap();
        assert_eq!(l.records, vec![vec![1], vec![2]]);
        assert!(l.torn);
        let mut a = Appender::open(&f, &l).unwrap();
        a.append_record(&vec![4u32]).unwrap();
        a.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "[1]\n\n[2]\n[4]\n");
    }

    #[test]
    fn a_last_record_without_newline_gets_one_and_a_bad_middle_line_is_corrupt() {
        let d = tmp("newline");
        let f = d.join("x.jsonl");
        std::fs::write(&f, "[1]").unwrap();
        let l: Loaded<Vec<u32>> = load(&f).unwrap();
        assert!(!l.torn);
        Appender::open(&f, &l)
            .unwrap()
            .append_record(&vec![2u32])
            .unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "[1]\n[2]\n");
        std::fs::write(&f, "[1]\nnot json\n[3]\n").unwrap();
        match load::<Vec<u32>>(&f) {
            Err(SweepError::Corrupt { line, .. }) => assert_eq!(line, 2),
            other => panic!("expected Corrupt at line 2, got {other:?}"),
        }
    }

    #[test]
    fn rewrite_replaces_the_file_and_leaves_no_temporary() {
        let d = tmp("rewrite");
        let f = d.join("x.jsonl");
        std::fs::write(&f, "[9]\n").unwrap();
        rewrite(&f, "x.jsonl.tmp", &[vec![1u32], vec![2]]).unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "[1]\n[2]\n");
        assert!(!d.join("x.jsonl.tmp").exists());
    }
}
