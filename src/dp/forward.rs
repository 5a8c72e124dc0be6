//! The forward pass: simulate the true model from `x0` with the controls the
//! backward pass implies.

use super::grid::StateGrid;
use super::problem::{Problem, Stage, Transition};
use super::reach::Infeasibility;
use super::scan::best_strict;
use super::tables::{CostToGo, Policy};

/// Why a solve ended the way it did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Termination {
    /// The backward pass found a finite cost-to-go at `x0` and the forward
    /// pass completed every stage.
    Optimal,
    /// The cost-to-go at `x0` is infeasible (`+∞`, or `≥ my_inf` with DPM
    /// conventions); the forward pass was not run. `located` names the
    /// first stage at which no state reachable from `x0` goes on.
    InfeasibleAtStart {
        /// The initial state.
        x0: f64,
        /// Where and why the problem fails, seen forward from `x0`.
        located: Infeasibility,
    },
    /// The forward pass found no feasible control at `stage` from `state`
    /// (strict: no candidate with a finite cost-to-go; DPM: the interpolated
    /// control is infeasible for the model). The trajectory up to `stage` is
    /// kept in the [`ForwardPass`].
    ForwardInfeasible {
        /// Stage at which the forward pass stopped.
        stage: usize,
        /// The true state at the start of that stage.
        state: f64,
    },
}

/// Trajectory of a forward pass.
///
/// When the pass stops early ([`Termination::ForwardInfeasible`] at stage
/// `k`) the vectors hold stages `0..k` (and `states` the `k + 1` states up to
/// the stopping point); `terminal_cost` and `total_cost` are then `+∞`.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardPass {
    /// True states `x_0 … x_N` (`N + 1` values, `x_0 = x0`).
    pub states: Vec<f64>,
    /// Chosen candidate per stage (strict conventions). Empty with DPM
    /// conventions, whose controls are interpolated and need not be candidates.
    pub candidates: Vec<usize>,
    /// Applied control value per stage ([`Stage::control_value`] of the chosen
    /// candidate, or the interpolated control with DPM conventions).
    pub controls: Vec<f64>,
    /// Stage cost `g_k(x_k, u_k)` per stage from the true model.
    pub stage_costs: Vec<f64>,
    /// Terminal cost interpolated at the final state (strict: `+∞` outside
    /// the grid; DPM: clamped interpolation of the clipped terminal cost).
    pub terminal_cost: f64,
    /// `Σ_k stage_costs[k] + terminal_cost`.
    pub total_cost: f64,
}

impl ForwardPass {
    pub(super) fn start_only(x0: f64) -> Self {
        ForwardPass {
            states: vec![x0],
            candidates: Vec::new(),
            controls: Vec::new(),
            stage_costs: Vec::new(),
            terminal_cost: f64::INFINITY,
            total_cost: f64::INFINITY,
        }
    }

    fn with_capacity(x0: f64, n_stages: usize) -> Self {
        let mut states = Vec::with_capacity(n_stages + 1);
        states.push(x0);
        ForwardPass {
            states,
            candidates: Vec::with_capacity(n_stages),
            controls: Vec::with_capacity(n_stages),
            stage_costs: Vec::with_capacity(n_stages),
            terminal_cost: f64::INFINITY,
            total_cost: f64::INFINITY,
        }
    }

    /// Last state reached.
    pub fn final_state(&self) -> f64 {
        *self
            .states
            .last()
            .expect("a forward pass holds at least x0")
    }

    /// `Σ_k stage_costs[k]`, without the terminal cost.
    pub fn stage_cost_sum(&self) -> f64 {
        self.stage_costs.iter().sum()
    }

    fn stop(self, stage: usize) -> (Self, Termination) {
        let state = self.final_state();
        (self, Termination::ForwardInfeasible { stage, state })
    }
}

/// What a convention applies at one stage from the true state.
pub(super) enum Pick {
    /// A candidate, with its transition.
    Candidate(usize, Transition),
    /// A candidate that misses the next stage's feasible set; the pass goes
    /// on and its termination names the first such stage.
    Fallback(usize, Transition),
    /// An interpolated control value, with its transition.
    Control(f64, Transition),
    /// Nothing applies: the pass stops at this stage.
    Stop,
}

