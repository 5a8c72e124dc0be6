//! The house style of every figure at print size: text sizes in points,
//! line widths and markers in points, and the legend below a chart, whose
//! swatches are drawn by the same code as the series they stand for (so a
//! dashed line is dashed in the legend too).

use super::plots::DrawResult;
use plotters::coord::CoordTranslate;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Print resolution of the PNG files, dots per inch.
pub const DPI: f64 = 300.0;

/// The family every text is drawn in ([`super::fonts`]).
pub const FONT: &str = "sans-serif";

/// Pixels of `points` pt at [`DPI`].
pub fn px(points: f64) -> i32 {
    (points * DPI / 72.0).round() as i32
}

/// The plotters font size whose em is `points` pt at print size: the SVG
/// backend writes `font-size` = size / 1.24 and the bitmap backend scales
/// the glyphs' ascent − descent (1.164 em for DejaVu Sans) to the size, so
/// the em is `points` pt in SVG and 6.5 % more in PNG.
pub fn font_size(points: f64) -> f64 {
    points * DPI / 72.0 * 1.24
}

/// Tick labels, legend entries and annotations, pt.
pub const TEXT_PT: f64 = 8.0;
/// Axis descriptions, pt.
pub const LABEL_PT: f64 = 8.5;
/// Titles, pt.
pub const TITLE_PT: f64 = 9.0;

/// The house text style of `points` pt.
pub fn text(points: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, font_size(points)))
}

/// A line: colour, width and dashes (pt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Colour.
    pub color: RGBAColor,
    /// Width, pt.
    pub width_pt: f64,
    /// Dash and gap lengths, pt (solid when absent).
    pub dash_pt: Option<(f64, f64)>,
}

impl Line {
    /// A solid line.
    pub fn solid(color: impl Color, width_pt: f64) -> Self {
        Self {
            color: color.to_rgba(),
            width_pt,
            dash_pt: None,
        }
    }

    /// A dashed line.
    pub fn dashed(color: impl Color, width_pt: f64, dash_pt: (f64, f64)) -> Self {
        Self {
            dash_pt: Some(dash_pt),
            ..Self::solid(color, width_pt)
        }
    }

    fn style(&self) -> ShapeStyle {
        self.color.stroke_width(px(self.width_pt).max(1) as u32)
    }

    /// Draws the polyline `points` on `area`.
    pub fn draw<DB: DrawingBackend, CT: CoordTranslate>(
        &self,
        area: &DrawingArea<DB, CT>,
        points: Vec<CT::From>,
    ) -> DrawResult
    where
        CT::From: Clone + 'static,
        DB::ErrorType: 'static,
    {
        match self.dash_pt {
            None => area.draw(&PathElement::new(points, self.style()))?,
            Some((on, off)) => area.draw(&DashedPathElement::new(
                points,
                px(on).max(1),
                px(off).max(1),
                self.style(),
            ))?,
        }
        Ok(())
    }
}

/// The shape of a [`Marker`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// ●
    Circle,
    /// ■
    Square,
    /// ▲
    Triangle,
    /// ◆
    Diamond,
    /// ×
    Cross,
}

/// A marker: shape, size (pt across), fill (hollow: none) and outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Shape.
    pub shape: Shape,
    /// Size across, pt.
    pub size_pt: f64,
    /// Fill; `None` draws a hollow marker (only its outline).
    pub fill: Option<RGBAColor>,
    /// Outline colour.
    pub stroke: RGBAColor,
    /// Outline width, pt.
    pub stroke_pt: f64,
}

impl Marker {
    /// A filled marker with a black outline.
    pub fn filled(shape: Shape, size_pt: f64, fill: impl Color) -> Self {
        Self {
            shape,
            size_pt,
            fill: Some(fill.to_rgba()),
            stroke: BLACK.to_rgba(),
            stroke_pt: 0.5,
        }
    }

    /// A hollow marker (no fill) outlined in `stroke`.
    pub fn hollow(shape: Shape, size_pt: f64, stroke: impl Color) -> Self {
        Self {
            shape,
            size_pt,
            fill: None,
            stroke: stroke.to_rgba(),
            stroke_pt: 0.6,
        }
    }

    /// Half the size, px.
    pub fn radius_px(&self) -> i32 {
        (px(self.size_pt) / 2).max(1)
    }

