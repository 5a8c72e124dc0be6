//! Figures of traced calibrations (SVG, each with a PNG copy): engine
//! operating points on the efficiency and NOx maps (dot area ∝ time at the
//! point, colour by how the engine is used, as in the paper's highway
//! figure), the parallel-mode torque split against the torque request (the
//! paper's mountain figure), SoC over time, and the EV-mode energy per strategy.

use super::engine_map::{MapGrid, MapKind, MapStyle};
use super::plots::{
    canvas_of, draw_legend, draw_legend_at, finish, fmt_tick, house_chart, house_mesh, DrawResult,
    PlotError, FONT,
};
use super::png::{png_path, svg_to_png};
use crate::components::Engine;
use crate::trajectory::files::TrajectoryFolder;
use crate::trajectory::{ev_energy_j, EngineUse, TrajectoryInfo, TrajectoryRow};
use crate::vehicle::Arch;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The maps under operating points: pale, with room for a seven-line legend.
const FADED: MapStyle = MapStyle {
    headroom: 1.62,
    strength: 0.55,
    overlap: 0.3,
};

/// Colour of the i-th strategy of a mission (the same in every figure).
fn strategy_color(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(27, 120, 55),
        RGBColor(217, 95, 2),
        RGBColor(117, 112, 179),
        RGBColor(231, 41, 138),
        RGBColor(31, 119, 180),
        RGBColor(166, 118, 29),
    ];
    C[i % C.len()]
}

/// Colour and legend text of an engine use (the paper: red series, blue
/// engine alone, green electric boost).
fn use_style(u: EngineUse) -> (RGBColor, &'static str) {
    match u {
        EngineUse::Series => (full_palette::RED_600, "series mode"),
        EngineUse::ParallelAlone => (full_palette::BLUE_600, "parallel, engine alone"),
        EngineUse::ParallelBoost => (full_palette::GREEN_600, "parallel, motor boosting"),
        EngineUse::ParallelCharging => (full_palette::ORANGE_600, "parallel, load-point shifting"),
    }
}

/// Engine-on stages binned on a 60 × 60 grid of the map per engine use:
/// (use, mean ω_e, mean T_e, stages), largest bins first.
fn binned(rows: &[TrajectoryRow], grid: &MapGrid) -> Vec<(EngineUse, f64, f64, usize)> {
    let (bw, bt) = ((grid.w1 - grid.w0) / 60.0, grid.t1 / 60.0);
    let mut bins: BTreeMap<(EngineUse, i64, i64), (f64, f64, usize)> = BTreeMap::new();
    for r in rows {
        let Some(u) = r.engine_use() else { continue };
        let (w, t) = (r.engine_speed_radps, r.engine_torque_nm);
        let key = (u, (w / bw).floor() as i64, (t / bt).floor() as i64);
        let b = bins.entry(key).or_insert((0.0, 0.0, 0));
        *b = (b.0 + w, b.1 + t, b.2 + 1);
    }
    let mut out: Vec<_> = bins
        .into_iter()
        .map(|((u, _, _), (w, t, n))| (u, w / n as f64, t / n as f64, n))
        .collect();
    out.sort_by_key(|b| std::cmp::Reverse(b.3));
    out
}

/// Dot radius for `n` of `max` stages: area ∝ n.
fn radius(n: usize, max: usize) -> i32 {
    (2.5 + 11.0 * (n as f64 / max.max(1) as f64).sqrt()).round() as i32
}

/// Engine operating points of one calibration on the efficiency map (left)
/// and the NOx map (right).
pub fn engine_points_figure(
    path: &Path,
    engine: &Engine,
    title: &str,
    rows: &[TrajectoryRow],
) -> Result<(), PlotError> {
    finish(path, draw_engine_points(path, engine, title, rows))
}

