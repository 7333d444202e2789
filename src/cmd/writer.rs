//! Streaming writers for trajectories: one row per sample, flushed through a buffer, so a
//! long run never holds its trajectory in memory. Rows with a non-finite number are refused.

use std::io::Write;

use anyhow::{bail, Result};

use crate::cli::Format;

pub struct TrajectoryWriter<W: Write> {
    out: W,
    format: Format,
    rows: u64,
}

pub const COLUMNS: [&str; 6] = ["t", "alpha", "omega", "u", "v", "F"];

impl<W: Write> TrajectoryWriter<W> {
    pub fn new(mut out: W, format: Format) -> Result<Self> {
        if format == Format::Csv {
            writeln!(out, "{}", COLUMNS.join(","))?;
        }
        Ok(TrajectoryWriter {
            out,
            format,
            rows: 0,
        })
    }

    pub fn row(&mut self, values: &[f64; 6]) -> Result<()> {
        if let Some(bad) = values.iter().find(|x| !x.is_finite()) {
            bail!(
                "refusing to write a non-finite value ({bad}) at t = {}",
                values[0]
            );
        }
        match self.format {
            Format::Csv => {
                let mut first = true;
                for v in values {
                    if !first {
                        self.out.write_all(b",")?;
                    }
                    first = false;
                    write!(self.out, "{v:e}")?;
                }
                self.out.write_all(b"\n")?;
            }
            Format::Jsonl => {
                self.out.write_all(b"{")?;
                for (i, (k, v)) in COLUMNS.iter().zip(values).enumerate() {
                    if i > 0 {
                        self.out.write_all(b",")?;
                    }
                    write!(self.out, "\"{k}\":{v:e}")?;
                }
                self.out.write_all(b"}\n")?;
            }
        }
        self.rows += 1;
        Ok(())
    }

    pub fn finish(mut self) -> Result<u64> {
        self.out.flush()?;
        Ok(self.rows)
    }
}
