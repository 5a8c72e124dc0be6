//! The trade-off figure: normalised fronts of the architectures (log x),
//! the base vehicle at (1, 1), S★ (●), S⁻⁻ (◆), S▲ (▲), S■ (■), hollow
//! dominated points and the line NOx = 0.1·NOx₀, with the legend below.
//!
//! The H2/H2₀ axis covers where the architectures are compared (the base
//! point, S★, S⁻⁻ and S▲); a far S■ does not squeeze it: the fronts are
//! clipped at the top edge and a marker above it is drawn on the edge with
//! its value.

use super::axes::{front_axes, log_range};
use super::figure::{titled_over_legend, Figure, PrintSize, COLUMN_IN};
use super::plots::{arch_color, arch_line, DrawResult, FrontSeries, PlotError};
use super::style::{dodge, px, text, Legend, Line, Marker, Shape, Swatch, TEXT_PT};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The trade-off figure of one mission.
pub struct Tradeoff {
    title: String,
    series: Vec<FrontSeries>,
}

/// The marked points of a front, in drawing order.
const MARKS: [(Shape, &str); 4] = [
    (Shape::Circle, "S★: least H2"),
    (Shape::Diamond, "S⁻⁻: NOx = NOx₀"),
    (Shape::Triangle, "S▲: NOx = 0.1·NOx₀"),
    (Shape::Square, "S■: least NOx"),
];

fn mark(shape: Shape, fill: RGBColor) -> Marker {
    let size = if shape == Shape::Square { 5.0 } else { 6.0 };
    Marker::filled(shape, size, fill)
}

fn base_marker() -> Marker {
    Marker::hollow(Shape::Cross, 6.0, BLACK)
}

fn target_line() -> Line {
    Line::dashed(BLACK.mix(0.55), 0.8, (2.5, 1.5))
}

impl FrontSeries {
    /// The marked points (S★, S⁻⁻, S▲, S■) with their shapes.
    fn marks(&self) -> Vec<(Shape, (f64, f64))> {
        let pts = [self.star, self.equal_nox, self.triangle, self.square];
        MARKS
            .iter()
            .zip(pts)
            .filter_map(|((shape, _), p)| p.map(|p| (*shape, p)))
            .collect()
    }
}

impl Tradeoff {
    /// The figure of `series` (at least one).
    pub fn new(title: impl Into<String>, series: Vec<FrontSeries>) -> Result<Self, PlotError> {
        let title = title.into();
        if series.is_empty() {
            return Err(PlotError::Data(format!("{title}: no front to plot")));
        }
        Ok(Self { title, series })
    }

    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        for s in &self.series {
            let dot = Marker::filled(Shape::Circle, 2.4, arch_color(s.arch));
            l.add(Swatch::LineMarker(arch_line(s.arch), dot), s.arch.name());
        }
        let (_, y1) = y_window(&self.series, self.points());
        if self
            .series
            .iter()
            .any(|s| s.dominated.iter().any(|p| p.1 <= y1))
        {
            let hollow = Marker::hollow(Shape::Circle, 3.4, BLACK.mix(0.7));
            l.add(Swatch::Marker(hollow), "not Pareto-optimal");
        }
        for (k, (shape, label)) in MARKS.iter().enumerate() {
            let present = self
                .series
                .iter()
                .any(|s| s.marks().iter().any(|m| m.0 == *shape));
            if present {
                let grey = RGBColor(150, 150, 150);
                l.add(Swatch::Marker(mark(*shape, grey)), *label);
            }
            if k == 0 {
                l.add(Swatch::Marker(base_marker()), "base vehicle (1, 1)");
            }
        }
        l.add(Swatch::Line(target_line()), "NOx = 0.1·NOx₀");
        l
    }

    /// All points of the fronts.
    fn points(&self) -> impl Iterator<Item = (f64, f64)> + Clone + '_ {
        self.series.iter().flat_map(|s| {
            s.pareto
                .iter()
                .chain(&s.dominated)
                .copied()
                .chain(s.marks().into_iter().map(|m| m.1))
        })
    }
}

