//! `h2hev calibrate`: a systematic calibration of the synthetic maps against
//! the paper's published numbers.
//!
//! A TOML spec ([`spec::CalibrationSpec`]) names the vehicle keys to vary
//! with their bounds, the targets (Table 5, the WLTC equal-NOx comparisons,
//! S▲ reachability, …) with tolerances, and hard constraints on the model
//! (the anchors of MODEL.md §7, the 2 mg/s NOx contour). The run:
//! 1. Nelder–Mead (argmin) minimises Σ w·((y − t)/tol)² on a coarse grid,
//!    every evaluation appended to `evaluations.csv` (resumable);
//! 2. the best distinct sets are re-checked on the fine grid;
//! 3. one-at-a-time sensitivities at the winner, and the conflicting targets.
//!
//! Output: `best.toml` (a vehicle file), `residuals.csv`, `sensitivity.csv`,
//! `conflicts.csv`, `README.md`.

mod analysis;
mod anchors;
mod apply;
mod log;
mod point;
mod report;
mod run;
mod search;
pub mod spec;
mod targets;

pub use analysis::{Conflict, Sensitivity};
pub use anchors::Quantity;
pub use log::Phase;
pub use point::{PointResult, INFEASIBLE_COST};
pub use report::write_files;
pub use run::{calibrate, CalibrationResult, RunOptions};
pub use search::Stop;
pub use spec::CalibrationSpec;
pub use targets::{Kpi, Metric};

/// Errors of a calibration.
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    /// A file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// The spec is malformed.
    #[error("calibration spec {path}: {reason}")]
    Spec {
        /// The spec file.
        path: String,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// The evaluation log cannot be resumed.
    #[error("{path}, line {line}: {reason}")]
    Log {
        /// The log file.
        path: String,
        /// The line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The output folder holds another run.
    #[error(
        "{path} already holds a calibration; pass --resume to continue it or choose an empty --out"
    )]
    NotEmpty {
        /// The folder.
        path: String,
    },
    /// The start point itself is unusable.
    #[error("the start point is infeasible: {0}")]
    InfeasibleStart(String),
    /// No feasible point was found.
    #[error("no evaluated point meets the hard constraints; widen the bounds or the constraints")]
    NoFeasiblePoint,
    /// A cycle could not be built.
    #[error(transparent)]
    Cycle(#[from] crate::cycle::CycleError),
    /// The optimiser failed.
    #[error("Nelder–Mead: {0}")]
    Search(String),
    /// A worker panicked while holding the log.
    #[error("the evaluation log was left inconsistent by a failed worker")]
    Poisoned,
}

/// A number with 4 significant digits ("-" when not finite).
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}
