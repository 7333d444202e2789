//! A [`Figure`]: a title over rows of panels, each row split evenly, saved to
//! `<stem>.svg` and `<stem>.png`.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::panel::draw_plot;
use crate::render::{write_svg_png, DrawResult, Drawing, FONT};
use crate::{FigureError, Plot};

/// A figure: a title and rows of plots, each row split evenly across its plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    /// Pixels.
    pub width: u32,
    /// Pixels per row.
    pub row_height: u32,
    pub rows: Vec<Vec<Plot>>,
}

/// The files [`Figure::save`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
}

const TITLE_H: u32 = 40;

impl Figure {
    pub fn new(title: impl Into<String>, rows: Vec<Vec<Plot>>) -> Self {
        let cols = rows.iter().map(Vec::len).max().unwrap_or(1).max(1) as u32;
        Self {
            title: title.into(),
            width: (cols * 560).clamp(760, 1200),
            row_height: 380,
            rows,
        }
    }

    /// Draws the figure to `dir/<stem>.svg` and `dir/<stem>.png` (creating `dir`).
    pub fn save(&self, dir: &Path, stem: &str) -> Result<FigureFiles, FigureError> {
        std::fs::create_dir_all(dir).map_err(|e| FigureError::io("create", dir, e))?;
        let files = FigureFiles {
            svg: dir.join(format!("{stem}.svg")),
            png: dir.join(format!("{stem}.png")),
        };
        write_svg_png(self, &files.svg, &files.png)?;
        Ok(files)
    }
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        (
            self.width,
            TITLE_H + self.row_height * self.rows.len().max(1) as u32,
        )
    }

    fn render<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 21))?;
        let n = self.rows.len().max(1);
        let rows = body.split_evenly((n, 1));
        for (row, area) in self.rows.iter().zip(rows.iter()) {
            if row.is_empty() {
                continue;
            }
            let cells = area.split_evenly((1, row.len()));
            for (plot, cell) in row.iter().zip(cells.iter()) {
                draw_plot(cell, plot)?;
            }
        }
        root.present()
    }
}
