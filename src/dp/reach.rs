//! Where a problem without a feasible solution fails, seen forward from the
//! initial state: the hull of the states reachable from `x0`,
//!
//! ```text
//! R_0   = [x0, x0]
//! R_k+1 = [ min_{x ∈ S_k} min_c f_k(x, c),  max_{x ∈ S_k} max_c f_k(x, c) ] ∩ [lo, hi]
//! ```
//!
//! with `S_k` the ends of `R_k` and the grid points inside it (a state
//! between two reachable ones counts as reachable). The first stage whose
//! `R_k+1` is empty is reported with why it is empty; when every `R_k` is
//! non-empty, `R_N` is compared with the final set.

use super::grid::{StateGrid, ON_POINT_TOL};
use super::problem::{Problem, Stage};

/// The first stage at which a problem without a feasible solution fails.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Infeasibility {
    /// The stage (`N`, the number of stages, for the final state).
    pub stage: usize,
    /// The hull `[lo, hi]` of the states reachable from `x0` at the start of
    /// `stage`.
    pub reachable: (f64, f64),
    /// Why nothing goes on from there.
    pub cause: InfeasibleCause,
}

/// Why a problem fails at the stage an [`Infeasibility`] names.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum InfeasibleCause {
    /// The stage has no control candidate at all.
    NoCandidate,
    /// Candidates exist, but none admits a transition from any reachable
    /// state (the model refuses them there).
    NoTransition,
    /// Every transition from the reachable states lands below the grid's
    /// lower bound; `highest` is the highest next state.
    BelowGrid {
        /// Highest next state of any candidate from any reachable state.
        highest: f64,
    },
    /// Every transition lands above the grid's upper bound; `lowest` is the
    /// lowest next state.
    AboveGrid {
        /// Lowest next state of any candidate from any reachable state.
        lowest: f64,
    },
    /// The reachable final states miss the final set `[lo, hi]` (the hull
    /// of the states with a feasible terminal cost).
    MissesFinalSet {
        /// Lower end of the final set.
        lo: f64,
        /// Upper end of the final set.
        hi: f64,
    },
    /// No final state has a feasible terminal cost.
    EmptyFinalSet,
    /// The reachable hull meets the final set and never empties: the state
    /// grid is too coarse to follow the dynamics (or the reachable set has
    /// gaps the hull fills); a finer grid may make the problem feasible.
    Grid,
}

/// The first stage at which no state reachable from `x0` goes on, or the
/// final state when the reachable hull misses `final_set` (`None`: no
/// final state is feasible).
pub(super) fn locate<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    x0: f64,
    final_set: Option<(f64, f64)>,
) -> Infeasibility {
    let tol = ON_POINT_TOL * grid.step();
    let (lo, hi) = (grid.lo() - tol, grid.hi() + tol);
    let mut reach = (x0, x0);
    for k in 0..problem.num_stages() {
        let fail = |cause| Infeasibility {
            stage: k,
            reachable: reach,
            cause,
        };
        let stage = problem.stage(k);
        if stage.num_candidates() == 0 {
            return fail(InfeasibleCause::NoCandidate);
        }
        let Some((down, up)) = next_hull(&stage, grid, reach) else {
            return fail(InfeasibleCause::NoTransition);
        };
        if up < lo {
            return fail(InfeasibleCause::BelowGrid { highest: up });
        }
        if down > hi {
            return fail(InfeasibleCause::AboveGrid { lowest: down });
        }
        reach = (down.max(grid.lo()), up.min(grid.hi()));
    }
    let cause = match final_set {
        None => InfeasibleCause::EmptyFinalSet,
        Some((a, b)) if reach.1 < a - tol || reach.0 > b + tol => {
            InfeasibleCause::MissesFinalSet { lo: a, hi: b }
        }
        Some(_) => InfeasibleCause::Grid,
    };
    Infeasibility {
        stage: problem.num_stages(),
        reachable: reach,
        cause,
    }
}

/// `(min, max)` of the next states of every candidate from the ends of
/// `reach` and the grid points inside it; None when no candidate is
/// feasible from any of them.
fn next_hull<S: Stage>(stage: &S, grid: &StateGrid, reach: (f64, f64)) -> Option<(f64, f64)> {
    let pts = grid.points();
    let first = pts.partition_point(|&x| x <= reach.0);
    let end = pts.partition_point(|&x| x < reach.1).max(first);
    let samples = [reach.0, reach.1]
        .into_iter()
        .chain(pts[first..end].iter().copied());
    let mut hull: Option<(f64, f64)> = None;
    for x in samples {
        let (Some(down), Some(up)) = (stage.reach(x, false), stage.reach(x, true)) else {
            continue;
        };
        hull = Some(match hull {
            Some((d, u)) => (d.min(down), u.max(up)),
            None => (down, up),
        });
    }
    hull
}

