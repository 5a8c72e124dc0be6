//! A figure drawn once for any plotters backend and written as SVG and PNG
//! at print size: the PNG at [`DPI`] with its resolution recorded (pHYs),
//! the SVG with the same pixel grid as its view box and its width and height
//! in inches, so both print at the same size with the same text sizes.

use super::axes::titled;
use super::fonts;
use super::plots::{finish, DrawResult, PlotError};
use super::style::{Legend, DPI};
use crate::fsutil::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Width of one journal column, in.
pub const COLUMN_IN: f64 = 3.5;
/// Width of a full page (two columns), in.
pub const PAGE_IN: f64 = 7.16;

/// The printed size of a figure, inches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrintSize {
    /// Width, in.
    pub width_in: f64,
    /// Height, in.
    pub height_in: f64,
}

impl PrintSize {
    /// The canvas in pixels at [`DPI`].
    pub fn pixels(&self) -> (u32, u32) {
        let p = |inches: f64| (inches * DPI).round() as u32;
        (p(self.width_in), p(self.height_in))
    }

    /// `width_in` wide: a chart `chart_in` high and `legend` below it.
    pub fn with_legend(width_in: f64, chart_in: f64, legend: &Legend) -> Self {
        let w = (width_in * DPI).round() as u32;
        Self {
            width_in,
            height_in: chart_in + f64::from(legend.height_px(w)) / DPI,
        }
    }
}

/// A chart that can draw itself on any backend.
pub trait Figure {
    /// Draws the figure on the white canvas `root` of [`Figure::print_size`].
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;

    /// The printed size (one column wide unless a figure needs more).
    fn print_size(&self) -> PrintSize {
        PrintSize {
            width_in: COLUMN_IN,
            height_in: 2.7,
        }
    }
}

/// Splits `root` into the chart area and the area of `legend` below it.
pub fn split_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    legend: &Legend,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let (w, h) = root.dim_in_pixel();
    let lh = legend.height_px(w).min(h);
    root.split_vertically(h - lh)
}

/// The areas of a figure with a title and a legend below: the area under
/// the title (wrapped to the width, [`titled`]) and the legend's area.
pub fn titled_over_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    legend: &Legend,
    title: &str,
) -> DrawResult<(DrawingArea<DB, Shift>, DrawingArea<DB, Shift>)>
where
    DB::ErrorType: 'static,
{
    let (top, key) = split_legend(root, legend);
    Ok((titled(&top, title)?, key))
}

/// Writes `figure` to `<stem>.svg` and `<stem>.png` (any extension of
/// `stem` is replaced); returns both paths.
pub fn write_figure(stem: &Path, figure: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
    fonts::register()?;
    let size = figure.print_size();
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    let mut text = String::new();
    finish(&svg, {
        let root = SVGBackend::with_string(&mut text, size.pixels()).into_drawing_area();
        paint(&root, figure)
    })?;
    save(&svg, print_svg(&text, size).as_bytes())?;
    let (w, h) = size.pixels();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    finish(&png, {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        paint(&root, figure)
    })?;
    let bytes = encode_png(&rgb, (w, h)).map_err(|e| PlotError::Draw {
        path: png.display().to_string(),
        reason: e.to_string(),
    })?;
    save(&png, &bytes)?;
    Ok([svg, png])
}

fn save(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    write_atomic(path, bytes).map_err(|e| PlotError::Draw {
        path: path.display().to_string(),
        reason: e.to_string(),
    })
}

/// The SVG of plotters with its width and height in inches (the view box
/// keeps the pixel grid) and its embedded bitmaps typed `image/png`.
fn print_svg(text: &str, size: PrintSize) -> String {
    let (w, h) = size.pixels();
    let pixel = format!("<svg width=\"{w}\" height=\"{h}\"");
    let inches = format!(
        "<svg width=\"{:.3}in\" height=\"{:.3}in\"",
        size.width_in, size.height_in
    );
    text.replacen(&pixel, &inches, 1)
        .replace("href=\"data:png;base64,", "href=\"data:image/png;base64,")
}

/// An 8-bit RGB PNG of `rgb` with the print resolution [`DPI`] in its pHYs chunk.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let per_metre = (DPI / 0.0254).round() as u32;
    enc.set_pixel_dims(Some(png::PixelDimensions {
        xppu: per_metre,
        yppu: per_metre,
        unit: png::Unit::Meter,
    }));
    enc.write_header()?.write_image_data(rgb)?;
    Ok(out)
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

#[cfg(test)]
mod tests {
    use super::*;

    struct Dot;

    impl Figure for Dot {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
        where
            DB::ErrorType: 'static,
        {
            root.draw(&Circle::new((50, 50), 20, RED.filled()))?;
            Ok(())
        }
    }

    #[test]
    fn a_figure_is_written_at_print_size_in_both_formats() {
        let d = tempfile::tempdir().unwrap();
        let [svg, png] = write_figure(&d.path().join("dot.svg"), &Dot).unwrap();
        let svg = std::fs::read_to_string(svg).unwrap();
        assert!(
            svg.starts_with("<svg width=\"3.500in\" height=\"2.700in\" viewBox=\"0 0 1050 810\""),
            "{}",
            &svg[..80]
        );
        let dec = png::Decoder::new(std::fs::File::open(png).unwrap());
        let reader = dec.read_info().unwrap();
        let info = reader.info();
        assert_eq!((info.width, info.height), (1050, 810));
        let dims = info.pixel_dims.unwrap();
        assert_eq!((dims.xppu, dims.unit), (11811, png::Unit::Meter));
    }

    #[test]
    fn a_legend_adds_its_rows_to_the_height() {
        fonts::register().unwrap();
        let mut l = Legend::default();
        let bare = PrintSize::with_legend(COLUMN_IN, 2.0, &l);
        assert!((bare.height_in - 2.0).abs() < 1e-12);
        l.add(super::super::style::Swatch::Bar(BLACK.to_rgba()), "x");
        let one = PrintSize::with_legend(COLUMN_IN, 2.0, &l);
        assert!(one.height_in > 2.1 && one.height_in < 2.3, "{one:?}");
    }
}
