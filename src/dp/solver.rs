//! Solver state (the per-stage tables of the backward pass) and the runner
//! [`solve`].
//!
//! # Backward pass, strict conventions (h2hev's default)
//!
//! With `φ` the terminal cost on the grid and `I[J](x)` the linear
//! interpolation of [`StateGrid::interp`]:
//!
//! ```text
//! J_N(x_i) = φ(x_i)
//! J_k(x_i) = min_c [ g_k(x_i, c) + I[J_{k+1}](f_k(x_i, c)) ],  k = N−1, …, 0
//! ```
//!
//! An infeasible candidate, or a next state outside `[lo, hi]`, contributes
//! `+∞`; ties go to the lowest candidate. Every row `J_0 … J_N` is kept
//! (`8·(N + 1)·n_x` bytes: 35 MB for 7200 stages × 601 points) because the
//! forward pass re-optimises against them at the true, off-grid state.
//!
//! # Backward pass, DPM conventions
//!
//! As in DPM (Sundström & Guzzella 2009) with `BoundaryMethod = 'none'`:
//! a finite `my_inf` marks infeasibility and enters the interpolation,
//!
//! ```text
//! Jt(x_i, c) = my_inf                                   if infeasible or f_k ∉ [lo, hi]
//!            = min(g_k(x_i, c) + I_clamp[J_{k+1}](f_k), my_inf)   otherwise
//! J_k(x_i)   = min_c Jt(x_i, c),   Uo_k(x_i) = argmin_c (lowest on ties)
//! ```
//!
//! with the terminal cost clipped to `my_inf`. Only two cost rows are live;
//! the policy is stored as candidate indices, `2·N·n_x` bytes (`u16`) or
//! `4·N·n_x` bytes when a stage has more than 65 536 candidates.

use super::error::DpError;
use super::forward::{self, ForwardPass, Termination};
use super::grid::StateGrid;
use super::problem::{Problem, Stage};
use super::reach;
use super::scan::best_strict;
use super::split::dpm_stage_split;
use super::tables::{CostToGo, Policy};

/// Conventions of a solve: how infeasibility, the grid bounds and the forward
/// pass are treated.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Conventions {
    /// h2hev's conventions: infeasible = `+∞`, next states outside the grid
    /// are infeasible, and the forward pass re-optimises over the candidates
    /// at the true state of every stage.
    #[default]
    Strict,
    /// The conventions of the DPM Matlab tool: a finite `my_inf` that enters
    /// the interpolation, arc cost `my_inf` when infeasible or out of bounds,
    /// cost-to-go clipped to `my_inf`, and a forward pass that interpolates
    /// the stored policy (control values) at the true state and applies it
    /// with [`Stage::transition_at_control`].
    DpmCompat {
        /// The finite stand-in for infinity (DPM's `MyInf`).
        my_inf: f64,
    },
}

/// Options of [`solve`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DpOptions {
    /// Conventions of the solve.
    pub conventions: Conventions,
    /// Return the full cost-to-go table (and, for DPM conventions, the policy)
    /// in the [`Solution`]. With DPM conventions this makes the backward pass
    /// keep every cost row (`8·(N + 1)·n_x` bytes) instead of two.
    pub keep_tables: bool,
}

impl DpOptions {
    /// Strict conventions, tables dropped after the forward pass.
    pub fn strict() -> Self {
        DpOptions::default()
    }

    /// DPM conventions with the given `my_inf`, tables dropped.
    pub fn dpm_compat(my_inf: f64) -> Self {
        DpOptions {
            conventions: Conventions::DpmCompat { my_inf },
            keep_tables: false,
        }
    }
}

/// Result of [`solve`].
#[derive(Clone, Debug)]
pub struct Solution {
    /// Cost-to-go of stage 0 interpolated at `x0` (includes the terminal cost).
    pub j0: f64,
    /// The forward pass from `x0` on the true model.
    pub forward: ForwardPass,
    /// How the solve ended.
    pub termination: Termination,
    /// Backward-pass evaluations: `Σ_k n_x · num_candidates(k)`.
    pub transitions_evaluated: u64,
    /// Every cost-to-go row, if [`DpOptions::keep_tables`] was set.
    pub cost_to_go: Option<CostToGo>,
    /// The policy table (DPM conventions only), if [`DpOptions::keep_tables`]
    /// was set.
    pub policy: Option<Policy>,
}

impl Solution {
    /// Whether the solve ended with [`Termination::Optimal`].
    pub fn is_optimal(&self) -> bool {
        self.termination == Termination::Optimal
    }
}

