//! The H2-HEV optimal control problem (MODEL.md §8, paper eq. 23) as an
//! instance of the generic DP core.
//!
//! For a NOx weight λ_N (g H2 per g NOx) the stage cost is
//! (ṁ_H2 + λ_N·ṁ_NOx)·Δt and the state is the SoC with
//! SoC_k+1 = SoC_k − I_b(P_b, SoC_k)·Δt/Q_max (eqs. 19–20), bounded to
//! [SoC_min, SoC_max]; the terminal set is SoC_N ∈ [SoC_target, SoC_target + δ]
//! (charge sustaining, never below the start), enforced exactly with the
//! boundary-line method of [`crate::dp::boundary`].
//!
//! Per weight, the stage candidates are reduced once to the staircase that
//! can be optimal: sorted by P_b, a candidate is kept only if its weighted
//! cost is below that of every candidate that charges more.
//!
//! Several weights are solved together as one family ([`solve_weights`]): the SoC
//! step of a candidate does not depend on λ_N, so the backward pass computes
//! it once for all of them ([`dp::family`]); each weight's result is
//! bit-identical to its own solve.
//!
//! Each thread keeps the problems of its last solve and rebuilds the next
//! ones in their buffers (`dp::reuse`), as the DP core does with the
//! cost-to-go tables: a thread holds on to about one family's memory, sized
//! to its current mission, until it ends. A result never depends on what
//! its thread solved before (tested).

use crate::components::Battery;
use crate::dp::{self, BatchCost, Family, Problem, StateGrid, Termination, Transition};
use crate::vehicle::candidates::CandidateSet;
use serde::{Deserialize, Serialize};

mod battery_step;
mod error;
mod family;

use crate::dp::reuse::{self, lend, Slot};
use battery_step::BatteryStep;
use family::{with_family, MAX_FAMILY};

pub use error::{Infeasible, OcpError};

/// DP settings of the H2-HEV problem.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DpSettings {
    /// SoC grid step (default 0.004: the coarsest step that keeps every KPI
    /// of the standard cycles within 0.4 pp of the 0.001 grid; README
    /// "Convergence and the default grid").
    pub soc_step: f64,
    /// Width δ of the final-SoC window [SoC_target, SoC_target + δ].
    pub final_soc_window: f64,
}

impl Default for DpSettings {
    fn default() -> Self {
        Self {
            soc_step: 0.004,
            final_soc_window: 5e-4,
        }
    }
}

/// The problem for one NOx weight.
pub struct WeightedProblem {
    offsets: Vec<usize>,
    p_batt: Vec<f64>,
    cost: Vec<f64>,
    /// Index of each kept candidate in the [`CandidateSet`].
    source: Vec<u32>,
    step: BatteryStep,
}

/// One stage of a [`WeightedProblem`].
pub struct WeightedStage<'a> {
    p_batt: &'a [f64],
    cost: &'a [f64],
    step: BatteryStep,
}

impl dp::Stage for WeightedStage<'_> {
    #[inline(always)]
    fn num_candidates(&self) -> usize {
        self.p_batt.len()
    }

    #[inline(always)]
    fn transition(&self, c: usize, state: f64) -> Option<Transition> {
        let next = self.step.next(self.p_batt[c], state)?;
        Some(Transition {
            next_state: next,
            cost: self.cost[c],
        })
    }

    #[inline(always)]
    fn transition_batch(
        &self,
        c: usize,
        states: &[f64],
        next: &mut [f64],
        _cost: &mut [f64],
    ) -> BatchCost {
        self.step.next_batch(self.p_batt[c], states, next);
        BatchCost::Uniform(self.cost[c])
    }

    #[inline(always)]
    fn transitions_from(&self, state: f64, next: &mut [f64], cost: &mut [f64]) {
        self.step.next_from(state, self.p_batt, next);
        cost.copy_from_slice(self.cost);
    }

    /// The candidates are sorted by P_b and SoC' falls with P_b (weakly, also
    /// in floating point: every operation of the battery step is
    /// monotone), while the feasible ones form one run (I_b rises with P_b):
    /// the highest SoC' is that of the first feasible candidate, the lowest
    /// that of the last.
    #[inline]
    fn reach(&self, state: f64, up: bool) -> Option<f64> {
        let next = |&p: &f64| self.step.next(p, state);
        if up {
            self.p_batt.iter().find_map(next)
        } else {
            self.p_batt.iter().rev().find_map(next)
        }
    }
}

