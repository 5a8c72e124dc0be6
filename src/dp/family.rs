//! A family of problems on the same stages that share their dynamics, solved
//! in one backward pass.
//!
//! Member m of a [`Family`] is a [`Problem`] of its own. At stage k it offers
//! some of the stage's shared candidates, each with a cost g_m,k(c) that does
//! not depend on the state; the next state f_k(x, c) of a candidate is the
//! same for every member that offers it. The backward pass of every member is
//!
//! ```text
//! J_m,k(x_i) = min_{c offered by m} [ g_m,k(c) + Ĩ[J_m,k+1](f_k(x_i, c)) ]
//! ```
//!
//! as in [`solve_with_final_window`](super::solve_with_final_window), but
//! f_k(x_i, c) is computed once per stage, state and candidate for all
//! members. The NOx-weight sweep of a Pareto front is such a family: every
//! weight moves the SoC the same way and only prices H2 and NOx differently.
//!
//! Each member's solution is bit-identical to its own solve (tested), so a
//! family may be split across threads in any way without changing a result.

use super::boundary::{check_window_inputs, finish, terminal_tables, StagePrep};
use super::error::DpError;
use super::grid::StateGrid;
use super::kernel::{min_over_shared, Target};
use super::problem::{Problem, SharedStage, Stage};
use super::reuse;
use super::row::Boundary;
use super::solver::Solution;

/// Problems that share the candidates' next states (see the module docs).
pub trait Family: Sync {
    /// A member problem; its stage `k` offers, in this order, the shared
    /// candidates `c` with `shared(k).cost(m, c) = Some(_)`, with the same
    /// next states and those costs.
    type Member: Problem;
    /// The shared view of one stage.
    type Shared<'a>: SharedStage
    where
        Self: 'a;

    /// The member problems (all with the same number of stages).
    fn members(&self) -> &[Self::Member];

    /// The shared view of stage `k`.
    fn shared(&self, k: usize) -> Self::Shared<'_>;
}

/// Solves every member of `family` with the final-state window [a, b] by the
/// boundary-line method (as [`solve_with_final_window`](super::solve_with_final_window))
/// in one backward pass, then runs each member's forward pass.
///
/// Memory: 8·(N + 1)·n_x bytes of cost-to-go rows per member.
///
/// # Errors
/// [`DpError`] when `x0` is outside the grid, the window is not a finite
/// interval, or the members do not have the same number of stages.
pub fn solve_family_with_final_window<F: Family>(
    family: &F,
    grid: &StateGrid,
    window: (f64, f64),
    x0: f64,
) -> Result<Vec<Solution>, DpError> {
    check_window_inputs(grid, window, x0)?;
    let members = family.members();
    let Some(n_stages) = members.first().map(Problem::num_stages) else {
        return Ok(Vec::new());
    };
    if let Some(m) = members.iter().position(|p| p.num_stages() != n_stages) {
        return Err(DpError::InvalidProblem(format!(
            "family member {m} has {} stages, member 0 has {n_stages}",
            members[m].num_stages()
        )));
    }
    let tables = backward(family, grid, n_stages, window);
    Ok(members
        .iter()
        .zip(tables)
        .map(|(p, t)| {
            let solution = finish(p, grid, &t.values, &t.bounds, x0, t.evaluated);
            reuse::give_back(t.values);
            solution
        })
        .collect())
}

/// One member's backward-pass tables.
struct Tables {
    values: Vec<f64>,
    bounds: Vec<Boundary>,
    evaluated: u64,
}

fn backward<F: Family>(
    family: &F,
    grid: &StateGrid,
    n_stages: usize,
    window: (f64, f64),
) -> Vec<Tables> {
    let n = grid.len();
    let members = family.members();
    let mut tables: Vec<Tables> = members
        .iter()
        .map(|_| {
            let (values, bounds) = terminal_tables(grid, n_stages, window);
            Tables {
                values,
                bounds,
                evaluated: 0,
            }
        })
        .collect();
    for k in (0..n_stages).rev() {
        let stages: Vec<_> = members.iter().map(|p| p.stage(k)).collect();
        let preps: Vec<Option<StagePrep>> = stages
            .iter()
            .zip(&tables)
            .map(|(stage, t)| {
                let next = &t.values[(k + 1) * n..(k + 2) * n];
                StagePrep::new(stage, grid, next, t.bounds[k + 1])
            })
            .collect();
        let mut targets: Vec<Target<'_>> = tables
            .iter_mut()
            .zip(&preps)
            .enumerate()
            .filter_map(|(m, (t, prep))| {
                let prep = prep.as_ref()?;
                t.evaluated += (prep.inside.len() * stages[m].num_candidates()) as u64;
                Some(Target {
                    member: m,
                    next: &prep.next,
                    first: prep.inside.start,
                    out: &mut t.values[k * n..][prep.inside.clone()],
                })
            })
            .collect();
        min_over_shared(&family.shared(k), grid.points(), &mut targets);
        for ((stage, t), prep) in stages.iter().zip(tables.iter_mut()).zip(&preps) {
            if let Some(prep) = prep {
                t.bounds[k] = prep.boundary(stage);
            }
        }
    }
    tables
}
