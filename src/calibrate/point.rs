//! One evaluation of the objective: a parameter point → vehicle → hard
//! constraints → the paper's cycles → target KPIs → cost.
//!
//! cost(x) = Σ_i w_i·((y_i(x) − t_i)/tol_i)² when every constraint holds,
//! else [`INFEASIBLE_COST`] plus the constraint violations (so the search
//! is pushed back into the feasible region).

use super::apply::apply;
use super::spec::{CalibrationSpec, GridSpec};
use crate::cycle::Cycle;
use crate::paper::{run_cycle, PaperCycle};
use crate::parallel::try_map;
use crate::vehicle::VehicleParams;
use std::path::Path;

/// Cost of a point that breaks a hard constraint or cannot be evaluated.
pub const INFEASIBLE_COST: f64 = 1e6;

/// The result of one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointResult {
    /// Parameter values, in spec order.
    pub x: Vec<f64>,
    /// Target KPI values, in spec order (NaN when not evaluated).
    pub y: Vec<f64>,
    /// Constraint quantities, in spec order (NaN when not evaluated).
    pub c: Vec<f64>,
    /// The cost.
    pub cost: f64,
    /// Whether every constraint holds and every KPI was computed.
    pub feasible: bool,
    /// Why the point is infeasible (empty when feasible).
    pub note: String,
}

impl PointResult {
    /// |y_i − t_i|/tol_i of every target (NaN when not evaluated).
    pub fn scaled_residuals(&self, spec: &CalibrationSpec) -> Vec<f64> {
        self.y
            .iter()
            .zip(&spec.targets)
            .map(|(y, t)| (y - t.value) / t.tol)
            .collect()
    }

    /// Whether target `i` is met.
    pub fn met(&self, spec: &CalibrationSpec, i: usize) -> bool {
        let t = &spec.targets[i];
        (self.y[i] - t.value).abs() <= t.tol
    }
}

/// What every evaluation shares.
pub struct Evaluator<'a> {
    /// The spec.
    pub spec: &'a CalibrationSpec,
    /// The vehicle the parameters are set into.
    pub base: &'a VehicleParams,
    /// Where measured-map paths of `base` are resolved.
    pub base_dir: &'a Path,
    /// The cycles the targets need.
    pub cycles: Vec<(PaperCycle, Cycle)>,
}

impl Evaluator<'_> {
    /// Evaluates one point on `grid`.
    pub fn evaluate(&self, x: &[f64], grid: &GridSpec) -> PointResult {
        let n_t = self.spec.targets.len();
        let n_c = self.spec.constraints.len();
        let mut r = PointResult {
            x: x.to_vec(),
            y: vec![f64::NAN; n_t],
            c: vec![f64::NAN; n_c],
            cost: INFEASIBLE_COST,
            feasible: false,
            note: String::new(),
        };
        let params = match apply(self.base, self.base_dir, &self.spec.parameters, x) {
            Ok(p) => self.spec.search.convention.apply(&p),
            Err(e) => {
                r.note = e;
                return r;
            }
        };
        let (violation, notes) = self.constraints(&params, &mut r.c);
        if violation > 0.0 {
            r.cost += violation;
            r.note = notes.join("; ");
            return r;
        }
        let settings = grid.settings();
        let runs = try_map(&self.cycles, |(which, cycle)| {
            run_cycle(&params, &settings, *which, cycle)
        });
        let runs = match runs {
            Ok(runs) => runs,
            Err(e) => {
                r.note = e.to_string();
                return r;
            }
        };
        for (y, t) in r.y.iter_mut().zip(&self.spec.targets) {
            *y = t.kpi.value(&runs).unwrap_or(f64::NAN);
        }
        if let Some(i) = r.y.iter().position(|y| !y.is_finite()) {
            r.note = format!("{} could not be computed", self.spec.targets[i].kpi);
            return r;
        }
        r.cost = r
            .scaled_residuals(self.spec)
            .iter()
            .zip(&self.spec.targets)
            .map(|(s, t)| t.weight * s * s)
            .sum();
        r.feasible = true;
        r
    }

    /// Fills the constraint quantities; returns the summed relative
    /// violation and a message per violated constraint.
    fn constraints(&self, params: &VehicleParams, c: &mut [f64]) -> (f64, Vec<String>) {
        let mut total = 0.0;
        let mut notes = Vec::new();
        for (v, k) in c.iter_mut().zip(&self.spec.constraints) {
            *v = k.quantity.of(params);
            let (lo, hi) = (
                k.min.unwrap_or(f64::NEG_INFINITY),
                k.max.unwrap_or(f64::INFINITY),
            );
            if !(lo..=hi).contains(v) {
                let scale = v.abs().max(1e-9);
                total += if v.is_nan() {
                    1.0
                } else {
                    ((lo - *v).max(*v - hi) / scale).max(1e-9)
                };
                notes.push(format!(
                    "{} = {} outside [{}, {}]",
                    k.quantity.name(),
                    super::num(*v),
                    lo,
                    hi
                ));
            }
        }
        (total, notes)
    }
}
