//! Engine operating points on the NOx map: a colour map of log ṁ_NOx over
//! engine speed × torque, the full-load and ultra-lean curves, and the
//! operating points of calibrations.

use super::plots::{
    canvas, draw_legend, finish, fmt_tick, house_chart, house_mesh, DrawResult, HouseChart,
    PlotError, FONT, SIZE,
};
use crate::components::Engine;
use crate::vehicle::candidates::CandidateSet;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::path::Path;

/// A perceptually uniform colour scale (viridis anchors, linear between them), t in [0, 1].
pub fn viridis(t: f64) -> RGBColor {
    const A: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 82, 139),
        (44, 114, 142),
        (33, 145, 140),
        (39, 173, 129),
        (94, 201, 98),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let x = t.clamp(0.0, 1.0) * (A.len() - 1) as f64;
    let i = (x.floor() as usize).min(A.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (A[i], A[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Engine speed and torque of the stages where the chosen candidates run
/// the engine (from [`crate::ocp::OperatingPoint::choices`]).
pub fn engine_points(set: &CandidateSet, choices: &[usize]) -> Vec<(f64, f64)> {
    choices
        .iter()
        .filter_map(|&i| set.controls.get(i))
        .filter(|c| c.engine_torque_nm > 0.0 && c.engine_speed_radps > 0.0)
        .map(|c| {
            (
                f64::from(c.engine_speed_radps),
                f64::from(c.engine_torque_nm),
            )
        })
        .collect()
}

/// One set of engine operating points with its label and marker.
#[derive(Clone, Debug)]
pub struct PointSet {
    /// Legend label.
    pub label: String,
    /// (ω_e rad/s, T_e Nm) per engine-on stage.
    pub points: Vec<(f64, f64)>,
    /// Triangles instead of circles.
    pub triangles: bool,
}

/// Engine operating points on the NOx map: colour map of log ṁ_NOx over
/// engine speed × torque below the full-load curve T_max(ω), the ultra-lean
/// iso-line T_iso(ω), and the point sets.
pub fn engine_map_svg(
    path: &Path,
    engine: &Engine,
    title: &str,
    sets: &[PointSet],
) -> Result<(), PlotError> {
    finish(path, draw_engine_map(path, engine, title, sets))
}

/// The quantity of a map panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    /// ṁ_NOx, mg/s (log colour scale over four decades).
    Nox,
    /// Brake efficiency η = ω·T/(ṁ_H2·H_l) (linear colour scale from [`EFFICIENCY_FLOOR`]).
    Efficiency,
}

/// Efficiencies below this share the lowest colour.
pub const EFFICIENCY_FLOOR: f64 = 0.2;

/// How a map is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct MapStyle {
    /// The torque axis reaches this multiple of max T_max (room for the legend).
    pub(super) headroom: f64,
    /// Cell colours blended with white: 1 keeps them, 0 gives white.
    pub(super) strength: f64,
    /// Cells reach this share of a cell into their lower and left neighbours
    /// (drawn before them), hiding the seams of anti-aliased rasterisation.
    pub(super) overlap: f64,
}

/// The style of `plot engine`: full colours, 1.32·T_max.
pub(super) const FULL: MapStyle = MapStyle {
    headroom: 1.32,
    strength: 1.0,
    overlap: 0.0,
};

/// A map on the cell centres of an ω_e × T_e grid below full load, with its
/// colour range and style.
pub(super) struct MapGrid {
    kind: MapKind,
    style: MapStyle,
    pub(super) w0: f64,
    pub(super) w1: f64,
    pub(super) t1: f64,
    dw: f64,
    dtq: f64,
    cells: Vec<(usize, usize, f64)>,
    lo: f64,
    hi: f64,
}

impl MapGrid {
    /// The 90 × 70 cells of `kind` (NOx in mg/s floored at 10⁻¹²).
    pub(super) fn new(engine: &Engine, kind: MapKind, style: MapStyle) -> Self {
        let (w0, w1) = (engine.spec().speed_min_radps, engine.spec().speed_max_radps);
        let (nw, nt) = (90usize, 70usize);
        let t_peak = (0..=200)
            .filter_map(|i| engine.max_torque(w0 + (w1 - w0) * i as f64 / 200.0))
            .fold(0.0, f64::max);
        let t1 = t_peak * style.headroom;
        let mut cells = Vec::with_capacity(nw * nt);
        let (dw, dtq) = ((w1 - w0) / nw as f64, t1 / nt as f64);
        for i in 0..nw {
            let w = w0 + (i as f64 + 0.5) * dw;
            let tmax = engine.max_torque(w).unwrap_or(0.0);
            for j in 0..nt {
                let t = (j as f64 + 0.5) * dtq;
                if t > tmax {
                    continue;
                }
                let v = match kind {
                    MapKind::Nox => engine.nox_rate_gps(w, t).map(|n| (n * 1e3).max(1e-12)),
                    MapKind::Efficiency => engine.efficiency(w, t),
                };
                if let Some(v) = v {
                    cells.push((i, j, v));
                }
            }
        }
        let (lo, hi) = match kind {
            MapKind::Nox => {
                let hi = cells.iter().map(|c| c.2).fold(1e-9, f64::max);
                (hi * 1e-4, hi)
            }
            MapKind::Efficiency => {
                let hi = cells
                    .iter()
                    .map(|c| c.2)
                    .fold(EFFICIENCY_FLOOR + 0.01, f64::max);
                (EFFICIENCY_FLOOR, hi)
            }
        };
        Self {
            kind,
            style,
            w0,
            w1,
            t1,
            dw,
            dtq,
            cells,
            lo,
            hi,
        }
    }

    /// Position of `v` on the colour scale, in [0, 1].
    fn frac(&self, v: f64) -> f64 {
        let (lo, hi) = (self.lo, self.hi);
        match self.kind {
            MapKind::Nox => {
                ((v.max(lo).log10() - lo.log10()) / (hi.log10() - lo.log10())).clamp(0.0, 1.0)
            }
            MapKind::Efficiency => ((v - lo) / (hi - lo)).clamp(0.0, 1.0),
        }
    }

    /// Draws the cells (viridis colours in the grid's style), the
    /// full-load curve and the ultra-lean iso-line, with legend entries.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        chart: &mut HouseChart<'_, DB, std::ops::Range<f64>, std::ops::Range<f64>>,
        engine: &Engine,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (ow, ot) = (self.style.overlap * self.dw, self.style.overlap * self.dtq);
        chart.draw_series(self.cells.iter().map(|&(i, j, v)| {
            let x = self.w0 + i as f64 * self.dw;
            let y = j as f64 * self.dtq;
            let c = faded(viridis(self.frac(v)), self.style.strength);
            let (xl, yl) = ((x - ow).max(self.w0), (y - ot).max(0.0));
            Rectangle::new([(xl, yl), (x + self.dw, y + self.dtq)], c.filled())
        }))?;
        let (w0, w1) = (self.w0, self.w1);
        let curve = |f: &dyn Fn(f64) -> Option<f64>| -> Vec<(f64, f64)> {
            (0..=300)
                .filter_map(|i| {
                    let w = w0 + (w1 - w0) * i as f64 / 300.0;
                    f(w).map(|t| (w, t))
                })
                .collect()
        };
        chart
            .draw_series(LineSeries::new(
                curve(&|w| engine.max_torque(w)),
                BLACK.stroke_width(3),
            ))?
            .label("full load T_max(ω_e)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(3)));
        chart
            .draw_series(DashedLineSeries::new(
                curve(&|w| {
                    let t = engine.iso_torque(w);
                    t.is_finite().then_some(t)
                }),
                8,
                5,
                WHITE.stroke_width(2),
            ))?
            .label("ultra-lean limit T_iso(ω_e)")
            .legend(|(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 22, y)],
                    full_palette::GREY_600.stroke_width(2),
                )
            });
        Ok(())
    }

    /// The colour bar of the map on `area`.
    pub(super) fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match self.kind {
            MapKind::Nox => draw_colour_bar(area, self.lo, self.hi, self.style),
            MapKind::Efficiency => draw_linear_colour_bar(area, self.lo, self.hi, self.style),
        }
    }
}