    /// Draws the marker at `at`, moved by `offset` px.
    pub fn draw<DB: DrawingBackend, CT: CoordTranslate>(
        &self,
        area: &DrawingArea<DB, CT>,
        at: CT::From,
        offset: (i32, i32),
    ) -> DrawResult
    where
        CT::From: Clone + 'static,
        DB::ErrorType: 'static,
    {
        let r = self.radius_px();
        let (dx, dy) = offset;
        let fill = self.fill.map(|c| c.filled());
        let line = self.stroke.stroke_width(px(self.stroke_pt).max(1) as u32);
        let o = || EmptyElement::at(at.clone());
        let poly = |k: &[(i32, i32)]| -> Vec<(i32, i32)> {
            k.iter().map(|(x, y)| (x + dx, y + dy)).collect()
        };
        match self.shape {
            Shape::Circle => {
                if let Some(fill) = fill {
                    area.draw(&(o() + Circle::new((dx, dy), r, fill)))?;
                }
                area.draw(&(o() + Circle::new((dx, dy), r, line)))?;
            }
            Shape::Square => {
                let corners = [(dx - r, dy - r), (dx + r, dy + r)];
                if let Some(fill) = fill {
                    area.draw(&(o() + Rectangle::new(corners, fill)))?;
                }
                area.draw(&(o() + Rectangle::new(corners, line)))?;
            }
            Shape::Triangle | Shape::Diamond => {
                let h = (f64::from(r) * 1.15).round() as i32;
                let pts = match self.shape {
                    Shape::Triangle => poly(&[(0, -h), (h, r), (-h, r)]),
                    _ => poly(&[(0, -h), (h, 0), (0, h), (-h, 0)]),
                };
                let mut ring = pts.clone();
                ring.push(pts[0]);
                if let Some(fill) = fill {
                    area.draw(&(o() + Polygon::new(pts, fill)))?;
                }
                area.draw(&(o() + PathElement::new(ring, line)))?;
            }
            Shape::Cross => {
                let style = self.stroke.stroke_width(px(1.2) as u32);
                let a = PathElement::new(poly(&[(-r, -r), (r, r)]), style);
                let b = PathElement::new(poly(&[(-r, r), (r, -r)]), style);
                area.draw(&(o() + a))?;
                area.draw(&(o() + b))?;
            }
        }
        Ok(())
    }
}

/// What a legend entry shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Swatch {
    /// A line.
    Line(Line),
    /// Lines drawn over each other (a dashed line on a casing).
    Lines(Vec<Line>),
    /// A marker.
    Marker(Marker),
    /// A line with a marker on it.
    LineMarker(Line, Marker),
    /// A filled box (bars, bands).
    Bar(RGBAColor),
}

/// A legend drawn below (or beside) a chart: entries in columns, read row by row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Legend {
    /// (swatch, text) per entry.
    pub entries: Vec<(Swatch, String)>,
}

/// Width of a swatch, pt.
const SWATCH_PT: f64 = 16.0;
/// Gap after a swatch and between columns, pt.
const GAP_PT: f64 = 4.0;
/// Height of a legend row, pt.
const ROW_PT: f64 = TEXT_PT * 1.45;

impl Legend {
    /// Adds an entry.
    pub fn add(&mut self, swatch: Swatch, text: impl Into<String>) {
        self.entries.push((swatch, text.into()));
    }

    /// Width of one entry (swatch, gap, text, gap), px.
    fn entry_px(label: &str) -> i32 {
        let w = text(TEXT_PT)
            .font
            .box_size(label)
            .map_or(label.chars().count() as u32 * 25, |b| b.0);
        px(SWATCH_PT + 2.0 * GAP_PT) + w as i32
    }

    /// Columns and rows of the legend in `width_px`: the most columns (each
    /// as wide as its widest entry, entries read row by row) that fit.
    pub fn grid(&self, width_px: u32) -> (usize, usize) {
        let (lefts, rows) = self.layout(width_px);
        (lefts.len(), rows)
    }

    /// The left edge of each column, px, and the number of rows.
    fn layout(&self, width_px: u32) -> (Vec<i32>, usize) {
        let n = self.entries.len();
        if n == 0 {
            return (vec![px(GAP_PT)], 0);
        }
        let widths: Vec<i32> = self.entries.iter().map(|e| Self::entry_px(&e.1)).collect();
        for cols in (1..=n.min(4)).rev() {
            let col_w: Vec<i32> = (0..cols)
                .map(|c| {
                    widths
                        .iter()
                        .skip(c)
                        .step_by(cols)
                        .copied()
                        .max()
                        .unwrap_or(0)
                })
                .collect();
            let total: i32 = col_w.iter().sum::<i32>() + px(GAP_PT);
            if total <= width_px as i32 || cols == 1 {
                let spare = (width_px as i32 - total).max(0) / cols as i32;
                let lefts = col_w
                    .iter()
                    .scan(px(GAP_PT), |x, w| {
                        let left = *x;
                        *x += w + spare;
                        Some(left)
                    })
                    .collect();
                return (lefts, n.div_ceil(cols));
            }
        }
        (vec![px(GAP_PT)], n)
    }

    /// Height of the legend in `width_px`, px (0 without entries).
    pub fn height_px(&self, width_px: u32) -> u32 {
        let rows = self.grid(width_px).1;
        if rows == 0 {
            return 0;
        }
        (rows as i32 * px(ROW_PT) + px(2.0 * GAP_PT)) as u32
    }

