//! What a diagram is drawn as ([`View`], [`DiagramOptions`]) and the files it goes to.

use std::path::PathBuf;

/// File names of the diagram in a results directory.
pub const SVG_FILE: &str = "phase-diagram.svg";
pub const PNG_FILE: &str = "phase-diagram.png";
pub const HTML_FILE: &str = "phase-diagram.html";

/// How the panels show the classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum View {
    /// Regions for a refined sweep, symbols for a grid.
    #[default]
    Auto,
    /// One symbol per point, as in the paper.
    Symbols,
    /// The cells of the mesh filled by class, boundaries, the points on top.
    Regions,
}

/// How to draw a diagram.
#[derive(Debug, Clone, Copy, Default)]
pub struct DiagramOptions {
    pub view: View,
    /// In the regions view, the points as the paper's symbols (in their class's colour)
    /// rather than dots.
    pub paper_symbols: bool,
}

/// The files written by [`super::draw_dir`] and [`super::draw_sweep`].
#[derive(Debug, Clone)]
pub struct DiagramFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
    /// The interactive page (written by [`super::draw_dir_with`] only).
    pub html: Option<PathBuf>,
    /// Points drawn.
    pub points: usize,
    /// Panels (distinct V).
    pub panels: usize,
    /// The view drawn.
    pub view: View,
}