/// How a pass ends at the final state `x_N`.
pub(super) struct End {
    /// The terminal cost at `x_N`.
    pub(super) terminal_cost: f64,
    /// Whether a `+∞` terminal cost makes the pass infeasible at stage `N`.
    pub(super) must_be_finite: bool,
}

/// The forward pass of every convention: from `x0`, apply at each stage
/// what `pick` chooses at the true state, `x_{k+1} = f_k(x_k, u_k)`, record
/// the trajectory, and close it with `end(x_N)`.
pub(super) fn run<P: Problem>(
    problem: &P,
    x0: f64,
    mut pick: impl FnMut(usize, &P::Stage<'_>, f64) -> Pick,
    end: impl FnOnce(f64) -> End,
) -> (ForwardPass, Termination) {
    let n_stages = problem.num_stages();
    let mut fp = ForwardPass::with_capacity(x0, n_stages);
    let mut x = x0;
    let mut first_miss = None;
    for k in 0..n_stages {
        let stage = problem.stage(k);
        let (candidate, control, tr) = match pick(k, &stage, x) {
            Pick::Candidate(c, tr) => (Some(c), stage.control_value(c), tr),
            Pick::Fallback(c, tr) => {
                first_miss.get_or_insert((k, x));
                (Some(c), stage.control_value(c), tr)
            }
            Pick::Control(u, tr) => (None, u, tr),
            Pick::Stop => return fp.stop(k),
        };
        x = tr.next_state;
        fp.states.push(x);
        fp.candidates.extend(candidate);
        fp.controls.push(control);
        fp.stage_costs.push(tr.cost);
    }
    let end = end(x);
    fp.terminal_cost = end.terminal_cost;
    fp.total_cost = fp.stage_cost_sum() + end.terminal_cost;
    let termination = match first_miss {
        Some((stage, state)) => Termination::ForwardInfeasible { stage, state },
        None if end.must_be_finite && !end.terminal_cost.is_finite() => {
            Termination::ForwardInfeasible {
                stage: n_stages,
                state: x,
            }
        }
        None => Termination::Optimal,
    };
    (fp, termination)
}

/// Strict forward pass: at every stage re-optimise at the true state,
/// `c_k = argmin_c [g_k(x_k, c) + I[J_{k+1}](f_k(x_k, c))]`, then
/// `x_{k+1} = f_k(x_k, c_k)` from the problem's own transition.
pub(super) fn forward_strict<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    cost_to_go: &CostToGo,
    x0: f64,
) -> (ForwardPass, Termination) {
    let pick = |k: usize, stage: &P::Stage<'_>, x: f64| {
        let nc = stage.num_candidates();
        match best_strict(stage, nc, grid, cost_to_go.row(k + 1), x) {
            (best, c, Some(tr)) if best.is_finite() => Pick::Candidate(c, tr),
            _ => Pick::Stop,
        }
    };
    let end = |x: f64| End {
        terminal_cost: grid.interp(cost_to_go.row(problem.num_stages()), x),
        must_be_finite: false,
    };
    run(problem, x0, pick, end)
}

/// DPM forward pass: `u_k = I_clamp[Uo_k](x_k)` (linear interpolation of the
/// policy's control values at the true state, clamped into the grid), then
/// the model at that control via [`Stage::transition_at_control`].
///
/// The interpolation is `u_i + t·(u_{i+1} − u_i)`, so a control shared by
/// both neighbouring grid points is reproduced exactly.
pub(super) fn forward_dpm<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    policy: &Policy,
    terminal: &[f64],
    x0: f64,
) -> (ForwardPass, Termination) {
    let pick = |k: usize, stage: &P::Stage<'_>, x: f64| {
        if x.is_nan() {
            return Pick::Stop;
        }
        let (i, t) = grid.locate(x);
        let ua = stage.control_value(policy.candidate(k, i));
        let ub = stage.control_value(policy.candidate(k, i + 1));
        let u = ua + t * (ub - ua);
        match stage.transition_at_control(u, x) {
            Some(tr) => Pick::Control(u, tr),
            None => Pick::Stop,
        }
    };
    let end = |x: f64| End {
        terminal_cost: if x.is_nan() {
            f64::INFINITY
        } else {
            grid.interp_clamped(terminal, x)
        },
        must_be_finite: false,
    };
    run(problem, x0, pick, end)
}
