//! The calibration spec (TOML): the parameters with their bounds, the
//! published targets with their tolerances, the hard constraints, and the
//! search settings.
//!
//! ```toml
//! [search]
//! max_evals = 300
//! [[parameter]]
//! key = "engine.rich_efficiency_penalty"   # any numeric key of `h2hev vehicle dump`
//! min = 0.05
//! max = 0.35
//! [[target]]
//! kpi = "mountain.mixed.dh2_pct"           # see `targets::Kpi`
//! value = 38.9
//! tol = 11.7
//! [[constraint]]
//! quantity = "peak_engine_efficiency"      # see `anchors::Quantity`
//! min = 0.43
//! max = 0.45
//! ```

use super::anchors::Quantity;
use super::targets::Kpi;
use super::CalibrateError;
use crate::numfmt::Num;
use crate::vehicle::Convention;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The whole spec.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSpec {
    /// Search settings.
    #[serde(default)]
    pub search: Search,
    /// The parameters to vary.
    #[serde(rename = "parameter")]
    pub parameters: Vec<Parameter>,
    /// The published targets.
    #[serde(rename = "target")]
    pub targets: Vec<Target>,
    /// Hard constraints on the model (anchors, physical limits).
    #[serde(rename = "constraint", default)]
    pub constraints: Vec<Constraint>,
}

/// How the search runs.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Search {
    /// Most objective evaluations of the Nelder–Mead search.
    pub max_evals: usize,
    /// Stop when the sample standard deviation of the simplex's costs falls below this.
    pub sd_tolerance: f64,
    /// Size of the initial simplex, as a fraction of each parameter's range.
    pub initial_step: f64,
    /// Modelling convention of every evaluation.
    pub convention: Convention,
    /// How many of the best distinct sets of the search are re-checked on the fine grid.
    pub recheck: usize,
    /// Step of the one-at-a-time sensitivities, as a fraction of each range.
    pub sensitivity_step: f64,
    /// The grid of the search (coarse).
    pub grid: GridSpec,
    /// The grid of the re-check (default: the study's standard grid).
    pub recheck_grid: GridSpec,
}

impl Default for Search {
    fn default() -> Self {
        Self {
            max_evals: 300,
            sd_tolerance: 1e-3,
            initial_step: 0.25,
            convention: Convention::Paper,
            recheck: 3,
            sensitivity_step: 0.05,
            grid: GridSpec::coarse(),
            recheck_grid: GridSpec::standard(),
        }
    }
}

/// The DP and control grid of an evaluation.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// SoC grid step.
    pub soc_step: f64,
    /// Engine torque levels per engine speed.
    pub torque_steps: usize,
    /// Engine speed levels of the series generator set.
    pub speed_steps: usize,
    /// Split levels of the mixed vehicle's electric torque.
    pub split_steps: usize,
    /// Least number of points per front.
    pub points: usize,
}

impl GridSpec {
    /// The coarse grid of the search (about 5 s for the paper's five cycles on 2 cores).
    pub fn coarse() -> Self {
        Self {
            soc_step: 0.004,
            torque_steps: 20,
            speed_steps: 11,
            split_steps: 6,
            points: 10,
        }
    }

    /// The study's standard grid (`h2hev front` defaults).
    pub fn standard() -> Self {
        let s = crate::evaluate::Settings::standard();
        Self {
            soc_step: s.dp.soc_step,
            torque_steps: s.candidates.engine_torque_steps,
            speed_steps: s.candidates.engine_speed_steps,
            split_steps: s.candidates.split_steps,
            points: s.sweep.min_points,
        }
    }

    /// The evaluation settings of this grid.
    pub fn settings(&self) -> crate::evaluate::Settings {
        let mut s = crate::evaluate::Settings::standard();
        s.dp.soc_step = self.soc_step;
        s.candidates.engine_torque_steps = self.torque_steps;
        s.candidates.engine_speed_steps = self.speed_steps;
        s.candidates.split_steps = self.split_steps;
        s.sweep.min_points = self.points;
        s
    }
}

