//! Bulk evaluation of many missions (DESIGN.md, "Bulk and scale").
//!
//! A study takes cycle files, evaluates per mission the base vehicle (H2₀,
//! NOx₀) and each requested hybrid (front and KPIs, [`crate::evaluate`]),
//! and writes into its output folder:
//!
//! - `rows/<mission>.csv`: the rows of one mission (one per architecture),
//!   written to a `.tmp` file and renamed, so a row file is either complete
//!   or absent; it is the commit marker of the mission;
//! - `fronts/<mission>_<arch>.csv`: each front ([`crate::pareto::Front::to_csv`]), written
//!   the same way before the row file;
//! - `missions.csv`: all rows of the study, assembled from the row files in
//!   mission-id order at the end;
//! - `failures.csv`: `mission_id,input,reason` of the missions that failed;
//! - `manifest.json`: parameters, settings, grid sizes, version, inputs
//!   (path, FNV-1a 64-bit and SHA-256 hash of each cycle file), the vehicle
//!   parameter file and its measured maps with their SHA-256 (or the
//!   built-in defaults), seeds and shard;
//! - `.lock`: the exclusive lock of the folder ([`lock`]), held for the
//!   whole run, so a second study on the same folder is refused at once.
//!
//! A resumed study must have the architectures, shard, settings, vehicle
//! parameters and vehicle/map file hashes of its manifest; it skips every
//! mission that has a row file whose input hash matches the current file,
//! so an interrupt loses no row and duplicates none, and a changed cycle
//! file is evaluated again. `--resume` on a folder without a manifest is a
//! fresh start, refused when the folder already holds results. Missions are
//! evaluated in parallel but every result is computed independently and
//! written in id order, so the files do not depend on the thread count. A mission fails as a whole when any of its architectures
//! fails, so all architectures are compared on the same missions.
//!
//! The modules: [`inputs`] (which missions), [`shard`] (which share of
//! them), [`rows`] (the row files), [`manifest`] (what reproduces a run),
//! [`sources`] (the hashed vehicle files), [`dir`] (the folder layout, for
//! every command that reads a study), [`lock`] (one writer per folder),
//! [`run`] (the loop), and for the tables [`results`] (what a folder holds,
//! whether its study is finished) and [`shardset`] (whether the folders make
//! whole studies). File utilities are in [`crate::fsutil`].

pub mod dir;
pub mod inputs;
pub mod lock;
pub mod manifest;
pub mod results;
pub mod rows;
pub mod run;
pub mod shard;
pub mod shardset;
pub mod sources;

pub use crate::cycle::INDEX_FILE;
pub use crate::fsutil::{fnv1a64, fnv1a64_hex};
pub use dir::{front_file_name, StudyDir};
pub use inputs::{collect_inputs, read_index, Inputs, MissionInput, Skipped};
pub use lock::{LockHolder, StudyLock, LOCK_FILE};
pub use manifest::{GridSizes, Identity, Manifest, ManifestInput};
pub use results::{read_result_set, MissingRow, NoRow, ResultSet};
pub use rows::{
    failures_to_csv, read_rows, row_header, rows_from_csv, rows_to_csv, table_rows_from_csv,
    table_rows_to_csv, Absent, Failure, KpiColumn, RowFeatures, RowKey, StudyRow, TableRow,
};
pub use run::{
    evaluate_input, family_of, run_study, MissionOutput, Progress, StudyConfig, StudySummary,
};
pub use shard::Shard;
pub use shardset::{load_results, Completeness, Gap, Loaded};
pub use sources::{HashedFile, VehicleSource};

use std::path::Path;

