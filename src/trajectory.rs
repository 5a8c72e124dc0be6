//! Per-stage trajectories of the calibrations of a front: the operating
//! points the DP chose (mode, engine, machines, battery) stage by stage.
//!
//! A [`Strategy`] names a point of the front (S★, S▲, S⁻⁻, S■ of MODEL.md §8)
//! or a NOx weight λ_N to solve; [`select`] picks the solved point that
//! stands for it, [`rows::build`] re-traces the point's chosen candidates on
//! the vehicle model, and [`verify`] checks the invariants that tie the
//! trajectory to the point: summed H2 and NOx, final SoC, the SoC window and
//! the battery's power balance per stage.

pub mod files;
pub mod rows;
#[cfg(test)]
mod tests;
pub mod verify;

use crate::components::Battery;
use crate::mission::Mission;
use crate::ocp::{solve_weight, DpSettings, OcpError, OperatingPoint};
use crate::pareto::{pareto_points, Front};
use crate::vehicle::candidates::CandidateSet;
use crate::vehicle::{Arch, Convention, VehicleParams};
pub use rows::{ev_energy_j, EngineUse, TrajectoryRow};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::str::FromStr;

/// A calibration whose trajectory is wanted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Strategy {
    /// S★: the H2-optimal point (λ_N = 0).
    Star,
    /// S▲: NOx = 0.1·NOx₀.
    Tri,
    /// S⁻⁻: NOx = NOx₀ (equal NOx).
    EqualNox,
    /// S■: the least NOx.
    MinNox,
    /// The optimum for a given NOx weight λ_N, g H2 per g NOx.
    Weight(f64),
}

/// The names of the named strategies, as on the command line.
pub const STRATEGY_NAMES: [&str; 4] = ["star", "tri", "equal_nox", "min_nox"];

impl Strategy {
    /// Name in files and on the command line: `star`, `tri`, `equal_nox`,
    /// `min_nox`, or `weight_<λ_N>` (λ_N in `{:e}` notation).
    pub fn name(self) -> String {
        match self {
            Strategy::Star => "star".into(),
            Strategy::Tri => "tri".into(),
            Strategy::EqualNox => "equal_nox".into(),
            Strategy::MinNox => "min_nox".into(),
            Strategy::Weight(w) => format!("weight_{w:e}"),
        }
    }

    /// The symbol of the paper (or λ_N = …).
    pub fn label(self) -> String {
        match self {
            Strategy::Star => "S★".into(),
            Strategy::Tri => "S▲".into(),
            Strategy::EqualNox => "S⁻⁻".into(),
            Strategy::MinNox => "S■".into(),
            Strategy::Weight(w) => format!("λ_N = {w}"),
        }
    }
}

impl Strategy {
    /// [`Strategy::Weight`] of a finite λ_N ≥ 0.
    pub fn weight(lambda_n: f64) -> Result<Self, TrajectoryError> {
        if lambda_n.is_finite() && lambda_n >= 0.0 {
            Ok(Strategy::Weight(lambda_n))
        } else {
            Err(TrajectoryError::BadWeight(lambda_n))
        }
    }
}

impl FromStr for Strategy {
    type Err = TrajectoryError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "star" => Ok(Strategy::Star),
            "tri" => Ok(Strategy::Tri),
            "equal_nox" => Ok(Strategy::EqualNox),
            "min_nox" => Ok(Strategy::MinNox),
            _ => Err(TrajectoryError::UnknownStrategy(s.to_string())),
        }
    }
}

