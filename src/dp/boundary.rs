//! Final-state constraints with the boundary-line method (Sundström,
//! Ambühl & Guzzella 2010, as DPM's `BoundaryMethod = 'Line'`).
//!
//! With a final-state window [a, b] and plain interpolation, the feasible
//! region shrinks by a whole grid step whenever a stage moves the state by
//! less than one step (an interval with an infinite end is infinite). Here
//! the exact feasible interval [x_l,k, x_h,k] of every stage is computed,
//! together with the cost-to-go on its two ends, and interpolation near a
//! boundary uses the boundary point instead of the infeasible grid point:
//!
//! ```text
//! x_l,N = a, x_h,N = b, J(x_l,N) = J(x_h,N) = 0
//! x_l,k = min { x : max_c f_k(x, c) ≥ x_l,k+1 }   (bisection; f_k rises with x)
//! x_h,k = max { x : min_c f_k(x, c) ≤ x_h,k+1 }
//! J_k(x) = min_c [ g_k(x, c) + Ĩ[J_k+1](f_k(x, c)) ],   x ∈ grid ∩ [x_l,k, x_h,k] and x ∈ {x_l,k, x_h,k}
//! ```
//!
//! where Ĩ interpolates linearly between the neighbouring points of
//! grid ∩ [x_l, x_h] ∪ {x_l, x_h} and is +∞ outside [x_l, x_h]. The
//! forward pass re-optimises against Ĩ[J_k+1] at the true state, so the
//! final state lands in [a, b].

use super::error::DpError;
use super::forward::{self, End, ForwardPass, Pick, Termination};
use super::grid::{StateGrid, ON_POINT_TOL};
use super::kernel::{best_in_row, min_over_candidates};
use super::problem::{Problem, Stage, Transition};
use super::reach;
use super::reuse;
use super::row::{Boundary, Row};
use super::solver::Solution;
use crate::numfmt::Num;

/// Bisection steps for a boundary (interval width 1 → below 1e-13).
const BISECTIONS: usize = 44;

/// The feasible interval of a stage given that of the next one.
fn stage_interval<S: Stage>(stage: &S, grid: &StateGrid, next: &Boundary) -> Option<(f64, f64)> {
    let up = |x: f64| stage.reach(x, true);
    let down = |x: f64| stage.reach(x, false);
    let reaches_up = |x: f64| up(x).is_some_and(|v| v >= next.lo);
    let reaches_down = |x: f64| down(x).is_some_and(|v| v <= next.hi);
    // The grid bounds hold to within rounding (ON_POINT_TOL of a cell).
    let tol = ON_POINT_TOL * grid.step();
    let (lo, hi) = (grid.lo() - tol, grid.hi() + tol);
    let x_l = if reaches_up(lo) {
        lo
    } else if reaches_up(hi) {
        solve_boundary(lo, hi, next.lo, up, reaches_up, true)
    } else {
        return None;
    };
    let x_h = if reaches_down(hi) {
        hi
    } else if reaches_down(lo) {
        solve_boundary(lo, hi, next.hi, down, reaches_down, false)
    } else {
        return None;
    };
    (x_l <= x_h).then_some((x_l, x_h))
}

/// The boundary x where `reach(x) = target`, on the side where `ok` holds.
///
/// A stage moves the state by a nearly constant amount, so the fixed-point
/// iteration x ← x − (reach(x) − target) converges in a few steps; its
/// result is accepted when `ok` holds there and fails a hair further out,
/// else bisection on [lo, hi] decides.
fn solve_boundary(
    lo: f64,
    hi: f64,
    target: f64,
    reach: impl Fn(f64) -> Option<f64>,
    ok: impl Fn(f64) -> bool,
    lower: bool,
) -> f64 {
    let mut x = target;
    for _ in 0..6 {
        let Some(r) = reach(x) else { break };
        let step = r - target;
        x = (x - step).clamp(lo, hi);
        if step.abs() < 1e-13 {
            break;
        }
    }
    let hair = 1e-12 * (hi - lo);
    let outside = if lower { x - hair } else { x + hair };
    for candidate in [x, if lower { x + hair } else { x - hair }] {
        if ok(candidate) && !ok(outside) {
            return candidate;
        }
    }
    if lower {
        bisect(lo, hi, ok)
    } else {
        bisect_down(lo, hi, ok)
    }
}

