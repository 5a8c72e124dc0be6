//! Engine operating points of one calibration on the efficiency map (left)
//! and the NOx map (right).

use crate::components::Engine;
use crate::report::axes::HouseChart;
use crate::report::engine_map::{curve_entries, map_chart, MapGrid, MapKind, MapStyle, BAR_PT};
use crate::report::figure::{titled_over_legend, Figure, PrintSize, PAGE_IN};
use crate::report::plots::DrawResult;
use crate::report::style::{px, Legend, Marker, Shape, Swatch};
use crate::trajectory::{EngineUse, TrajectoryRow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::collections::BTreeMap;
use std::ops::Range;

/// The maps under operating points: pale, with a little headroom.
const FADED: MapStyle = MapStyle {
    headroom: 1.08,
    strength: 0.55,
};

/// The figure: both maps with the engine-on stages as dots.
pub struct EnginePoints<'a, 'e> {
    /// The engine of the maps.
    pub engine: &'e Engine,
    /// Title.
    pub title: String,
    /// The trajectory.
    pub rows: &'a [TrajectoryRow],
}

impl EnginePoints<'_, '_> {
    fn legend(&self, bins: &[Bin]) -> Legend {
        let mut l = Legend::default();
        curve_entries(&mut l);
        let mut uses: Vec<EngineUse> = bins.iter().map(|b| b.engine_use).collect();
        uses.sort();
        uses.dedup();
        for u in uses {
            let (c, text) = use_style(u);
            let secs: usize = bins
                .iter()
                .filter(|b| b.engine_use == u)
                .map(|b| b.stages)
                .sum();
            l.add(
                Swatch::Marker(Marker::filled(Shape::Circle, 4.0, c)),
                format!("{text} ({secs} s)"),
            );
        }
        let max = bins.first().map_or(1, |b| b.stages);
        l.add(
            Swatch::Marker(Marker::hollow(Shape::Circle, 4.0, BLACK)),
            format!("dot area ∝ time at the point (largest {max} s)"),
        );
        l
    }
}

impl Figure for EnginePoints<'_, '_> {
    fn print_size(&self) -> PrintSize {
        let bins = binned(self.rows, &MapGrid::new(self.engine, MapKind::Nox, FADED));
        PrintSize::with_legend(PAGE_IN, 2.9, &self.legend(&bins))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let bins = binned(self.rows, &MapGrid::new(self.engine, MapKind::Nox, FADED));
        let legend = self.legend(&bins);
        let (body, key) = titled_over_legend(root, &legend, &self.title)?;
        for (area, kind) in body
            .split_evenly((1, 2))
            .iter()
            .zip([MapKind::Efficiency, MapKind::Nox])
        {
            let grid = MapGrid::new(self.engine, kind, FADED);
            let (w, _) = area.dim_in_pixel();
            let (main, bar) = area.split_horizontally(w as i32 - px(BAR_PT));
            let mut chart = map_chart(&main, &grid)?;
            grid.draw(&mut chart)?;
            draw_bins(&mut chart, &bins)?;
            grid.draw_colour_bar(&bar)?;
        }
        legend.draw(&key)?;
        Ok(())
    }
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

/// One bin of engine-on stages.
struct Bin {
    engine_use: EngineUse,
    /// Mean ω_e, rad/s.
    speed: f64,
    /// Mean T_e, Nm.
    torque: f64,
    stages: usize,
}

/// Engine-on stages binned on a 60 × 60 grid of the map per engine use,
/// largest bins first.
fn binned(rows: &[TrajectoryRow], grid: &MapGrid) -> Vec<Bin> {
    let (bw, bt) = ((grid.w1 - grid.w0) / 60.0, grid.t1 / 60.0);
    let mut bins: BTreeMap<(EngineUse, i64, i64), (f64, f64, usize)> = BTreeMap::new();
    for r in rows {
        let Some(u) = r.engine_use() else { continue };
        let (w, t) = (r.engine_speed_radps, r.engine_torque_nm);
        let key = (u, (w / bw).floor() as i64, (t / bt).floor() as i64);
        let b = bins.entry(key).or_insert((0.0, 0.0, 0));
        *b = (b.0 + w, b.1 + t, b.2 + 1);
    }
    let mut out: Vec<Bin> = bins
        .into_iter()
        .map(|((engine_use, _, _), (w, t, n))| Bin {
            engine_use,
            speed: w / n as f64,
            torque: t / n as f64,
            stages: n,
        })
        .collect();
    out.sort_by_key(|b| std::cmp::Reverse(b.stages));
    out
}

/// Dot size for `n` of `max` stages, pt: area ∝ n.
fn dot_pt(n: usize, max: usize) -> f64 {
    1.6 + 7.0 * (n as f64 / max.max(1) as f64).sqrt()
}

/// The bins as dots (area ∝ stages), outlined so that overlapping dots stay apart.
fn draw_bins<DB: DrawingBackend>(
    chart: &mut HouseChart<'_, DB, Range<f64>, Range<f64>>,
    bins: &[Bin],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let max = bins.first().map_or(1, |b| b.stages);
    let plot = chart.plotting_area();
    for b in bins {
        let (c, _) = use_style(b.engine_use);
        let m = Marker {
            stroke_pt: 0.35,
            ..Marker::filled(Shape::Circle, dot_pt(b.stages, max), c.mix(0.8))
        };
        m.draw(plot, (b.speed, b.torque), (0, 0))?;
    }
    Ok(())
}
