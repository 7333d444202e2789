//! The front ends' shared layer: the command line's flags validated into the libraries'
//! types ([`cli`]), how errors are reported ([`report`]) and the JSON some commands print
//! ([`json`]). The `peel` binary
//! (`src/main.rs`, with the commands in `cmd/`) and the Python package (`python/`) both
//! go through it, so a bad parameter gets the same message from either.

pub mod cli;
pub mod json;
pub mod report;
