//! The flags of `peel report`.

use std::path::PathBuf;

use clap::Args;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Write nothing: print a diff of every block that differs from what its results say,
    /// and exit 1 if any does.
    #[arg(long)]
    pub check: bool,
    /// The directory whose subdirectories the blocks name (`classes:paper-fig5` reads
    /// DIR/paper-fig5).
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub results: PathBuf,
    /// Markdown files with report blocks (default: README.md, BENCHMARKS.md,
    /// results/paper/REPRODUCTION.md and docs/*.md).
    pub files: Vec<PathBuf>,
}
