//! SVG plots (plotters): the normalised H2–NOx trade-off of the
//! architectures with the base point (1, 1), KPI histograms and KPIs
//! against mission features; the scaffolding every chart shares (canvas,
//! chart, axes, legend, ticks), also used by [`super::engine_map`].

use crate::ocp::OperatingPoint;
use crate::pareto::{pareto_points, parse_front_csv, Front, FrontRow};
use crate::vehicle::Arch;
use plotters::chart::{ChartContext, MeshStyle};
use plotters::coord::ranged1d::AsRangedCoord;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::path::Path;

/// Errors of the plot module.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing or writing the SVG failed.
    #[error("drawing {path}: {reason}")]
    Draw {
        /// The output file.
        path: String,
        /// The cause.
        reason: String,
    },
    /// The data cannot be plotted.
    #[error("{0}")]
    Data(String),
}

pub(crate) type DrawResult<T = ()> = Result<T, Box<dyn std::error::Error>>;

pub(crate) fn finish(path: &Path, r: DrawResult) -> Result<(), PlotError> {
    r.map_err(|e| PlotError::Draw {
        path: path.display().to_string(),
        reason: e.to_string(),
    })
}

pub(crate) const SIZE: (u32, u32) = (960, 680);
pub(crate) const FONT: &str = "sans-serif";

/// Line colour of an architecture (stable across plots).
pub fn arch_color(arch: Arch) -> RGBColor {
    match arch {
        Arch::Parallel => full_palette::BLUE_700,
        Arch::Series => full_palette::ORANGE_800,
        Arch::Mixed => full_palette::RED_700,
        Arch::Base => BLACK,
    }
}

/// One normalised front: x = NOx/NOx₀, y = H2/H2₀.
#[derive(Clone, Debug, PartialEq)]
pub struct FrontSeries {
    /// Architecture.
    pub arch: Arch,
    /// Non-dominated points by increasing NOx.
    pub pareto: Vec<(f64, f64)>,
    /// Dominated solved points.
    pub dominated: Vec<(f64, f64)>,
    /// S★ (λ_N = 0).
    pub star: Option<(f64, f64)>,
    /// S■ (least NOx).
    pub square: Option<(f64, f64)>,
    /// S▲ (NOx = 0.1·NOx₀), when reachable.
    pub triangle: Option<(f64, f64)>,
}

impl FrontSeries {
    /// The series of a computed front, normalised by the base values.
    pub fn from_front(arch: Arch, front: &Front, h2_0_g: f64, nox_0_g: f64) -> Self {
        let xy = |p: &OperatingPoint| {
            let (h2, nox) = p.normalised(h2_0_g, nox_0_g);
            (nox, h2)
        };
        let pareto: Vec<(f64, f64)> = pareto_points(&front.points).into_iter().map(xy).collect();
        let dominated = front
            .points
            .iter()
            .map(xy)
            .filter(|q| !pareto.contains(q))
            .collect();
        Self {
            arch,
            pareto,
            dominated,
            star: Some(xy(&front.points[front.star])),
            square: Some(xy(&front.points[front.square])),
            triangle: front
                .triangle_reachable
                .then(|| (front.triangle_nox_g / nox_0_g, front.triangle_h2_g / h2_0_g)),
        }
    }

    /// The series of a front CSV ([`FrontRow`]s, [`Front::to_csv`]); S▲
    /// must be given (from the KPIs).
    pub fn from_csv(
        arch: Arch,
        source: &str,
        text: &str,
        triangle: Option<(f64, f64)>,
    ) -> Result<Self, PlotError> {
        let rows = parse_front_csv(text).map_err(|e| PlotError::Data(format!("{source}: {e}")))?;
        if rows.is_empty() {
            return Err(PlotError::Data(format!("{source}: no points")));
        }
        let xy = |r: &FrontRow| (r.nox_norm, r.h2_norm);
        let mut pareto: Vec<(f64, f64)> = rows.iter().filter(|r| r.pareto).map(xy).collect();
        pareto.sort_by(|a, b| a.0.total_cmp(&b.0));
        let star = rows
            .iter()
            .min_by(|a, b| a.weight.total_cmp(&b.weight))
            .map(xy);
        let square = rows
            .iter()
            .min_by(|a, b| {
                a.nox_norm
                    .total_cmp(&b.nox_norm)
                    .then(a.h2_norm.total_cmp(&b.h2_norm))
            })
            .map(xy);
        Ok(Self {
            arch,
            pareto,
            dominated: rows.iter().filter(|r| !r.pareto).map(xy).collect(),
            star,
            square,
            triangle,
        })
    }
}

