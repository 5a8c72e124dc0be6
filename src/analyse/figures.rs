//! The figures of the analysis, each written as SVG and PNG
//! ([`write_svg_and_png`]) with the house chart of [`crate::report::plots`]:
//!
//! - the distribution of a KPI per city and architecture (box: quartiles,
//!   line: median, whiskers: p5 and p95, ◆: mean, dots: the missions);
//! - a KPI against a feature, one colour per city, with the least-squares
//!   line of each city and Pearson's r in the legend;
//! - the cloud of every mission's normalised front with the median front
//!   and its quartile band ([`super::fronts`]).

use super::fronts::MedianFront;
use crate::report::figure::Figure;
use crate::report::plots::{
    draw_legend, fmt_tick, front_axes, house_chart, house_mesh, lin_range, DrawResult,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;

/// Colour of the i-th city.
pub fn city_color(i: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        full_palette::BLUE_700,
        full_palette::ORANGE_800,
        full_palette::GREEN_700,
        full_palette::PURPLE_500,
        full_palette::BROWN_500,
        full_palette::CYAN_800,
    ];
    P[i % P.len()]
}

/// One box of [`KpiBoxes`]: a city (and architecture) and its values in percent.
pub struct BoxGroup {
    /// Axis label.
    pub label: String,
    /// Colour index (the city's).
    pub color: usize,
    /// Values, %.
    pub values: Vec<f64>,
    /// p5, p25, p50, p75, p95 and the mean, %.
    pub stats: [f64; 6],
}

/// The distribution of one KPI per city and architecture.
pub struct KpiBoxes {
    /// Title.
    pub title: String,
    /// y axis label.
    pub y_label: String,
    /// Boxes, left to right.
    pub groups: Vec<BoxGroup>,
}

/// A deterministic spread in [−½, ½) for the i-th point (golden-ratio sequence).
fn jitter(i: usize) -> f64 {
    (i as f64 * 0.618_033_988_749_895).fract() - 0.5
}

impl Figure for KpiBoxes {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let k = self.groups.len();
        let values = self.groups.iter().flat_map(|g| g.values.iter().copied());
        let (y0, y1) = lin_range(values, &[], 0.06);
        // Headroom for the legend; at least 2.5 slots wide, so one box is not a slab.
        let y1 = y1 + 0.18 * (y1 - y0);
        let half = (k as f64).max(2.5) / 2.0;
        let centre = (k as f64 - 1.0) / 2.0;
        let x = (centre - half)..(centre + half);
        let mut chart = house_chart(root, (&self.title, 24), 75, x, y0..y1)?;
        let labels: Vec<String> = self.groups.iter().map(|g| g.label.clone()).collect();
        let name = move |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        };
        house_mesh(
            chart
                .configure_mesh()
                .x_labels(k.max(1))
                .disable_x_mesh()
                .x_label_formatter(&name)
                .y_desc(self.y_label.as_str())
                .y_label_formatter(&|y| fmt_tick(*y)),
            0.12,
        )
        .draw()?;
        for (i, g) in self.groups.iter().enumerate() {
            let c = city_color(g.color);
            let xc = i as f64;
            let [p5, p25, p50, p75, p95, mean] = g.stats;
            let w = 0.28;
            chart.draw_series(g.values.iter().enumerate().map(|(j, v)| {
                Circle::new((xc + 0.9 * w * jitter(j), *v), 2, c.mix(0.35).filled())
            }))?;
            chart.draw_series([
                Rectangle::new([(xc - w, p25), (xc + w, p75)], c.mix(0.18).filled()),
                Rectangle::new([(xc - w, p25), (xc + w, p75)], c.stroke_width(2)),
            ])?;
            let seg = |a: (f64, f64), b: (f64, f64), width| {
                PathElement::new(vec![a, b], c.stroke_width(width))
            };
            chart.draw_series([
                seg((xc - w, p50), (xc + w, p50), 3),
                seg((xc, p75), (xc, p95), 2),
                seg((xc, p25), (xc, p5), 2),
                seg((xc - w / 2.0, p95), (xc + w / 2.0, p95), 2),
                seg((xc - w / 2.0, p5), (xc + w / 2.0, p5), 2),
            ])?;
            chart.draw_series([EmptyElement::at((xc, mean))
                + Polygon::new(vec![(0, -7), (7, 0), (0, 7), (-7, 0)], WHITE.filled())
                + PathElement::new(
                    vec![(0, -7), (7, 0), (0, 7), (-7, 0), (0, -7)],
                    BLACK.stroke_width(2),
                )])?;
        }
        let k = BLACK;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("box: p25–p75, line: median, whiskers: p5–p95")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], k.stroke_width(2)));
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("mean; dots: missions")
            .legend(move |(x, y)| {
                PathElement::new(
                    vec![
                        (x + 9, y - 6),
                        (x + 15, y),
                        (x + 9, y + 6),
                        (x + 3, y),
                        (x + 9, y - 6),
                    ],
                    k.stroke_width(2),
                )
            });
        draw_legend(&mut chart, 0.85)?;
        Ok(())
    }
}

