//! The front ends' shared layer: the command line's flags validated into the libraries'
//! types, how errors are reported and the JSON some commands print. The `peel` binary
//! (`src/main.rs`, with the commands in `cmd/`) and the Python package (`python/`) both
//! go through it, so a bad parameter gets the same message from either.
//!
//! # Map
//!
//! - [`cli`]: the clap definition, [`cli::Cli`] with its [`cli::Command`]s, one `*Args` per
//!   command ([`cli::PointArgs`], [`cli::ConstArgs`], [`cli::TolArgs`] shared by many), and
//!   their validation into what the libraries run ([`cli::SimulateRun`],
//!   [`cli::LyapunovRun`], [`cli::classifier_settings`]).
//! - [`report`]: [`report::UsageError`] (exit code 2) against failures (exit code 1), and
//!   how durations and points are written.
//! - [`json`]: the objects `peel stability --json` and `peel lyapunov --json` print.

pub mod cli;
pub mod json;
pub mod report;
