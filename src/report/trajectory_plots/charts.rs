//! The parallel-mode torque split, SoC over time and EV-mode energy of traced calibrations.

use super::strategy_color;
use crate::report::figure::Figure;
use crate::report::plots::{
    draw_legend, draw_legend_at, fmt_tick, house_chart, house_mesh, DrawResult, FONT,
};
use crate::trajectory::TrajectoryRow;
use crate::vehicle::Arch;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The parallel-mode torque split of calibrations, one panel each: the
/// engine's and the electric machines' shares of the wheel torque against
/// the torque request T_req, with the 45° line (engine alone).
pub struct TorqueSplit<'a> {
    /// Title.
    pub title: String,
    /// (label, rows) per calibration.
    pub panels: Vec<(String, &'a [TrajectoryRow])>,
}

impl TorqueSplit<'_> {
    fn grid(&self) -> (usize, usize) {
        let cols = self.panels.len().clamp(1, 2);
        (self.panels.len().div_ceil(cols).max(1), cols)
    }

    /// Axis ranges over every panel's parallel-mode stages, with headroom
    /// for the legend.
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
        let (px, py) = (0.04 * (x1 - x0), 0.05 * (y1 - y0));
        (x0 - px, x1 + px, y0 - py, y1 + 7.0 * py)
    }
}

impl Figure for TorqueSplit<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (cols as u32 * 760, rows as u32 * 560 + 50)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = root.titled(&self.title, (FONT, 24))?;
        let (x0, x1, y0, y1) = self.ranges();
        let diagonal = (x0.max(y0), x1.min(y1));
        for (area, (label, rows)) in body.split_evenly(self.grid()).iter().zip(&self.panels) {
            let pts: Vec<&TrajectoryRow> = rows.iter().filter(|r| r.mode == 2).collect();
            let caption = format!("{label}: {} s in parallel mode", pts.len());
            let mut chart = house_chart(area, (caption.as_str(), 20), 75, x0..x1, y0..y1)?;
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
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(diagonal.0, diagonal.0), (diagonal.1, diagonal.1)],
                    8,
                    5,
                    BLACK.stroke_width(1),
                ))?
                .label("45° line: engine alone")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(1))
                });
            chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.3)))?;
            let eng = full_palette::BLUE_700;
            chart
                .draw_series(pts.iter().map(|r| {
                    let p = (r.wheel_torque_nm, r.engine_wheel_torque_nm);
                    Circle::new(p, 4, eng.stroke_width(1))
                }))?
                .label("engine (○)")
                .legend(move |(x, y)| Circle::new((x + 11, y), 5, eng.stroke_width(2)));
            let el = full_palette::RED_600;
            chart
                .draw_series(pts.iter().map(|r| {
                    let t = r.wheel_torque_nm - r.engine_wheel_torque_nm;
                    Cross::new((r.wheel_torque_nm, t), 4, el.stroke_width(1))
                }))?
                .label("motor and generator (×), T_req − engine")
                .legend(move |(x, y)| Cross::new((x + 11, y), 5, el.stroke_width(2)));
            draw_legend_at(&mut chart, 0.85, SeriesLabelPosition::UpperLeft)?;
        }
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
    fn size(&self) -> (u32, u32) {
        (1500, self.panels.len().max(1) as u32 * 340 + 50)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = root.titled(&self.title, (FONT, 24))?;
        let n = self.panels.len().max(1);
        for (panel, (arch, lines)) in body.split_evenly((n, 1)).iter().zip(&self.panels) {
            let (area, key) = panel.split_horizontally(1080);
            let (lo, hi) = soc_range(lines);
            let pad = 0.08 * (hi - lo);
            let t1 = lines.iter().map(|l| l.rows.len()).max().unwrap_or(1) as f64 * self.dt_s;
            let caption = format!("{arch} vehicle");
            let y = lo - pad..hi + pad;
            let mut chart = house_chart(&area, (caption.as_str(), 20), 75, 0.0..t1, y)?;
            house_mesh(
                chart
                    .configure_mesh()
                    .x_desc("time (s)")
                    .y_desc("SoC (–)")
                    .x_label_formatter(&|x| format!("{x:.0}"))
                    .y_label_formatter(&|y| format!("{y:.3}")),
                0.12,
            )
            .draw()?;
            for l in lines {
                let c = strategy_color(l.index);
                let mut pts: Vec<(f64, f64)> =
                    l.rows.iter().map(|r| (r.time_s, r.soc_start)).collect();
                if let Some(r) = l.rows.last() {
                    pts.push((r.time_s + self.dt_s, r.soc_end));
                }
                chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
            }
            let entries: Vec<(RGBColor, &str)> = lines
                .iter()
                .map(|l| (strategy_color(l.index), l.label.as_str()))
                .collect();
            draw_key(&key, &entries)?;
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

/// A legend beside a chart: a line of each colour and its text, from the top.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(RGBColor, &str)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from((FONT, 15)).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (c, text)) in entries.iter().enumerate() {
        let y = 70 + 26 * i as i32;
        area.draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(3)))?;
        area.draw(&Text::new(text.to_string(), (44, y), style.clone()))?;
    }
    Ok(())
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

impl Figure for EvEnergy {
    fn size(&self) -> (u32, u32) {
        (1200, 680)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let n = self.groups.len().max(1);
        let bars = || self.groups.iter().flat_map(|g| g.1.iter());
        let top = bars().map(|b| b.energy_j).fold(0.0, f64::max) * 1e-6;
        let top = if top > 0.0 { top * 1.45 } else { 1.0 };
        let names: Vec<&'static str> = self.groups.iter().map(|g| g.0.name()).collect();
        let x = -0.5..n as f64 - 0.5;
        let mut chart = house_chart(root, (self.title.as_str(), 24), 75, x, 0.0..top)?;
        house_mesh(
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n)
                .x_desc("architecture")
                .y_desc("positive electric energy in EV mode (MJ)")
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
        let mut labelled: Vec<usize> = Vec::new();
        for (g, (_, group)) in self.groups.iter().enumerate() {
            let w = 0.8 / group.len().max(1) as f64;
            for (j, b) in group.iter().enumerate() {
                let x0 = g as f64 - 0.4 + j as f64 * w;
                let mj = b.energy_j * 1e-6;
                let c = strategy_color(b.index);
                let rect = Rectangle::new([(x0 + 0.1 * w, 0.0), (x0 + 0.9 * w, mj)], c.filled());
                let drawn = chart.draw_series([rect])?;
                if !labelled.contains(&b.index) {
                    labelled.push(b.index);
                    drawn.label(b.label.clone()).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 18, y + 6)], c.filled())
                    });
                }
                let at = (x0 + 0.2 * w, mj + top * 0.045);
                chart.draw_series([Text::new(format!("{mj:.2}"), at, (FONT, 14))])?;
            }
        }
        draw_legend(&mut chart, 0.9)?;
        Ok(())
    }
}