fn draw_engine_points(
    path: &Path,
    engine: &Engine,
    title: &str,
    rows: &[TrajectoryRow],
) -> DrawResult {
    let root = canvas_of(path, (1720, 700))?;
    let body = root.titled(title, (FONT, 24))?;
    let (left, right) = body.split_horizontally(860);
    for (area, kind) in [(left, MapKind::Efficiency), (right, MapKind::Nox)] {
        let grid = MapGrid::new(engine, kind, FADED);
        let (main, bar) = area.split_horizontally(860 - 130);
        let caption = match kind {
            MapKind::Efficiency => "on the efficiency map",
            MapKind::Nox => "on the NOx map",
        };
        let mut chart = house_chart(&main, (caption, 20), 70, grid.w0..grid.w1, 0.0..grid.t1)?;
        house_mesh(
            chart
                .configure_mesh()
                .x_desc("engine speed ω_e (rad/s)")
                .y_desc("engine torque T_e (Nm)")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.0}")),
            0.0,
        )
        .draw()?;
        grid.draw(&mut chart, engine)?;
        draw_bins(&mut chart, &binned(rows, &grid))?;
        draw_legend(&mut chart, 0.85)?;
        grid.draw_colour_bar(&bar)?;
    }
    root.present()?;
    Ok(())
}

/// The bins of [`binned`] as dots (area ∝ stages), with a legend entry per
/// engine use (its seconds) and one for the dot size.
fn draw_bins(
    chart: &mut super::plots::HouseChart<'_, '_, std::ops::Range<f64>, std::ops::Range<f64>>,
    bins: &[(EngineUse, f64, f64, usize)],
) -> DrawResult {
    let max = bins.first().map_or(1, |b| b.3);
    for &(u, w, t, n) in bins {
        let (c, _) = use_style(u);
        let r = radius(n, max);
        chart.draw_series([
            Circle::new((w, t), r, c.mix(0.8).filled()),
            Circle::new((w, t), r, BLACK.stroke_width(1)),
        ])?;
    }
    let mut uses: Vec<EngineUse> = bins.iter().map(|b| b.0).collect();
    uses.sort();
    uses.dedup();
    for u in uses {
        let (c, text) = use_style(u);
        let secs: usize = bins.iter().filter(|b| b.0 == u).map(|b| b.3).sum();
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(format!("{text} ({secs} s)"))
            .legend(move |(x, y)| Circle::new((x + 11, y), 6, c.filled()));
    }
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label(format!("dot area ∝ time at the point (largest {max} s)"))
        .legend(|(x, y)| Circle::new((x + 11, y), 6, BLACK.stroke_width(1)));
    Ok(())
}

/// The parallel-mode torque split of calibrations, one panel each: the
/// engine's and the electric machines' shares of the wheel torque against
/// the torque request T_req, with the 45° line (engine alone).
pub fn torque_split_figure(
    path: &Path,
    title: &str,
    panels: &[(String, &[TrajectoryRow])],
) -> Result<(), PlotError> {
    if panels.is_empty() {
        return Err(PlotError::Data(format!(
            "{}: no calibration",
            path.display()
        )));
    }
    finish(path, draw_torque_split(path, title, panels))
}

