//! The one renderer: anything drawable ([`Drawing`]) goes to an SVG and a PNG of the same
//! pixel size, with text in DejaVu Sans, embedded from `assets/` (with its licence), so that
//! no system font is needed.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::FigureError;

/// The family every text is drawn in; [`register_font`] binds it to the embedded font.
pub(crate) const FONT: &str = "sans-serif";
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

fn register_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS)
            .map_err(|_| "the embedded DejaVu Sans font could not be loaded".to_string())
    })
    .clone()
}

pub(crate) type DrawResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Something drawn the same way on any plotters backend.
pub(crate) trait Drawing {
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draws onto `root`, of [`Drawing::size`], and presents it.
    fn render<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// Draws `d` to `svg` and to `png`.
pub(crate) fn write_svg_png(d: &impl Drawing, svg: &Path, png: &Path) -> Result<(), FigureError> {
    let failed = |path: &Path, message: String| FigureError::Draw {
        path: path.to_path_buf(),
        message,
    };
    register_font().map_err(|m| failed(svg, m))?;
    let size = d.size();
    d.render(SVGBackend::new(svg, size).into_drawing_area())
        .map_err(|e| failed(svg, e.to_string()))?;
    d.render(BitMapBackend::new(png, size).into_drawing_area())
        .map_err(|e| failed(png, e.to_string()))?;
    Ok(())
}