/// `strategies` without repetitions, in the order given.
pub fn unique(strategies: impl IntoIterator<Item = Strategy>) -> Vec<Strategy> {
    let mut out: Vec<Strategy> = Vec::new();
    for s in strategies {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// How the point of a strategy was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// The front's own point (S★, S■, or S▲ found by root finding).
    Exact,
    /// The Pareto point nearest in NOx to an interpolated target (S▲ or S⁻⁻).
    NearestPoint,
    /// S■, standing in for an unreachable S▲ (as in the KPIs).
    SquareForTri,
    /// Solved for the given weight.
    Solved,
}

/// The point of a named strategy on `front` (for [`Strategy::Weight`], `None`:
/// it is solved, see [`compute`]). Interpolated targets (S▲ when root finding
/// did not hit it, S⁻⁻ always) take the Pareto point nearest in NOx.
pub fn select(front: &Front, strategy: Strategy, nox_0_g: f64) -> Option<(usize, Selection)> {
    let nearest = |target: f64| {
        let best = pareto_points(&front.points).into_iter().min_by(|a, b| {
            (a.nox_g - target)
                .abs()
                .total_cmp(&(b.nox_g - target).abs())
        })?;
        front
            .points
            .iter()
            .position(|p| std::ptr::eq(p, best))
            .map(|i| (i, Selection::NearestPoint))
    };
    match strategy {
        Strategy::Star => Some((front.star, Selection::Exact)),
        Strategy::MinNox => Some((front.square, Selection::Exact)),
        Strategy::Tri => match front.triangle {
            Some(i) => Some((i, Selection::Exact)),
            None if front.triangle_reachable => nearest(front.triangle_nox_g),
            None => Some((front.square, Selection::SquareForTri)),
        },
        Strategy::EqualNox => nearest(nox_0_g),
        Strategy::Weight(_) => None,
    }
}

/// The point a trajectory traces and how it was found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryInfo {
    /// Architecture.
    pub arch: Arch,
    /// [`Strategy::name`].
    pub strategy: String,
    /// [`Strategy::label`].
    pub label: String,
    /// How the point was found.
    pub selection: Selection,
    /// NOx weight λ_N of the point, g H2 per g NOx.
    pub weight: f64,
    /// H2 of the point (the front's total), g.
    pub h2_g: f64,
    /// NOx of the point, g.
    pub nox_g: f64,
    /// Final SoC of the point.
    pub final_soc: f64,
    /// Positive electric energy through the motor in EV mode, Σ max(0, P_mot)·Δt, J.
    pub ev_energy_j: f64,
    /// CSV file of the rows, relative to the manifest (when written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

/// One traced calibration.
#[derive(Clone, Debug, Serialize)]
pub struct Trajectory {
    /// The point.
    #[serde(flatten)]
    pub info: TrajectoryInfo,
    /// One row per stage.
    pub rows: Vec<TrajectoryRow>,
}

/// The trajectories of one mission written by `h2hev front --out DIR`
/// (`DIR/trajectories/<mission>_trajectories.json`), read by the plots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryManifest {
    /// Mission name.
    pub mission: String,
    /// Stage length Δt, s.
    pub dt_s: f64,
    /// Stages (rows of each CSV).
    pub stages: usize,
    /// Vehicle file of the run (absolute), `None` for the default set.
    pub vehicle: Option<PathBuf>,
    /// Modelling convention of the run.
    pub convention: Convention,
    /// Base H2 H2₀, g.
    pub h2_0_g: f64,
    /// Base NOx NOx₀, g.
    pub nox_0_g: f64,
    /// The trajectories (with their files).
    pub trajectories: Vec<TrajectoryInfo>,
}

/// File name of a trajectory CSV: `<mission>_<arch>_<strategy>.csv`.
pub fn trajectory_file_name(mission: &str, arch: Arch, strategy: &str) -> String {
    format!("{mission}_{arch}_{strategy}.csv")
}

/// File name of a mission's trajectory manifest.
pub fn manifest_file_name(mission: &str) -> String {
    format!("{mission}_trajectories.json")
}

