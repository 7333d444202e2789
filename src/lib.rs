//! The command line's shared layer: the flags, parsed by clap and handed to the libraries'
//! checks ([`cli`]), and how errors are reported with the flags that settle them
//! ([`report`]). The `peel` binary (`src/main.rs`, with the commands in `cmd/`) is built on
//! it; the Python package (`python/`) calls the libraries' checks directly, so a bad
//! parameter gets the same error from either.
//!
//! # Map
//!
//! - [`cli`]: the clap definition, [`cli::Cli`] with its [`cli::Command`]s, one `*Args` per
//!   command ([`cli::PointArgs`], [`cli::ConstArgs`], [`cli::TolArgs`] shared by many); each
//!   hands its values to the libraries' checks (`peel_sweep::request`).
//! - [`report`]: [`report::UsageError`] (exit code 2) against failures (exit code 1), the
//!   libraries' errors worded with the flags that settle them, and how durations and points
//!   are written.

pub mod cli;
pub mod report;
