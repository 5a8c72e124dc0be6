//! Engine maps under operating points: a heat map (one bitmap image, the
//! colours of plotters' viridis map) of log ṁ_NOx or of the brake
//! efficiency over engine speed × torque below the full-load curve, the
//! full-load curve T_max(ω), the ultra-lean iso-line T_iso(ω), the
//! ṁ_NOx = 2 mg/s contour (the paper's bound of the ultra-lean region) and
//! the operating points of calibrations.

use super::axes::{fmt_tick, house_chart, house_mesh, log_ticks, HouseChart};
use super::figure::{titled_over_legend, Figure, PrintSize, COLUMN_IN};
use super::plots::DrawResult;
use super::style::{px, text, Legend, Line, Marker, Shape, Swatch, LABEL_PT, TEXT_PT};
use crate::components::Engine;
use crate::vehicle::candidates::CandidateSet;
use contour::ContourBuilder;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::ops::Range;

/// The NOx level of the contour, mg/s (the paper: NOx below 2 mg/s in the
/// ultra-lean region).
pub const NOX_CONTOUR_MGPS: f64 = 2.0;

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
    /// The torque axis reaches this multiple of max T_max.
    pub(super) headroom: f64,
    /// Colours blended with white: 1 keeps them, 0 gives white.
    pub(super) strength: f64,
}

/// The style of `plot engine`: full colours, 1.08·T_max.
pub(super) const FULL: MapStyle = MapStyle {
    headroom: 1.08,
    strength: 1.0,
};

/// The full-load curve.
pub(super) fn full_load_line() -> Line {
    Line::solid(BLACK, 1.4)
}

/// The ultra-lean iso-line: white dashes on a black casing (seen on the
/// dark and the light end of the colour map, and in the legend).
pub(super) fn iso_lines() -> Vec<Line> {
    vec![
        Line::solid(BLACK, 1.6),
        Line::dashed(WHITE, 0.9, (3.0, 2.0)),
    ]
}

/// The 2 mg/s contour.
pub(super) fn contour_line() -> Line {
    Line::solid(full_palette::PINK_A400, 1.2)
}

/// The legend entries of the curves of a map.
pub(super) fn curve_entries(l: &mut Legend) {
    l.add(Swatch::Line(full_load_line()), "full load T_max(ω_e)");
    l.add(Swatch::Lines(iso_lines()), "ultra-lean limit T_iso(ω_e)");
    l.add(
        Swatch::Line(contour_line()),
        format!("ṁ_NOx = {NOX_CONTOUR_MGPS} mg/s"),
    );
}

/// A map of one quantity over ω_e × T_e below full load, with its colour range.
pub(super) struct MapGrid<'e> {
    engine: &'e Engine,
    kind: MapKind,
    style: MapStyle,
    pub(super) w0: f64,
    pub(super) w1: f64,
    pub(super) t1: f64,
    lo: f64,
    hi: f64,
}

