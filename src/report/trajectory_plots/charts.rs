//! The parallel-mode torque split, SoC over time and EV-mode energy of traced calibrations.

use super::strategy_color;
use crate::report::axes::{fmt_tick, house_chart, house_mesh, titled, titled_in};
use crate::report::figure::{titled_over_legend, Figure, PrintSize, COLUMN_IN, PAGE_IN};
use crate::report::plots::DrawResult;
use crate::report::style::{text, Legend, Line, Marker, Shape, Swatch, TEXT_PT};
use crate::trajectory::TrajectoryRow;
use crate::vehicle::Arch;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;

/// The parallel-mode torque split of calibrations, one panel each: the
/// engine's and the electric machines' shares of the wheel torque against
/// the torque request T_req, with the 45° line (engine alone).
pub struct TorqueSplit<'a> {
    /// Title.
    pub title: String,
    /// (label, rows) per calibration.
    pub panels: Vec<(String, &'a [TrajectoryRow])>,
}

fn diagonal_line() -> Line {
    Line::dashed(BLACK, 0.8, (3.0, 2.0))
}

fn engine_marker() -> Marker {
    Marker::hollow(Shape::Circle, 3.2, full_palette::BLUE_700)
}

fn machine_marker() -> Marker {
    Marker::hollow(Shape::Cross, 3.2, full_palette::RED_600)
}

impl TorqueSplit<'_> {
    fn grid(&self) -> (usize, usize) {
        let cols = self.panels.len().clamp(1, 2);
        (self.panels.len().div_ceil(cols).max(1), cols)
    }

    /// Axis ranges over every panel's parallel-mode stages.
    fn ranges(&self) -> (f64, f64, f64, f64) {
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 10.0f64, 0.0f64, 10.0f64);
        for r in self
            .panels
            .iter()
            .flat_map(|p| p.1.iter().filter(|r| r.mode == 2))
        {
            let e = r.wheel_torque_nm - r.engine_wheel_torque_nm;
            x0 = x0.min(r.wheel_torque_nm);
            x1 = x1.max(r.wheel_torque_nm);
            y0 = y0.min(r.engine_wheel_torque_nm).min(e);
            y1 = y1.max(r.engine_wheel_torque_nm).max(e);
        }
        let (px_, py) = (0.04 * (x1 - x0), 0.05 * (y1 - y0));
        (x0 - px_, x1 + px_, y0 - py, y1 + py)
    }

    fn legend() -> Legend {
        let mut l = Legend::default();
        l.add(Swatch::Line(diagonal_line()), "45° line: engine alone");
        l.add(Swatch::Marker(engine_marker()), "engine");
        l.add(
            Swatch::Marker(machine_marker()),
            "motor and generator (T_req − engine)",
        );
        l
    }
}

impl Figure for TorqueSplit<'_> {
    fn print_size(&self) -> PrintSize {
        let (rows, _) = self.grid();
        PrintSize::with_legend(PAGE_IN, 0.3 + 2.6 * rows as f64, &Self::legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = Self::legend();
        let (body, key) = titled_over_legend(root, &legend, &self.title)?;
        let (x0, x1, y0, y1) = self.ranges();
        let diagonal = (x0.max(y0), x1.min(y1));
        for (area, (label, rows)) in body.split_evenly(self.grid()).iter().zip(&self.panels) {
            let pts: Vec<&TrajectoryRow> = rows.iter().filter(|r| r.mode == 2).collect();
            let caption = format!("{label}: {} s parallel", pts.len());
            let area = titled_in(area, &caption, TEXT_PT)?;
            let mut chart = house_chart(&area, 4.6 * TEXT_PT, x0..x1, y0..y1)?;
            house_mesh(
                chart
                    .configure_mesh()
                    .x_desc("torque request at the wheel T_req (Nm)")
                    .y_desc("torque at the wheel (Nm)")
                    .x_label_formatter(&|x| fmt_tick(*x))
                    .y_label_formatter(&|y| fmt_tick(*y)),
                0.12,
            )
            .draw()?;
            let plot = chart.plotting_area();
            Line::solid(BLACK.mix(0.3), 0.5).draw(plot, vec![(x0, 0.0), (x1, 0.0)])?;
            diagonal_line().draw(
                plot,
                vec![(diagonal.0, diagonal.0), (diagonal.1, diagonal.1)],
            )?;
            for r in &pts {
                let t = r.wheel_torque_nm - r.engine_wheel_torque_nm;
                engine_marker().draw(
                    plot,
                    (r.wheel_torque_nm, r.engine_wheel_torque_nm),
                    (0, 0),
                )?;
                machine_marker().draw(plot, (r.wheel_torque_nm, t), (0, 0))?;
            }
        }
        legend.draw(&key)?;
        Ok(())
    }
}

/// One line of a [`SocFigure`].
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Index of the strategy (its colour).
    pub index: usize,
    /// The rows.
    pub rows: &'a [TrajectoryRow],
}

/// The SoC line of strategy `index`: the first ones wider and solid, the
/// later ones thinner and dashed on top, so that strategies with the same
/// trajectory (S★ and S⁻⁻ where NOx★ ≤ NOx₀) stay visible.
fn soc_line(index: usize) -> Line {
    const DASHES: [Option<(f64, f64)>; 4] =
        [None, Some((4.0, 2.0)), Some((1.2, 1.4)), Some((6.0, 1.5))];
    let width = (1.6 - 0.35 * index as f64).max(0.6);
    Line {
        dash_pt: DASHES[index % DASHES.len()],
        ..Line::solid(strategy_color(index), width)
    }
}