/// Errors of trajectories.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// A name is not a strategy.
    #[error("unknown strategy `{0}`; expected star, tri, equal_nox or min_nox (comma-separated)")]
    UnknownStrategy(String),
    /// A weight is not a finite number ≥ 0.
    #[error("{0}: expected a NOx weight λ_N >= 0 (g H2 per g NOx)")]
    BadWeight(f64),
    /// The front has no point to trace.
    #[error("{mission}, {arch}: the front has no point for {strategy}")]
    NoPoint {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The strategy.
        strategy: String,
    },
    /// Solving the given weight failed.
    #[error("{mission}, {arch}, λ_N = {weight}: {cause}")]
    Solve {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The weight.
        weight: f64,
        /// The solver error.
        cause: OcpError,
    },
    /// Re-tracing a stage failed (the candidate set does not belong to the point).
    #[error("{mission}, {arch}, {strategy}: stage {stage} (t = {time_s} s): {reason}")]
    Stage {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The strategy.
        strategy: String,
        /// Stage index.
        stage: usize,
        /// Stage start, s.
        time_s: f64,
        /// What is wrong.
        reason: String,
    },
    /// The trajectory breaks an invariant (a model inconsistency).
    #[error("{mission}, {arch}, {strategy}: {violation}")]
    Invariant {
        /// Mission name.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// The strategy.
        strategy: String,
        /// The broken invariant.
        violation: verify::Violation,
    },
}

/// What [`compute`] needs besides the front.
pub struct TraceInput<'a> {
    /// The vehicle.
    pub params: &'a VehicleParams,
    /// The mission.
    pub mission: &'a Mission,
    /// Architecture.
    pub arch: Arch,
    /// The candidates the front was solved on.
    pub set: &'a CandidateSet,
    /// DP settings of the front (for solving a given weight).
    pub dp: &'a DpSettings,
    /// Base NOx NOx₀, g.
    pub nox_0_g: f64,
}

/// The trajectories of `strategies` on `front`, each verified ([`verify::check`]).
pub fn compute(
    input: &TraceInput,
    front: &Front,
    strategies: &[Strategy],
) -> Result<Vec<Trajectory>, TrajectoryError> {
    strategies
        .iter()
        .map(|&s| {
            let solved;
            let (point, selection) = match (s, select(front, s, input.nox_0_g)) {
                (Strategy::Weight(w), _) => {
                    solved = solve(input, w)?;
                    (&solved, Selection::Solved)
                }
                (_, Some((i, sel))) => (&front.points[i], sel),
                (_, None) => {
                    return Err(TrajectoryError::NoPoint {
                        mission: input.mission.name.clone(),
                        arch: input.arch,
                        strategy: s.name(),
                    })
                }
            };
            trace(input, s, point, selection)
        })
        .collect()
}

fn solve(input: &TraceInput, w: f64) -> Result<OperatingPoint, TrajectoryError> {
    let b: &Battery = &input.params.battery;
    solve_weight(input.set, b, input.mission.dt_s, input.dp, w).map_err(|cause| {
        TrajectoryError::Solve {
            mission: input.mission.name.clone(),
            arch: input.arch,
            weight: w,
            cause,
        }
    })
}

/// The verified trajectory of one point.
fn trace(
    input: &TraceInput,
    s: Strategy,
    point: &OperatingPoint,
    selection: Selection,
) -> Result<Trajectory, TrajectoryError> {
    let rows = rows::build(input, &s.name(), point)?;
    verify::check(&rows, point, &input.params.battery, input.mission.dt_s).map_err(
        |violation| TrajectoryError::Invariant {
            mission: input.mission.name.clone(),
            arch: input.arch,
            strategy: s.name(),
            violation,
        },
    )?;
    Ok(Trajectory {
        info: TrajectoryInfo {
            arch: input.arch,
            strategy: s.name(),
            label: s.label(),
            selection,
            weight: point.weight,
            h2_g: point.h2_g,
            nox_g: point.nox_g,
            final_soc: point.final_soc,
            ev_energy_j: ev_energy_j(&rows, input.mission.dt_s),
            file: None,
        },
        rows,
    })
}