impl<'e> MapGrid<'e> {
    /// The map of `kind`; its colour range from a 90 × 70 scan (NOx: four
    /// decades below the highest rate).
    pub(super) fn new(engine: &'e Engine, kind: MapKind, style: MapStyle) -> Self {
        let (w0, w1) = (engine.spec().speed_min_radps, engine.spec().speed_max_radps);
        let t_peak = (0..=200)
            .filter_map(|i| engine.max_torque(w0 + (w1 - w0) * i as f64 / 200.0))
            .fold(0.0, f64::max);
        let mut g = Self {
            engine,
            kind,
            style,
            w0,
            w1,
            t1: t_peak * style.headroom,
            lo: 0.0,
            hi: 1.0,
        };
        let hi = (0..90)
            .flat_map(|i| (0..70).map(move |j| (i, j)))
            .filter_map(|(i, j)| {
                let w = w0 + (f64::from(i) + 0.5) * (w1 - w0) / 90.0;
                g.value(w, (f64::from(j) + 0.5) * g.t1 / 70.0)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        (g.lo, g.hi) = match kind {
            MapKind::Nox => (hi.max(1e-9) * 1e-4, hi.max(1e-9)),
            MapKind::Efficiency => (EFFICIENCY_FLOOR, hi.max(EFFICIENCY_FLOOR + 0.01)),
        };
        g
    }

    /// The quantity at (ω, T) (NOx in mg/s floored at 10⁻¹²); `None` above full load.
    fn value(&self, w: f64, t: f64) -> Option<f64> {
        if t > self.engine.max_torque(w)? {
            return None;
        }
        match self.kind {
            MapKind::Nox => self.engine.nox_rate_gps(w, t).map(|n| (n * 1e3).max(1e-12)),
            MapKind::Efficiency => self.engine.efficiency(w, t),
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

    /// The colour at `frac` in the grid's style.
    fn color(&self, frac: f64) -> [u8; 3] {
        let c = ViridisRGB::get_color(frac);
        let s = self.style.strength.clamp(0.0, 1.0);
        let f = |x: u8| (255.0 - s * (255.0 - f64::from(x))).round() as u8;
        [f(c.0), f(c.1), f(c.2)]
    }

    /// The RGB pixels of the map over `w` × `h` pixels (white above full
    /// load), sampled at every second pixel in both directions (a smooth
    /// map; the full-load curve is drawn over its edge).
    fn raster(&self, (w, h): (u32, u32)) -> Vec<u8> {
        let (sw, sh) = (w.div_ceil(2), h.div_ceil(2));
        let samples: Vec<[u8; 3]> = (0..sh)
            .flat_map(|j| (0..sw).map(move |i| (i, j)))
            .map(|(i, j)| {
                let t = self.t1 * (1.0 - (f64::from(2 * j) + 1.0) / f64::from(h));
                let s = self.w0 + (self.w1 - self.w0) * (f64::from(2 * i) + 1.0) / f64::from(w);
                self.value(s, t)
                    .map_or([255; 3], |v| self.color(self.frac(v)))
            })
            .collect();
        let mut buf = Vec::with_capacity(w as usize * h as usize * 3);
        for j in 0..h {
            for i in 0..w {
                buf.extend_from_slice(&samples[((j / 2) * sw + i / 2) as usize]);
            }
        }
        buf
    }

    /// The ṁ_NOx = [`NOX_CONTOUR_MGPS`] isolines as polylines (ω, T),
    /// marching squares on a 181 × 141 grid of log ṁ_NOx (continued above
    /// full load by its value there), cut where they run along the grid's edge.
    pub(super) fn nox_contour(&self) -> Vec<Vec<(f64, f64)>> {
        let (nx, ny) = (181usize, 141usize);
        let (dw, dt) = (
            (self.w1 - self.w0) / (nx - 1) as f64,
            self.t1 / (ny - 1) as f64,
        );
        let e = self.engine;
        let log_nox = |w: f64, t: f64| {
            let t = e.max_torque(w).map_or(t, |m| t.min(m));
            e.nox_rate_gps(w, t)
                .map_or(f64::NAN, |n| (n * 1e3).max(1e-12).log10())
        };
        let values: Vec<f64> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| log_nox(self.w0 + i as f64 * dw, j as f64 * dt))
            .collect();
        let Ok(lines) = ContourBuilder::new(nx, ny, true)
            .x_origin(self.w0)
            .x_step(dw)
            .y_step(dt)
            .lines(&values, &[NOX_CONTOUR_MGPS.log10()])
        else {
            return Vec::new();
        };
        let inside = |p: &(f64, f64)| {
            p.0 > self.w0 + 0.6 * dw
                && p.0 < self.w1 - 0.6 * dw
                && p.1 > 0.6 * dt
                && p.1 < self.t1 - 0.6 * dt
        };
        let mut out = Vec::new();
        for line in lines.iter().flat_map(|l| l.geometry().0.iter()) {
            let pts: Vec<(f64, f64)> = line.0.iter().map(|c| (c.x, c.y)).collect();
            for piece in pts.split(|p| !inside(p)).filter(|s| s.len() > 1) {
                out.push(piece.to_vec());
            }
        }
        out
    }

    /// Draws the heat map (one bitmap over the plotting area), the
    /// full-load curve, the ultra-lean iso-line and, on the NOx map, the
    /// 2 mg/s contour.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        chart: &mut HouseChart<'_, DB, Range<f64>, Range<f64>>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let plot = chart.plotting_area();
        let (xr, yr) = plot.get_pixel_range();
        let size = ((xr.end - xr.start) as u32, (yr.end - yr.start) as u32);
        if let Some(img) =
            BitMapElement::with_owned_buffer((self.w0, self.t1), size, self.raster(size))
        {
            plot.draw(&img)?;
        }
        let e = self.engine;
        let curve = |f: &dyn Fn(f64) -> Option<f64>| -> Vec<(f64, f64)> {
            (0..=300)
                .filter_map(|i| {
                    let w = self.w0 + (self.w1 - self.w0) * i as f64 / 300.0;
                    f(w).map(|t| (w, t))
                })
                .collect()
        };
        if self.kind == MapKind::Nox {
            for piece in self.nox_contour() {
                contour_line().draw(plot, piece)?;
            }
        }
        let iso = curve(&|w| Some(e.iso_torque(w)).filter(|t| t.is_finite()));
        for l in iso_lines() {
            l.draw(plot, iso.clone())?;
        }
        full_load_line().draw(plot, curve(&|w| e.max_torque(w)))?;
        Ok(())
    }

    /// The colour bar of the map on `area` (aligned with a [`map_chart`]
    /// beside it): a bitmap, the scale on the right (log for NOx).
    pub(super) fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (lo, hi) = (self.lo, self.hi);
        let plot = match self.kind {
            MapKind::Nox => {
                let (bold, light) = log_ticks(lo, hi);
                let y = (lo..hi)
                    .log_scale()
                    .with_key_points(bold)
                    .with_light_points(light);
                let mut bar = bar_builder(area).build_cartesian_2d(0.0..1.0, y)?;
                bar_mesh(&mut bar, "ṁ_NOx (mg/s, log scale)", |y| fmt_tick(*y))?;
                bar.plotting_area().strip_coord_spec()
            }
            MapKind::Efficiency => {
                let mut bar =
                    bar_builder(area).build_cartesian_2d(0.0..1.0, lo * 100.0..hi * 100.0)?;
                bar_mesh(&mut bar, "brake efficiency η (%)", |y| format!("{y:.0}"))?;
                bar.plotting_area().strip_coord_spec()
            }
        };
        let (w, h) = plot.dim_in_pixel();
        let mut buf = Vec::with_capacity(w as usize * h as usize * 3);
        for j in 0..h {
            let c = self.color(1.0 - (f64::from(j) + 0.5) / f64::from(h));
            (0..w).for_each(|_| buf.extend_from_slice(&c));
        }
        if let Some(img) = BitMapElement::with_owned_buffer((0, 0), (w, h), buf) {
            plot.draw(&img)?;
        }
        Ok(())
    }
}

/// The chart builder of a colour bar: the margins of [`map_chart`], the
/// scale on the right.
fn bar_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin(px(6.0))
        .margin_left(px(2.0))
        .x_label_area_size(px(2.6 * TEXT_PT + 6.0))
        .right_y_label_area_size(px(4.0 * TEXT_PT));
    b
}

