//! Generic backward/forward dynamic programming over a one-dimensional state
//! grid.
//!
//! The split follows the problem / solver state / runner pattern; each
//! module uses only those above it in this list:
//! - [`error`]: [`DpError`] for inputs the solver refuses;
//! - [`grid`]: the [`StateGrid`] and its linear interpolation;
//! - [`problem`]: the traits a problem implements ([`Problem`], [`Stage`],
//!   and [`SharedStage`] for a family) and the [`Transition`] one candidate
//!   produces;
//! - [`reach`]: where a problem without a feasible solution fails, seen
//!   forward from `x0` ([`Infeasibility`]);
//! - `lanes`: vector loops in chunks without a scalar tail (also used by
//!   the battery step of [`crate::ocp`]);
//! - `row`: a cost-to-go row with its feasible interval ([`Boundary`]) and
//!   its interpolation at a batch of next states;
//! - `scan`: the best candidate at one state, for every convention;
//! - [`tables`]: what a backward pass keeps ([`CostToGo`], [`Policy`]);
//! - [`forward`]: the forward pass on the true model ([`ForwardPass`]), one
//!   loop for every convention, and its [`Termination`] reason;
//! - `kernel`: the backward pass's hot loop, compiled per vector width;
//! - `split`: a DPM-convention stage's states cut into parts that threads
//!   compute at once;
//! - [`solver`]: the options ([`DpOptions`], [`Conventions`]) and the runner
//!   [`solve`], which returns a [`Solution`];
//! - `reuse`: memory kept per thread from one solve for the next (the
//!   cost-to-go tables, and the problems of [`crate::ocp`]);
//! - [`boundary`]: the final-state window by the boundary-line method;
//! - [`family`]: problems that share their dynamics ([`Family`]), solved in
//!   one backward pass ([`solve_family_with_final_window`]).
//!
//! Two conventions are available. [`Conventions::Strict`] (the default) uses
//! `+∞` for infeasibility and re-optimises at the true state in the forward
//! pass. [`Conventions::DpmCompat`] reproduces the DPM Matlab tool, for
//! comparisons against it (see `benchmarks/dpm-hev/README.md`).
//!
//! ```
//! use h2hev::dp::{solve, DpOptions, Problem, Stage, StateGrid, Transition};
//!
//! /// Move by -1, 0 or +1 per stage; moving costs 1.
//! struct Walk;
//! struct Step;
//! impl Stage for Step {
//!     fn num_candidates(&self) -> usize { 3 }
//!     fn transition(&self, c: usize, x: f64) -> Option<Transition> {
//!         let d = c as f64 - 1.0;
//!         Some(Transition { next_state: x + d, cost: d.abs() })
//!     }
//! }
//! impl Problem for Walk {
//!     type Stage<'a> = Step;
//!     fn num_stages(&self) -> usize { 3 }
//!     fn stage(&self, _k: usize) -> Step { Step }
//! }
//!
//! let grid = StateGrid::linspace(0.0, 4.0, 5).unwrap();
//! // Must end at x = 4.
//! let terminal = [f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY, 0.0];
//! let sol = solve(&Walk, &grid, &terminal, 2.0, &DpOptions::strict()).unwrap();
//! assert!((sol.j0 - 2.0).abs() < 1e-12);
//! assert!((sol.forward.final_state() - 4.0).abs() < 1e-12);
//! ```

pub mod boundary;
pub mod error;
pub mod family;
pub mod forward;
pub mod grid;
mod kernel;
pub(crate) mod lanes;
pub mod problem;
pub mod reach;
pub(crate) mod reuse;
mod row;
mod scan;
pub mod solver;
mod split;
pub mod tables;

pub use boundary::solve_with_final_window;
pub use error::DpError;
pub use family::{solve_family_with_final_window, Family};
pub use forward::{ForwardPass, Termination};
pub use grid::StateGrid;
pub use kernel::vector_width;
pub use problem::{BatchCost, Problem, SharedStage, Stage, Transition};
pub use reach::{Infeasibility, InfeasibleCause};
pub use row::Boundary;
pub use solver::{solve, Conventions, DpOptions, Solution};
pub use tables::{CostToGo, Policy};

#[cfg(test)]
mod tests;
