//! The command line's shared layer: the flags, parsed by clap and handed to the libraries'
//! checks ([`cli`]), and how errors are reported with the flags that settle them
//! ([`report`]). The `peel` binary (`src/main.rs`, with the commands in `cmd/`) is built on
//! it; the Python package (`python/`) calls the libraries' checks directly, so a bad
//! parameter gets the same error from either.

pub mod cli;
pub mod report;
