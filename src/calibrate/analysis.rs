//! After the search: one-at-a-time sensitivities of every target KPI to
//! every parameter, and the targets that conflict.
//!
//! Sensitivity of KPI j to parameter i (central difference on the search
//! grid, step h = `sensitivity_step`·(max_i − min_i), clamped into the box):
//! S_ij = (y_j(x + h·e_i) − y_j(x − h·e_i)) / (x_i⁺ − x_i⁻), reported as the
//! change of y_j over 10 % of parameter i's range.
//!
//! Two targets conflict when feasible evaluations of the search met each of
//! them but none met both, or when, at the best point, their descent
//! directions d_j = −r_j·∇r_j (r_j = (y_j − t_j)/tol_j, ∇ over the unit
//! cube) point against each other (cos(d_j, d_k) < 0) while neither is met.
//! A target that no feasible evaluation met is out of reach within the
//! bounds and constraints ([`unreachable`]).

use super::log::{Entry, Phase};
use super::point::PointResult;
use super::spec::CalibrationSpec;

/// The sensitivity matrix at a point.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    /// dy_j per 10 % of parameter i's range: `per_tenth[i][j]` (NaN when a
    /// neighbour was infeasible).
    pub per_tenth: Vec<Vec<f64>>,
}

impl Sensitivity {
    /// From the evaluated neighbours `(x⁻, x⁺)` of each parameter and the
    /// centre `x` on the same grid: central differences where both
    /// neighbours are feasible, one-sided (against the centre) where only
    /// one is (the best point often sits on a constraint).
    pub fn from_pairs(
        spec: &CalibrationSpec,
        centre: &PointResult,
        pairs: &[(PointResult, PointResult)],
    ) -> Self {
        let per_tenth = pairs
            .iter()
            .zip(&spec.parameters)
            .enumerate()
            .map(|(i, ((lo, hi), p))| {
                let (a, b) = match (lo.feasible, hi.feasible) {
                    (true, true) => (Some(lo), Some(hi)),
                    (true, false) => (Some(lo), Some(centre)),
                    (false, true) => (Some(centre), Some(hi)),
                    (false, false) => (None, None),
                };
                (0..spec.targets.len())
                    .map(|j| match (a, b) {
                        (Some(a), Some(b)) if b.x[i] > a.x[i] && centre.feasible => {
                            (b.y[j] - a.y[j]) / (b.x[i] - a.x[i]) * 0.1 * (p.max - p.min)
                        }
                        _ => f64::NAN,
                    })
                    .collect()
            })
            .collect();
        Self { per_tenth }
    }

    /// ∂r_j/∂u_i with r_j scaled by its tolerance (u: the unit cube).
    fn scaled_gradient(&self, spec: &CalibrationSpec, j: usize) -> Vec<f64> {
        self.per_tenth
            .iter()
            .map(|row| row[j] * 10.0 / spec.targets[j].tol)
            .collect()
    }
}

/// One conflicting pair of targets.
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    /// Indices of the two targets.
    pub pair: (usize, usize),
    /// Feasible search evaluations that met the first, the second, both.
    pub met: (usize, usize, usize),
    /// The best max(|r_a|, |r_b|) over the search, and its evaluation index.
    pub best_joint: (f64, usize),
    /// Cosine of the descent directions at the best point (NaN when unknown).
    pub cosine: f64,
}

fn cosine(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let na: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    dot / (na * nb)
}

