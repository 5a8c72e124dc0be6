//! The figures of the analysis, each written as SVG and PNG
//! ([`crate::report::figure::write_figure`]) with the house axes of
//! [`crate::report::axes`] and the legend of [`crate::report::style`]:
//!
//! - the distribution of a KPI per city and architecture (box: quartiles,
//!   line: median, whiskers: p5 and p95, ◆: mean, dots: the missions);
//! - a KPI against a feature, one colour per city (or architecture), with
//!   the least-squares line of each and Pearson's r in the legend;
//! - the cloud of every mission's normalised front with the median front
//!   and its quartile band ([`super::fronts`]).

use super::fronts::MedianFront;
use crate::report::axes::{fmt_tick, front_axes, house_chart, house_mesh, lin_range, log_range};
use crate::report::figure::{titled_over_legend, Figure, PrintSize, COLUMN_IN};
use crate::report::plots::DrawResult;
use crate::report::style::{text, Legend, Line, Marker, Shape, Swatch, TEXT_PT};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

fn mean_marker() -> Marker {
    Marker::filled(Shape::Diamond, 4.5, WHITE)
}

impl KpiBoxes {
    fn legend() -> Legend {
        let mut l = Legend::default();
        let k = BLACK.to_rgba();
        l.add(Swatch::Bar(k.mix(0.18)), "box: p25–p75");
        l.add(Swatch::Line(Line::solid(BLACK, 1.4)), "median");
        l.add(Swatch::Line(Line::solid(BLACK, 0.7)), "whiskers: p5–p95");
        l.add(Swatch::Marker(mean_marker()), "mean");
        let dot = Marker::filled(Shape::Circle, 1.8, BLACK.mix(0.35));
        l.add(
            Swatch::Marker(Marker {
                stroke: dot.fill.unwrap_or(k),
                ..dot
            }),
            "missions",
        );
        l
    }
}

impl Figure for KpiBoxes {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.6, &Self::legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = Self::legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let k = self.groups.len();
        let values = self.groups.iter().flat_map(|g| g.values.iter().copied());
        let (y0, y1) = lin_range(values, &[], 0.06);
        // Room for the counts; at least 2.5 slots wide, so one box is not a slab.
        let y1 = y1 + 0.08 * (y1 - y0);
        let half = (k as f64).max(2.5) / 2.0;
        let centre = (k as f64 - 1.0) / 2.0;
        let x = (centre - half)..(centre + half);
        let mut chart = house_chart(&area, 4.6 * TEXT_PT, x, y0..y1)?;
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
                .disable_x_mesh()
                .x_label_formatter(&name)
                .y_desc(self.y_label.as_str())
                .y_label_formatter(&|y| fmt_tick(*y)),
            0.12,
        )
        // After the house mesh (six labels): one tick per group.
        .x_labels(k.max(1))
        .draw()?;
        let plot = chart.plotting_area();
        let count = text(TEXT_PT).pos(Pos::new(HPos::Center, VPos::Top));
        for (i, g) in self.groups.iter().enumerate() {
            let c = city_color(g.color);
            let xc = i as f64;
            let [p5, p25, p50, p75, p95, mean] = g.stats;
            let w = 0.28;
            let dot = Marker::filled(Shape::Circle, 1.8, c.mix(0.35));
            let dot = Marker {
                stroke: c.mix(0.35),
                ..dot
            };
            for (j, v) in g.values.iter().enumerate() {
                dot.draw(plot, (xc + 0.9 * w * jitter(j), *v), (0, 0))?;
            }
            plot.draw(&Rectangle::new(
                [(xc - w, p25), (xc + w, p75)],
                c.mix(0.18).filled(),
            ))?;
            let edge = Line::solid(c, 0.8);
            edge.draw(
                plot,
                vec![
                    (xc - w, p25),
                    (xc + w, p25),
                    (xc + w, p75),
                    (xc - w, p75),
                    (xc - w, p25),
                ],
            )?;
            Line::solid(c, 1.4).draw(plot, vec![(xc - w, p50), (xc + w, p50)])?;
            let whisker = Line::solid(c, 0.7);
            for (a, b) in [(p75, p95), (p25, p5)] {
                whisker.draw(plot, vec![(xc, a), (xc, b)])?;
                whisker.draw(plot, vec![(xc - w / 2.0, b), (xc + w / 2.0, b)])?;
            }
            mean_marker().draw(plot, (xc, mean), (0, 0))?;
            plot.draw(&Text::new(
                format!("n = {}", g.values.len()),
                (xc, y1),
                count.clone(),
            ))?;
        }
        legend.draw(&key)?;
        Ok(())
    }
}