/// Smallest x in (a, b] with `ok(x)`, given !ok(a) and ok(b).
fn bisect(mut a: f64, mut b: f64, ok: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if ok(m) {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

/// Largest x in [a, b) with `ok(x)`, given ok(a) and !ok(b).
fn bisect_down(mut a: f64, mut b: f64, ok: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if ok(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// Cost-to-go rows (terminal row set) and feasible intervals (terminal one
/// set) of a solve with the final-state window [a, b], before the backward
/// pass; the rows in memory of this thread's earlier solves ([`reuse`]).
pub(super) fn terminal_tables(
    grid: &StateGrid,
    n_stages: usize,
    window: (f64, f64),
) -> (Vec<f64>, Vec<Boundary>) {
    let n = grid.len();
    let mut values = reuse::take_filled((n_stages + 1) * n, f64::INFINITY);
    let mut bounds = vec![Boundary::EMPTY; n_stages + 1];
    bounds[n_stages] = Boundary {
        lo: window.0,
        j_lo: 0.0,
        hi: window.1,
        j_hi: 0.0,
    };
    for (v, &x) in values[n_stages * n..].iter_mut().zip(grid.points()) {
        if x >= window.0 && x <= window.1 {
            *v = 0.0;
        }
    }
    (values, bounds)
}

/// One stage of the backward pass before its hot loop: the feasible
/// interval [x_l, x_h], the grid points inside it, and Ĩ[J_k+1].
pub(super) struct StagePrep {
    pub(super) x_l: f64,
    pub(super) x_h: f64,
    pub(super) inside: std::ops::Range<usize>,
    pub(super) next: Row,
}

impl StagePrep {
    /// None when no state of the stage reaches the next feasible interval.
    pub(super) fn new<S: Stage>(
        stage: &S,
        grid: &StateGrid,
        next: &[f64],
        nb: Boundary,
    ) -> Option<Self> {
        let (x_l, x_h) = stage_interval(stage, grid, &nb)?;
        let pts = grid.points();
        Some(StagePrep {
            x_l,
            x_h,
            inside: pts.partition_point(|&x| x < x_l)..pts.partition_point(|&x| x <= x_h),
            next: Row::new(grid, next, nb),
        })
    }

    /// The stage's feasible interval and the cost-to-go on its ends.
    pub(super) fn boundary<S: Stage>(&self, stage: &S) -> Boundary {
        Boundary {
            lo: self.x_l,
            j_lo: best_in_row(stage, &self.next, self.x_l).0,
            hi: self.x_h,
            j_hi: best_in_row(stage, &self.next, self.x_h).0,
        }
    }
}

/// Backward pass: cost-to-go rows and feasible intervals of every stage.
fn backward<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    window: (f64, f64),
) -> (Vec<f64>, Vec<Boundary>, u64) {
    let n = grid.len();
    let n_stages = problem.num_stages();
    let (mut values, mut bounds) = terminal_tables(grid, n_stages, window);
    let mut evaluated = 0u64;
    for k in (0..n_stages).rev() {
        let stage = problem.stage(k);
        let (head, tail) = values.split_at_mut((k + 1) * n);
        let Some(prep) = StagePrep::new(&stage, grid, &tail[..n], bounds[k + 1]) else {
            continue;
        };
        let inside = prep.inside.clone();
        evaluated += (inside.len() * stage.num_candidates()) as u64;
        min_over_candidates(
            &stage,
            &prep.next,
            inside.start,
            &grid.points()[inside.clone()],
            &mut head[k * n..][inside],
        );
        bounds[k] = prep.boundary(&stage);
    }
    (values, bounds, evaluated)
}

/// Solves with the final-state window [a, b] (terminal cost 0 inside, +∞
/// outside) by the boundary-line method; the forward pass re-optimises at
/// the true state. Memory: 8·(N + 1)·n_x bytes for the cost-to-go rows.
pub fn solve_with_final_window<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    window: (f64, f64),
    x0: f64,
) -> Result<Solution, DpError> {
    check_window_inputs(grid, window, x0)?;
    let (values, bounds, evaluated) = backward(problem, grid, window);
    let solution = finish(problem, grid, &values, &bounds, x0, evaluated);
    reuse::give_back(values);
    Ok(solution)
}

/// Refuses an initial state outside the grid and a window that is not a
/// finite interval.
pub(super) fn check_window_inputs(
    grid: &StateGrid,
    window: (f64, f64),
    x0: f64,
) -> Result<(), DpError> {
    if !grid.contains(x0) {
        return Err(DpError::InitialStateOutsideGrid {
            x0,
            lo: grid.lo(),
            hi: grid.hi(),
        });
    }
    if !(window.0.is_finite() && window.1.is_finite() && window.0 <= window.1) {
        return Err(DpError::InvalidProblem(format!(
            "final-state window [{}, {}] must be finite with lower end ≤ upper end",
            Num(window.0),
            Num(window.1)
        )));
    }
    Ok(())
}

/// J_0(x0) and the forward pass against the backward pass's tables.
pub(super) fn finish<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    values: &[f64],
    bounds: &[Boundary],
    x0: f64,
    evaluated: u64,
) -> Solution {
    let j0 = Row::new(grid, &values[..grid.len()], bounds[0]).interp(x0);
    let (forward, termination) = if j0.is_finite() {
        forward(problem, grid, values, bounds, x0)
    } else {
        let last = bounds[problem.num_stages()];
        let located = reach::locate(problem, grid, x0, Some((last.lo, last.hi)));
        (
            ForwardPass::start_only(x0),
            Termination::InfeasibleAtStart { x0, located },
        )
    };
    Solution {
        j0,
        forward,
        termination,
        transitions_evaluated: evaluated,
        cost_to_go: None,
        policy: None,
    }
}

/// Fallback of the forward pass where the true state sees no candidate with
/// a finite cost-to-go (the candidates jump over the next feasible
/// interval): the feasible candidate landing closest to that interval.
fn closest_to_interval<S: Stage>(stage: &S, b: &Boundary, x: f64) -> Option<(usize, Transition)> {
    let miss = |t: &Transition| (b.lo - t.next_state).max(t.next_state - b.hi).max(0.0);
    (0..stage.num_candidates())
        .filter_map(|c| stage.transition(c, x).map(|t| (c, t)))
        .min_by(|a, b| {
            miss(&a.1)
                .total_cmp(&miss(&b.1))
                .then(a.1.cost.total_cmp(&b.1.cost))
        })
}

/// Forward pass against Ĩ[J_k+1] at the true state. Where no candidate has a
/// finite cost-to-go, the closest one is taken and the run goes on; the
/// termination then names the first such stage.
fn forward<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    values: &[f64],
    bounds: &[Boundary],
    x0: f64,
) -> (ForwardPass, Termination) {
    let n = grid.len();
    let pick = |k: usize, stage: &P::Stage<'_>, x: f64| {
        let row = Row::new(grid, &values[(k + 1) * n..(k + 2) * n], bounds[k + 1]);
        match best_in_row(stage, &row, x) {
            (v, c, Some(tr)) if v.is_finite() => Pick::Candidate(c, tr),
            _ => match closest_to_interval(stage, &bounds[k + 1], x) {
                Some((c, tr)) => Pick::Fallback(c, tr),
                None => Pick::Stop,
            },
        }
    };
    let last = bounds[problem.num_stages()];
    let end = |x: f64| End {
        terminal_cost: if x >= last.lo && x <= last.hi {
            0.0
        } else {
            f64::INFINITY
        },
        must_be_finite: true,
    };
    forward::run(problem, x0, pick, end)
}