impl Problem for WeightedProblem {
    type Stage<'a> = WeightedStage<'a>;

    fn num_stages(&self) -> usize {
        self.offsets.len() - 1
    }

    #[inline]
    fn stage(&self, k: usize) -> WeightedStage<'_> {
        let r = self.offsets[k]..self.offsets[k + 1];
        WeightedStage {
            p_batt: &self.p_batt[r.clone()],
            cost: &self.cost[r],
            step: self.step,
        }
    }
}

impl WeightedProblem {
    /// Builds the staircase of candidates for weight `lambda_n` (the set's
    /// stages are sorted by P_b).
    pub fn new(set: &CandidateSet, battery: &Battery, dt: f64, lambda_n: f64) -> Self {
        let mut prob = Self::empty(battery, dt);
        prob.rebuild(set, battery, dt, lambda_n);
        prob
    }

    /// No stage yet (buffers for [`WeightedProblem::rebuild`]).
    fn empty(battery: &Battery, dt: f64) -> Self {
        Self {
            offsets: vec![0],
            p_batt: Vec::new(),
            cost: Vec::new(),
            source: Vec::new(),
            step: BatteryStep::new(battery, dt),
        }
    }

    /// [`WeightedProblem::new`] in the buffers of `self`.
    fn rebuild(&mut self, set: &CandidateSet, battery: &Battery, dt: f64, lambda_n: f64) {
        self.clear(battery, dt);
        for k in 0..set.num_stages() {
            let mut best = f64::INFINITY;
            for i in set.range(k) {
                self.offer(set, i, lambda_n, dt, &mut best);
            }
            self.end_stage();
        }
        self.fit();
    }

    /// Gives back the memory the buffers do not need ([`reuse::fit`]).
    fn fit(&mut self) {
        reuse::fit(&mut self.offsets);
        reuse::fit(&mut self.p_batt);
        reuse::fit(&mut self.cost);
        reuse::fit(&mut self.source);
    }

    /// No stage, in the buffers of `self`.
    fn clear(&mut self, battery: &Battery, dt: f64) {
        self.step = BatteryStep::new(battery, dt);
        self.p_batt.clear();
        self.cost.clear();
        self.source.clear();
        self.offsets.clear();
        self.offsets.push(0);
    }

    /// The staircase step: set candidate i joins the stage being built when
    /// its cost (ṁ_H2,i + λ_N·ṁ_NOx,i)·Δt is below `best`, that of every
    /// candidate before it (which charge more); then `best` is its cost.
    #[inline(always)]
    fn offer(
        &mut self,
        set: &CandidateSet,
        i: usize,
        lambda_n: f64,
        dt: f64,
        best: &mut f64,
    ) -> bool {
        let c = (set.h2_gps[i] + lambda_n * set.nox_gps[i]) * dt;
        let kept = c < *best;
        if kept {
            *best = c;
            self.p_batt.push(set.p_batt_w[i]);
            self.cost.push(c);
            self.source.push(i as u32);
        }
        kept
    }

    /// Closes the stage being built.
    fn end_stage(&mut self) {
        self.offsets.push(self.p_batt.len());
    }

    /// Candidate-set index of kept candidate `c` of stage `k`.
    pub fn source(&self, k: usize, c: usize) -> usize {
        self.source[self.offsets[k] + c] as usize
    }
}

