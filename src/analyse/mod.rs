//! Statistics over studies: what a KPI is across the missions of a city,
//! how sure its mean is, how many missions a given certainty needs, and
//! which mission features explain it.
//!
//! For one or more study folders (one per city or name) and every
//! architecture and KPI ([`crate::study::KpiColumn`]): the distribution with a seeded
//! percentile-bootstrap interval of the mean ([`bootstrap`]), the missions
//! n = ⌈(1.96·s/h)²⌉ that an interval of half-width h needs, and a
//! least-squares regression on the mission features ([`features`],
//! [`regression`]) per city and pooled, whose standardised coefficients
//! rank the features. [`figures`] draws the distributions, each KPI against
//! its most important feature and the cloud of normalised fronts with its
//! median ([`fronts`], [`charts`]); [`report`] writes Markdown, CSV and JSON.
//!
//! Same inputs and seed give the same bytes whatever the thread count:
//! every group draws its resamples from its own stream ([`bootstrap`]).

pub mod bootstrap;
pub mod charts;
pub mod features;
pub mod figures;
pub mod fronts;
pub mod regression;
pub mod report;
pub mod stats;
pub mod studies;

use crate::cycle::CycleError;
use crate::report::plots::PlotError;
use crate::study::StudyError;
use bootstrap::BootstrapSettings;
use std::path::PathBuf;
use studies::StudySource;

/// Errors of the analysis.
#[derive(Debug, thiserror::Error)]
pub enum AnalyseError {
    /// A file or folder could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// Reading a study failed.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// Reading a cycle failed.
    #[error(transparent)]
    Cycle(#[from] CycleError),
    /// Drawing a figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The folder has no manifest.
    #[error("{path}: no manifest.json; expected a study folder written by `h2hev study`")]
    NotAStudy {
        /// The folder.
        path: String,
    },
    /// The study has not finished.
    #[error("{path} is unfinished: {why}; finish it (h2hev study --resume) before analysing it")]
    Unfinished {
        /// The folder.
        path: String,
        /// What is missing.
        why: String,
    },
    /// A study without rows.
    #[error("{path}: no rows; the study has no evaluated mission")]
    NoRows {
        /// The missions.csv.
        path: String,
    },
    /// A file is malformed.
    #[error("{path}: {reason}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A row holds a value that is not finite.
    #[error("{path}: mission `{mission}`, column {column}: {value} is not a finite number")]
    NonFinite {
        /// The missions.csv.
        path: String,
        /// Mission id.
        mission: String,
        /// Column.
        column: String,
        /// The value.
        value: f64,
    },
    /// No cycle file of a mission was found.
    #[error("mission `{mission}`: no cycle file at {}; the braking share needs the study's input cycles: pass --cycles DIR with <mission>.csv files, or regenerate them (for results/monaco-200: scripts/run.sh)", .tried.join(" or "))]
    CycleMissing {
        /// Mission id.
        mission: String,
        /// The paths looked at.
        tried: Vec<String>,
    },
    /// The cycle file is not the one the study evaluated.
    #[error("mission `{mission}`: {path} has FNV-1a {found}, the study evaluated a file with {expected}; give the study's own input (--cycles DIR)")]
    InputChanged {
        /// Mission id.
        mission: String,
        /// The file.
        path: String,
        /// Hash in the rows.
        expected: String,
        /// Hash of the file.
        found: String,
    },
    /// Two studies with one label.
    #[error("{first} and {second} are both labelled `{label}`; name them with --label NAME=DIR")]
    SameLabel {
        /// The label.
        label: String,
        /// First folder.
        first: String,
        /// Second folder.
        second: String,
    },
    /// The study has no fronts folder.
    #[error("{path}: not found; the front cloud needs the study's fronts (for results/monaco-200: scripts/run.sh writes them), or pass --no-fronts")]
    NoFronts {
        /// The fronts folder.
        path: String,
    },
    /// An option is out of range.
    #[error("{0}")]
    Option(String),
}

/// What to analyse and how.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalyseConfig {
    /// The studies, each with its label if given.
    pub studies: Vec<StudySource>,
    /// Folders searched for `<mission>.csv` before the manifest's paths.
    pub cycle_dirs: Vec<PathBuf>,
    /// Output folder.
    pub out: PathBuf,
    /// Bootstrap resamples, seed and coverage.
    pub bootstrap: BootstrapSettings,
    /// Half-width of the mean's interval the mission count is computed for, fraction.
    pub half_width: f64,
    /// Whether to draw the front cloud (needs each study's fronts/).
    pub fronts: bool,
}

impl AnalyseConfig {
    /// Refuses no study, fewer than 100 resamples, and a half-width that is
    /// not in (0, 1).
    pub fn validate(&self) -> Result<(), AnalyseError> {
        if self.studies.is_empty() {
            return Err(AnalyseError::Option(
                "no study given; name study folders (or --label NAME=DIR)".into(),
            ));
        }
        if self.bootstrap.resamples < 100 {
            return Err(AnalyseError::Option(format!(
                "--resamples {}: a percentile interval needs at least 100 resamples (2000 is usual)",
                self.bootstrap.resamples
            )));
        }
        let h = self.half_width;
        if !(h > 0.0 && h < 1.0) {
            return Err(AnalyseError::Option(format!(
                "--half-width {}: expected percentage points in (0, 100)",
                crate::numfmt::Approx(h * 100.0)
            )));
        }
        Ok(())
    }
}

/// Runs the analysis and writes its files into `cfg.out`
/// ([`report::write`]); returns what was written.
pub fn analyse(cfg: &AnalyseConfig) -> Result<report::Analysis, AnalyseError> {
    cfg.validate()?;
    let studies = studies::read_studies(&cfg.studies, &cfg.cycle_dirs)?;
    report::write(cfg, &studies)
}
