//! The SVG file every picture is drawn into.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::PlotError;

/// A picture's drawing area.
pub(crate) type Svg<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// What can go wrong while drawing on an [`Svg`].
pub(crate) type DrawError = DrawingAreaErrorKind<std::io::Error>;

/// Draws a picture of `size` pixels on white with `draw`, then writes it to `path`. The picture
/// is drawn in memory, then written (and checked) as one file: plotters' own file output does
/// not report a failed write.
pub(crate) fn write_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Svg<'_>) -> Result<(), DrawError>,
) -> Result<(), PlotError> {
    let fail = PlotError::draw(path);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        draw(&root).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    khepera_files::write_atomic(path, svg.as_bytes())?;
    Ok(())
}

/// The SVG text `write` draws into a file of a fresh directory.
#[cfg(test)]
pub(crate) fn drawn(write: impl FnOnce(&Path) -> Result<(), PlotError>) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("picture.svg");
    write(&path).unwrap();
    std::fs::read_to_string(&path).unwrap()
}