/// `c` blended with white: `strength` 1 keeps it, 0 gives white.
fn faded(c: RGBColor, strength: f64) -> RGBColor {
    if strength >= 1.0 {
        return c;
    }
    let f = |x: u8| (255.0 - strength * (255.0 - f64::from(x))).round() as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

fn draw_engine_map(path: &Path, engine: &Engine, title: &str, sets: &[PointSet]) -> DrawResult {
    let grid = MapGrid::new(engine, MapKind::Nox, FULL);
    let root = canvas(path)?;
    let (main, bar) = root.split_horizontally(SIZE.0 - 130);
    let mut chart = house_chart(&main, (title, 22), 70, grid.w0..grid.w1, 0.0..grid.t1)?;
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
    for s in sets {
        let mut pts: Vec<(i64, i64)> = s
            .points
            .iter()
            .map(|p| ((p.0 * 2.0).round() as i64, (p.1 * 2.0).round() as i64))
            .collect();
        pts.sort_unstable();
        pts.dedup();
        let pts: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.0 as f64 / 2.0, p.1 as f64 / 2.0))
            .collect();
        let label = format!("{} ({} engine-on s)", s.label, s.points.len());
        if s.triangles {
            let c = full_palette::PINK_A200;
            chart.draw_series(
                pts.iter()
                    .map(|&p| TriangleMarker::new(p, 8, BLACK.filled())),
            )?;
            chart
                .draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 6, c.filled())))?
                .label(label)
                .legend(move |(x, y)| {
                    EmptyElement::at((x + 11, y))
                        + TriangleMarker::new((0, 0), 8, BLACK.filled())
                        + TriangleMarker::new((0, 0), 6, c.filled())
                });
        } else {
            let c = WHITE;
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, 4, BLACK.stroke_width(1))),
                )?
                .label(label)
                .legend(move |(x, y)| {
                    EmptyElement::at((x + 11, y))
                        + Circle::new((0, 0), 5, WHITE.filled())
                        + Circle::new((0, 0), 5, BLACK.stroke_width(1))
                });
        }
    }
    draw_legend(&mut chart, 0.92)?;
    grid.draw_colour_bar(&bar)?;
    root.present()?;
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    style: MapStyle,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut bar = ChartBuilder::on(area)
        .margin_top(60)
        .margin_bottom(73)
        .margin_right(10)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..1.0, (lo..hi).log_scale())?;
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc("ṁ_NOx (mg/s, log scale)")
        .y_label_formatter(&|y| fmt_tick(*y))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(WHITE.mix(0.0))
        .draw()?;
    let n = 100;
    let r = hi / lo;
    bar.draw_series((0..n).map(|k| {
        let a = lo * r.powf((k as f64 - style.overlap).max(0.0) / n as f64);
        let b = lo * r.powf((k + 1) as f64 / n as f64);
        let c: RGBColor = faded(viridis((k as f64 + 0.5) / n as f64), style.strength);
        Rectangle::new([(0.0, a), (1.0, b)], c.filled())
    }))?;
    Ok(())
}

/// A linear colour bar of efficiency in percent.
fn draw_linear_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    style: MapStyle,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut bar = ChartBuilder::on(area)
        .margin_top(60)
        .margin_bottom(73)
        .margin_right(10)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..1.0, lo * 100.0..hi * 100.0)?;
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc("brake efficiency η (%)")
        .y_label_formatter(&|y| format!("{y:.0}"))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(WHITE.mix(0.0))
        .draw()?;
    let n = 100;
    bar.draw_series((0..n).map(|k| {
        let a = 100.0 * (lo + (hi - lo) * (k as f64 - style.overlap).max(0.0) / n as f64);
        let b = 100.0 * (lo + (hi - lo) * (k + 1) as f64 / n as f64);
        let c = faded(viridis((k as f64 + 0.5) / n as f64), style.strength);
        Rectangle::new([(0.0, a), (1.0, b)], c.filled())
    }))?;
    Ok(())
}