/// The points of one group in [`KpiVsFeature`] and its least-squares line.
pub struct ScatterGroup {
    /// Group label (a city, an architecture).
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// (feature, KPI %) points.
    pub points: Vec<(f64, f64)>,
    /// Intercept and slope of the line, when fitted.
    pub line: Option<(f64, f64)>,
    /// Pearson r.
    pub r: f64,
}

/// A KPI against one feature: the points of each group and its
/// least-squares line, Pearson's r in the legend; the y axis spans the
/// values only.
pub struct KpiVsFeature {
    /// Title.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The groups.
    pub groups: Vec<ScatterGroup>,
}

fn trend_line(c: RGBColor) -> Line {
    Line::solid(c, 1.4)
}

fn scatter_dot(c: RGBColor) -> Marker {
    Marker {
        stroke: c.mix(0.55),
        ..Marker::filled(Shape::Circle, 2.6, c.mix(0.55))
    }
}

impl KpiVsFeature {
    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        for g in &self.groups {
            let text = format!("{}: r = {:.2} (n = {})", g.label, g.r, g.points.len());
            l.add(
                Swatch::LineMarker(trend_line(g.color), scatter_dot(g.color)),
                text,
            );
        }
        l.add(
            Swatch::Line(trend_line(BLACK)),
            "line: least squares of each group",
        );
        l
    }
}

impl Figure for KpiVsFeature {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.6, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let pts = || self.groups.iter().flat_map(|g| g.points.iter());
        let (x0, x1) = lin_range(pts().map(|p| p.0), &[], 0.04);
        let (y0, y1) = lin_range(pts().map(|p| p.1), &[], 0.08);
        let mut chart = house_chart(&area, 4.6 * TEXT_PT, x0..x1, y0..y1)?;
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
        let plot = chart.plotting_area();
        for g in &self.groups {
            for &p in &g.points {
                scatter_dot(g.color).draw(plot, p, (0, 0))?;
            }
        }
        for g in &self.groups {
            let Some((a, b)) = g.line else { continue };
            let (lo, hi) = g
                .points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| {
                    (m.0.min(p.0), m.1.max(p.0))
                });
            let ends = vec![(lo, a + b * lo), (hi, a + b * hi)];
            Line::solid(WHITE, 2.4).draw(plot, ends.clone())?;
            trend_line(g.color).draw(plot, ends)?;
        }
        legend.draw(&key)?;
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

fn median_line() -> Line {
    Line::solid(BLACK, 1.6)
}

fn target_line() -> Line {
    Line::dashed(BLACK.mix(0.55), 0.8, (2.5, 1.5))
}

impl FrontCloud {
    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        for c in &self.cities {
            let line = Line::solid(city_color(c.color), 0.8);
            l.add(
                Swatch::Line(line),
                format!("{}: {} fronts", c.label, c.fronts.len()),
            );
        }
        l.add(
            Swatch::Bar(BLACK.mix(0.15)),
            "p25–p75 of H2/H2₀ at each NOx",
        );
        l.add(
            Swatch::Line(median_line()),
            "median front (≥ 50 % of fronts reach)",
        );
        l.add(Swatch::Line(target_line()), "NOx = 0.1·NOx₀ (S▲ target)");
        l.add(
            Swatch::Marker(Marker::hollow(Shape::Cross, 6.0, BLACK)),
            "base vehicle (1, 1)",
        );
        l
    }
}

impl Figure for FrontCloud {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.75, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let all = || {
            self.cities
                .iter()
                .flat_map(|c| c.fronts.iter().flatten().copied())
        };
        let x = log_range(all().map(|p| p.0), &[0.1, 1.0], 1.3);
        let (y0, y1) = lin_range(all().map(|p| p.1), &[1.0], 0.04);
        let chart = front_axes(&area, x, (y0, y1))?;
        let plot = chart.plotting_area();
        for CityFronts { color, fronts, .. } in &self.cities {
            let c = city_color(*color);
            let alpha = (10.0 / fronts.len().max(1) as f64).clamp(0.12, 0.5);
            for f in fronts {
                Line::solid(c.mix(alpha), 0.5).draw(plot, f.clone())?;
            }
        }
        let m = &self.median;
        let band: Vec<(f64, f64)> =
            m.x.iter()
                .zip(&m.p25)
                .map(|(x, y)| (*x, *y))
                .chain(m.x.iter().zip(&m.p75).rev().map(|(x, y)| (*x, *y)))
                .collect();
        plot.draw(&Polygon::new(band, BLACK.mix(0.15).filled()))?;
        median_line().draw(
            plot,
            m.x.iter().copied().zip(m.p50.iter().copied()).collect(),
        )?;
        target_line().draw(plot, vec![(0.1, y0), (0.1, y1)])?;
        Marker::hollow(Shape::Cross, 6.0, BLACK).draw(plot, (1.0, 1.0), (0, 0))?;
        legend.draw(&key)?;
        Ok(())
    }
}