/// SoC over time, one panel per architecture, one line per calibration,
/// the legend beside each panel.
pub struct SocFigure<'a> {
    /// Title.
    pub title: String,
    /// Stage length Δt, s.
    pub dt_s: f64,
    /// (architecture, lines) per panel.
    pub panels: Vec<(Arch, Vec<Series<'a>>)>,
}

impl Figure for SocFigure<'_> {
    fn print_size(&self) -> PrintSize {
        PrintSize {
            width_in: PAGE_IN,
            height_in: 0.3 + 1.7 * self.panels.len().max(1) as f64,
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let n = self.panels.len().max(1);
        let (w, _) = body.dim_in_pixel();
        for (panel, (arch, lines)) in body.split_evenly((n, 1)).iter().zip(&self.panels) {
            let (area, key) = panel.split_horizontally(w as i32 * 62 / 100);
            let area = titled(&area, &format!("{arch} vehicle"))?;
            let (lo, hi) = soc_range(lines);
            let pad = 0.08 * (hi - lo);
            let t1 = lines.iter().map(|l| l.rows.len()).max().unwrap_or(1) as f64 * self.dt_s;
            let y = lo - pad..hi + pad;
            let mut chart = house_chart(&area, 5.2 * TEXT_PT, 0.0..t1, y)?;
            house_mesh(
                chart
                    .configure_mesh()
                    .x_desc("time (s)")
                    .y_desc("SoC (–)")
                    .y_labels(4)
                    .x_label_formatter(&|x| format!("{x:.0}"))
                    .y_label_formatter(&|y| format!("{y:.3}")),
                0.12,
            )
            .draw()?;
            let mut legend = Legend::default();
            for l in lines {
                let mut pts: Vec<(f64, f64)> =
                    l.rows.iter().map(|r| (r.time_s, r.soc_start)).collect();
                if let Some(r) = l.rows.last() {
                    pts.push((r.time_s + self.dt_s, r.soc_end));
                }
                soc_line(l.index).draw(chart.plotting_area(), pts)?;
                legend.add(Swatch::Line(soc_line(l.index)), l.label.clone());
            }
            let (_, key) = key.split_vertically(key.dim_in_pixel().1 as i32 / 6);
            legend.draw(&key)?;
        }
        Ok(())
    }
}

/// The SoC range of the lines (a small range around a constant one; (0, 1) without data).
fn soc_range(lines: &[Series]) -> (f64, f64) {
    let socs = lines
        .iter()
        .flat_map(|l| l.rows.iter().map(|r| r.soc_start));
    let (lo, hi) = socs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    match (lo.is_finite(), hi > lo) {
        (true, true) => (lo, hi),
        (true, false) => (lo - 0.01, hi + 0.01),
        (false, _) => (0.0, 1.0),
    }
}

/// One bar of an [`EvEnergy`] figure.
pub struct Bar {
    /// Legend label.
    pub label: String,
    /// Index of the strategy (its colour).
    pub index: usize,
    /// The value, J.
    pub energy_j: f64,
}

/// Bars of the positive electric energy through the motor in EV mode
/// (MJ), grouped by architecture, one bar per calibration.
pub struct EvEnergy {
    /// Title.
    pub title: String,
    /// (architecture, bars) per group.
    pub groups: Vec<(Arch, Vec<Bar>)>,
}

impl EvEnergy {
    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        let mut seen: Vec<usize> = Vec::new();
        for b in self.groups.iter().flat_map(|g| g.1.iter()) {
            if !seen.contains(&b.index) {
                seen.push(b.index);
                l.add(
                    Swatch::Bar(strategy_color(b.index).to_rgba()),
                    b.label.clone(),
                );
            }
        }
        l
    }

    /// One column for up to six bars, the page width beyond.
    fn width_in(&self) -> f64 {
        let bars: usize = self.groups.iter().map(|g| g.1.len()).sum();
        if bars <= 6 {
            COLUMN_IN
        } else {
            PAGE_IN
        }
    }
}

impl Figure for EvEnergy {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(self.width_in(), 2.6, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let n = self.groups.len().max(1);
        let bars = || self.groups.iter().flat_map(|g| g.1.iter());
        let top_mj = bars().map(|b| b.energy_j).fold(0.0, f64::max) * 1e-6;
        let top_mj = if top_mj > 0.0 { top_mj * 1.15 } else { 1.0 };
        let names: Vec<&'static str> = self.groups.iter().map(|g| g.0.name()).collect();
        let x = -0.5..n as f64 - 0.5;
        let mut chart = house_chart(&area, 4.2 * TEXT_PT, x, 0.0..top_mj)?;
        house_mesh(
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n)
                .x_desc("architecture")
                .y_desc("EV-mode electric energy (MJ)")
                .x_label_formatter(&|x| {
                    let i = x.round();
                    let on = (x - i).abs() < 1e-6 && i >= 0.0;
                    let name = on.then(|| names.get(i as usize)).flatten();
                    name.map_or(String::new(), |s| s.to_string())
                })
                .y_label_formatter(&|y| fmt_tick(*y)),
            0.12,
        )
        .draw()?;
        let value = text(TEXT_PT).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Bottom,
        ));
        for (g, (_, group)) in self.groups.iter().enumerate() {
            let w = 0.8 / group.len().max(1) as f64;
            for (j, b) in group.iter().enumerate() {
                let x0 = g as f64 - 0.4 + j as f64 * w;
                let mj = b.energy_j * 1e-6;
                let c = strategy_color(b.index);
                let rect = Rectangle::new([(x0 + 0.08 * w, 0.0), (x0 + 0.92 * w, mj)], c.filled());
                chart.draw_series([rect])?;
                let at = (x0 + 0.5 * w, mj);
                chart.draw_series([Text::new(format!("{mj:.2}"), at, value.clone())])?;
            }
        }
        legend.draw(&key)?;
        Ok(())
    }
}
