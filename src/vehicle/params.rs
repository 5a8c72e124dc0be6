//! The whole parameter set in one serde struct (one TOML file).
//!
//! `h2hev vehicle dump` writes [`VehicleParams::default`]; `--vehicle FILE`
//! loads an edited copy. Every key is required and unknown keys are errors,
//! except the optional measured-map paths.

use super::Arch;
use crate::components::{
    engine::EngineError, machine::MachineError, Battery, Driveline, Engine, Machine, ParamError,
    Road,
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

/// The complete parameter set.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Road load.
    pub road: Road,
    /// Masses per architecture.
    pub masses: Masses,
    /// Gears, ratios, auxiliaries.
    pub driveline: Driveline,
    /// H2 combustion engine.
    pub engine: Engine,
    /// Motor and generator (same make).
    pub machine: Machine,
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

impl Default for VehicleParams {
    /// The default parameter set of MODEL.md, prepared for evaluation.
    fn default() -> Self {
        let mut p = Self::unprepared_default();
        p.prepare(Path::new("."), Path::new("<defaults>"))
            .expect("the default parameter set is valid");
        p
    }
}

impl VehicleParams {
    fn unprepared_default() -> Self {
        Self {
            road: Road::default(),
            masses: Masses::default(),
            driveline: Driveline::default(),
            engine: Engine::default(),
            machine: Machine::default(),
            battery: Battery::default(),
        }
    }

    /// Parses TOML text; `file` names the source in messages and `base_dir`
    /// resolves measured-map paths.
    pub fn from_toml_str(text: &str, file: &Path, base_dir: &Path) -> Result<Self, ParamsError> {
        let mut p: Self = toml::from_str(text).map_err(|e| ParamsError::Toml {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        p.prepare(base_dir, file)?;
        Ok(p)
    }

    /// Loads and validates a parameter file.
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
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(text, path, base)
    }

    /// The parameter set as TOML text (what `h2hev vehicle dump` prints).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("parameters serialise to TOML")
    }

    /// Checks every parameter of every component against its physical range
    /// (with the unit and the reason in the message), NaN and infinities
    /// included, and the length of every vector; parameters an architecture
    /// does not use are checked too. Measured maps are checked when they are
    /// read. [`VehicleParams::load`] and [`VehicleParams::from_toml_str`] run
    /// it; a caller that changes fields should run it again.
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

    fn prepare(&mut self, base_dir: &Path, file: &Path) -> Result<(), ParamsError> {
        self.validate().map_err(|cause| ParamsError::Param {
            file: file.to_path_buf(),
            cause,
        })?;
        self.engine
            .prepare(base_dir)
            .map_err(|cause| ParamsError::Engine {
                file: file.to_path_buf(),
                cause,
            })?;
        self.machine
            .prepare(base_dir)
            .map_err(|cause| ParamsError::Machine {
                file: file.to_path_buf(),
                cause,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_round_trip_preserves_every_value() {
        let p = VehicleParams::default();
        let text = p.to_toml_string();
        let q = VehicleParams::from_toml_str(&text, Path::new("t.toml"), Path::new(".")).unwrap();
        assert_eq!(text, q.to_toml_string());
        assert!((q.engine.rated_power_w - 163e3).abs() < 1e-9);
    }

    #[test]
    fn unknown_key_is_an_error_naming_it() {
        let text = VehicleParams::default()
            .to_toml_string()
            .replace("[road]", "[road]\nbogus_key = 1.0");
        let e =
            VehicleParams::from_toml_str(&text, Path::new("v.toml"), Path::new(".")).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("v.toml") && m.contains("bogus_key"), "{m}");
    }

    #[test]
    fn missing_key_is_an_error_naming_it() {
        let text = VehicleParams::default()
            .to_toml_string()
            .lines()
            .filter(|l| !l.starts_with("drag_area_m2"))
            .collect::<Vec<_>>()
            .join("\n");
        let m = VehicleParams::from_toml_str(&text, Path::new("v.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(m.contains("drag_area_m2"), "{m}");
    }

    #[test]
    fn bad_toml_syntax_names_the_line() {
        let m = VehicleParams::from_toml_str("[road\nx=1", Path::new("v.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(m.contains("v.toml") && m.contains("line 1"), "{m}");
    }

    #[test]
    fn out_of_range_value_is_named() {
        let text = VehicleParams::default()
            .to_toml_string()
            .replace("capacity_ah = 48.0", "capacity_ah = -1.0");
        let m = VehicleParams::from_toml_str(&text, Path::new("v.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(m.contains("battery.capacity_ah") && m.contains("-1"), "{m}");
    }

    #[test]
    fn missing_map_file_is_named() {
        let text = VehicleParams::default()
            .to_toml_string()
            .replace("[engine]", "[engine]\nfuel_map_csv = \"nowhere.csv\"");
        let m = VehicleParams::from_toml_str(&text, Path::new("v.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(m.contains("nowhere.csv"), "{m}");
    }

    /// The default TOML with the `n`-th numeric value (scalar or array
    /// entry) replaced by `value`, and the key that value belongs to.
    fn with_value(n: usize, value: &str) -> Option<(String, String)> {
        let text = VehicleParams::default().to_toml_string();
        let (mut section, mut array, mut index, mut seen) = ("", String::new(), 0, 0);
        let mut out = Vec::new();
        let mut key = None;
        for line in text.lines() {
            let t = line.trim();
            let mut replaced = line.to_string();
            if t.starts_with('[') && t.ends_with(']') && !t.contains('=') {
                section = t.trim_matches(['[', ']']);
            } else if let Some((k, v)) = t.split_once(" = ") {
                array = String::new();
                if v == "[" {
                    (array, index) = (format!("{section}.{}", k), 0);
                } else if v.parse::<f64>().is_ok() {
                    if seen == n {
                        replaced = format!("{k} = {value}");
                        key = Some(format!("{section}.{k}"));
                    }
                    seen += 1;
                }
            } else if !array.is_empty() && t.trim_end_matches(',').parse::<f64>().is_ok() {
                if seen == n {
                    replaced = format!("{value},");
                    key = Some(format!("{array}[{index}]"));
                }
                (seen, index) = (seen + 1, index + 1);
            }
            out.push(replaced);
        }
        key.map(|k| (out.join("\n"), k))
    }

    #[test]
    fn nan_and_infinities_are_refused_for_every_numeric_key() {
        let mut keys = 0;
        for n in 0.. {
            let Some((_, key)) = with_value(n, "nan") else {
                break;
            };
            keys += 1;
            for value in ["nan", "inf", "-inf", "1e308", "-1e308"] {
                let (text, _) = with_value(n, value).unwrap();
                let e = VehicleParams::from_toml_str(&text, Path::new("v.toml"), Path::new("."))
                    .expect_err(&format!("{key} = {value} must be refused"));
                let m = e.to_string();
                assert!(
                    m.contains("v.toml") && m.contains(&key),
                    "{key} = {value}: {m}"
                );
            }
        }
        assert!(keys > 70, "only {keys} numeric keys found");
    }

    #[test]
    fn the_reported_reproducers_are_refused_with_units_and_reasons() {
        let cases = [
            (
                "mass_kg = 40.0",
                "mass_kg = nan",
                "machine.mass_kg = NaN",
                "kg",
            ),
            (
                "mixed_clutch_ratio = 0.6564",
                "mixed_clutch_ratio = 0",
                "= 0",
                "positive",
            ),
            ("nox_ref_ppm = 100.0", "nox_ref_ppm = -100", "= -100", "ppm"),
            (
                "pumping_torque_nm = 10.0",
                "pumping_torque_nm = -1000",
                "= -1000",
                "Nm",
            ),
        ];
        let text = VehicleParams::default().to_toml_string();
        for (from, to, value, unit) in cases {
            assert!(text.contains(from), "{from}");
            let m = VehicleParams::from_toml_str(
                &text.replace(from, to),
                Path::new("v.toml"),
                Path::new("."),
            )
            .unwrap_err()
            .to_string();
            assert!(m.contains(value) && m.contains(unit), "{to}: {m}");
        }
        let mut p = VehicleParams::default();
        p.driveline.generator_ratio = -2.4;
        let m = p.validate().unwrap_err().to_string();
        assert!(m.contains("driveline.generator_ratio = -2.4"), "{m}");
    }

    #[test]
    fn a_file_that_is_not_utf8_or_too_large_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("v.toml");
        std::fs::write(&p, b"[road]\nrolling_resistance = 0.0\xff1\n").unwrap();
        let m = VehicleParams::load(&p).unwrap_err().to_string();
        assert!(m.contains("v.toml") && m.contains("line 2, byte 25"), "{m}");
        std::fs::write(&p, vec![b'#'; (MAX_VEHICLE_FILE_BYTES + 1) as usize]).unwrap();
        let m = VehicleParams::load(&p).unwrap_err().to_string();
        assert!(m.contains("more than 1048576 bytes"), "{m}");
    }

    #[test]
    fn coefficient_arrays_must_have_their_exact_length() {
        let text = VehicleParams::default().to_toml_string();
        for (key, extra) in [("loss_coeffs = [", "1.0"), ("friction_coeffs = [", "2.0")] {
            let longer = text.replacen(key, &format!("{key}\n    {extra},"), 1);
            let m = VehicleParams::from_toml_str(&longer, Path::new("v.toml"), Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(m.contains("v.toml") && m.contains("invalid length"), "{m}");
        }
    }

    #[test]
    fn wheel_torque_anchor_at_142_kmh_is_372_nm() {
        let p = VehicleParams::default();
        let f = p
            .road
            .traction_force(p.masses.mixed_kg, 142.0 / 3.6, 0.0, 0.0);
        let t = f * p.road.wheel_radius_m;
        assert!((t / 372.0 - 1.0).abs() < 0.01, "wheel torque {t}");
    }
}
