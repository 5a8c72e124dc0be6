//! Several NOx weights as one [`Family`] of the DP core, built in buffers
//! each thread keeps from one family to the next.
//!
//! Per stage the family holds the union of its weights' staircases (sorted
//! by P_b), which weights offer each union candidate, and their costs. The
//! next SoC of a union candidate is computed once for every weight offering
//! it ([`crate::dp::family`]).

use super::battery_step::BatteryStep;
use super::WeightedProblem;
use crate::components::Battery;
use crate::dp::reuse::{fit, lend, Slot};
use crate::dp::{Family, SharedStage};
use crate::vehicle::candidates::CandidateSet;

/// Most weights in one [`WeightedFamily`] (one bit each in a mask).
pub(super) const MAX_FAMILY: usize = 64;

/// The problems of several NOx weights (at most [`MAX_FAMILY`]) and the
/// union of their staircases.
pub(super) struct WeightedFamily {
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

thread_local! {
    /// The last family this thread solved, whose buffers the next one reuses.
    static FAMILY: Slot<WeightedFamily> = const { Slot::new() };
}

/// `solve(family)` for the family of `weights` (at most [`MAX_FAMILY`]),
/// built in the buffers of the last family this thread solved.
pub(super) fn with_family<R>(
    set: &CandidateSet,
    battery: &Battery,
    dt: f64,
    weights: &[f64],
    solve: impl FnOnce(&WeightedFamily) -> R,
) -> R {
    lend(
        &FAMILY,
        || WeightedFamily::empty(battery, dt),
        |family| family.rebuild(set, battery, dt, weights),
        solve,
    )
}

impl WeightedFamily {
    fn empty(battery: &Battery, dt: f64) -> Self {
        WeightedFamily {
            members: Vec::new(),
            offsets: Vec::new(),
            p_batt: Vec::new(),
            offered: Vec::new(),
            first_cost: Vec::new(),
            costs: Vec::new(),
            step: BatteryStep::new(battery, dt),
        }
    }

    /// The staircases of `weights` and their union, in the buffers of `self`,
    /// in one pass over the set.
    fn rebuild(&mut self, set: &CandidateSet, battery: &Battery, dt: f64, weights: &[f64]) {
        debug_assert!(weights.len() <= MAX_FAMILY);
        self.step = BatteryStep::new(battery, dt);
        self.members.truncate(weights.len());
        while self.members.len() < weights.len() {
            self.members.push(WeightedProblem::empty(battery, dt));
        }
        for p in &mut self.members {
            p.clear(battery, dt);
        }
        self.offsets.clear();
        self.offsets.push(0);
        self.p_batt.clear();
        self.offered.clear();
        self.first_cost.clear();
        self.costs.clear();
        for k in 0..set.num_stages() {
            self.push_stage(set, k, weights, dt);
        }
        for p in &mut self.members {
            p.fit();
        }
        fit(&mut self.offsets);
        fit(&mut self.p_batt);
        fit(&mut self.offered);
        fit(&mut self.first_cost);
        fit(&mut self.costs);
    }

    /// Stage `k` of every member's staircase and of their union, in the
    /// order of the set: a union candidate is one some member keeps.
    fn push_stage(&mut self, set: &CandidateSet, k: usize, weights: &[f64], dt: f64) {
        let mut best = [f64::INFINITY; MAX_FAMILY];
        for i in set.range(k) {
            let mut bits = 0u64;
            for (m, (p, &w)) in self.members.iter_mut().zip(weights).enumerate() {
                if p.offer(set, i, w, dt, &mut best[m]) {
                    bits |= 1 << m;
                }
            }
            if bits == 0 {
                continue;
            }
            self.p_batt.push(set.p_batt_w[i]);
            self.offered.push(bits);
            self.first_cost.push(self.costs.len());
            for (m, p) in self.members.iter().enumerate() {
                if bits & (1 << m) != 0 {
                    self.costs.extend(p.cost.last());
                }
            }
        }
        for p in &mut self.members {
            p.end_stage();
        }
        self.offsets.push(self.p_batt.len());
    }
}

/// One stage of a [`WeightedFamily`].
pub(super) struct WeightedSharedStage<'a> {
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
