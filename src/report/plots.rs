//! What the figures share: their errors, the colour and line of each
//! architecture, and the normalised front of one architecture
//! ([`FrontSeries`], drawn by [`super::tradeoff`]).

use super::style::Line;
use crate::ocp::OperatingPoint;
use crate::pareto::{pareto_points, parse_front_csv, Front, FrontRow};
use crate::vehicle::Arch;
use plotters::prelude::*;
use plotters::style::full_palette;
use std::path::Path;

/// Errors of the plot module.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing or writing a figure failed.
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

/// Colour of an architecture (stable across figures).
pub fn arch_color(arch: Arch) -> RGBColor {
    match arch {
        Arch::Parallel => full_palette::BLUE_700,
        Arch::Series => full_palette::ORANGE_800,
        Arch::Mixed => full_palette::RED_700,
        Arch::Base => BLACK,
    }
}

/// Line of an architecture's front: mixed solid, series dashed, parallel
/// dotted (told apart in grey-scale print too).
pub fn arch_line(arch: Arch) -> Line {
    let c = arch_color(arch);
    match arch {
        Arch::Series => Line::dashed(c, 1.1, (3.5, 1.8)),
        Arch::Parallel => Line::dashed(c, 1.1, (1.2, 1.2)),
        Arch::Mixed | Arch::Base => Line::solid(c, 1.1),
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
    /// S⁻⁻ (NOx = NOx₀), when the front spans NOx₀.
    pub equal_nox: Option<(f64, f64)>,
}

/// S⁻⁻ on normalised Pareto points sorted by x: H2/H2₀ at NOx/NOx₀ = 1 by
/// linear interpolation between the neighbouring points (as
/// [`crate::pareto::interpolate_at_nox`] reads it for the KPI), `None`
/// where the front does not span 1.
pub fn equal_nox_point(pareto: &[(f64, f64)]) -> Option<(f64, f64)> {
    let i = pareto.partition_point(|p| p.0 <= 1.0);
    if i == 0 {
        return None;
    }
    let a = pareto[i - 1];
    if a.0 == 1.0 {
        return Some(a);
    }
    let b = *pareto.get(i)?;
    let t = (1.0 - a.0) / (b.0 - a.0);
    Some((1.0, a.1 + t * (b.1 - a.1)))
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
            equal_nox: equal_nox_point(&pareto),
            dominated,
            star: Some(xy(&front.points[front.star])),
            square: Some(xy(&front.points[front.square])),
            triangle: front
                .triangle_reachable
                .then(|| (front.triangle_nox_g / nox_0_g, front.triangle_h2_g / h2_0_g)),
            pareto,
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
            equal_nox: equal_nox_point(&pareto),
            pareto,
            dominated: rows.iter().filter(|r| !r.pareto).map(xy).collect(),
            star,
            square,
            triangle,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_nox_point_interpolates_at_base_nox_and_needs_a_spanning_front() {
        let f = [(0.5, 1.2), (0.8, 1.1), (1.2, 0.9), (2.0, 0.8)];
        let (x, y) = equal_nox_point(&f).unwrap();
        assert!((x - 1.0).abs() < 1e-12 && (y - 1.0).abs() < 1e-12, "{y}");
        assert_eq!(equal_nox_point(&f[2..]), None, "front right of NOx₀");
        assert_eq!(equal_nox_point(&f[..2]), None, "front left of NOx₀");
        assert_eq!(equal_nox_point(&[(1.0, 0.7)]), Some((1.0, 0.7)));
    }
}