pub(crate) fn log_range(values: impl Iterator<Item = f64>, must: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values
        .chain(must.iter().copied())
        .filter(|v| *v > 0.0 && v.is_finite())
    {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.01, 10.0);
    }
    (lo / 1.6, hi * 1.6)
}

pub(crate) fn lin_range(values: impl Iterator<Item = f64>, must: &[f64], pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.chain(must.iter().copied()).filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let d = (hi - lo) * pad;
    (lo - d, hi + d)
}

pub(crate) fn fmt_tick(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else if a >= 1.0 {
        let s = format!("{x:.1}");
        s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
    } else if a >= 0.001 {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').to_string()
    } else {
        format!("{x:.0e}")
    }
}

/// The trade-off figure: normalised fronts of the architectures (log x),
/// the base vehicle at (1, 1), S★ (●), S▲ (▲), S■ (■) and the line
/// NOx = 0.1·NOx₀.
pub fn tradeoff_svg(path: &Path, title: &str, series: &[FrontSeries]) -> Result<(), PlotError> {
    if series.is_empty() {
        return Err(PlotError::Data(format!(
            "{}: no front to plot",
            path.display()
        )));
    }
    finish(path, draw_tradeoff(path, title, series))
}

fn draw_tradeoff(path: &Path, title: &str, series: &[FrontSeries]) -> DrawResult {
    let root = canvas(path)?;
    let points = series
        .iter()
        .flat_map(|s| s.pareto.iter().chain(&s.dominated).copied());
    let (mut chart, (y0, y1)) = front_axes(&root, (title, 24), points, 0.06)?;
    chart
        .draw_series(DashedLineSeries::new(
            vec![(0.1, y0), (0.1, y1)],
            6,
            4,
            BLACK.mix(0.5).stroke_width(1),
        ))?
        .label("NOx = 0.1·NOx₀ (S▲ target)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], BLACK.mix(0.5)));
    for s in series {
        let c = arch_color(s.arch);
        chart
            .draw_series(LineSeries::new(s.pareto.iter().copied(), c.stroke_width(2)))?
            .label(s.arch.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(2)));
        chart.draw_series(s.pareto.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        chart.draw_series(
            s.dominated
                .iter()
                .map(|&p| Circle::new(p, 3, c.mix(0.6).stroke_width(1))),
        )?;
        if let Some(p) = s.star {
            chart.draw_series([
                Circle::new(p, 7, c.filled()),
                Circle::new(p, 7, BLACK.stroke_width(1)),
            ])?;
        }
        if let Some(p) = s.triangle {
            chart.draw_series([TriangleMarker::new(p, 11, BLACK.filled())])?;
            chart.draw_series([TriangleMarker::new(p, 8, c.filled())])?;
        }
        if let Some(p) = s.square {
            chart.draw_series([
                EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], c.filled())
            ])?;
            chart.draw_series([
                EmptyElement::at(p) + Rectangle::new([(-6, -6), (6, 6)], BLACK.stroke_width(1))
            ])?;
        }
    }
    chart
        .draw_series([Cross::new((1.0, 1.0), 9, BLACK.stroke_width(3))])?
        .label("base vehicle (1, 1)")
        .legend(|(x, y)| Cross::new((x + 11, y), 6, BLACK.stroke_width(3)));
    let k = BLACK;
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label("S★: least H2 (λ_N = 0)")
        .legend(move |(x, y)| Circle::new((x + 11, y), 6, k.filled()));
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label("S▲: NOx = 0.1·NOx₀")
        .legend(move |(x, y)| TriangleMarker::new((x + 11, y), 8, k.filled()));
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label("S■: least NOx")
        .legend(move |(x, y)| Rectangle::new([(x + 6, y - 5), (x + 16, y + 5)], k.filled()));
    draw_legend(&mut chart, 0.9)?;
    root.present()?;
    Ok(())
}

