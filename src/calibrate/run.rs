//! The calibration run: search, re-check, sensitivities, conflicts, files.

use super::analysis::{
    active_constraints, best_search_points, conflicts, neighbours, unreachable, Conflict,
    Sensitivity, Unreachable,
};
use super::apply::{apply, base_values};
use super::log::{EvalLog, Phase};
use super::point::{Evaluator, PointResult};
use super::search::{self, evaluate_all, Problem, Progress, Stop};
use super::spec::CalibrationSpec;
use super::CalibrateError;
use crate::cycle::Cycle;
use crate::paper::{paper_cycles, PaperCycle};
use crate::vehicle::VehicleParams;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where and how to run.
pub struct RunOptions<'a> {
    /// Output folder.
    pub out: PathBuf,
    /// Continue the run in `out`.
    pub resume: bool,
    /// The urban cycle of the targets `urban.*`.
    pub urban: Cycle,
    /// Called after every new evaluation.
    pub progress: Progress<'a>,
}

/// What a calibration found.
#[derive(Clone, Debug)]
pub struct CalibrationResult {
    /// Why the search stopped.
    pub stop: Stop,
    /// The start point on the re-check grid.
    pub start: PointResult,
    /// The best point on the re-check grid.
    pub best: PointResult,
    /// The best parameter set (without the convention applied).
    pub best_params: VehicleParams,
    /// The re-checked candidates, best first.
    pub rechecked: Vec<PointResult>,
    /// Sensitivities at the best point.
    pub sensitivity: Sensitivity,
    /// Conflicting targets.
    pub conflicts: Vec<Conflict>,
    /// Targets no feasible evaluation met.
    pub unreachable: Vec<Unreachable>,
    /// Constraints the best point sits on.
    pub active: Vec<String>,
    /// Evaluations per phase in the log (search, re-check, sensitivity).
    pub evaluations: (usize, usize, usize),
    /// Wall time of this invocation, s.
    pub wall_s: f64,
}

fn needed_cycles(
    spec: &CalibrationSpec,
    urban: Cycle,
) -> Result<Vec<(PaperCycle, Cycle)>, CalibrateError> {
    Ok(paper_cycles(urban)?
        .into_iter()
        .filter(|(w, _)| spec.targets.iter().any(|t| t.kpi.cycle() == *w))
        .collect())
}

fn prepare_out(out: &Path, resume: bool) -> Result<PathBuf, CalibrateError> {
    std::fs::create_dir_all(out).map_err(|cause| CalibrateError::Io {
        path: out.display().to_string(),
        cause,
    })?;
    let log = out.join("evaluations.csv");
    if log.exists() && !resume {
        return Err(CalibrateError::NotEmpty {
            path: out.display().to_string(),
        });
    }
    Ok(log)
}

/// Runs a calibration of `base` (measured maps resolved in `base_dir`).
pub fn calibrate(
    spec: &CalibrationSpec,
    base: &VehicleParams,
    base_dir: &Path,
    opts: RunOptions<'_>,
) -> Result<CalibrationResult, CalibrateError> {
    let t0 = Instant::now();
    let spec_err = |reason: String| CalibrateError::Spec {
        path: "<spec>".into(),
        reason,
    };
    let defaults = base_values(base, &spec.parameters).map_err(spec_err)?;
    let x0: Vec<f64> = spec
        .parameters
        .iter()
        .zip(&defaults)
        .map(|(p, d)| p.start.unwrap_or(*d))
        .collect();
    if let Some(p) = spec
        .parameters
        .iter()
        .zip(&x0)
        .find(|(p, x)| !(p.min..=p.max).contains(*x))
    {
        return Err(spec_err(format!(
            "parameter `{}`: the vehicle's value {} is outside [{}, {}]; set `start`",
            p.0.key, p.1, p.0.min, p.0.max
        )));
    }
    let log_path = prepare_out(&opts.out, opts.resume)?;
    let log = EvalLog::open(&log_path, spec, opts.resume)?;
    let eval = Evaluator {
        spec,
        base,
        base_dir,
        cycles: needed_cycles(spec, opts.urban)?,
    };
    let problem = Problem::new(&eval, &log, opts.progress);
    let stop = search::run(&problem, &x0)?;
    let entries = log.entries();
    let mut candidates = best_search_points(&entries, spec.search.recheck);
    if candidates.is_empty() {
        return Err(CalibrateError::NoFeasiblePoint);
    }
    let fine = &spec.search.recheck_grid;
    let mut xs: Vec<Vec<f64>> = vec![x0.clone()];
    xs.extend(candidates.drain(..).map(|c| c.x));
    let mut checked = evaluate_all(&eval, &log, Phase::Recheck, fine, &xs, opts.progress)?;
    let start = checked.remove(0);
    checked.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    let best = checked
        .iter()
        .find(|p| p.feasible)
        .cloned()
        .ok_or(CalibrateError::NoFeasiblePoint)?;
    let best_params = apply(base, base_dir, &spec.parameters, &best.x)
        .map_err(CalibrateError::InfeasibleStart)?;
    let pairs_x = neighbours(spec, &best.x);
    let flat: Vec<Vec<f64>> = pairs_x
        .iter()
        .flat_map(|(a, b)| [a.clone(), b.clone()])
        .collect();
    let flat_res = evaluate_all(
        &eval,
        &log,
        Phase::Sensitivity,
        &spec.search.grid,
        &flat,
        opts.progress,
    )?;
    let pairs: Vec<(PointResult, PointResult)> = flat_res
        .chunks(2)
        .map(|c| (c[0].clone(), c[1].clone()))
        .collect();
    let centre = problem.point(&best.x)?;
    let sensitivity = Sensitivity::from_pairs(spec, &centre, &pairs);
    let entries = log.entries();
    let conflicts = conflicts(spec, &entries, &best, &sensitivity);
    let unreachable = unreachable(spec, &entries);
    let active = active_constraints(spec, &best);
    Ok(CalibrationResult {
        stop,
        start,
        best,
        best_params,
        rechecked: checked,
        sensitivity,
        conflicts,
        unreachable,
        active,
        evaluations: (
            log.count(Phase::Search),
            log.count(Phase::Recheck),
            log.count(Phase::Sensitivity),
        ),
        wall_s: t0.elapsed().as_secs_f64(),
    })
}
