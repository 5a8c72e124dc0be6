//! The derivative-free search: argmin's Nelder–Mead on the unit cube of the
//! parameters, x_i = min_i + u_i·(max_i − min_i).
//!
//! The cube's walls are kept by clamping u to [0, 1] before evaluating and
//! adding 10³·Σ (u_i − clamp(u_i))² to the cost, so the simplex is pushed
//! back inside. Every evaluation goes through the log: a resumed run finds
//! its earlier points there and re-walks the same deterministic path.

use super::log::{EvalLog, Phase};
use super::point::{Evaluator, PointResult};
use super::spec::GridSpec;
use super::CalibrateError;
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

/// A progress callback: the phase and the result of each new evaluation.
pub type Progress<'a> = &'a (dyn Fn(Phase, &PointResult) + Sync);

/// Weight of the wall penalty outside the unit cube.
const WALL_PENALTY: f64 = 1e3;

/// Why the search stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Stop {
    /// The simplex's costs agree within the tolerance.
    Converged,
    /// The evaluation budget is spent.
    Budget,
    /// Nelder–Mead stopped for another reason (argmin's message).
    Other(String),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Converged => {
                f.write_str("converged (simplex cost spread below search.sd_tolerance)")
            }
            Stop::Budget => f.write_str("evaluation budget (search.max_evals) spent"),
            Stop::Other(s) => write!(f, "stopped: {s}"),
        }
    }
}

/// The search problem as argmin sees it.
pub struct Problem<'a> {
    /// Evaluates points.
    pub eval: &'a Evaluator<'a>,
    /// The log.
    pub log: &'a EvalLog,
    /// Called after every new evaluation.
    pub progress: Progress<'a>,
}

#[derive(Debug, thiserror::Error)]
#[error("evaluation budget spent")]
struct BudgetSpent;

impl<'a> Problem<'a> {
    /// A problem over the spec's parameters.
    pub fn new(eval: &'a Evaluator<'a>, log: &'a EvalLog, progress: Progress<'a>) -> Self {
        Self {
            eval,
            log,
            progress,
        }
    }

    /// The parameter point of a unit-cube point (clamped into the cube).
    pub fn to_x(&self, u: &[f64]) -> Vec<f64> {
        self.eval
            .spec
            .parameters
            .iter()
            .zip(u)
            .map(|(p, &ui)| p.min + ui.clamp(0.0, 1.0) * (p.max - p.min))
            .collect()
    }

    /// The unit-cube point of a parameter point.
    pub fn to_u(&self, x: &[f64]) -> Vec<f64> {
        self.eval
            .spec
            .parameters
            .iter()
            .zip(x)
            .map(|(p, &xi)| (xi - p.min) / (p.max - p.min))
            .collect()
    }

    /// The result at `x` on the search grid: from the log, or evaluated and logged.
    pub fn point(&self, x: &[f64]) -> Result<PointResult, CalibrateError> {
        let grid = &self.eval.spec.search.grid;
        let mut one = evaluate_all(
            self.eval,
            self.log,
            Phase::Search,
            grid,
            &[x.to_vec()],
            self.progress,
        )?;
        Ok(one.remove(0))
    }
}

/// The problem as argmin's cost function (argmin takes it by value).
struct Cost<'p, 'a>(&'p Problem<'a>);

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Self::Param) -> Result<f64, argmin::core::Error> {
        self.0.cost(u)
    }
}

impl Problem<'_> {
    fn cost(&self, u: &[f64]) -> Result<f64, argmin::core::Error> {
        let x = self.to_x(u);
        let grid = &self.eval.spec.search.grid;
        let known = self.log.lookup(Phase::Search, grid, &x).is_some();
        if !known && self.log.count(Phase::Search) >= self.eval.spec.search.max_evals {
            return Err(BudgetSpent.into());
        }
        let wall: f64 = u.iter().map(|v| (v - v.clamp(0.0, 1.0)).powi(2)).sum();
        let p = self.point(&x)?;
        Ok(p.cost + WALL_PENALTY * wall)
    }
}

/// The first simplex: the start point and one step of `initial_step` along
/// each axis (inwards when the step would leave the cube).
pub fn initial_simplex(u0: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut s = vec![u0.to_vec()];
    for i in 0..u0.len() {
        let mut v = u0.to_vec();
        v[i] = if u0[i] + step <= 1.0 {
            u0[i] + step
        } else {
            u0[i] - step
        };
        s.push(v);
    }
    s
}

/// Evaluates points of one phase in parallel; logged ones are read back,
/// new ones are logged in the order of `xs` (whatever the thread count).
pub fn evaluate_all(
    eval: &Evaluator<'_>,
    log: &EvalLog,
    phase: Phase,
    grid: &GridSpec,
    xs: &[Vec<f64>],
    progress: Progress<'_>,
) -> Result<Vec<PointResult>, CalibrateError> {
    let results: Vec<(PointResult, bool)> = xs
        .par_iter()
        .map(|x| match log.lookup(phase, grid, x) {
            Some(p) => (p, false),
            None => (eval.evaluate(x, grid), true),
        })
        .collect();
    for (p, new) in &results {
        if *new {
            log.record(phase, grid, p)?;
            progress(phase, p);
        }
    }
    Ok(results.into_iter().map(|(p, _)| p).collect())
}

/// Runs the search from `x0`; the first simplex is evaluated in parallel.
pub fn run(problem: &Problem<'_>, x0: &[f64]) -> Result<Stop, CalibrateError> {
    let spec = problem.eval.spec;
    let simplex = initial_simplex(&problem.to_u(x0), spec.search.initial_step);
    let xs: Vec<Vec<f64>> = simplex.iter().map(|u| problem.to_x(u)).collect();
    evaluate_all(
        problem.eval,
        problem.log,
        Phase::Search,
        &spec.search.grid,
        &xs,
        problem.progress,
    )?;
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(spec.search.sd_tolerance)
        .map_err(|e| CalibrateError::Search(e.to_string()))?;
    let res = Executor::new(Cost(problem), solver)
        .configure(|s| s.max_iters(u64::MAX))
        .run();
    match res {
        Ok(r) => Ok(match r.state().termination_status {
            argmin::core::TerminationStatus::Terminated(
                argmin::core::TerminationReason::SolverConverged,
            ) => Stop::Converged,
            ref other => Stop::Other(other.to_string()),
        }),
        Err(e) if e.downcast_ref::<BudgetSpent>().is_some() => Ok(Stop::Budget),
        Err(e) => match e.downcast::<CalibrateError>() {
            Ok(c) => Err(c),
            Err(e) => Err(CalibrateError::Search(e.to_string())),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_simplex_stays_in_the_cube() {
        let s = initial_simplex(&[0.1, 0.9], 0.25);
        assert_eq!(s.len(), 3);
        for v in &s {
            assert!(v.iter().all(|u| (0.0..=1.0).contains(u)), "{v:?}");
        }
        assert!((s[2][1] - 0.65).abs() < 1e-12);
    }
}