/// What one weighted solve achieved on the true model.
#[derive(Clone, Debug, Serialize)]
pub struct OperatingPoint {
    /// NOx weight λ_N, g H2 per g NOx.
    pub weight: f64,
    /// H2 of the forward re-simulation, g.
    pub h2_g: f64,
    /// NOx of the forward re-simulation, g.
    pub nox_g: f64,
    /// Final SoC.
    pub final_soc: f64,
    /// Cost-to-go at the initial SoC from the backward pass, g.
    pub j0_g: f64,
    /// Weighted cost of the forward pass, g.
    pub forward_cost_g: f64,
    /// Chosen candidate (index into the candidate set) per stage.
    #[serde(skip)]
    pub choices: Vec<usize>,
    /// DP transitions evaluated.
    #[serde(skip)]
    pub transitions: u64,
}

impl OperatingPoint {
    /// (H2/H2₀, NOx/NOx₀): the point normalised by the base vehicle.
    pub fn normalised(&self, h2_0_g: f64, nox_0_g: f64) -> (f64, f64) {
        (self.h2_g / h2_0_g, self.nox_g / nox_0_g)
    }
}

/// Largest accepted |SoC_N − SoC_target| of a forward pass that had to
/// leave the DP's feasible set (see [`crate::dp::boundary`]).
pub const FINAL_SOC_TOLERANCE: f64 = 1e-3;

/// The SoC grid [SoC_min, SoC_max] with the target on a grid point.
pub fn soc_grid(b: &Battery, settings: &DpSettings) -> Result<StateGrid, dp::DpError> {
    let below = ((b.soc_target - b.soc_min) / settings.soc_step).round();
    let above = ((b.soc_max - b.soc_target) / settings.soc_step).round();
    let lo = b.soc_target - below * settings.soc_step;
    let hi = b.soc_target + above * settings.soc_step;
    StateGrid::linspace(lo, hi, (below + above) as usize + 1)
}

thread_local! {
    /// The last single-weight problem this thread solved, whose buffers the
    /// next one reuses.
    static PROBLEM: Slot<WeightedProblem> = const { Slot::new() };
}

/// Solves for one weight and re-simulates the optimal controls.
pub fn solve_weight(
    set: &CandidateSet,
    battery: &Battery,
    dt: f64,
    settings: &DpSettings,
    lambda_n: f64,
) -> Result<OperatingPoint, OcpError> {
    let grid = soc_grid(battery, settings)?;
    lend(
        &PROBLEM,
        || WeightedProblem::empty(battery, dt),
        |problem| problem.rebuild(set, battery, dt, lambda_n),
        |problem| {
            let sol = dp::solve_with_final_window(
                problem,
                &grid,
                final_window(battery, settings),
                battery.soc_target,
            )?;
            operating_point(problem, set, battery, dt, settings, &sol, lambda_n)
        },
    )
}

/// The final-SoC window [SoC_target, SoC_target + δ].
fn final_window(battery: &Battery, settings: &DpSettings) -> (f64, f64) {
    (
        battery.soc_target,
        battery.soc_target + settings.final_soc_window,
    )
}

/// Solves for several weights in one backward pass (a family of at most 64;
/// a single weight alone) and re-simulates each weight's optimal controls;
/// the points come in the order of `weights` and equal those of
/// [`solve_weight`] bit for bit.
pub fn solve_weights(
    set: &CandidateSet,
    battery: &Battery,
    dt: f64,
    settings: &DpSettings,
    weights: &[f64],
) -> Result<Vec<OperatingPoint>, OcpError> {
    if let [w] = weights {
        return Ok(vec![solve_weight(set, battery, dt, settings, *w)?]);
    }
    let grid = soc_grid(battery, settings)?;
    let window = final_window(battery, settings);
    let mut points = Vec::with_capacity(weights.len());
    for group in weights.chunks(MAX_FAMILY) {
        with_family(set, battery, dt, group, |family| {
            let solutions =
                dp::solve_family_with_final_window(family, &grid, window, battery.soc_target)?;
            for ((problem, sol), &w) in family.members().iter().zip(&solutions).zip(group) {
                points.push(operating_point(
                    problem, set, battery, dt, settings, sol, w,
                )?);
            }
            Ok::<(), OcpError>(())
        })?;
    }
    Ok(points)
}