/// How a parameter's value enters the vehicle file.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// The key takes the value.
    #[default]
    Set,
    /// Every element of the key (a number or an array) is multiplied by the
    /// value (e.g. a gear-schedule scale).
    Scale,
}

/// One parameter of the search.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Dotted key of the vehicle file, with `[i]` for an array element,
    /// e.g. `engine.iso_torque_nm[4]`.
    pub key: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Start value (default: the vehicle's value; 1 for `scale`).
    #[serde(default)]
    pub start: Option<f64>,
    /// `set` (default) or `scale`.
    #[serde(default)]
    pub mode: Mode,
}

/// One published target.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// The KPI, e.g. `mountain.mixed.dh2_pct` or `wltc.mixed_vs_base_pct`.
    pub kpi: Kpi,
    /// The published value (in the KPI's unit; 1/0 for yes/no KPIs).
    pub value: f64,
    /// Tolerance: the target is met when |ours − value| ≤ tol.
    pub tol: f64,
    /// Weight in the objective (default 1).
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// A hard constraint: `min ≤ quantity ≤ max`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// The quantity.
    pub quantity: Quantity,
    /// Lower bound (none when absent).
    #[serde(default)]
    pub min: Option<f64>,
    /// Upper bound (none when absent).
    #[serde(default)]
    pub max: Option<f64>,
}

impl CalibrationSpec {
    /// Reads and validates a spec file.
    pub fn load(path: &Path) -> Result<Self, CalibrateError> {
        let text = std::fs::read_to_string(path).map_err(|cause| CalibrateError::Io {
            path: path.display().to_string(),
            cause,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and validates spec text; `path` names it in messages.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, CalibrateError> {
        let spec: Self = toml::from_str(text).map_err(|e| CalibrateError::Spec {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        spec.validate().map_err(|reason| CalibrateError::Spec {
            path: path.display().to_string(),
            reason,
        })?;
        Ok(spec)
    }

    fn validate(&self) -> Result<(), String> {
        if self.parameters.is_empty() || self.targets.is_empty() {
            return Err("needs at least one [[parameter]] and one [[target]]".into());
        }
        for p in &self.parameters {
            if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
                return Err(format!(
                    "parameter `{}`: bounds [{}, {}] must be finite with min < max",
                    p.key,
                    Num(p.min),
                    Num(p.max)
                ));
            }
            if let Some(s) = p.start {
                if !(p.min..=p.max).contains(&s) {
                    return Err(format!(
                        "parameter `{}`: start {} is outside [{}, {}]",
                        p.key,
                        Num(s),
                        Num(p.min),
                        Num(p.max)
                    ));
                }
            }
        }
        if let Some(t) = self
            .targets
            .iter()
            .find(|t| !(t.tol > 0.0 && t.weight >= 0.0 && t.value.is_finite()))
        {
            return Err(format!(
                "target `{}`: needs a finite value, tol > 0 and weight >= 0",
                t.kpi
            ));
        }
        let s = &self.search;
        if s.max_evals < self.parameters.len() + 1 {
            return Err(format!(
                "search.max_evals = {} is below the {} evaluations of the first simplex",
                s.max_evals,
                self.parameters.len() + 1
            ));
        }
        let in_range = |v: f64, hi: f64| v > 0.0 && v <= hi;
        if !in_range(s.initial_step, 1.0) || !in_range(s.sensitivity_step, 0.5) {
            return Err(
                "search.initial_step must be in (0, 1] and search.sensitivity_step in (0, 0.5]"
                    .into(),
            );
        }
        for g in [&s.grid, &s.recheck_grid] {
            if !(g.soc_step > 0.0 && g.soc_step <= 0.05)
                || g.torque_steps < 2
                || g.speed_steps < 2
                || g.split_steps < 1
                || g.points < 3
            {
                return Err(format!(
                    "grid soc_step = {}, torque_steps = {}, speed_steps = {}, split_steps = {}, \
                     points = {} is out of range (soc_step in (0, 0.05], torque/speed steps \
                     >= 2, split steps >= 1, points >= 3)",
                    Num(g.soc_step),
                    g.torque_steps,
                    g.speed_steps,
                    g.split_steps,
                    g.points
                ));
            }
        }
        Ok(())
    }
}
