//! Errors of the dynamic-programming core.

use crate::numfmt::Num;
use thiserror::Error;

/// Why a DP solve (or the construction of one of its inputs) was refused.
///
/// Every message names the offending value and says what would be accepted.
/// Infeasibility of the *problem* is not an error: it is reported through
/// [`Termination`](super::Termination).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DpError {
    /// `StateGrid::linspace` was given bounds or a point count it cannot use.
    #[error(
        "invalid state grid linspace({}, {}, {n}): {reason}; \
         use finite bounds with lo < hi and n >= 2",
        Num(*.lo),
        Num(*.hi)
    )]
    InvalidGrid {
        /// Requested lower bound.
        lo: f64,
        /// Requested upper bound.
        hi: f64,
        /// Requested number of points.
        n: usize,
        /// What is wrong with the request.
        reason: &'static str,
    },
    /// `StateGrid::with_step` was given a step that does not tile `[lo, hi]`.
    #[error(
        "invalid state grid step {} on [{}, {}]: {reason}; \
         use a positive step that divides hi - lo (to 1e-9 relative)",
        Num(*.step),
        Num(*.lo),
        Num(*.hi)
    )]
    InvalidGridStep {
        /// Requested lower bound.
        lo: f64,
        /// Requested upper bound.
        hi: f64,
        /// Requested step.
        step: f64,
        /// What is wrong with the request.
        reason: &'static str,
    },
    /// The terminal cost does not have one entry per grid point.
    #[error(
        "terminal cost has {found} entries but the state grid has {expected} points; \
         pass exactly one terminal cost per grid point"
    )]
    TerminalCostLength {
        /// Number of grid points.
        expected: usize,
        /// Length of the terminal-cost slice that was passed.
        found: usize,
    },
    /// A terminal-cost entry is NaN or negative infinity.
    #[error(
        "terminal cost {} at grid point {index} (x = {}) is not allowed; \
         use a finite value, or +inf for an infeasible final state",
        Num(*.value),
        Num(*.state)
    )]
    TerminalCostInvalid {
        /// Index of the grid point.
        index: usize,
        /// State value of that grid point.
        state: f64,
        /// The rejected value.
        value: f64,
    },
    /// The initial state is NaN or outside the state grid.
    #[error(
        "initial state x0 = {} is outside the state grid [{}, {}]; \
         widen the grid or start inside it",
        Num(*.x0),
        Num(*.lo),
        Num(*.hi)
    )]
    InitialStateOutsideGrid {
        /// The rejected initial state.
        x0: f64,
        /// Lower bound of the grid.
        lo: f64,
        /// Upper bound of the grid.
        hi: f64,
    },
    /// `Conventions::DpmCompat` was given an unusable `my_inf`.
    #[error(
        "DpmCompat my_inf = {} is not usable; use a finite, positive value such as 1000",
        Num(*.my_inf)
    )]
    InvalidMyInf {
        /// The rejected value.
        my_inf: f64,
    },
    /// The per-stage tables would not fit in addressable memory.
    #[error(
        "a table of {stages} stages x {points} grid points does not fit in memory; \
         use fewer stages or grid points"
    )]
    TableTooLarge {
        /// Number of stage rows requested.
        stages: usize,
        /// Number of grid points per row.
        points: usize,
    },
    /// A problem instance could not be built from its parameters or data.
    #[error("invalid problem: {0}")]
    InvalidProblem(String),
}