fn draw_torque_split(
    path: &Path,
    title: &str,
    panels: &[(String, &[TrajectoryRow])],
) -> DrawResult {
    let cols = panels.len().min(2);
    let nrows = panels.len().div_ceil(cols);
    let root = canvas_of(path, (cols as u32 * 760, nrows as u32 * 560 + 50))?;
    let body = root.titled(title, (FONT, 24))?;
    let parallel = |r: &&TrajectoryRow| r.mode == 2;
    let all = panels.iter().flat_map(|p| p.1.iter().filter(parallel));
    let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 10.0f64, 0.0f64, 10.0f64);
    for r in all {
        let e = r.wheel_torque_nm - r.engine_wheel_torque_nm;
        x0 = x0.min(r.wheel_torque_nm);
        x1 = x1.max(r.wheel_torque_nm);
        y0 = y0.min(r.engine_wheel_torque_nm).min(e);
        y1 = y1.max(r.engine_wheel_torque_nm).max(e);
    }
    let (px, py) = (0.04 * (x1 - x0), 0.05 * (y1 - y0));
    let (x0, x1, y0, y1) = (x0 - px, x1 + px, y0 - py, y1 + 7.0 * py);
    let diagonal = (x0.max(y0), x1.min(y1));
    for (area, (label, rows)) in body.split_evenly((nrows, cols)).iter().zip(panels) {
        let pts: Vec<&TrajectoryRow> = rows.iter().filter(parallel).collect();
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
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(1)));
        chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.3)))?;
        let eng = full_palette::BLUE_700;
        chart
            .draw_series(pts.iter().map(|r| {
                Circle::new(
                    (r.wheel_torque_nm, r.engine_wheel_torque_nm),
                    4,
                    eng.stroke_width(1),
                )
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
    root.present()?;
    Ok(())
}

/// One line of [`soc_figure`] or one bar of [`ev_energy_figure`].
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Index of the strategy (its colour).
    pub index: usize,
    /// The rows.
    pub rows: &'a [TrajectoryRow],
}

/// SoC over time, one panel per architecture, one line per calibration.
pub fn soc_figure(
    path: &Path,
    title: &str,
    dt_s: f64,
    panels: &[(Arch, Vec<Series>)],
) -> Result<(), PlotError> {
    if panels.is_empty() {
        return Err(PlotError::Data(format!(
            "{}: no trajectory",
            path.display()
        )));
    }
    finish(path, draw_soc(path, title, dt_s, panels))
}

fn draw_soc(path: &Path, title: &str, dt_s: f64, panels: &[(Arch, Vec<Series>)]) -> DrawResult {
    let root = canvas_of(path, (1500, panels.len() as u32 * 340 + 50))?;
    let body = root.titled(title, (FONT, 24))?;
    for (panel, (arch, lines)) in body.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let (area, key) = panel.split_horizontally(1080);
        let socs = lines
            .iter()
            .flat_map(|l| l.rows.iter().map(|r| r.soc_start));
        let (lo, hi) = socs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (lo, hi) = match (lo.is_finite(), hi > lo) {
            (true, true) => (lo, hi),
            (true, false) => (lo - 0.01, hi + 0.01),
            (false, _) => (0.0, 1.0),
        };
        let pad = 0.08 * (hi - lo);
        let t1 = lines.iter().map(|l| l.rows.len()).max().unwrap_or(1) as f64 * dt_s;
        let caption = format!("{arch} vehicle");
        let mut chart = house_chart(
            &area,
            (caption.as_str(), 20),
            75,
            0.0..t1,
            lo - pad..hi + pad,
        )?;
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
            let mut pts: Vec<(f64, f64)> = l.rows.iter().map(|r| (r.time_s, r.soc_start)).collect();
            if let Some(r) = l.rows.last() {
                pts.push((r.time_s + dt_s, r.soc_end));
            }
            chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
        }
        let entries: Vec<(RGBColor, &str)> = lines
            .iter()
            .map(|l| (strategy_color(l.index), l.label.as_str()))
            .collect();
        draw_key(&key, &entries)?;
    }
    root.present()?;
    Ok(())
}

/// One bar of [`ev_energy_figure`].
pub struct Bar {
    /// Legend label.
    pub label: String,
    /// Index of the strategy (its colour).
    pub index: usize,
    /// The value, J.
    pub energy_j: f64,
}

/// A legend beside a chart: a line of each colour and its text, from the top.
fn draw_key(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    entries: &[(RGBColor, &str)],
) -> DrawResult {
    for (i, (c, text)) in entries.iter().enumerate() {
        let y = 70 + 26 * i as i32;
        area.draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(3)))?;
        area.draw(&Text::new(
            text.to_string(),
            (44, y),
            TextStyle::from((FONT, 15)).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            )),
        ))?;
    }
    Ok(())
}