/// A white canvas of the house size, drawn into the SVG file `path`.
pub(super) fn canvas(path: &Path) -> DrawResult<DrawingArea<SVGBackend<'_>, Shift>> {
    super::fonts::register()?;
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    Ok(root)
}

/// A chart on a canvas of backend `DB` with the axes `X` × `Y`.
pub(crate) type HouseChart<'c, DB, X, Y> = ChartContext<
    'c,
    DB,
    Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>,
>;

/// The chart of every figure on `area`: the caption (text, font size), the
/// house margin and x label area, a y label area of `y_label_px`, and the
/// axes `x` × `y`.
pub(crate) fn house_chart<'c, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &DrawingArea<DB, Shift>,
    (title, caption_px): (&str, u32),
    y_label_px: u32,
    x: X,
    y: Y,
) -> DrawResult<HouseChart<'c, DB, X, Y>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .caption(title, (FONT, caption_px))
        .margin(18)
        .x_label_area_size(55)
        .y_label_area_size(y_label_px)
        .build_cartesian_2d(x, y)?)
}

/// A chart of normalised fronts: log NOx/NOx₀ against H2/H2₀.
pub(crate) type FrontChart<'c, DB> =
    ChartContext<'c, DB, Cartesian2d<LogCoord<f64>, RangedCoordf64>>;

/// The axes of a chart of normalised fronts, mesh drawn: NOx/NOx₀ on a log
/// scale (0.1 and 1 always in range) against H2/H2₀ (1 always in range,
/// `y_pad` of headroom). Returns the chart and its H2/H2₀ range.
pub(crate) fn front_axes<'c, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: (&str, u32),
    points: impl Iterator<Item = (f64, f64)> + Clone,
    y_pad: f64,
) -> DrawResult<(FrontChart<'c, DB>, (f64, f64))>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = log_range(points.clone().map(|p| p.0), &[0.1, 1.0]);
    let (y0, y1) = lin_range(points.map(|p| p.1), &[1.0], y_pad);
    let mut chart = house_chart(area, title, 75, (x0..x1).log_scale(), y0..y1)?;
    house_mesh(
        chart
            .configure_mesh()
            .x_desc("NOx / NOx₀ (–, log scale)")
            .y_desc("H2 / H2₀ (–)")
            .x_label_formatter(&|x| fmt_tick(*x))
            .y_label_formatter(&|y| format!("{y:.2}")),
        0.12,
    )
    .draw()?;
    Ok((chart, (y0, y1)))
}

/// The axes of every chart: fonts, no minor grid, a light major grid
/// (`bold` its opacity).
pub(crate) fn house_mesh<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    bold: f64,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB> {
    mesh.label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(bold))
}

/// The legend of every chart: upper right, on a translucent white box.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    background: f64,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    draw_legend_at(chart, background, SeriesLabelPosition::UpperRight)
}

/// The house legend at `position`.
pub(crate) fn draw_legend_at<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    background: f64,
    position: SeriesLabelPosition,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT, 15))
        .background_style(WHITE.mix(background))
        .border_style(BLACK.mix(0.4))
        .margin(10)
        .draw()?;
    Ok(())
}

/// Overlaid histograms (one per group, same bins), x in percent.
pub fn histogram_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    groups: &[(Arch, Vec<f64>)],
    bins: usize,
) -> Result<(), PlotError> {
    let finite = |v: &Vec<f64>| {
        v.iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect::<Vec<_>>()
    };
    let groups: Vec<(Arch, Vec<f64>)> = groups.iter().map(|(a, v)| (*a, finite(v))).collect();
    if groups.iter().all(|g| g.1.is_empty()) {
        return Err(PlotError::Data(format!(
            "{}: no values to plot",
            path.display()
        )));
    }
    finish(
        path,
        draw_histogram(path, title, x_label, &groups, bins.max(1)),
    )
}

