//! Evaluation of one mission: the base vehicle, and for each hybrid its
//! candidates, Pareto front and KPIs.

mod checks;
mod explain;

pub use explain::{Blocker, Explanation};

use crate::cycle::GradeOptions;
use crate::kpi::Kpis;
use crate::mission::Mission;
use crate::numfmt::{Approx, Num};
use crate::ocp::{DpSettings, Infeasible, OcpError};
use crate::pareto::{compute_front, Front, SweepInput, SweepSettings};
use crate::simulate::{simulate_base, SimulateError, Simulation};
use crate::vehicle::candidates::{CandidateGrid, CandidateSet};
use crate::vehicle::{Arch, VehicleParams};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Every numerical setting of an evaluation (recorded in manifests). The
/// default is [`Settings::standard`]; [`Settings::validate`] checks the
/// ranges of the grids.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Control discretisation.
    pub candidates: CandidateGrid,
    /// SoC grid.
    pub dp: DpSettings,
    /// Weight sweep.
    pub sweep: SweepSettings,
    /// Altitude smoothing window, m.
    pub grade_window_m: f64,
    /// Largest plausible |grade| (fraction); steeper values are clipped.
    pub grade_max: f64,
}

impl Settings {
    /// Defaults of the study (grid chosen from the convergence study in the README).
    pub fn standard() -> Self {
        let g = GradeOptions::default();
        Self {
            candidates: CandidateGrid::default(),
            dp: DpSettings::default(),
            sweep: SweepSettings::default(),
            grade_window_m: g.window_m,
            grade_max: g.max_abs_grade,
        }
    }

    /// Refuses grids too coarse to give a front: a SoC step outside
    /// (0, 0.05], fewer than 2 engine torque or speed levels, no split level,
    /// fewer than 3 points per front.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let step = self.dp.soc_step;
        if !(step > 0.0 && step <= 0.05) {
            return Err(SettingsError::SocStep(step));
        }
        let c = &self.candidates;
        if c.engine_torque_steps < 2 || c.engine_speed_steps < 2 || c.split_steps < 1 {
            return Err(SettingsError::ControlSteps);
        }
        if self.sweep.min_points < 3 {
            return Err(SettingsError::FrontPoints(self.sweep.min_points));
        }
        Ok(())
    }

    /// The settings with the SoC step halved and every control resolution
    /// doubled (the grid of the convergence check).
    pub fn refined(&self) -> Self {
        let mut r = self.clone();
        r.dp.soc_step /= 2.0;
        r.candidates = self.candidates.refined();
        r
    }

    /// The grade options of these settings.
    pub fn grade(&self) -> GradeOptions {
        GradeOptions {
            window_m: self.grade_window_m,
            max_abs_grade: self.grade_max,
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self::standard()
    }
}

/// Settings that cannot give a front (the messages name the command-line
/// options that set them).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The SoC grid step.
    #[error("--soc-step {} is out of range; expected a step in (0, 0.05]", Num(*.0))]
    SocStep(f64),
    /// The control grid.
    #[error("--torque-steps and --speed-steps must be at least 2, --split-steps at least 1")]
    ControlSteps,
    /// The least number of points per front.
    #[error("--points {0} is too few; expected at least 3")]
    FrontPoints(usize),
}

/// Errors of an evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The base vehicle cannot drive the mission.
    #[error(transparent)]
    Base(#[from] SimulateError),
    /// A hybrid has no admissible control at some stage.
    #[error("{mission}: the {arch} vehicle cannot drive the mission: {why}")]
    NotDrivable {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The stage and what stops it.
        why: Box<Explanation>,
    },
    /// No charge-sustaining control exists: where the SoC trajectory
    /// fails, and (unless the SoC grid is to blame) why, in the vehicle's terms.
    #[error("{mission}, {arch}: {cause}{}", why.as_ref().map(|w| format!("; {w}")).unwrap_or_default())]
    Infeasible {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// Where the DP found the problem infeasible.
        cause: Box<Infeasible>,
        /// The vehicle's side of it.
        why: Option<Box<Explanation>>,
    },
    /// The base vehicle burns no H2 or emits no NOx: every KPI is relative
    /// to both.
    #[error(
        "{mission}: the base vehicle burns {} g H2 and emits {} g NOx, so the savings \
         relative to it are undefined; likely cause: {cause}",
        Approx(*.h2_g),
        Approx(*.nox_g)
    )]
    DegenerateBase {
        /// Mission name.
        mission: String,
        /// H2₀, g.
        h2_g: f64,
        /// NOx₀, g.
        nox_g: f64,
        /// The likely cause.
        cause: &'static str,
    },
    /// A front point is not a finite amount ≥ 0.
    #[error(
        "{mission}, {arch}: the front point of weight λ_N = {} has H2 {} g and NOx {} g, \
         not finite amounts >= 0; likely cause: an engine, machine or battery parameter or \
         measured map outside its physical range (`h2hev vehicle check` names it)",
        Approx(*.weight),
        Approx(*.h2_g),
        Approx(*.nox_g)
    )]
    UnphysicalFront {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The NOx weight λ_N of the point.
        weight: f64,
        /// Its H2, g.
        h2_g: f64,
        /// Its NOx, g.
        nox_g: f64,
    },
    /// A KPI is not finite.
    #[error(
        "{mission}, {arch}: KPI {name} is {}; likely cause: a front point or a base \
         value of zero that a KPI divides by",
        Approx(*.value)
    )]
    UndefinedKpi {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The KPI.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The optimisation failed.
    #[error("{mission}, {arch}: {cause}")]
    Ocp {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The solver error.
        cause: OcpError,
    },
}

