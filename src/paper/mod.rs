//! The paper's study end to end (MODEL.md §8–9): the WLTC fronts of the
//! three hybrids with the equal-NOx comparisons, and Table 5 (ΔH2_add, ΔH2,
//! f_x) on the urban, real-driving, mountain and highway cycles, written as
//! a Markdown report with tables, CSV files, front files, SVG plots and a
//! manifest, side by side with the paper's published numbers.
//!
//! The urban cycle is a generated Monaco mission chosen by a fixed rule
//! ([`select_urban`]) and committed as `cycles/urban_monaco.csv`; it is
//! embedded here, so the study needs no SUMO at run time.

use crate::cycle::CycleError;
use crate::evaluate::EvalError;
use crate::report::plots::PlotError;
use crate::simulate::SimulateError;
use crate::study::StudyError;

mod before;
mod readme;
mod reference;
mod report;
mod run;
mod sets;
mod tables;
mod urban;

pub use before::*;
pub use readme::*;
pub use reference::*;
pub use report::*;
pub use run::*;
pub use sets::*;
pub use tables::*;
pub use urban::*;

/// Errors of the paper study.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// A cycle could not be read or built.
    #[error(transparent)]
    Cycle(#[from] CycleError),
    /// The base vehicle cannot drive a cycle.
    #[error(transparent)]
    Base(#[from] SimulateError),
    /// A front could not be computed.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] StudyError),
    /// A folder could not be created.
    #[error("{path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// A mission index is malformed.
    #[error("{path}: {reason}")]
    Index {
        /// The index file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// No mission of an index satisfies the urban rule.
    #[error("{path}: no mission lasts 15 to 30 min, so the urban rule picks none; generate more missions")]
    NoUrbanMission {
        /// The index file.
        path: String,
    },
}

#[cfg(test)]
mod tests;