/// Bars of the positive electric energy through the motor in EV mode
/// (MJ), grouped by architecture, one bar per calibration.
pub fn ev_energy_figure(
    path: &Path,
    title: &str,
    groups: &[(Arch, Vec<Bar>)],
) -> Result<(), PlotError> {
    if groups.is_empty() {
        return Err(PlotError::Data(format!(
            "{}: no trajectory",
            path.display()
        )));
    }
    finish(path, draw_ev_energy(path, title, groups))
}

fn draw_ev_energy(path: &Path, title: &str, groups: &[(Arch, Vec<Bar>)]) -> DrawResult {
    let root = canvas_of(path, (1200, 680))?;
    let n = groups.len();
    let top = groups
        .iter()
        .flat_map(|g| g.1.iter().map(|b| b.energy_j))
        .fold(0.0, f64::max)
        * 1e-6;
    let top = if top > 0.0 { top * 1.45 } else { 1.0 };
    let names: Vec<&'static str> = groups.iter().map(|g| g.0.name()).collect();
    let mut chart = house_chart(&root, (title, 24), 75, -0.5..n as f64 - 0.5, 0.0..top)?;
    house_mesh(
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n)
            .x_desc("architecture")
            .y_desc("positive electric energy in EV mode (MJ)")
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    names
                        .get(i as usize)
                        .map_or(String::new(), |s| s.to_string())
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|y| fmt_tick(*y)),
        0.12,
    )
    .draw()?;
    let mut labelled: Vec<usize> = Vec::new();
    for (g, (_, bars)) in groups.iter().enumerate() {
        let w = 0.8 / bars.len().max(1) as f64;
        for (j, s) in bars.iter().enumerate() {
            let x0 = g as f64 - 0.4 + j as f64 * w;
            let mj = s.energy_j * 1e-6;
            let c = strategy_color(s.index);
            let bar = chart.draw_series([Rectangle::new(
                [(x0 + 0.1 * w, 0.0), (x0 + 0.9 * w, mj)],
                c.filled(),
            )])?;
            if !labelled.contains(&s.index) {
                labelled.push(s.index);
                bar.label(s.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], c.filled())
                });
            }
            chart.draw_series([Text::new(
                format!("{mj:.2}"),
                (x0 + 0.2 * w, mj + top * 0.045),
                (FONT, 14),
            )])?;
        }
    }
    draw_legend(&mut chart, 0.9)?;
    root.present()?;
    Ok(())
}

/// Every figure of one mission's trajectories into `out` (SVG and PNG):
/// `<mission>_<arch>_<strategy>_engine`, `<mission>_<arch>_torque_split`
/// (architectures with a parallel mode), `<mission>_soc`, `<mission>_ev_energy`.
/// Returns the written files.
pub fn plot_folder(
    folder: &TrajectoryFolder,
    engine: &Engine,
    out: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let f = Folder::new(folder);
    let mut svgs = f.engine_figures(engine, out)?;
    svgs.extend(f.torque_split_figures(out)?);
    svgs.push(f.soc(out)?);
    svgs.push(f.ev_energy(out)?);
    let mut written = Vec::with_capacity(2 * svgs.len());
    for svg in svgs {
        let png = png_path(&svg);
        svg_to_png(&svg, &png)?;
        written.push(svg);
        written.push(png);
    }
    Ok(written)
}

/// A folder's trajectories with their strategies and architectures in order
/// of first appearance.
struct Folder<'a> {
    f: &'a TrajectoryFolder,
    strategies: Vec<&'a str>,
    archs: Vec<Arch>,
}