/// The H2/H2₀ range of the chart: the base point (1), S★, S⁻⁻ and S▲ of
/// every front and the points below them, padded by 6 %; the points above
/// are kept too while they lie within one span of that core, else the axis
/// ends half a span above it and they are clipped.
pub(crate) fn y_window(
    series: &[FrontSeries],
    points: impl Iterator<Item = (f64, f64)>,
) -> (f64, f64) {
    let core = series
        .iter()
        .flat_map(|s| [s.star, s.equal_nox, s.triangle])
        .flatten()
        .map(|p| p.1)
        .chain([1.0]);
    let (mut lo, mut top) = (f64::INFINITY, f64::NEG_INFINITY);
    for y in core.filter(|y| y.is_finite()) {
        lo = lo.min(y);
        top = top.max(y);
    }
    let all_hi = points.filter(|p| p.1.is_finite()).fold(top, |m, p| {
        lo = lo.min(p.1);
        m.max(p.1)
    });
    let span = (top - lo).max(0.05);
    let hi = if all_hi <= top + span {
        all_hi
    } else {
        top + 0.5 * span
    };
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Notes the true H2/H2₀ of the markers drawn on the top edge of `plot`
/// beside them on a white box, each value in its marker's colour, left to
/// right as the markers stand (`above`: their x in the pixels of `plot`,
/// colour and value).
fn note_off_scale<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    above: &[(i32, RGBAColor, f64)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut above = above.to_vec();
    above.sort_by_key(|a| a.0);
    let (Some(first), Some(last)) = (above.first(), above.last()) else {
        return Ok(());
    };
    let head = "↑ off scale: ".to_string();
    let mut pieces: Vec<(String, RGBAColor)> = vec![(head, BLACK.to_rgba())];
    for (i, a) in above.iter().enumerate() {
        let sep = if i + 1 < above.len() { ", " } else { "" };
        pieces.push((format!("{:.2}", a.2), a.1));
        pieces.push((sep.to_string(), BLACK.to_rgba()));
    }
    let style = text(TEXT_PT).pos(Pos::new(HPos::Left, VPos::Top));
    let width = |s: &str| style.font.box_size(s).map_or(0, |b| b.0 as i32);
    let tw: i32 = pieces.iter().map(|p| width(&p.0)).sum();
    let th = style.font.box_size("0").map_or(px(TEXT_PT), |b| b.1 as i32);
    let (w, _) = plot.dim_in_pixel();
    let r = px(4.0);
    let mut x = if last.0 + r + tw < w as i32 {
        last.0 + r
    } else {
        (first.0 - r - tw).max(0)
    };
    let (y, pad) = (px(1.5), px(1.0));
    let boxed = [(x - pad, y - pad), (x + tw + pad, y + th + pad)];
    plot.draw(&Rectangle::new(boxed, WHITE.mix(0.85).filled()))?;
    for (s, c) in pieces {
        let w = width(&s);
        plot.draw(&Text::new(s, (x, y), style.color(&c)))?;
        x += w;
    }
    Ok(())
}

/// `line` cut where it rises above `top` (interpolated in log x), as the
/// pieces that stay at or below it.
pub(crate) fn clip_below(line: &[(f64, f64)], top: f64) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let cross = |a: (f64, f64), b: (f64, f64)| {
        let t = (top - a.1) / (b.1 - a.1);
        ((a.0.ln() + t * (b.0.ln() - a.0.ln())).exp(), top)
    };
    for (i, &p) in line.iter().enumerate() {
        let prev = i.checked_sub(1).map(|j| line[j]);
        match (prev, p.1 <= top) {
            (Some(a), true) if a.1 > top => cur.push(cross(a, p)),
            (Some(a), false) if a.1 <= top => {
                cur.push(cross(a, p));
                pieces.push(std::mem::take(&mut cur));
            }
            _ => {}
        }
        if p.1 <= top {
            cur.push(p);
        }
    }
    if !cur.is_empty() {
        pieces.push(cur);
    }
    pieces
}

