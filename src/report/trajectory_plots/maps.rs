//! Engine operating points of one calibration on the efficiency map (left)
//! and the NOx map (right).

use crate::components::Engine;
use crate::report::engine_map::{MapGrid, MapKind, MapStyle};
use crate::report::figure::Figure;
use crate::report::plots::{draw_legend, house_chart, house_mesh, DrawResult, HouseChart, FONT};
use crate::trajectory::{EngineUse, TrajectoryRow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::collections::BTreeMap;
use std::ops::Range;

/// The maps under operating points: pale, with room for a seven-line legend.
const FADED: MapStyle = MapStyle {
    headroom: 1.62,
    strength: 0.55,
    overlap: 0.3,
};

/// Width of one of the two panels (map and colour bar), px.
const PANEL_W: u32 = 860;

/// The figure: both maps with the engine-on stages as dots.
pub struct EnginePoints<'a, 'e> {
    /// The engine of the maps.
    pub engine: &'e Engine,
    /// Title.
    pub title: String,
    /// The trajectory.
    pub rows: &'a [TrajectoryRow],
}

impl Figure for EnginePoints<'_, '_> {
    fn size(&self) -> (u32, u32) {
        (2 * PANEL_W, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = root.titled(&self.title, (FONT, 24))?;
        let (left, right) = body.split_horizontally(PANEL_W);
        for (area, kind) in [(left, MapKind::Efficiency), (right, MapKind::Nox)] {
            let grid = MapGrid::new(self.engine, kind, FADED);
            let (main, bar) = area.split_horizontally(PANEL_W - 130);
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
            grid.draw(&mut chart, self.engine)?;
            draw_bins(&mut chart, &binned(self.rows, &grid))?;
            draw_legend(&mut chart, 0.85)?;
            grid.draw_colour_bar(&bar)?;
        }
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

/// Dot radius for `n` of `max` stages: area ∝ n.
fn radius(n: usize, max: usize) -> i32 {
    (2.5 + 11.0 * (n as f64 / max.max(1) as f64).sqrt()).round() as i32
}

/// The bins as dots (area ∝ stages), with a legend entry per engine use
/// (its seconds) and one for the dot size.
fn draw_bins<DB: DrawingBackend>(
    chart: &mut HouseChart<'_, DB, Range<f64>, Range<f64>>,
    bins: &[Bin],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let max = bins.first().map_or(1, |b| b.stages);
    for b in bins {
        let (c, _) = use_style(b.engine_use);
        let (p, r) = ((b.speed, b.torque), radius(b.stages, max));
        chart.draw_series([
            Circle::new(p, r, c.mix(0.8).filled()),
            Circle::new(p, r, BLACK.stroke_width(1)),
        ])?;
    }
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
