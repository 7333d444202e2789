//! How the front end reports: usage errors (exit code 2) against failures (exit code 1),
//! the libraries' errors with the flags that settle them, durations, and point labels.

use std::process::ExitCode;

use peel_figures::FigureError;
use peel_sweep::request::RangeError;
use peel_sweep::SweepError;

pub use peel_figures::{point_label, LabelStyle};

/// An error in what the user asked for (flags, parameters, files): exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// A usage error with this message.
pub fn usage(msg: impl Into<String>) -> anyhow::Error {
    UsageError(msg.into()).into()
}

/// A library's setting out of range, named as the flag that sets it.
impl From<RangeError> for UsageError {
    fn from(e: RangeError) -> Self {
        UsageError(e.message(flag))
    }
}

/// The flag of a library's setting: `t_end` is `--t-end`.
pub fn flag(name: &str) -> String {
    format!("--{}", name.replace('_', "-"))
}

/// Errors in the user's definition or output directory exit with 2, the rest with 1.
pub fn sweep_err(e: SweepError) -> anyhow::Error {
    if e.is_usage() {
        usage(sweep_message(&e))
    } else {
        e.into()
    }
}

/// A sweep error's message with the flags that settle it: what the library says in its own
/// words ("another output directory", "start afresh") as `--out DIR` and `--force-new`.
pub fn sweep_message(e: &SweepError) -> String {
    match e {
        SweepError::Changed {
            dir,
            found,
            expected,
        } => format!(
            "{} holds a different sweep (fingerprint {found}, this definition has {expected}); \
             use a new output directory (--out DIR) or --force-new to move the old one aside",
            dir.display()
        ),
        SweepError::Unidentified { dir, reason } => format!(
            "{} has points but no valid sweep.json ({reason}); use a new output directory \
             (--out DIR) or --force-new to move it aside",
            dir.display()
        ),
        SweepError::ShardSpec { spec, message } => format!("--shard {spec}: {message}"),
        e => e.to_string(),
    }
}

/// A figure's bad settings, parameters or inputs exit with 2, the rest with 1.
pub fn fig_err(e: FigureError) -> anyhow::Error {
    if e.is_usage() {
        usage(e.to_string())
    } else {
        e.into()
    }
}

/// Prints the first line of `e` after `peel: ` and gives its exit code: 2 for a usage error,
/// a setting out of range or a parameter the model refused, else 1.
pub fn fail(e: &anyhow::Error) -> ExitCode {
    let usage = e.downcast_ref::<UsageError>().is_some()
        || e.downcast_ref::<RangeError>().is_some()
        || e.downcast_ref::<peel_model::ModelError>().is_some();
    let msg = match e.downcast_ref::<RangeError>() {
        Some(r) => r.message(flag),
        None => format!("{e:#}"),
    };
    eprintln!("peel: {}", msg.lines().next().unwrap_or(""));
    ExitCode::from(if usage { 2 } else { 1 })
}

/// `42s`, `3m05s`, `2h10m`.
pub fn fmt_duration(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..=59 => format!("{s}s"),
        60..=3599 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations() {
        assert_eq!(fmt_duration(42.4), "42s");
        assert_eq!(fmt_duration(185.0), "3m05s");
        assert_eq!(fmt_duration(7800.0), "2h10m");
    }
}