/// Solve `problem` on `grid` from `x0` by backward dynamic programming and a
/// forward pass on the true model.
///
/// `terminal_cost[i]` is `φ(x_i)`, finite or `+∞` (infeasible final state).
/// The solve is single-threaded and deterministic; it allocates its tables
/// once and nothing per transition.
///
/// # Errors
/// [`DpError`] when `terminal_cost` does not have one finite-or-`+∞` entry
/// per grid point, `x0` is outside the grid, `my_inf` is not finite and
/// positive, or the tables would not fit in memory.
pub fn solve<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    terminal_cost: &[f64],
    x0: f64,
    options: &DpOptions,
) -> Result<Solution, DpError> {
    validate(grid, terminal_cost, x0, options)?;
    let n_stages = problem.num_stages();
    match options.conventions {
        Conventions::Strict => {
            let (ctg, evaluated) = backward_strict(problem, grid, terminal_cost)?;
            let j0 = grid.interp(ctg.row(0), x0);
            let (forward, termination) = if j0.is_finite() {
                forward::forward_strict(problem, grid, &ctg, x0)
            } else {
                let finite = reach::final_set(grid, terminal_cost, f64::is_finite);
                let located = reach::locate(problem, grid, x0, finite);
                (
                    ForwardPass::start_only(x0),
                    Termination::InfeasibleAtStart { x0, located },
                )
            };
            debug_assert_eq!(ctg.num_rows(), n_stages + 1);
            Ok(Solution {
                j0,
                forward,
                termination,
                transitions_evaluated: evaluated,
                cost_to_go: options.keep_tables.then_some(ctg),
                policy: None,
            })
        }
        Conventions::DpmCompat { my_inf } => {
            let terminal: Vec<f64> = terminal_cost.iter().map(|&v| v.min(my_inf)).collect();
            let out = backward_dpm(problem, grid, &terminal, my_inf, options.keep_tables)?;
            let j0 = grid.interp_clamped(&out.j_first, x0);
            let (forward, termination) = if j0 < my_inf {
                forward::forward_dpm(problem, grid, &out.policy, &terminal, x0)
            } else {
                let below = reach::final_set(grid, &terminal, |v| v < my_inf);
                let located = reach::locate(problem, grid, x0, below);
                (
                    ForwardPass::start_only(x0),
                    Termination::InfeasibleAtStart { x0, located },
                )
            };
            Ok(Solution {
                j0,
                forward,
                termination,
                transitions_evaluated: out.evaluated,
                cost_to_go: out.cost_to_go,
                policy: options.keep_tables.then_some(out.policy),
            })
        }
    }
}

fn validate(
    grid: &StateGrid,
    terminal_cost: &[f64],
    x0: f64,
    options: &DpOptions,
) -> Result<(), DpError> {
    if terminal_cost.len() != grid.len() {
        return Err(DpError::TerminalCostLength {
            expected: grid.len(),
            found: terminal_cost.len(),
        });
    }
    if let Some((index, &value)) = terminal_cost
        .iter()
        .enumerate()
        .find(|(_, v)| v.is_nan() || **v == f64::NEG_INFINITY)
    {
        return Err(DpError::TerminalCostInvalid {
            index,
            state: grid.points()[index],
            value,
        });
    }
    if !grid.contains(x0) {
        return Err(DpError::InitialStateOutsideGrid {
            x0,
            lo: grid.lo(),
            hi: grid.hi(),
        });
    }
    if let Conventions::DpmCompat { my_inf } = options.conventions {
        if !(my_inf.is_finite() && my_inf > 0.0) {
            return Err(DpError::InvalidMyInf { my_inf });
        }
    }
    Ok(())
}

fn table_len(rows: usize, points: usize) -> Result<usize, DpError> {
    let err = DpError::TableTooLarge {
        stages: rows,
        points,
    };
    let len = rows.checked_mul(points).ok_or(err.clone())?;
    // A Vec<f64> may hold at most isize::MAX bytes.
    if len > isize::MAX as usize / std::mem::size_of::<f64>() {
        return Err(err);
    }
    Ok(len)
}

fn backward_strict<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    terminal_cost: &[f64],
) -> Result<(CostToGo, u64), DpError> {
    let n = grid.len();
    let n_stages = problem.num_stages();
    let mut values = vec![0.0; table_len(n_stages + 1, n)?];
    values[n_stages * n..].copy_from_slice(terminal_cost);
    let mut evaluated = 0u64;
    for k in (0..n_stages).rev() {
        let stage = problem.stage(k);
        let nc = stage.num_candidates();
        let (head, tail) = values.split_at_mut((k + 1) * n);
        let current = &mut head[k * n..];
        let next = &tail[..n];
        for (out, &x) in current.iter_mut().zip(grid.points()) {
            *out = best_strict(&stage, nc, grid, next, x).0;
        }
        evaluated += (n as u64) * (nc as u64);
    }
    Ok((
        CostToGo {
            n_points: n,
            values,
        },
        evaluated,
    ))
}

struct DpmBackward {
    policy: Policy,
    j_first: Vec<f64>,
    cost_to_go: Option<CostToGo>,
    evaluated: u64,
}

fn backward_dpm<P: Problem>(
    problem: &P,
    grid: &StateGrid,
    terminal: &[f64],
    my_inf: f64,
    keep_tables: bool,
) -> Result<DpmBackward, DpError> {
    let n = grid.len();
    let n_stages = problem.num_stages();
    table_len(n_stages, n)?;
    let mut policy = Policy::new(n_stages, n);
    let mut table = if keep_tables {
        let mut t = vec![0.0; table_len(n_stages + 1, n)?];
        t[n_stages * n..].copy_from_slice(terminal);
        Some(t)
    } else {
        None
    };
    let mut next = terminal.to_vec();
    let mut current = vec![0.0; n];
    let mut args = vec![0; n];
    let mut evaluated = 0u64;
    for k in (0..n_stages).rev() {
        let stage = problem.stage(k);
        let nc = stage.num_candidates();
        policy.reserve_width(nc);
        dpm_stage_split(&stage, grid, &next, my_inf, &mut current, &mut args);
        for (i, &arg) in args.iter().enumerate() {
            policy.set(k, i, arg);
        }
        if let Some(t) = table.as_mut() {
            t[k * n..(k + 1) * n].copy_from_slice(&current);
        }
        std::mem::swap(&mut next, &mut current);
        evaluated += (n as u64) * (nc as u64);
    }
    Ok(DpmBackward {
        policy,
        j_first: next,
        cost_to_go: table.map(|values| CostToGo {
            n_points: n,
            values,
        }),
        evaluated,
    })
}
