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

/// A measured map a vehicle file may name (an optional key).
pub struct MapKey {
    /// Its section.
    pub section: &'static str,
    /// Its key in the section.
    pub key: &'static str,
    /// The dotted key, `section.key`.
    pub dotted: &'static str,
    /// What the map holds.
    pub what: &'static str,
}

/// The measured maps that replace the analytic laws (paths relative to the
/// parameter file), in the order of [`map_paths`].
pub const MAP_KEYS: [MapKey; 3] = [
    MapKey {
        section: "engine",
        key: "fuel_map_csv",
        dotted: "engine.fuel_map_csv",
        what: "measured H2 map, g/s over rad/s x Nm",
    },
    MapKey {
        section: "engine",
        key: "nox_map_csv",
        dotted: "engine.nox_map_csv",
        what: "measured NOx map, mg/s over rad/s x Nm",
    },
    MapKey {
        section: "machine",
        key: "loss_map_csv",
        dotted: "machine.loss_map_csv",
        what: "measured loss map, W over rad/s x Nm",
    },
];

/// The path each of [`MAP_KEYS`] names, in that order.
pub fn map_paths<'a>(engine: &'a EngineSpec, machine: &'a MachineSpec) -> [Option<&'a PathBuf>; 3] {
    [
        engine.fuel_map_csv.as_ref(),
        engine.nox_map_csv.as_ref(),
        machine.loss_map_csv.as_ref(),
    ]
}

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

    /// The parameter set as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("parameters serialise to TOML")
    }

    /// [`VehicleSpec::to_toml_string`] with every optional key that is not
    /// set shown as a comment under its section (what `h2hev vehicle dump`
    /// prints), so a user sees where measured maps go.
    pub fn to_documented_toml(&self) -> String {
        let mut out = String::new();
        for line in self.to_toml_string().lines() {
            out.push_str(line);
            out.push('\n');
            let paths = map_paths(&self.engine, &self.machine);
            for (m, path) in MAP_KEYS.iter().zip(paths) {
                if path.is_none()
                    && line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) == Some(m.section)
                {
                    let (key, what) = (m.key, m.what);
                    out.push_str(&format!("# {key} = \"{key}.csv\"  # optional: {what}\n"));
                }
            }
        }
        out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dump_shows_every_optional_key_and_still_loads() {
        let text = VehicleSpec::default().to_documented_toml();
        for key in ["fuel_map_csv", "nox_map_csv", "loss_map_csv"] {
            assert!(text.contains(&format!("# {key} = ")), "{key} not shown");
        }
        let back = VehicleSpec::from_toml_str(&text, Path::new("dump.toml")).unwrap();
        assert_eq!(
            back.to_toml_string(),
            VehicleSpec::default().to_toml_string()
        );
        let with_map = VehicleSpec {
            machine: MachineSpec {
                loss_map_csv: Some("loss.csv".into()),
                ..MachineSpec::default()
            },
            ..VehicleSpec::default()
        };
        let text = with_map.to_documented_toml();
        assert!(text.contains("loss_map_csv = \"loss.csv\""));
        assert!(!text.contains("# loss_map_csv"));
    }
}