    /// Draws the entries on `area` (the width [`Legend::height_px`] was asked for).
    pub fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = area.dim_in_pixel();
        let (lefts, _) = self.layout(w);
        let cols = lefts.len();
        let style = text(TEXT_PT).pos(Pos::new(HPos::Left, VPos::Center));
        for (i, (swatch, label)) in self.entries.iter().enumerate() {
            let x = lefts[i % cols];
            let y = px(GAP_PT) + (i / cols) as i32 * px(ROW_PT) + px(ROW_PT) / 2;
            draw_swatch(area, swatch, (x, y))?;
            let at = (x + px(SWATCH_PT + GAP_PT), y);
            area.draw(&Text::new(label.clone(), at, style.clone()))?;
        }
        Ok(())
    }
}

/// Draws `swatch` with its left end at `(x, y)`.
fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    swatch: &Swatch,
    (x, y): (i32, i32),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let w = px(SWATCH_PT);
    let mid = (x + w / 2, y);
    match swatch {
        Swatch::Line(l) => l.draw(area, vec![(x, y), (x + w, y)])?,
        Swatch::Lines(ls) => {
            for l in ls {
                l.draw(area, vec![(x, y), (x + w, y)])?;
            }
        }
        Swatch::Marker(m) => m.draw(area, mid, (0, 0))?,
        Swatch::LineMarker(l, m) => {
            l.draw(area, vec![(x, y), (x + w, y)])?;
            m.draw(area, mid, (0, 0))?;
        }
        Swatch::Bar(c) => {
            let h = px(TEXT_PT * 0.4);
            area.draw(&Rectangle::new([(x, y - h), (x + w, y + h)], c.filled()))?;
        }
    }
    Ok(())
}

/// Spreads markers that would overlap: `centres` are their pixel positions;
/// returns a horizontal offset per marker, px, so that the markers of a group
/// closer than `min_px` to each other stand side by side, centred on the
/// group's position, in the order given.
pub fn dodge(centres: &[(i32, i32)], min_px: i32) -> Vec<i32> {
    let n = centres.len();
    let mut group: Vec<usize> = (0..n).collect();
    let find = |g: &Vec<usize>, mut i: usize| {
        while g[i] != i {
            i = g[i];
        }
        i
    };
    for i in 0..n {
        for j in 0..i {
            let (a, b) = (centres[i], centres[j]);
            if (a.0 - b.0).abs() < min_px && (a.1 - b.1).abs() < min_px {
                let (ri, rj) = (find(&group, i), find(&group, j));
                group[ri.max(rj)] = ri.min(rj);
            }
        }
    }
    let roots: Vec<usize> = (0..n).map(|i| find(&group, i)).collect();
    (0..n)
        .map(|i| {
            let members: Vec<usize> = (0..n).filter(|&k| roots[k] == roots[i]).collect();
            let rank = members.iter().position(|&k| k == i).unwrap_or(0) as i32;
            let mean_x = members.iter().map(|&k| centres[k].0).sum::<i32>() / members.len() as i32;
            let first = mean_x - (members.len() as i32 - 1) * min_px / 2;
            first + rank * min_px - centres[i].0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_points_are_33_pixels_at_300_dpi() {
        assert_eq!(px(8.0), 33);
        assert!((font_size(8.0) / 1.24 - 33.33).abs() < 0.01);
    }

    #[test]
    fn dodge_spreads_coincident_markers_and_leaves_lone_ones() {
        let off = dodge(&[(100, 50), (101, 50), (300, 50)], 20);
        assert_eq!(off[2], 0, "a lone marker stays");
        assert_eq!(off[1] + 101 - (off[0] + 100), 20, "side by side");
        assert!(
            (off[0] + 100 + off[1] + 101 - 2 * 100).abs() <= 1,
            "centred"
        );
    }

    #[test]
    fn dodge_joins_chains_of_close_markers() {
        let off = dodge(&[(0, 0), (15, 0), (30, 0)], 20);
        let x: Vec<i32> = off.iter().zip([0, 15, 30]).map(|(o, c)| o + c).collect();
        assert_eq!(x, vec![-5, 15, 35]);
    }

    #[test]
    fn a_legend_takes_as_many_columns_as_fit() {
        super::super::fonts::register().unwrap();
        let mut l = Legend::default();
        for t in ["parallel", "series", "mixed", "base vehicle"] {
            l.add(Swatch::Bar(BLACK.to_rgba()), t);
        }
        let (cols, rows) = l.grid(1050);
        assert!(cols >= 2 && cols * rows >= 4, "{cols} × {rows}");
        assert_eq!(l.grid(200), (1, 4));
        assert!(l.height_px(200) > l.height_px(1050));
    }
}