/// The mesh of a colour bar: only its right axis, labelled.
fn bar_mesh<DB: DrawingBackend, Y: Ranged + ValueFormatter<<Y as Ranged>::ValueType>>(
    bar: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, Y>>,
    desc: &str,
    fmt: impl Fn(&Y::ValueType) -> String,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .disable_y_mesh()
        .y_desc(desc)
        .y_label_formatter(&fmt)
        .label_style(text(TEXT_PT))
        .axis_desc_style(text(LABEL_PT))
        .set_all_tick_mark_size(px(2.0))
        .draw()?;
    Ok(())
}

/// The chart of a map on `area` (ω_e × T_e, labelled axes, no grid).
pub(super) fn map_chart<'c, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    grid: &MapGrid,
) -> DrawResult<HouseChart<'c, DB, Range<f64>, Range<f64>>>
where
    DB::ErrorType: 'static,
{
    let mut chart = house_chart(area, 4.2 * TEXT_PT, grid.w0..grid.w1, 0.0..grid.t1)?;
    house_mesh(
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("engine speed ω_e (rad/s)")
            .y_desc("engine torque T_e (Nm)")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}")),
        0.0,
    )
    .draw()?;
    Ok(chart)
}

/// Width of a colour bar with its scale, pt.
pub(super) const BAR_PT: f64 = 6.0 * TEXT_PT;

