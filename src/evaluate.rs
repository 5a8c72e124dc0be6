//! Evaluation of one mission: the base vehicle, and for each hybrid its
//! candidates, Pareto front and KPIs.

use crate::cycle::GradeOptions;
use crate::kpi::Kpis;
use crate::mission::Mission;
use crate::ocp::{DpSettings, OcpError};
use crate::pareto::{compute_front, Front, SweepInput, SweepSettings};
use crate::simulate::{simulate_base, SimulateError, Simulation};
use crate::vehicle::candidates::{CandidateGrid, CandidateSet};
use crate::vehicle::{Arch, VehicleParams};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Every numerical setting of an evaluation (recorded in manifests).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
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
            grade_window_m: g.window_m,
            grade_max: g.max_abs_grade,
            ..Default::default()
        }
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

/// Errors of an evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The base vehicle cannot drive the mission.
    #[error(transparent)]
    Base(#[from] SimulateError),
    /// A hybrid has no admissible control at some stage.
    #[error("{mission}: the {arch} vehicle has no admissible control at t = {time_s} s (torque or power beyond its limits)")]
    NotDrivable {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// Stage start, s.
        time_s: f64,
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
            time_s: k as f64 * mission.dt_s,
        }),
        None => Ok(set),
    }
}

/// Front and KPIs of one hybrid against the base simulation.
pub fn evaluate_arch(
    params: &VehicleParams,
    mission: &Mission,
    base: &Simulation,
    arch: Arch,
    settings: &Settings,
) -> Result<ArchResult, EvalError> {
    let t0 = Instant::now();
    let set = candidates(params, mission, arch, &settings.candidates)?;
    let input = SweepInput {
        set: &set,
        battery: &params.battery,
        dt: mission.dt_s,
        dp: &settings.dp,
        nox_0_g: base.nox_g,
    };
    let front = compute_front(&input, &settings.sweep).map_err(|cause| EvalError::Ocp {
        mission: mission.name.clone(),
        arch,
        cause,
    })?;
    let kpis = Kpis::new(&front, base.h2_g, base.nox_g);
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
