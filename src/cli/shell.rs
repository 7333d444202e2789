//! The flags of `peel schema`, `peel completions` and `peel man`: what the shell and other
//! tools need to know about peel's files and command line.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

/// The files `peel schema` describes.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum SchemaKindArg {
    /// A sweep definition file.
    Sweep,
    /// A classifier settings file.
    Settings,
    /// One line of points.jsonl.
    Point,
    /// summary.json.
    Summary,
}

#[derive(Debug, Args)]
pub struct SchemaArgs {
    /// Which file's schema.
    #[arg(value_enum)]
    pub kind: SchemaKindArg,
}

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to write a completion script for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write peel.1 and a page per command (peel-sweep.1, ...) into DIR instead of printing
    /// peel.1.
    #[arg(long, short = 'o', value_name = "DIR")]
    pub out: Option<PathBuf>,
}
