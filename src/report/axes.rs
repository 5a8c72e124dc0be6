//! The axes every chart shares: ranges, tick labels, log-scale ticks
//! (decades and intermediates, each labelled once), titles that wrap, the
//! house chart and mesh, and the axes of normalised fronts.

use super::plots::DrawResult;
use super::style::{px, text, LABEL_PT, TEXT_PT, TITLE_PT};
use plotters::chart::{ChartContext, MeshStyle};
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::AsRangedCoord;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The positive, finite range of `values` and `must`, widened by the factor
/// `pad` on both sides ((0.01, 10) without values).
pub(crate) fn log_range(values: impl Iterator<Item = f64>, must: &[f64], pad: f64) -> (f64, f64) {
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
    (lo / pad, hi * pad)
}

/// The finite range of `values` and `must`, widened by the share `pad` of
/// its span on both sides (± 0.5 around a single value, (0, 1) without values).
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

/// A tick label: integers without decimals, small numbers with up to four.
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

/// Ticks of a log axis over `[lo, hi]`: labelled ticks at the decades (and
/// at 2 and 5 times them when the axis spans less than 2.5 decades, also 3
/// below 1.3 decades) and unlabelled ticks at the other multiples 1…9 of
/// each decade. Each value occurs once.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let decades = (hi / lo).log10();
    let labelled: &[u32] = if decades < 1.3 {
        &[1, 2, 3, 5]
    } else if decades < 2.5 {
        &[1, 2, 5]
    } else {
        &[1]
    };
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        for m in 1..=9u32 {
            let v = f64::from(m) * 10f64.powi(k);
            if v < lo || v > hi {
                continue;
            }
            if labelled.contains(&m) {
                bold.push(v);
            } else {
                light.push(v);
            }
        }
    }
    (bold, light)
}

/// Draws `title` at the top of `area` (wrapped at spaces to its width) and
/// returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> DrawResult<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    titled_in(area, title, TITLE_PT)
}

/// [`titled`] in `points` pt (the captions of panels).
pub(crate) fn titled_in<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    points: f64,
) -> DrawResult<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    if title.is_empty() {
        return Ok(area.clone());
    }
    let style = text(points);
    let (w, _) = area.dim_in_pixel();
    let fits = |s: &str| {
        style
            .font
            .box_size(s)
            .map_or(true, |b| b.0 + 2 * px(4.0) as u32 <= w)
    };
    let mut lines: Vec<String> = Vec::new();
    for word in title.split(' ') {
        match lines.last_mut() {
            Some(l) if fits(&format!("{l} {word}")) => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    let line_h = px(points * 1.3);
    let centred = style.pos(Pos::new(HPos::Center, VPos::Top));
    for (i, l) in lines.iter().enumerate() {
        let at = (w as i32 / 2, px(3.0) + i as i32 * line_h);
        area.draw(&Text::new(l.clone(), at, centred.clone()))?;
    }
    let (_, rest) = area.split_vertically(px(4.0) + lines.len() as i32 * line_h);
    Ok(rest)
}

/// A chart on a canvas of backend `DB` with the axes `X` × `Y`.
pub(crate) type HouseChart<'c, DB, X, Y> = ChartContext<
    'c,
    DB,
    Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>,
>;

/// The chart of every figure on `area`: the house margin and x label area,
/// a y label area of `y_label_pt`, and the axes `x` × `y`.
pub(crate) fn house_chart<'c, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &DrawingArea<DB, Shift>,
    y_label_pt: f64,
    x: X,
    y: Y,
) -> DrawResult<HouseChart<'c, DB, X, Y>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .margin(px(6.0))
        .x_label_area_size(px(2.6 * TEXT_PT + 6.0))
        .y_label_area_size(px(y_label_pt))
        .build_cartesian_2d(x, y)?)
}

/// The axes of every chart: fonts, at most six labels per axis, ticks and
/// axis lines at print size, faint minor lines, a light major grid (`bold`
/// its opacity).
pub(crate) fn house_mesh<'m, 'a, 'b, X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    bold: f64,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB> {
    mesh.label_style(text(TEXT_PT))
        .axis_desc_style(text(LABEL_PT))
        .x_labels(6)
        .y_labels(6)
        .max_light_lines(0)
        .set_all_tick_mark_size(px(2.5))
        .axis_style(BLACK.stroke_width(px(0.6) as u32))
        .light_line_style(BLACK.mix(bold * 0.4))
        .bold_line_style(BLACK.mix(bold).stroke_width(px(0.4) as u32))
}

/// A chart of normalised fronts: log NOx/NOx₀ (with [`log_ticks`]) against H2/H2₀.
pub(crate) type FrontChart<'c, DB> =
    ChartContext<'c, DB, Cartesian2d<WithKeyPoints<LogCoord<f64>>, RangedCoordf64>>;

/// The axes of a chart of normalised fronts, mesh drawn: NOx/NOx₀ over `x`
/// on a log scale against H2/H2₀ over `y`.
pub(crate) fn front_axes<'c, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> DrawResult<FrontChart<'c, DB>>
where
    DB::ErrorType: 'static,
{
    let (bold, light) = log_ticks(x0, x1);
    let x = (x0..x1)
        .log_scale()
        .with_key_points(bold)
        .with_light_points(light);
    let mut chart = house_chart(area, 4.6 * TEXT_PT, x, y0..y1)?;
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
    Ok(chart)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_label_each_value_once() {
        let (bold, light) = log_ticks(0.25, 4.2);
        let labels: Vec<String> = bold.iter().map(|v| fmt_tick(*v)).collect();
        assert_eq!(labels, ["0.3", "0.5", "1", "2", "3"]);
        assert_eq!(light.len(), 6, "0.4, 0.6–0.9 and 4: {light:?}");
        let mut all: Vec<f64> = bold.iter().chain(&light).copied().collect();
        all.sort_by(f64::total_cmp);
        all.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * b.abs());
        assert_eq!(all.len(), bold.len() + light.len(), "no tick twice");
    }

    #[test]
    fn wide_log_axes_label_only_decades() {
        let (bold, light) = log_ticks(0.004, 40.0);
        let labels: Vec<String> = bold.iter().map(|v| fmt_tick(*v)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10"]);
        assert!(light.iter().any(|v| (v - 0.005).abs() < 1e-12));
    }

    #[test]
    fn ranges_pad_and_keep_what_they_must() {
        let (lo, hi) = lin_range([2.0, 4.0].into_iter(), &[], 0.1);
        assert!((lo - 1.8).abs() < 1e-12 && (hi - 4.2).abs() < 1e-12);
        let (lo, hi) = log_range([0.5].into_iter(), &[0.1, 1.0], 2.0);
        assert!((lo - 0.05).abs() < 1e-12 && (hi - 2.0).abs() < 1e-12);
    }
}