impl<'a> Folder<'a> {
    fn new(f: &'a TrajectoryFolder) -> Self {
        let (mut strategies, mut archs) = (Vec::new(), Vec::new());
        for t in &f.manifest.trajectories {
            if !strategies.contains(&t.strategy.as_str()) {
                strategies.push(t.strategy.as_str());
            }
            if !archs.contains(&t.arch) {
                archs.push(t.arch);
            }
        }
        Self {
            f,
            strategies,
            archs,
        }
    }

    fn mission(&self) -> &str {
        &self.f.manifest.mission
    }

    /// The strategy's colour index.
    fn index(&self, t: &TrajectoryInfo) -> usize {
        self.strategies
            .iter()
            .position(|s| *s == t.strategy)
            .unwrap_or(0)
    }

    fn label(t: &TrajectoryInfo) -> String {
        format!(
            "{} ({:.1} g H2, {:.1} mg NOx)",
            t.label,
            t.h2_g,
            t.nox_g * 1e3
        )
    }

    fn all(&self) -> impl Iterator<Item = (&'a TrajectoryInfo, &'a [TrajectoryRow])> {
        let f = self.f;
        f.manifest
            .trajectories
            .iter()
            .zip(f.rows.iter().map(Vec::as_slice))
    }

    fn of(&self, a: Arch) -> impl Iterator<Item = (&'a TrajectoryInfo, &'a [TrajectoryRow])> {
        self.all().filter(move |(t, _)| t.arch == a)
    }

    fn engine_figures(&self, engine: &Engine, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
        self.all()
            .map(|(t, rows)| {
                let p = out.join(format!(
                    "{}_{}_{}_engine.svg",
                    self.mission(),
                    t.arch,
                    t.strategy
                ));
                let title = format!(
                    "{} vehicle on {}, {}: engine operating points",
                    t.arch,
                    self.mission(),
                    Self::label(t)
                );
                engine_points_figure(&p, engine, &title, rows).map(|()| p)
            })
            .collect()
    }

    fn torque_split_figures(&self, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let with_parallel = self
            .archs
            .iter()
            .filter(|a| matches!(a, Arch::Parallel | Arch::Mixed));
        with_parallel
            .map(|&a| {
                let panels: Vec<(String, &[TrajectoryRow])> =
                    self.of(a).map(|(t, r)| (Self::label(t), r)).collect();
                let p = out.join(format!("{}_{a}_torque_split.svg", self.mission()));
                let title = format!(
                    "{a} vehicle on {}: torque split in parallel mode",
                    self.mission()
                );
                torque_split_figure(&p, &title, &panels).map(|()| p)
            })
            .collect()
    }

    fn soc(&self, out: &Path) -> Result<PathBuf, PlotError> {
        let panels: Vec<(Arch, Vec<Series>)> = self
            .archs
            .iter()
            .map(|&a| {
                let lines = self.of(a).map(|(t, rows)| Series {
                    label: Self::label(t),
                    index: self.index(t),
                    rows,
                });
                (a, lines.collect())
            })
            .collect();
        let p = out.join(format!("{}_soc.svg", self.mission()));
        let dt = self.f.manifest.dt_s;
        soc_figure(&p, &format!("SoC on {}", self.mission()), dt, &panels).map(|()| p)
    }

    fn ev_energy(&self, out: &Path) -> Result<PathBuf, PlotError> {
        let dt = self.f.manifest.dt_s;
        let groups: Vec<(Arch, Vec<Bar>)> = self
            .archs
            .iter()
            .map(|&a| {
                let bars = self.of(a).map(|(t, rows)| Bar {
                    label: t.label.clone(),
                    index: self.index(t),
                    energy_j: ev_energy_j(rows, dt),
                });
                (a, bars.collect())
            })
            .collect();
        let p = out.join(format!("{}_ev_energy.svg", self.mission()));
        let title = format!("EV-mode electric energy on {}", self.mission());
        ev_energy_figure(&p, &title, &groups).map(|()| p)
    }
}
