//! Overlaid histograms of a KPI, one per architecture (same bins, bars side
//! by side), with each group's median (solid) and mean (dashed) as vertical
//! lines; the values stand in the legend.

use super::axes::{fmt_tick, house_chart, house_mesh, lin_range};
use super::figure::{titled_over_legend, Figure, PrintSize, COLUMN_IN};
use super::plots::{arch_color, DrawResult, PlotError};
use super::style::{Legend, Line, Swatch, TEXT_PT};
use super::tables::stats::summarize;
use crate::vehicle::Arch;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The histogram figure.
pub struct Histogram {
    title: String,
    x_label: String,
    groups: Vec<(Arch, Vec<f64>)>,
    bins: usize,
}

fn median_line(c: RGBColor) -> Line {
    Line::solid(c, 1.3)
}

fn mean_line(c: RGBColor) -> Line {
    Line::dashed(c, 1.3, (3.0, 1.6))
}

impl Histogram {
    /// The histogram of the finite values of `groups` in `bins` bins (at
    /// least one value).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        groups: &[(Arch, Vec<f64>)],
        bins: usize,
    ) -> Result<Self, PlotError> {
        let title = title.into();
        let groups: Vec<(Arch, Vec<f64>)> = groups
            .iter()
            .map(|(a, v)| (*a, v.iter().copied().filter(|x| x.is_finite()).collect()))
            .filter(|g: &(Arch, Vec<f64>)| !g.1.is_empty())
            .collect();
        if groups.is_empty() {
            return Err(PlotError::Data(format!("{title}: no values to plot")));
        }
        Ok(Self {
            title,
            x_label: x_label.into(),
            groups,
            bins: bins.max(1),
        })
    }

    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        for (arch, v) in &self.groups {
            let s = summarize(v);
            let c = arch_color(*arch);
            l.add(
                Swatch::Bar(c.mix(0.8)),
                format!(
                    "{} (n = {}): median {}, mean {}",
                    arch.name(),
                    s.n,
                    fmt_tick(s.p50),
                    fmt_tick(s.mean)
                ),
            );
        }
        l.add(Swatch::Line(median_line(BLACK)), "median");
        l.add(Swatch::Line(mean_line(BLACK)), "mean");
        l
    }

    /// The lowest value and the bin width.
    fn bins(&self) -> (f64, f64) {
        let (lo, hi) = lin_range(
            self.groups.iter().flat_map(|g| g.1.iter().copied()),
            &[],
            0.02,
        );
        (lo, (hi - lo) / self.bins as f64)
    }

    /// Counts per bin of each group.
    fn counts(&self) -> Vec<Vec<u32>> {
        let (lo, w) = self.bins();
        let bin = |x: f64| (((x - lo) / w).floor() as usize).min(self.bins - 1);
        self.groups
            .iter()
            .map(|(_, v)| {
                let mut c = vec![0; self.bins];
                v.iter().for_each(|&x| c[bin(x)] += 1);
                c
            })
            .collect()
    }
}

impl Figure for Histogram {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.5, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let (lo, w) = self.bins();
        let hi = lo + w * self.bins as f64;
        let counts = self.counts();
        let ymax = f64::from(counts.iter().flatten().copied().max().unwrap_or(1).max(1));
        let y1 = ymax * 1.12;
        let mut chart = house_chart(&area, 4.2 * TEXT_PT, lo..hi, 0.0..y1)?;
        house_mesh(
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc("missions")
                .x_label_formatter(&|x| fmt_tick(*x))
                .y_label_formatter(&|y| fmt_tick(*y)),
            0.12,
        )
        .draw()?;
        let k = self.groups.len().max(1) as f64;
        let slot = w * 0.9 / k;
        for (g, ((arch, _), c)) in self.groups.iter().zip(&counts).enumerate() {
            let col = arch_color(*arch).mix(0.8).filled();
            let x_of = |i: usize| lo + i as f64 * w + 0.05 * w + g as f64 * slot;
            chart.draw_series(c.iter().enumerate().filter(|(_, n)| **n > 0).map(|(i, n)| {
                Rectangle::new([(x_of(i), 0.0), (x_of(i) + slot, f64::from(*n))], col)
            }))?;
        }
        let plot = chart.plotting_area();
        for (arch, v) in &self.groups {
            let s = summarize(v);
            let c = arch_color(*arch);
            // On a white casing, so that the lines stand out on the bars.
            for (x, line) in [(s.p50, median_line(c)), (s.mean, mean_line(c))] {
                let at = vec![(x, 0.0), (x, y1)];
                Line::solid(WHITE, 2.6).draw(plot, at.clone())?;
                line.draw(plot, at)?;
            }
        }
        legend.draw(&key)?;
        Ok(())
    }
}
