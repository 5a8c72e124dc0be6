//! The best candidate at one state, `min_c [g(x, c) + I[J](f(x, c))]`, lowest
//! candidate on ties: one scan for every convention, which differ only in
//! how the transitions are produced and how the next cost-to-go `I[J]` is
//! interpolated.

use super::grid::StateGrid;
use super::problem::{Stage, Transition};
use super::row::Row;

/// `(v, c, t)` with `v = min over candidates of t.cost + cost_to_go(t.next_state)`,
/// `c` the first candidate reaching it and `t` its transition; `(+∞, 0,
/// None)` when no candidate gives a value below `+∞`.
#[inline(always)]
pub(super) fn best_candidate(
    candidates: impl Iterator<Item = (usize, Transition)>,
    cost_to_go: impl Fn(f64) -> f64,
) -> (f64, usize, Option<Transition>) {
    let mut best = f64::INFINITY;
    let mut arg = 0;
    let mut chosen = None;
    for (c, tr) in candidates {
        let v = tr.cost + cost_to_go(tr.next_state);
        if v < best {
            best = v;
            arg = c;
            chosen = Some(tr);
        }
    }
    (best, arg, chosen)
}

/// Strict conventions: the transitions of [`Stage::transition`] against
/// `I[next]` = [`StateGrid::interp`].
#[inline(always)]
pub(super) fn best_strict<S: Stage>(
    stage: &S,
    num_candidates: usize,
    grid: &StateGrid,
    next: &[f64],
    x: f64,
) -> (f64, usize, Option<Transition>) {
    best_candidate(
        (0..num_candidates).filter_map(|c| stage.transition(c, x).map(|t| (c, t))),
        |y| grid.interp(next, y),
    )
}

/// Boundary-line method: the transitions of [`Stage::transitions_from`]
/// (`NaN` next state where infeasible) against Ĩ[J_k+1] = [`Row::interp`].
#[inline(always)]
pub(super) fn best_in_row<S: Stage>(
    stage: &S,
    row: &Row,
    x: f64,
) -> (f64, usize, Option<Transition>) {
    let nc = stage.num_candidates();
    let (mut next, mut cost) = (vec![0.0; nc], vec![0.0; nc]);
    stage.transitions_from(x, &mut next, &mut cost);
    best_candidate(
        (0..nc).filter(|&c| !next[c].is_nan()).map(|c| {
            let t = Transition {
                next_state: next[c],
                cost: cost[c],
            };
            (c, t)
        }),
        |y| row.interp(y),
    )
}