/// The hull of the grid points whose terminal cost passes `feasible`.
pub(super) fn final_set(
    grid: &StateGrid,
    terminal: &[f64],
    feasible: impl Fn(f64) -> bool,
) -> Option<(f64, f64)> {
    let pts = grid.points();
    let first = terminal.iter().position(|&v| feasible(v))?;
    let last = terminal.iter().rposition(|&v| feasible(v))?;
    Some((pts[first], pts[last]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dp::{solve, solve_with_final_window, DpOptions, Termination, Transition};

    /// Per stage the state steps it may take; a step is feasible only from
    /// states below `ceiling`.
    struct Steps {
        stages: Vec<Vec<f64>>,
        ceiling: f64,
    }

    struct StepStage<'a>(&'a [f64], f64);

    impl Stage for StepStage<'_> {
        fn num_candidates(&self) -> usize {
            self.0.len()
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            (x < self.1).then(|| Transition {
                next_state: x + self.0[c],
                cost: self.0[c].abs(),
            })
        }
    }

    impl Problem for Steps {
        type Stage<'a> = StepStage<'a>;
        fn num_stages(&self) -> usize {
            self.stages.len()
        }
        fn stage(&self, k: usize) -> StepStage<'_> {
            StepStage(&self.stages[k], self.ceiling)
        }
    }

    fn steps(stages: &[&[f64]]) -> Steps {
        Steps {
            stages: stages.iter().map(|s| s.to_vec()).collect(),
            ceiling: f64::INFINITY,
        }
    }

    /// The located infeasibility of a solve with the final window [a, b]
    /// on the grid 0, 0.1, …, 1 from x0.
    fn located(p: &Steps, window: (f64, f64), x0: f64) -> Infeasibility {
        let grid = StateGrid::linspace(0.0, 1.0, 11).unwrap();
        match solve_with_final_window(p, &grid, window, x0)
            .unwrap()
            .termination
        {
            Termination::InfeasibleAtStart { x0: x, located } => {
                assert_eq!(x, x0);
                located
            }
            t => panic!("expected an infeasible start, got {t:?}"),
        }
    }

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12
    }

    #[test]
    fn a_stage_without_candidates_is_named() {
        let p = steps(&[&[0.0, 0.1], &[0.0], &[], &[0.0]]);
        let at = located(&p, (0.5, 0.7), 0.5);
        assert_eq!((at.stage, at.cause), (2, InfeasibleCause::NoCandidate));
        assert!(close(at.reachable, (0.5, 0.6)), "{:?}", at.reachable);
    }

    #[test]
    fn a_draining_state_is_named_where_it_leaves_the_grid() {
        let p = steps(&[&[-0.3, -0.2], &[-0.4, -0.35], &[0.5]]);
        let at = located(&p, (0.5, 0.6), 0.5);
        assert_eq!(at.stage, 1);
        assert!(close(at.reachable, (0.2, 0.3)), "{:?}", at.reachable);
        match at.cause {
            InfeasibleCause::BelowGrid { highest } => assert!((highest + 0.05).abs() < 1e-12),
            c => panic!("expected BelowGrid, got {c:?}"),
        }
        let up = steps(&[&[0.6]]);
        let at = located(&up, (0.5, 0.6), 0.5);
        assert_eq!(at.stage, 0);
        assert!(matches!(at.cause, InfeasibleCause::AboveGrid { lowest } if lowest > 1.0));
    }

    #[test]
    fn a_model_that_refuses_every_candidate_is_no_transition() {
        let mut p = steps(&[&[0.1], &[0.1], &[-0.1]]);
        p.ceiling = 0.65;
        let at = located(&p, (0.5, 0.5), 0.5);
        assert_eq!(at.stage, 2);
        assert_eq!(at.cause, InfeasibleCause::NoTransition);
        assert!(close(at.reachable, (0.7, 0.7)), "{:?}", at.reachable);
    }

    #[test]
    fn reachable_states_that_miss_the_final_window_name_the_final_stage() {
        let p = steps(&[&[0.0, -0.1], &[0.0, -0.1]]);
        let at = located(&p, (0.8, 0.9), 0.5);
        assert_eq!(at.stage, 2);
        assert_eq!(
            at.cause,
            InfeasibleCause::MissesFinalSet { lo: 0.8, hi: 0.9 }
        );
        assert!(close(at.reachable, (0.3, 0.5)), "{:?}", at.reachable);
    }

    #[test]
    fn terminal_costs_give_the_final_set_or_blame_the_grid() {
        let grid = StateGrid::linspace(0.0, 1.0, 3).unwrap();
        let p = steps(&[&[0.3]]);
        let at = |terminal: [f64; 3]| match solve(&p, &grid, &terminal, 0.5, &DpOptions::strict())
            .unwrap()
            .termination
        {
            Termination::InfeasibleAtStart { located, .. } => located,
            t => panic!("expected an infeasible start, got {t:?}"),
        };
        let inf = f64::INFINITY;
        assert_eq!(at([inf; 3]).cause, InfeasibleCause::EmptyFinalSet);
        assert_eq!(
            at([inf, inf, 0.0]).cause,
            InfeasibleCause::MissesFinalSet { lo: 1.0, hi: 1.0 }
        );
        // 0.8 lies between the feasible ends 0 and 1, but next to the
        // infeasible point 0.5: only the grid stands in the way.
        let grid_bound = at([0.0, inf, 0.0]);
        assert_eq!(
            (grid_bound.stage, grid_bound.cause),
            (1, InfeasibleCause::Grid)
        );
        assert!(close(grid_bound.reachable, (0.8, 0.8)));
    }
}
