//! The pooled cloud of normalised fronts and its median front.
//!
//! Each mission's front, normalised by its base vehicle (x = NOx/NOx₀,
//! y = H2/H2₀), defines h(x): the least H2 of a calibration with at most
//! NOx x, read off the front as [`interpolate_at_nox`] reads S▲ and S⁻⁻
//! (linear between neighbouring non-dominated points; H2(S★) for x beyond
//! S★). Below the front's least NOx (S■) h(x) does not exist. On a
//! log-spaced grid of x the median and quartiles of h(x) are taken over
//! the missions whose front reaches x, where at least half of them do.

use super::AnalyseError;
use crate::ocp::OperatingPoint;
use crate::pareto::{interpolate_at_nox, pareto_points, parse_front_csv};
use crate::report::tables::percentile;
use crate::study::{StudyDir, StudyRow};
use std::path::Path;

/// Grid points of the median front.
const GRID_POINTS: usize = 80;

/// One normalised front: every solved point as (NOx/NOx₀, H2/H2₀).
#[derive(Clone, Debug)]
pub struct NormFront {
    /// Points with the normalised values in `h2_g` and `nox_g`.
    points: Vec<OperatingPoint>,
}

impl NormFront {
    /// A front of normalised (x, y) points.
    pub fn new(xy: &[(f64, f64)]) -> Self {
        let points = xy
            .iter()
            .map(|&(x, y)| OperatingPoint {
                weight: f64::NAN,
                h2_g: y,
                nox_g: x,
                final_soc: f64::NAN,
                j0_g: f64::NAN,
                forward_cost_g: f64::NAN,
                choices: Vec::new(),
                transitions: 0,
            })
            .collect();
        Self { points }
    }

    /// The non-dominated points by increasing x, as (x, y).
    pub fn pareto(&self) -> Vec<(f64, f64)> {
        pareto_points(&self.points)
            .into_iter()
            .map(|p| (p.nox_g, p.h2_g))
            .collect()
    }

    /// h(x), None below the least NOx of the front.
    pub fn h2_at(&self, x: f64) -> Option<f64> {
        let least = self
            .points
            .iter()
            .map(|p| p.nox_g)
            .fold(f64::INFINITY, f64::min);
        (x >= least).then(|| interpolate_at_nox(&self.points, x).0)
    }
}

/// Reads the fronts of `rows` (one architecture) from the study folder.
pub fn read_fronts(dir: &Path, rows: &[&StudyRow]) -> Result<Vec<NormFront>, AnalyseError> {
    let study = StudyDir(dir.to_path_buf());
    if !study.fronts().is_dir() {
        return Err(AnalyseError::NoFronts {
            path: study.fronts().display().to_string(),
        });
    }
    rows.iter()
        .map(|r| {
            let p = study.front_file(&r.key.mission_id, r.key.arch);
            let text = std::fs::read_to_string(&p).map_err(|cause| AnalyseError::Io {
                path: p.display().to_string(),
                cause,
            })?;
            let front = parse_front_csv(&text).map_err(|reason| AnalyseError::Corrupt {
                path: p.display().to_string(),
                reason,
            })?;
            let xy: Vec<(f64, f64)> = front
                .iter()
                .filter(|f| f.nox_norm.is_finite() && f.h2_norm.is_finite())
                .map(|f| (f.nox_norm, f.h2_norm))
                .collect();
            if xy.is_empty() {
                return Err(AnalyseError::Corrupt {
                    path: p.display().to_string(),
                    reason: "no point with finite h2_norm and nox_norm".into(),
                });
            }
            Ok(NormFront::new(&xy))
        })
        .collect()
}

/// The median front and its quartiles on a grid of x.
#[derive(Clone, Debug, PartialEq)]
pub struct MedianFront {
    /// x = NOx/NOx₀ (increasing).
    pub x: Vec<f64>,
    /// First quartile of h(x).
    pub p25: Vec<f64>,
    /// Median of h(x).
    pub p50: Vec<f64>,
    /// Third quartile of h(x).
    pub p75: Vec<f64>,
    /// Share of the fronts that reach x.
    pub reached: Vec<f64>,
}