/// The point a solve achieved: H2 and NOx of the chosen candidates, the
/// final SoC; an error if the forward pass is not charge-sustaining.
fn operating_point(
    problem: &WeightedProblem,
    set: &CandidateSet,
    battery: &Battery,
    dt: f64,
    settings: &DpSettings,
    sol: &dp::Solution,
    lambda_n: f64,
) -> Result<OperatingPoint, OcpError> {
    let f = &sol.forward;
    let final_soc = *f.states.last().unwrap_or(&battery.soc_target);
    let n_stages = problem.num_stages();
    let sustained = f.states.len() == n_stages + 1
        && (final_soc - battery.soc_target).abs() <= FINAL_SOC_TOLERANCE;
    if !sustained {
        match &sol.termination {
            Termination::Optimal => {}
            Termination::InfeasibleAtStart { located, .. } => {
                return Err(OcpError::Infeasible(Box::new(Infeasible {
                    weight: lambda_n,
                    soc_target: battery.soc_target,
                    soc_bounds: (battery.soc_min, battery.soc_max),
                    soc_step: settings.soc_step,
                    dt_s: dt,
                    located: located.clone(),
                })))
            }
            Termination::ForwardInfeasible { stage, .. } => {
                return Err(OcpError::NotSustained {
                    weight: lambda_n,
                    left_at_s: (*stage < n_stages).then_some(*stage as f64 * dt),
                    final_soc,
                    soc_target: battery.soc_target,
                })
            }
        }
    }
    let choices: Vec<usize> = f
        .candidates
        .iter()
        .enumerate()
        .map(|(k, &c)| problem.source(k, c))
        .collect();
    let (h2, nox) = choices.iter().fold((0.0, 0.0), |(h, n), &i| {
        (h + set.h2_gps[i] * dt, n + set.nox_gps[i] * dt)
    });
    Ok(OperatingPoint {
        weight: lambda_n,
        h2_g: h2,
        nox_g: nox,
        final_soc,
        j0_g: sol.j0,
        forward_cost_g: f.total_cost,
        choices,
        transitions: sol.transitions_evaluated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dp::Stage;

    /// Powers from strong charging to beyond the current limit, sorted.
    fn stage_powers() -> Vec<f64> {
        (0..400).map(|i| -150e3 + 1e3 * i as f64).collect()
    }

    #[test]
    fn reach_takes_the_first_and_last_feasible_candidates() {
        let battery = Battery::default();
        let p_batt = stage_powers();
        let cost = vec![1.0; p_batt.len()];
        let stage = WeightedStage {
            p_batt: &p_batt,
            cost: &cost,
            step: BatteryStep::new(&battery, 1.0),
        };
        let scan = |x: f64, up: bool| {
            (0..stage.num_candidates())
                .filter_map(|c| stage.transition(c, x).map(|t| t.next_state))
                .reduce(|a, b| if up == (b > a) { b } else { a })
        };
        let feasible = (0..p_batt.len()).filter(|&c| stage.transition(c, 0.5).is_some());
        assert!(
            feasible.count() < p_batt.len(),
            "some candidates must be infeasible"
        );
        for soc in [0.3, 0.42, 0.5, 0.7, 0.9] {
            for up in [true, false] {
                let (fast, slow) = (stage.reach(soc, up), scan(soc, up));
                assert_eq!(
                    fast.map(f64::to_bits),
                    slow.map(f64::to_bits),
                    "SoC {soc}, up {up}"
                );
            }
        }
    }
}
