//! The parameter set as written in one TOML vehicle file: plain serde data
//! (`deny_unknown_fields`; every key is required except the optional
//! measured-map paths). [`VehicleParams::new`](super::VehicleParams::new)
//! turns a [`VehicleSpec`] into the evaluable model.

use super::Arch;
use crate::components::{
    engine::EngineError, machine::MachineError, Battery, Driveline, EngineSpec, MachineSpec,
    ParamError, Road,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Largest vehicle parameter file, bytes (1 MiB; the defaults take 3 KB).
pub const MAX_VEHICLE_FILE_BYTES: u64 = 1 << 20;

/// Vehicle masses per architecture (paper Table 1), kg.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Masses {
    /// Base H2 vehicle.
    pub base_kg: f64,
    /// Parallel H2-HEV.
    pub parallel_kg: f64,
    /// Series H2-HEV.
    pub series_kg: f64,
    /// Mixed H2-HEV.
    pub mixed_kg: f64,
}

impl Default for Masses {
    fn default() -> Self {
        Self {
            base_kg: 1300.0,
            parallel_kg: 1460.0,
            series_kg: 1500.0,
            mixed_kg: 1500.0,
        }
    }
}

impl Masses {
    /// Mass of an architecture, kg.
    pub fn of(&self, arch: Arch) -> f64 {
        match arch {
            Arch::Base => self.base_kg,
            Arch::Parallel => self.parallel_kg,
            Arch::Series => self.series_kg,
            Arch::Mixed => self.mixed_kg,
        }
    }
}

/// The complete parameter set, as `h2hev vehicle dump` writes it.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Road load.
    pub road: Road,
    /// Masses per architecture.
    pub masses: Masses,
    /// Gears, ratios, auxiliaries.
    pub driveline: Driveline,
    /// H2 combustion engine.
    pub engine: EngineSpec,
    /// Motor and generator (same make).
    pub machine: MachineSpec,
    /// HV battery.
    pub battery: Battery,
}

/// Errors of loading or validating a parameter set.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// The file could not be read.
    #[error("cannot read vehicle file {file}: {cause}")]
    Io {
        /// File path.
        file: PathBuf,
        /// Underlying error.
        cause: std::io::Error,
    },
    /// TOML syntax error, unknown or missing key.
    #[error("vehicle file {file}: {message}\n(run `h2hev vehicle dump` to see every key with its default)")]
    Toml {
        /// File path.
        file: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value is out of range.
    #[error("vehicle file {file}: {cause}")]
    Param {
        /// File path.
        file: PathBuf,
        /// The range violation.
        cause: ParamError,
    },
    /// An engine curve or map is invalid.
    #[error("vehicle file {file}: {cause}")]
    Engine {
        /// File path.
        file: PathBuf,
        /// Engine error.
        cause: EngineError,
    },
    /// A machine map is invalid.
    #[error("vehicle file {file}: {cause}")]
    Machine {
        /// File path.
        file: PathBuf,
        /// Machine error.
        cause: MachineError,
    },
}

impl VehicleSpec {
    /// Parses TOML text; `file` names the source in messages. Nothing is
    /// validated yet ([`VehicleSpec::validate`]).
    pub fn from_toml_str(text: &str, file: &Path) -> Result<Self, ParamsError> {
        toml::from_str(text).map_err(|e| ParamsError::Toml {
            file: file.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a parameter file (not validated yet).
    /// At most [`MAX_VEHICLE_FILE_BYTES`] are read; a byte that is not UTF-8
    /// is named by its line and offset.
    pub fn load(path: &Path) -> Result<Self, ParamsError> {
        let io = |cause| ParamsError::Io {
            file: path.to_path_buf(),
            cause,
        };
        let toml = |message: String| ParamsError::Toml {
            file: path.to_path_buf(),
            message,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let bytes = crate::textfile::read_limited(file, MAX_VEHICLE_FILE_BYTES)
            .map_err(io)?
            .ok_or_else(|| {
                toml(format!(
                    "the file has more than {MAX_VEHICLE_FILE_BYTES} bytes; expected a \
                     parameter file"
                ))
            })?;
        let text = crate::textfile::decode(&bytes).map_err(|at| toml(at.to_string()))?;
        Self::from_toml_str(text, path)
    }

    /// The parameter set as TOML text (what `h2hev vehicle dump` prints).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("parameters serialise to TOML")
    }

    /// Checks every parameter of every component against its physical range
    /// (with the unit and the reason in the message), NaN and infinities
    /// included, and the length of every vector; parameters an architecture
    /// does not use are checked too. Measured maps are checked when they are
    /// read. [`VehicleParams::new`](super::VehicleParams::new) runs it.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.road.validate()?;
        self.driveline.validate()?;
        self.battery.validate()?;
        for (k, m) in [
            ("masses.base_kg", self.masses.base_kg),
            ("masses.parallel_kg", self.masses.parallel_kg),
            ("masses.series_kg", self.masses.series_kg),
            ("masses.mixed_kg", self.masses.mixed_kg),
        ] {
            crate::components::check_range(k, m, 100.0, 1e5)?;
        }
        self.engine.validate()?;
        self.machine.validate()
    }
}