/// Front and KPIs of one hybrid.
#[derive(Clone, Debug, Serialize)]
pub struct ArchResult {
    /// Architecture.
    pub arch: Arch,
    /// The front.
    pub front: Front,
    /// The KPIs.
    pub kpis: Kpis,
    /// Candidates after pruning, summed over stages.
    pub candidates: usize,
    /// DP transitions evaluated.
    pub transitions: u64,
    /// Wall time of candidates, front and KPIs, s.
    pub wall_s: f64,
}

/// Builds the candidates of a hybrid and checks that every stage has one.
pub fn candidates(
    params: &VehicleParams,
    mission: &Mission,
    arch: Arch,
    grid: &CandidateGrid,
) -> Result<CandidateSet, EvalError> {
    let set = CandidateSet::build(params, arch, mission, grid);
    match set.first_empty_stage() {
        Some(k) => Err(EvalError::NotDrivable {
            mission: mission.name.clone(),
            arch,
            why: Box::new(explain::stage(params, arch, mission, grid, k)),
        }),
        None => Ok(set),
    }
}

/// Front and KPIs of one hybrid against the base simulation. Results are
/// checked: a base vehicle without H2 or NOx, a front point that is not a
/// finite amount ≥ 0 or a KPI that is not finite is an error naming its
/// likely cause.
pub fn evaluate_arch(
    params: &VehicleParams,
    mission: &Mission,
    base: &Simulation,
    arch: Arch,
    settings: &Settings,
) -> Result<ArchResult, EvalError> {
    let t0 = Instant::now();
    checks::check_base(base)?;
    let set = candidates(params, mission, arch, &settings.candidates)?;
    let input = SweepInput {
        set: &set,
        battery: &params.battery,
        dt: mission.dt_s,
        dp: &settings.dp,
        nox_0_g: base.nox_g,
    };
    let front = compute_front(&input, &settings.sweep).map_err(|e| match e {
        OcpError::Infeasible(cause) => EvalError::Infeasible {
            mission: mission.name.clone(),
            arch,
            why: explain::trajectory(
                params,
                arch,
                mission,
                &settings.candidates,
                &set,
                &cause.located,
            )
            .map(Box::new),
            cause,
        },
        cause => EvalError::Ocp {
            mission: mission.name.clone(),
            arch,
            cause,
        },
    })?;
    checks::check_front(&mission.name, arch, &front)?;
    let kpis = Kpis::new(&front, base.h2_g, base.nox_g);
    checks::check_kpis(&mission.name, arch, &kpis)?;
    Ok(ArchResult {
        arch,
        transitions: front.points.iter().map(|p| p.transitions).sum(),
        kpis,
        front,
        candidates: set.len(),
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// Everything computed for one mission.
#[derive(Clone, Debug, Serialize)]
pub struct MissionResult {
    /// The base vehicle.
    pub base: Simulation,
    /// One result per requested hybrid.
    pub archs: Vec<ArchResult>,
}

/// Evaluates the base vehicle and the requested hybrids on a mission.
pub fn evaluate_mission(
    params: &VehicleParams,
    mission: &Mission,
    archs: &[Arch],
    settings: &Settings,
) -> Result<MissionResult, EvalError> {
    let base = simulate_base(params, mission)?;
    let archs = archs
        .iter()
        .filter(|a| **a != Arch::Base)
        .map(|&a| evaluate_arch(params, mission, &base, a, settings))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MissionResult { base, archs })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_settings_are_the_standard_ones_and_valid() {
        let s = Settings::default();
        assert_eq!(s, Settings::standard());
        assert!(s.grade_window_m > 0.0);
        assert_eq!(s.validate(), Ok(()));
    }

    #[test]
    fn validate_refuses_grids_too_coarse_for_a_front() {
        let mut s = Settings::standard();
        s.dp.soc_step = 0.1;
        assert_eq!(s.validate(), Err(SettingsError::SocStep(0.1)));
        let mut s = Settings::standard();
        s.candidates.split_steps = 0;
        assert_eq!(s.validate(), Err(SettingsError::ControlSteps));
        let mut s = Settings::standard();
        s.sweep.min_points = 2;
        let e = s.validate().unwrap_err();
        assert_eq!(e.to_string(), "--points 2 is too few; expected at least 3");
    }
}