/// The conflicting pairs among the targets.
pub fn conflicts(
    spec: &CalibrationSpec,
    entries: &[Entry],
    best: &PointResult,
    sens: &Sensitivity,
) -> Vec<Conflict> {
    let search: Vec<(usize, &PointResult)> = entries
        .iter()
        .enumerate()
        .filter(|(_, e)| e.phase == Phase::Search && e.point.feasible)
        .map(|(i, e)| (i, &e.point))
        .collect();
    let r_best = best.scaled_residuals(spec);
    let descent = |j: usize| -> Vec<f64> {
        sens.scaled_gradient(spec, j)
            .iter()
            .map(|g| -r_best[j] * g)
            .collect()
    };
    let n = spec.targets.len();
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let met_a = search.iter().filter(|(_, p)| p.met(spec, a)).count();
            let met_b = search.iter().filter(|(_, p)| p.met(spec, b)).count();
            let both = search
                .iter()
                .filter(|(_, p)| p.met(spec, a) && p.met(spec, b))
                .count();
            let best_joint = search
                .iter()
                .map(|(i, p)| {
                    let r = p.scaled_residuals(spec);
                    (r[a].abs().max(r[b].abs()), *i)
                })
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .unwrap_or((f64::NAN, 0));
            let cos = if best.met(spec, a) || best.met(spec, b) {
                f64::NAN
            } else {
                cosine(&descent(a), &descent(b))
            };
            let never_together = met_a > 0 && met_b > 0 && both == 0;
            if never_together || cos < 0.0 {
                out.push(Conflict {
                    pair: (a, b),
                    met: (met_a, met_b, both),
                    best_joint,
                    cosine: cos,
                });
            }
        }
    }
    out
}

/// A target that no feasible search evaluation met.
#[derive(Clone, Debug, PartialEq)]
pub struct Unreachable {
    /// Index of the target.
    pub target: usize,
    /// The smallest |r|/tol over the search, and its evaluation index.
    pub closest: (f64, usize),
}

/// The targets out of reach of the search.
pub fn unreachable(spec: &CalibrationSpec, entries: &[Entry]) -> Vec<Unreachable> {
    let feasible: Vec<(usize, &PointResult)> = entries
        .iter()
        .enumerate()
        .filter(|(_, e)| e.phase == Phase::Search && e.point.feasible)
        .map(|(i, e)| (i, &e.point))
        .collect();
    (0..spec.targets.len())
        .filter(|&j| !feasible.iter().any(|(_, p)| p.met(spec, j)))
        .map(|j| Unreachable {
            target: j,
            closest: feasible
                .iter()
                .map(|(i, p)| (p.scaled_residuals(spec)[j].abs(), *i))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap_or((f64::NAN, 0)),
        })
        .collect()
}

/// The constraints the point sits on: within 1 % of the bound's magnitude.
pub fn active_constraints(spec: &CalibrationSpec, p: &PointResult) -> Vec<String> {
    spec.constraints
        .iter()
        .zip(&p.c)
        .filter(|(k, v)| {
            let near =
                |b: Option<f64>| b.is_some_and(|b| (*v - b).abs() <= 0.01 * b.abs().max(1e-9));
            near(k.min) || near(k.max)
        })
        .map(|(k, v)| format!("{} = {}", k.quantity.name(), super::num(*v)))
        .collect()
}

/// The `k` best distinct feasible search points, best first.
pub fn best_search_points(entries: &[Entry], k: usize) -> Vec<PointResult> {
    let mut pts: Vec<&PointResult> = entries
        .iter()
        .filter(|e| e.phase == Phase::Search && e.point.feasible)
        .map(|e| &e.point)
        .collect();
    pts.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    let mut out: Vec<PointResult> = Vec::new();
    for p in pts {
        if out.len() == k {
            break;
        }
        if !out.iter().any(|q| q.x == p.x) {
            out.push(p.clone());
        }
    }
    out
}

/// The neighbours x ± h·e_i of every parameter, clamped into the box.
pub fn neighbours(spec: &CalibrationSpec, x: &[f64]) -> Vec<(Vec<f64>, Vec<f64>)> {
    spec.parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let h = spec.search.sensitivity_step * (p.max - p.min);
            let mut lo = x.to_vec();
            let mut hi = x.to_vec();
            lo[i] = (x[i] - h).max(p.min);
            hi[i] = (x[i] + h).min(p.max);
            (lo, hi)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_directions_have_negative_cosine() {
        assert!((cosine(&[1.0, 0.0], &[-1.0, 0.0]) + 1.0).abs() < 1e-12);
        assert!(cosine(&[1.0, 1.0], &[1.0, 0.0]) > 0.0);
    }
}