impl Figure for Tradeoff {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.75, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let x = log_range(self.points().map(|p| p.0), &[0.1, 1.0], 1.3);
        let (y0, y1) = y_window(&self.series, self.points());
        let chart = front_axes(&area, x, (y0, y1))?;
        let plot = chart.plotting_area();
        target_line().draw(plot, vec![(0.1, y0), (0.1, y1)])?;
        for s in &self.series {
            let c = arch_color(s.arch);
            for piece in clip_below(&s.pareto, y1) {
                arch_line(s.arch).draw(plot, piece)?;
            }
            let dot = Marker::filled(Shape::Circle, 2.4, c);
            let dot = Marker {
                stroke: c.to_rgba(),
                ..dot
            };
            for &p in s.pareto.iter().filter(|p| p.1 <= y1) {
                dot.draw(plot, p, (0, 0))?;
            }
            let hollow = Marker::hollow(Shape::Circle, 3.4, c);
            for &p in s.dominated.iter().filter(|p| p.1 <= y1) {
                hollow.draw(plot, p, (0, 0))?;
            }
        }
        // The marked points side by side where they would hide each other.
        let mut marks: Vec<(Marker, (f64, f64), f64)> = vec![(base_marker(), (1.0, 1.0), 1.0)];
        for s in &self.series {
            for (shape, p) in s.marks() {
                marks.push((mark(shape, arch_color(s.arch)), (p.0, p.1.min(y1)), p.1));
            }
        }
        let centres: Vec<(i32, i32)> = marks.iter().map(|m| chart.backend_coord(&m.1)).collect();
        let offsets = dodge(&centres, px(6.5));
        for ((m, at, y), dx) in marks.iter().zip(&offsets) {
            // A marker above the axis sits just inside its top edge.
            let dy = if *y > y1 { m.radius_px() + px(0.5) } else { 0 };
            m.draw(plot, *at, (*dx, dy))?;
        }
        let x0 = plot.get_pixel_range().0.start;
        let above: Vec<(i32, RGBAColor, f64)> = marks
            .iter()
            .zip(centres.iter().zip(&offsets))
            .filter(|(m, _)| m.2 > y1)
            .map(|(m, (c, dx))| (c.0 + dx - x0, m.0.fill.unwrap_or(BLACK.to_rgba()), m.2))
            .collect();
        note_off_scale(&plot.strip_coord_spec(), &above)?;
        legend.draw(&key)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Arch;

    fn series(pareto: Vec<(f64, f64)>) -> FrontSeries {
        FrontSeries {
            arch: Arch::Mixed,
            star: pareto.last().copied(),
            square: pareto.first().copied(),
            equal_nox: super::super::plots::equal_nox_point(&pareto),
            triangle: None,
            dominated: Vec::new(),
            pareto,
        }
    }

    #[test]
    fn a_far_least_nox_point_does_not_squeeze_the_axis() {
        // The highway front: S■ at 1.47, S★ at 1.00, S⁻⁻ at 1.09.
        let s = series(vec![
            (0.28, 1.47),
            (0.30, 1.45),
            (0.99, 1.094),
            (1.01, 1.09),
            (2.58, 1.004),
        ]);
        let (y0, y1) = y_window(std::slice::from_ref(&s), s.pareto.iter().copied());
        assert!(y0 < 1.0 && y0 > 0.98, "{y0}");
        assert!(y1 < 1.2, "clipped well below S■: {y1}");
        assert!(y1 > 1.094, "S⁻⁻ stays in: {y1}");
    }

    #[test]
    fn a_near_least_nox_point_stays_in_range() {
        let s = series(vec![(0.01, 0.9), (0.1, 0.6), (1.0, 0.56), (3.0, 0.55)]);
        let (_, y1) = y_window(std::slice::from_ref(&s), s.pareto.iter().copied());
        assert!(y1 > 1.0, "{y1}");
    }

    #[test]
    fn clipping_cuts_a_front_where_it_leaves_the_axis() {
        let pieces = clip_below(&[(0.1, 2.0), (1.0, 1.0), (10.0, 0.5)], 1.5);
        assert_eq!(pieces.len(), 1);
        let first = pieces[0][0];
        assert!((first.1 - 1.5).abs() < 1e-12);
        // Halfway in y between x = 0.1 and 1 is x = √0.1 on a log axis.
        assert!((first.0 - 0.1f64.sqrt()).abs() < 1e-12, "{first:?}");
        assert_eq!(pieces[0].len(), 3);
        let two = clip_below(&[(1.0, 1.0), (2.0, 3.0), (4.0, 1.0)], 2.0);
        assert_eq!(two.len(), 2, "{two:?}");
    }
}