/// `plot engine`: operating points of calibrations on the NOx map.
pub struct EngineMap<'e> {
    /// The engine of the map.
    pub engine: &'e Engine,
    /// Title.
    pub title: String,
    /// The operating points.
    pub sets: Vec<PointSet>,
}

impl EngineMap<'_> {
    fn marker(triangles: bool) -> Marker {
        if triangles {
            Marker::filled(Shape::Triangle, 3.6, full_palette::PINK_A200)
        } else {
            Marker::filled(Shape::Circle, 3.0, WHITE)
        }
    }

    fn legend(&self) -> Legend {
        let mut l = Legend::default();
        curve_entries(&mut l);
        for s in &self.sets {
            let label = format!("{}; {} s engine on", s.label, s.points.len());
            l.add(Swatch::Marker(Self::marker(s.triangles)), label);
        }
        l
    }
}

impl Figure for EngineMap<'_> {
    fn print_size(&self) -> PrintSize {
        PrintSize::with_legend(COLUMN_IN, 2.7, &self.legend())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let legend = self.legend();
        let (area, key) = titled_over_legend(root, &legend, &self.title)?;
        let grid = MapGrid::new(self.engine, MapKind::Nox, FULL);
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = area.split_horizontally(w as i32 - px(BAR_PT));
        let mut chart = map_chart(&main, &grid)?;
        grid.draw(&mut chart)?;
        let plot = chart.plotting_area();
        for s in &self.sets {
            let mut pts: Vec<(i64, i64)> = s
                .points
                .iter()
                .map(|p| ((p.0 * 2.0).round() as i64, (p.1 * 2.0).round() as i64))
                .collect();
            pts.sort_unstable();
            pts.dedup();
            let m = Self::marker(s.triangles);
            for p in pts {
                m.draw(plot, (p.0 as f64 / 2.0, p.1 as f64 / 2.0), (0, 0))?;
            }
        }
        grid.draw_colour_bar(&bar)?;
        legend.draw(&key)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::VehicleParams;

    #[test]
    fn the_nox_contour_lies_at_2_mg_per_s_inside_the_map() {
        let params = VehicleParams::default();
        let grid = MapGrid::new(&params.engine, MapKind::Nox, FULL);
        let lines = grid.nox_contour();
        let n: usize = lines.iter().map(Vec::len).sum();
        assert!(n > 50, "{n} contour points");
        for &(w, t) in lines.iter().flatten() {
            assert!(
                w > grid.w0 && w < grid.w1 && t > 0.0 && t < grid.t1,
                "({w}, {t})"
            );
            let tmax = params.engine.max_torque(w).unwrap();
            if t < tmax - 5.0 {
                let mg = params.engine.nox_rate_gps(w, t).unwrap() * 1e3;
                // Within a sixth of a decade of 2 mg/s (linear interpolation on log ṁ_NOx).
                assert!(
                    (mg / NOX_CONTOUR_MGPS).log10().abs() < 0.17,
                    "{mg} mg/s at ({w}, {t})"
                );
            }
        }
    }

    #[test]
    fn the_raster_is_white_above_full_load_and_coloured_below() {
        let params = VehicleParams::default();
        let grid = MapGrid::new(&params.engine, MapKind::Efficiency, FULL);
        let (w, h) = (40u32, 30u32);
        let px = grid.raster((w, h));
        assert_eq!(px.len(), (w * h * 3) as usize);
        let at = |i: u32, j: u32| &px[((j * w + i) * 3) as usize..((j * w + i) * 3 + 3) as usize];
        assert_eq!(
            at(w - 1, 0),
            [255, 255, 255],
            "above full load at top right"
        );
        assert_ne!(at(w / 2, h - 1), [255, 255, 255], "low load is on the map");
    }
}