fn draw_histogram(
    path: &Path,
    title: &str,
    x_label: &str,
    groups: &[(Arch, Vec<f64>)],
    bins: usize,
) -> DrawResult {
    let (lo, hi) = lin_range(groups.iter().flat_map(|g| g.1.iter().copied()), &[], 0.02);
    let w = (hi - lo) / bins as f64;
    let bin = |x: f64| (((x - lo) / w).floor() as usize).min(bins - 1);
    let counts: Vec<Vec<usize>> = groups
        .iter()
        .map(|(_, v)| {
            let mut c = vec![0; bins];
            v.iter().for_each(|&x| c[bin(x)] += 1);
            c
        })
        .collect();
    let ymax = counts.iter().flatten().copied().max().unwrap_or(1).max(1) as u32;
    let root = canvas(path)?;
    let mut chart = house_chart(&root, (title, 24), 70, lo..hi, 0u32..(ymax + ymax / 5 + 1))?;
    house_mesh(
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("missions")
            .x_label_formatter(&|x| fmt_tick(*x)),
        0.12,
    )
    .draw()?;
    // Bars side by side within each bin, one slot per group.
    let k = groups.len().max(1) as f64;
    let slot = w * 0.9 / k;
    for (g, ((arch, v), c)) in groups.iter().zip(&counts).enumerate() {
        let col = arch_color(*arch);
        let x_of = |i: usize| lo + i as f64 * w + 0.05 * w + g as f64 * slot;
        let bars = c.iter().enumerate().filter(|(_, n)| **n > 0).map(|(i, n)| {
            Rectangle::new(
                [(x_of(i), 0), (x_of(i) + slot, *n as u32)],
                col.mix(0.8).filled(),
            )
        });
        chart
            .draw_series(bars)?
            .label(format!("{} (n = {})", arch.name(), v.len()))
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 18, y + 6)], col.mix(0.8).filled())
            });
    }
    draw_legend(&mut chart, 0.9)?;
    root.present()?;
    Ok(())
}

/// A scatter plot of groups of (x, y) points.
pub fn scatter_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    groups: &[(Arch, Vec<(f64, f64)>)],
) -> Result<(), PlotError> {
    let ok = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let groups: Vec<(Arch, Vec<(f64, f64)>)> = groups
        .iter()
        .map(|(a, v)| (*a, v.iter().filter(ok).copied().collect()))
        .collect();
    if groups.iter().all(|g| g.1.is_empty()) {
        return Err(PlotError::Data(format!(
            "{}: no points to plot",
            path.display()
        )));
    }
    finish(path, draw_scatter(path, title, x_label, y_label, &groups))
}

fn draw_scatter(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    groups: &[(Arch, Vec<(f64, f64)>)],
) -> DrawResult {
    let (x0, x1) = lin_range(
        groups.iter().flat_map(|g| g.1.iter().map(|p| p.0)),
        &[],
        0.05,
    );
    let (y0, y1) = lin_range(
        groups.iter().flat_map(|g| g.1.iter().map(|p| p.1)),
        &[0.0],
        0.08,
    );
    let root = canvas(path)?;
    let mut chart = house_chart(&root, (title, 24), 75, x0..x1, y0..y1)?;
    house_mesh(
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|x| fmt_tick(*x))
            .y_label_formatter(&|y| fmt_tick(*y)),
        0.12,
    )
    .draw()?;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.4)))?;
    for (arch, pts) in groups {
        let c = arch_color(*arch);
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.mix(0.75).filled())))?
            .label(arch.name())
            .legend(move |(x, y)| Circle::new((x + 9, y), 5, c.filled()));
    }
    draw_legend(&mut chart, 0.9)?;
    root.present()?;
    Ok(())
}
