//! A figure drawn once for any plotters backend and written as SVG and PNG.

use super::fonts;
use super::plots::{finish, DrawResult, PlotError, SIZE};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A chart that can draw itself on any backend.
pub trait Figure {
    /// Draws the figure on the white canvas `root` of [`Figure::size`].
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;

    /// The canvas in pixels (the house size unless a figure needs more).
    fn size(&self) -> (u32, u32) {
        SIZE
    }
}

/// Writes `figure` to `<stem>.svg` and `<stem>.png`; returns both paths.
pub fn write_svg_and_png(stem: &Path, figure: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
    fonts::register()?;
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    finish(&svg, {
        let root = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        paint(&root, figure)
    })?;
    finish(&png, {
        let root = BitMapBackend::new(&png, figure.size()).into_drawing_area();
        paint(&root, figure)
    })?;
    Ok([svg, png])
}

fn paint<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &impl Figure) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    figure.draw(root)?;
    root.present()?;
    Ok(())
}
