//! The problem side of the DP core: what a user implements.
//!
//! A problem is a sequence of stages `k = 0..N`. At stage `k` and state `x`,
//! each control candidate `c` either is infeasible or yields a
//! [`Transition`]: the next state `x' = f_k(x, c)` and the stage cost
//! `g_k(x, c)`. The solver minimises
//! `Σ_k g_k(x_k, c_k) + φ(x_N)` over the candidate sequence, where `φ` is the
//! terminal cost given on the state grid.
//!
//! Everything that does not depend on the state (per-stage demands, the
//! drivetrain operating point of a candidate, ...) belongs in the
//! [`Problem::stage`] constructor, which the solver calls once per stage and
//! pass; [`Stage::transition`] is the hot path and is called
//! `grid points × candidates` times per stage.

/// Outcome of applying one control candidate at one state.
#[derive(Clone, Copy, Debug)]
pub struct Transition {
    /// State at the start of the next stage, `x_{k+1}`.
    pub next_state: f64,
    /// Cost of the stage, `g_k(x_k, c)`.
    pub cost: f64,
}

/// A finite-horizon, one-dimensional-state optimal control problem.
///
/// Implementors are plain data; the solver is generic over them so that the
/// hot loop inlines through [`Stage::transition`] (no dynamic dispatch).
pub trait Problem: Sync {
    /// The per-stage view, built once per stage by [`Problem::stage`].
    type Stage<'a>: Stage
    where
        Self: 'a;

    /// Number of stages `N` (the state trajectory has `N + 1` points).
    fn num_stages(&self) -> usize;

    /// The view of stage `k`, `0 <= k < num_stages()`.
    fn stage(&self, k: usize) -> Self::Stage<'_>;
}

/// One stage of a [`Problem`]: a finite set of control candidates (shared
/// by the threads that split the stage's states).
pub trait Stage: Sync {
    /// Number of control candidates at this stage (may be zero).
    fn num_candidates(&self) -> usize;

    /// Apply candidate `candidate` at state `state`. None = infeasible.
    fn transition(&self, candidate: usize, state: f64) -> Option<Transition>;

    /// Numeric control value of a candidate (DPM-compatible forward pass
    /// interpolates it). Default: candidate as f64.
    #[inline]
    fn control_value(&self, candidate: usize) -> f64 {
        candidate as f64
    }

    /// Apply an arbitrary (interpolated) control value; default None = not
    /// supported.
    ///
    /// Only the [`DpmCompat`](super::Conventions::DpmCompat) forward pass calls
    /// this; a problem used with those conventions must override it. A None
    /// ends that forward pass with
    /// [`Termination::ForwardInfeasible`](super::Termination::ForwardInfeasible).
    #[inline]
    fn transition_at_control(&self, _control: f64, _state: f64) -> Option<Transition> {
        None
    }

    /// Applies `candidate` to a batch of states: `next[i]` for `states[i]`,
    /// `NaN` where infeasible, and the stage costs, either one for the whole
    /// batch ([`BatchCost::Uniform`]) or written to `cost[i]`
    /// ([`BatchCost::PerState`]). The default calls [`Stage::transition`];
    /// problems override it with a branch-free loop for the backward pass's
    /// hot path.
    #[inline]
    fn transition_batch(
        &self,
        candidate: usize,
        states: &[f64],
        next: &mut [f64],
        cost: &mut [f64],
    ) -> BatchCost {
        for ((x, n), g) in states.iter().zip(next.iter_mut()).zip(cost.iter_mut()) {
            match self.transition(candidate, *x) {
                Some(t) => {
                    *n = t.next_state;
                    *g = t.cost;
                }
                None => {
                    *n = f64::NAN;
                    *g = f64::INFINITY;
                }
            }
        }
        BatchCost::PerState
    }

    /// Applies every candidate at one state: `next[c]` (`NaN` where
    /// infeasible) and `cost[c]`, bit-identical to [`Stage::transition`].
    /// The default calls [`Stage::transition`]; problems override it with a
    /// branch-free loop (the boundaries and the forward pass call it once
    /// per stage).
    #[inline]
    fn transitions_from(&self, state: f64, next: &mut [f64], cost: &mut [f64]) {
        for (c, (n, g)) in next.iter_mut().zip(cost.iter_mut()).enumerate() {
            (*n, *g) = match self.transition(c, state) {
                Some(t) => (t.next_state, t.cost),
                None => (f64::NAN, f64::INFINITY),
            };
        }
    }

    /// max_c f(x, c) (`up`) or min_c f(x, c) over the feasible candidates;
    /// None if none is feasible. The default scans every candidate; a
    /// problem that knows the order of its candidates overrides it.
    #[inline]
    fn reach(&self, state: f64, up: bool) -> Option<f64> {
        (0..self.num_candidates())
            .filter_map(|c| self.transition(c, state).map(|t| t.next_state))
            .reduce(|a, b| if up == (b > a) { b } else { a })
    }
}

/// The stage cost of a batch of transitions (see [`Stage::transition_batch`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BatchCost {
    /// The same cost for every state of the batch.
    Uniform(f64),
    /// One cost per state, written to the batch's cost slice.
    PerState,
}

/// The candidates of one stage of a [`Family`](super::Family), shared by its members.
pub trait SharedStage {
    /// Number of shared candidates (the union over the members).
    fn num_candidates(&self) -> usize;

    /// The next states f_k(x, c) of candidate `c` for a batch of states
    /// (`NaN` where infeasible), bit-identical to what each member's own
    /// [`Stage::transition_batch`] gives.
    fn next_batch(&self, c: usize, states: &[f64], next: &mut [f64]);

    /// Member `member`'s cost of candidate `c`, None if it does not offer it.
    fn cost(&self, member: usize, c: usize) -> Option<f64>;

    /// Calls `f(m, g_m(c))` for every member m < `members` that offers
    /// candidate `c`, in member order. The default asks
    /// [`SharedStage::cost`] of each member; a stage that stores which
    /// members offer a candidate overrides it (called once per stage and
    /// candidate in the backward pass).
    #[inline(always)]
    fn for_each_offer(&self, c: usize, members: usize, mut f: impl FnMut(usize, f64)) {
        for m in 0..members {
            if let Some(g) = self.cost(m, c) {
                f(m, g);
            }
        }
    }
}
