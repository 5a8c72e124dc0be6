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

use crate::components::Battery;
use crate::dp::{
    self, BatchCost, Family, Problem, SharedStage, StateGrid, Termination, Transition,
};
use crate::vehicle::candidates::CandidateSet;
use serde::{Deserialize, Serialize};

mod battery_step;
mod error;

use battery_step::BatteryStep;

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
        let mut prob = Self {
            offsets: vec![0],
            p_batt: Vec::new(),
            cost: Vec::new(),
            source: Vec::new(),
            step: BatteryStep::new(battery, dt),
        };
        for k in 0..set.num_stages() {
            let mut best = f64::INFINITY;
            for i in set.range(k) {
                let c = (set.h2_gps[i] + lambda_n * set.nox_gps[i]) * dt;
                if c < best {
                    best = c;
                    prob.p_batt.push(set.p_batt_w[i]);
                    prob.cost.push(c);
                    prob.source.push(i as u32);
                }
            }
            prob.offsets.push(prob.p_batt.len());
        }
        prob
    }

    /// Candidate-set index of kept candidate `c` of stage `k`.
    pub fn source(&self, k: usize, c: usize) -> usize {
        self.source[self.offsets[k] + c] as usize
    }
}

/// Most weights in one [`WeightedFamily`] (one bit each in a mask).
const MAX_FAMILY: usize = 64;

/// The problems of several NOx weights (at most 64) as one [`Family`]: per
/// stage the union of the weights' staircases (sorted by P_b), which weights
/// offer each union candidate, and their costs.
struct WeightedFamily {
    members: Vec<WeightedProblem>,
    offsets: Vec<usize>,
    p_batt: Vec<f64>,
    /// Bit m set: member m offers the union candidate.
    offered: Vec<u64>,
    /// Where the union candidate's costs start in `costs` (one per member
    /// offering it, in member order).
    first_cost: Vec<usize>,
    costs: Vec<f64>,
    step: BatteryStep,
}

impl WeightedFamily {
    /// The staircases of `weights` (at most [`MAX_FAMILY`]) and their union.
    fn new(set: &CandidateSet, battery: &Battery, dt: f64, weights: &[f64]) -> Self {
        debug_assert!(weights.len() <= MAX_FAMILY);
        let members: Vec<WeightedProblem> = weights
            .iter()
            .map(|&w| WeightedProblem::new(set, battery, dt, w))
            .collect();
        // One cost per member and kept candidate; the union has at most as
        // many candidates, and at most those of the set.
        let own: usize = members.iter().map(|p| p.p_batt.len()).sum();
        let union = own.min(set.len());
        let mut family = WeightedFamily {
            offsets: vec![0],
            p_batt: Vec::with_capacity(union),
            offered: Vec::with_capacity(union),
            first_cost: Vec::with_capacity(union),
            costs: Vec::with_capacity(own),
            step: BatteryStep::new(battery, dt),
            members: Vec::new(),
        };
        // mask[i − first] = the members offering set candidate i of the stage.
        let mut mask: Vec<u64> = Vec::new();
        let mut cursor = vec![0usize; members.len()];
        for k in 0..set.num_stages() {
            let range = set.range(k);
            mask.clear();
            mask.resize(range.len(), 0);
            for (m, p) in members.iter().enumerate() {
                for &src in &p.source[p.offsets[k]..p.offsets[k + 1]] {
                    mask[src as usize - range.start] |= 1 << m;
                }
                cursor[m] = p.offsets[k];
            }
            for (i, &bits) in range.zip(&mask) {
                if bits == 0 {
                    continue;
                }
                family.p_batt.push(set.p_batt_w[i]);
                family.offered.push(bits);
                family.first_cost.push(family.costs.len());
                for (m, p) in members.iter().enumerate() {
                    if bits & (1 << m) != 0 {
                        family.costs.push(p.cost[cursor[m]]);
                        cursor[m] += 1;
                    }
                }
            }
            family.offsets.push(family.p_batt.len());
        }
        family.members = members;
        family
    }
}

/// One stage of a [`WeightedFamily`].
struct WeightedSharedStage<'a> {
    p_batt: &'a [f64],
    offered: &'a [u64],
    first_cost: &'a [usize],
    costs: &'a [f64],
    step: BatteryStep,
}

impl SharedStage for WeightedSharedStage<'_> {
    #[inline(always)]
    fn num_candidates(&self) -> usize {
        self.p_batt.len()
    }

    #[inline(always)]
    fn next_batch(&self, c: usize, states: &[f64], next: &mut [f64]) {
        self.step.next_batch(self.p_batt[c], states, next);
    }

    /// The member's cost is the one after those of the lower members
    /// offering the candidate.
    #[inline(always)]
    fn cost(&self, member: usize, c: usize) -> Option<f64> {
        let bits = self.offered[c];
        let bit = 1u64 << member;
        (bits & bit != 0).then(|| {
            let rank = (bits & (bit - 1)).count_ones() as usize;
            self.costs[self.first_cost[c] + rank]
        })
    }

    /// The set bits of the candidate's mask, lowest first, with the costs
    /// stored in that order.
    #[inline(always)]
    fn for_each_offer(&self, c: usize, members: usize, mut f: impl FnMut(usize, f64)) {
        let below = if members >= MAX_FAMILY {
            u64::MAX
        } else {
            (1u64 << members) - 1
        };
        let mut bits = self.offered[c] & below;
        let costs = &self.costs[self.first_cost[c]..];
        let mut rank = 0;
        while bits != 0 {
            f(bits.trailing_zeros() as usize, costs[rank]);
            rank += 1;
            bits &= bits - 1;
        }
    }
}

impl Family for WeightedFamily {
    type Member = WeightedProblem;
    type Shared<'a> = WeightedSharedStage<'a>;

    fn members(&self) -> &[WeightedProblem] {
        &self.members
    }

    fn shared(&self, k: usize) -> WeightedSharedStage<'_> {
        let r = self.offsets[k]..self.offsets[k + 1];
        WeightedSharedStage {
            p_batt: &self.p_batt[r.clone()],
            offered: &self.offered[r.clone()],
            first_cost: &self.first_cost[r],
            costs: &self.costs,
            step: self.step,
        }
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

/// Solves for one weight and re-simulates the optimal controls.
pub fn solve_weight(
    set: &CandidateSet,
    battery: &Battery,
    dt: f64,
    settings: &DpSettings,
    lambda_n: f64,
) -> Result<OperatingPoint, OcpError> {
    let problem = WeightedProblem::new(set, battery, dt, lambda_n);
    let grid = soc_grid(battery, settings)?;
    let sol = dp::solve_with_final_window(
        &problem,
        &grid,
        final_window(battery, settings),
        battery.soc_target,
    )?;
    operating_point(&problem, set, battery, dt, settings, &sol, lambda_n)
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
        let family = WeightedFamily::new(set, battery, dt, group);
        let solutions =
            dp::solve_family_with_final_window(&family, &grid, window, battery.soc_target)?;
        for ((problem, sol), &w) in family.members().iter().zip(&solutions).zip(group) {
            points.push(operating_point(
                problem, set, battery, dt, settings, sol, w,
            )?);
        }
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