/// Errors of a study (the per-mission failures are not errors: they are
/// collected in [`StudySummary::failures`]).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A file or folder could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// An input path is neither a cycle file, a folder nor an index.
    #[error(
        "{path}: not found; expected a cycle CSV file, a folder of cycle files or an index.csv"
    )]
    MissingInput {
        /// The path.
        path: String,
    },
    /// An index file is malformed.
    #[error("{path}: {reason}")]
    Index {
        /// The index file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Two inputs have the same mission id.
    #[error("mission id `{id}` is given twice: {first} and {second}; mission ids (file stems) must be unique")]
    DuplicateId {
        /// The id.
        id: String,
        /// First input.
        first: String,
        /// Second input.
        second: String,
    },
    /// A cycle file of a folder is a link to a file outside it.
    #[error("{path} is a symbolic link to {target}, outside {folder}; the cycle files of a folder or of an index.csv must lie in that folder: copy the file in, or give it as an input of its own")]
    LinkOutside {
        /// The link.
        path: String,
        /// What it points to.
        target: String,
        /// The folder.
        folder: String,
    },
    /// No input mission.
    #[error(
        "no cycle files found in the inputs{}",
        skipped_list(.skipped)
    )]
    NoInputs {
        /// What the folders held instead.
        skipped: Vec<inputs::Skipped>,
    },
    /// The output folder already holds results.
    #[error("{path} already holds results ({what}); use --resume to continue that study or choose another output folder")]
    OutputNotEmpty {
        /// The folder.
        path: String,
        /// What was found.
        what: String,
    },
    /// Another process holds the lock of the output folder.
    #[error("another h2hev study ({holder}) holds {path}; wait for it or choose another --out")]
    Locked {
        /// The lock file.
        path: String,
        /// Its holder: process id and start time.
        holder: String,
    },
    /// `--resume` on a folder that holds results but no manifest.
    #[error("{path} holds results ({what}) but no manifest.json, so the settings they were computed with are unknown and they cannot be resumed; start a new --out, or remove them (rows/, fronts/, missions.csv, failures.csv) to start afresh in this folder")]
    NoManifest {
        /// The folder.
        path: String,
        /// What was found.
        what: String,
    },
    /// The study to resume was run with other settings.
    #[error("{path}: the study there was run with a different {what}; resume it with the same options or choose another output folder")]
    ManifestMismatch {
        /// The manifest.
        path: String,
        /// The differing part.
        what: String,
    },
    /// A manifest or a result file is malformed.
    #[error("{path}: {reason}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A path given for study results is not a study folder.
    #[error("{path}: {reason}")]
    NotAStudy {
        /// The path.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Two study folders cannot be merged.
    #[error("{first} and {second} were run with a different {what}; they cannot be merged into one table")]
    Inconsistent {
        /// The first folder.
        first: String,
        /// The second folder.
        second: String,
        /// The differing part.
        what: String,
    },
    /// The given results are not whole, finished studies.
    #[error("the results are incomplete:\n{gaps}\ngive every shard of each study and let every study finish (or resume it), or pass --allow-partial to make the table of what is there")]
    Incomplete {
        /// One line per gap.
        gaps: String,
    },
    /// The thread pool could not be built.
    #[error("cannot build a pool of {threads} threads: {reason}")]
    ThreadPool {
        /// Requested threads.
        threads: usize,
        /// The cause.
        reason: String,
    },
}

/// `; skipped: a (why), b (why)` for the message of [`StudyError::NoInputs`].
fn skipped_list(skipped: &[inputs::Skipped]) -> String {
    if skipped.is_empty() {
        return String::new();
    }
    let items: Vec<String> = skipped
        .iter()
        .map(|s| format!("{} ({})", s.path.display(), s.reason))
        .collect();
    format!("; skipped: {}", items.join(", "))
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |cause| StudyError::Io {
        path: path.display().to_string(),
        cause,
    }
}

impl From<crate::fsutil::FileError> for StudyError {
    fn from(e: crate::fsutil::FileError) -> Self {
        StudyError::Io {
            path: e.path,
            cause: e.cause,
        }
    }
}

/// Writes `bytes` to `path` atomically ([`crate::fsutil::write_atomic`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    Ok(crate::fsutil::write_atomic(path, bytes)?)
}