/// The median front over `fronts` on GRID_POINTS log-spaced x between the
/// least NOx of any front and the largest NOx of any S★ (see the module
/// documentation); only the x that half of the fronts reach are kept.
pub fn median_front(fronts: &[NormFront]) -> MedianFront {
    let pareto: Vec<Vec<(f64, f64)>> = fronts.iter().map(NormFront::pareto).collect();
    let lo = pareto
        .iter()
        .filter_map(|p| p.first().map(|q| q.0))
        .filter(|x| *x > 0.0)
        .fold(f64::INFINITY, f64::min);
    let hi = pareto
        .iter()
        .filter_map(|p| p.last().map(|q| q.0))
        .fold(f64::NEG_INFINITY, f64::max);
    let mut out = MedianFront {
        x: Vec::new(),
        p25: Vec::new(),
        p50: Vec::new(),
        p75: Vec::new(),
        reached: Vec::new(),
    };
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return out;
    }
    let (l0, l1) = (lo.ln(), hi.ln());
    for k in 0..GRID_POINTS {
        let x = (l0 + (l1 - l0) * k as f64 / (GRID_POINTS - 1) as f64)
            .exp()
            .clamp(lo, hi);
        let mut h: Vec<f64> = fronts.iter().filter_map(|f| f.h2_at(x)).collect();
        let reached = h.len() as f64 / fronts.len() as f64;
        if reached < 0.5 {
            continue;
        }
        h.sort_by(f64::total_cmp);
        out.x.push(x);
        out.p25.push(percentile(&h, 0.25));
        out.p50.push(percentile(&h, 0.5));
        out.p75.push(percentile(&h, 0.75));
        out.reached.push(reached);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn h2_at_interpolates_and_is_undefined_below_the_least_nox() {
        let f = NormFront::new(&[(0.05, 1.0), (0.5, 0.6), (0.8, 0.7), (0.2, 0.8)]);
        // (0.8, 0.7) is dominated by (0.5, 0.6)
        assert_eq!(f.pareto(), vec![(0.05, 1.0), (0.2, 0.8), (0.5, 0.6)]);
        assert!((f.h2_at(0.35).unwrap() - 0.7).abs() < 1e-12);
        assert!((f.h2_at(2.0).unwrap() - 0.6).abs() < 1e-12);
        assert_eq!(f.h2_at(0.04), None);
    }

    #[test]
    fn median_of_three_straight_fronts_is_the_middle_one_where_all_reach() {
        // h_k(x) = c_k at every x ≥ 0.1 (one point each at x = 0.1 and 1):
        // with c = 0.5, 0.6, 0.9 the median is 0.6 and the quartiles are
        // 0.55 and 0.75.
        let fronts: Vec<NormFront> = [0.5, 0.6, 0.9]
            .iter()
            .map(|c| NormFront::new(&[(0.1, *c + 0.001), (1.0, *c)]))
            .collect();
        let m = median_front(&fronts);
        assert_eq!(m.x.len(), GRID_POINTS);
        assert!((m.x[0] - 0.1).abs() < 1e-12 && (m.x[GRID_POINTS - 1] - 1.0).abs() < 1e-12);
        let last = GRID_POINTS - 1;
        assert!((m.p50[last] - 0.6).abs() < 1e-12);
        assert!((m.p25[last] - 0.55).abs() < 1e-12);
        assert!((m.p75[last] - 0.75).abs() < 1e-12);
        assert!(m.reached.iter().all(|r| (*r - 1.0).abs() < 1e-12));
    }

    #[test]
    fn grid_points_that_fewer_than_half_reach_are_dropped() {
        let fronts = vec![
            NormFront::new(&[(0.01, 1.0), (1.0, 0.5)]),
            NormFront::new(&[(0.5, 0.9), (1.0, 0.6)]),
            NormFront::new(&[(0.5, 0.9), (1.0, 0.7)]),
        ];
        let m = median_front(&fronts);
        assert!(m.x.iter().all(|x| *x >= 0.5 - 1e-12), "{:?}", m.x);
        assert!(!m.x.is_empty());
    }
}