/// The points of one city in [`KpiVsFeature`] and its least-squares line.
pub struct ScatterGroup {
    /// City label.
    pub label: String,
    /// Colour index.
    pub color: usize,
    /// (feature, KPI %) points.
    pub points: Vec<(f64, f64)>,
    /// Intercept and slope of the line, when fitted.
    pub line: Option<(f64, f64)>,
    /// Pearson r.
    pub r: f64,
}

/// A KPI against one feature.
pub struct KpiVsFeature {
    /// Title.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// One group per city.
    pub groups: Vec<ScatterGroup>,
}

impl Figure for KpiVsFeature {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let pts = || self.groups.iter().flat_map(|g| g.points.iter());
        let (x0, x1) = lin_range(pts().map(|p| p.0), &[], 0.04);
        let (y0, y1) = lin_range(pts().map(|p| p.1), &[], 0.08);
        // Headroom for the legend: one entry per city and the line's.
        let y1 = y1 + 0.08 * (y1 - y0) * (self.groups.len() + 1) as f64;
        let mut chart = house_chart(root, (&self.title, 24), 75, x0..x1, y0..y1)?;
        house_mesh(
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .x_label_formatter(&|x| fmt_tick(*x))
                .y_label_formatter(&|y| fmt_tick(*y)),
            0.12,
        )
        .draw()?;
        for g in &self.groups {
            let c = city_color(g.color);
            chart
                .draw_series(
                    g.points
                        .iter()
                        .map(|&p| Circle::new(p, 4, c.mix(0.55).filled())),
                )?
                .label(format!(
                    "{}: r = {:.2} (n = {})",
                    g.label,
                    g.r,
                    g.points.len()
                ))
                .legend(move |(x, y)| Circle::new((x + 9, y), 5, c.filled()));
            if let Some((a, b)) = g.line {
                let (lo, hi) = g
                    .points
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
                        (m.0.min(p.0), m.1.max(p.0))
                    });
                chart.draw_series(LineSeries::new(
                    [(lo, a + b * lo), (hi, a + b * hi)],
                    c.stroke_width(3),
                ))?;
            }
        }
        let k = BLACK;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("line: least squares of each city")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], k.stroke_width(3)));
        draw_legend(&mut chart, 0.85)?;
        Ok(())
    }
}

/// The normalised fronts of one city in [`FrontCloud`].
pub struct CityFronts {
    /// City label.
    pub label: String,
    /// Colour index.
    pub color: usize,
    /// Each front's Pareto points (x = NOx/NOx₀, y = H2/H2₀) by increasing x.
    pub fronts: Vec<Vec<(f64, f64)>>,
}

/// Every mission's normalised front, one colour per city, and the median front.
pub struct FrontCloud {
    /// Title.
    pub title: String,
    /// The fronts of each city.
    pub cities: Vec<CityFronts>,
    /// The pooled median front.
    pub median: MedianFront,
}

impl Figure for FrontCloud {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let all = self
            .cities
            .iter()
            .flat_map(|c| c.fronts.iter().flatten().copied());
        let (mut chart, (y0, y1)) = front_axes(root, (&self.title, 22), all, 0.04)?;
        for CityFronts {
            label,
            color,
            fronts,
        } in &self.cities
        {
            let c = city_color(*color);
            let alpha = (10.0 / fronts.len().max(1) as f64).clamp(0.12, 0.5);
            for (i, f) in fronts.iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(f.iter().copied(), c.mix(alpha)))?;
                if i == 0 {
                    s.label(format!("{label}: {} fronts", fronts.len()))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(2))
                        });
                }
            }
        }
        let m = &self.median;
        let band: Vec<(f64, f64)> =
            m.x.iter()
                .zip(&m.p25)
                .map(|(x, y)| (*x, *y))
                .chain(m.x.iter().zip(&m.p75).rev().map(|(x, y)| (*x, *y)))
                .collect();
        let k = BLACK;
        chart
            .draw_series([Polygon::new(band, k.mix(0.15).filled())])?
            .label("quartiles p25–p75 of H2/H2₀ at each NOx")
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 22, y + 5)], k.mix(0.15).filled())
            });
        chart
            .draw_series(LineSeries::new(
                m.x.iter().copied().zip(m.p50.iter().copied()),
                k.stroke_width(3),
            ))?
            .label("median front (where ≥ 50 % of fronts reach)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], k.stroke_width(3)));
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.1, y0), (0.1, y1)],
                6,
                4,
                k.mix(0.5).stroke_width(1),
            ))?
            .label("NOx = 0.1·NOx₀ (S▲ target)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], k.mix(0.5)));
        chart
            .draw_series([Cross::new((1.0, 1.0), 9, k.stroke_width(3))])?
            .label("base vehicle (1, 1)")
            .legend(move |(x, y)| Cross::new((x + 11, y), 6, k.stroke_width(3)));
        draw_legend(&mut chart, 0.9)?;
        Ok(())
    }
}
