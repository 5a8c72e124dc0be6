//! The evaluable parameter set: every component validated, the engine's
//! curves built and the measured maps read. It is built from a
//! [`VehicleSpec`] (one TOML file) by [`VehicleParams::new`], so a
//! `VehicleParams` is always ready to evaluate.

use super::spec::{map_paths, Masses, ParamsError, VehicleSpec, MAP_KEYS};
use crate::components::{Battery, Driveline, Engine, Machine, ParamError, Road};
use std::path::{Path, PathBuf};

/// The complete, prepared parameter set.
#[derive(Clone, Debug)]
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

impl Default for VehicleParams {
    /// The default parameter set of MODEL.md.
    fn default() -> Self {
        Self::new(
            VehicleSpec::default(),
            Path::new("."),
            Path::new("<defaults>"),
        )
        .expect("the default parameter set is valid")
    }
}

impl VehicleParams {
    /// Validates `spec` ([`VehicleSpec::validate`]) and builds the engine and
    /// machine models; measured-map paths are relative to `base_dir`, and
    /// `file` names the source in messages.
    pub fn new(spec: VehicleSpec, base_dir: &Path, file: &Path) -> Result<Self, ParamsError> {
        let named = |cause| ParamsError::Param {
            file: file.to_path_buf(),
            cause,
        };
        spec.validate().map_err(named)?;
        let engine = Engine::new(spec.engine, base_dir).map_err(|cause| ParamsError::Engine {
            file: file.to_path_buf(),
            cause,
        })?;
        let machine =
            Machine::new(spec.machine, base_dir).map_err(|cause| ParamsError::Machine {
                file: file.to_path_buf(),
                cause,
            })?;
        Ok(Self {
            road: spec.road,
            masses: spec.masses,
            driveline: spec.driveline,
            engine,
            machine,
            battery: spec.battery,
        })
    }

    /// Parses TOML text and builds the model; `file` names the source in
    /// messages and `base_dir` resolves measured-map paths.
    pub fn from_toml_str(text: &str, file: &Path, base_dir: &Path) -> Result<Self, ParamsError> {
        Self::new(VehicleSpec::from_toml_str(text, file)?, base_dir, file)
    }

    /// Loads a parameter file ([`VehicleSpec::load`]) and builds the model;
    /// map paths are relative to the file's folder.
    pub fn load(path: &Path) -> Result<Self, ParamsError> {
        Self::new(VehicleSpec::load(path)?, map_dir(path), path)
    }

    /// The measured-map files named by a parameter set loaded from `file`
    /// ([`VehicleParams::load`]), with their keys, as paths relative to the
    /// folder of `file`, in the order engine fuel, engine NOx, machine loss.
    pub fn map_files(&self, file: &Path) -> Vec<(&'static str, PathBuf)> {
        let paths = map_paths(self.engine.spec(), self.machine.spec());
        MAP_KEYS
            .iter()
            .zip(paths)
            .filter_map(|(m, p)| p.map(|p| (m.dotted, map_dir(file).join(p))))
            .collect()
    }

    /// The parameter set this model was built from.
    pub fn spec(&self) -> VehicleSpec {
        VehicleSpec {
            road: self.road.clone(),
            masses: self.masses.clone(),
            driveline: self.driveline.clone(),
            engine: self.engine.spec().clone(),
            machine: self.machine.spec().clone(),
            battery: self.battery.clone(),
        }
    }

    /// The parameter set as TOML text (what `h2hev vehicle dump` prints).
    pub fn to_toml_string(&self) -> String {
        self.spec().to_toml_string()
    }

    /// Checks the parameter set again ([`VehicleSpec::validate`]); a caller
    /// that changed the plain fields (road, masses, driveline, battery)
    /// should run it.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.spec().validate()
    }
}

/// The folder that measured-map paths of a parameter file are relative to.
fn map_dir(file: &Path) -> &Path {
    file.parent().unwrap_or(Path::new("."))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::spec::MAX_VEHICLE_FILE_BYTES;

    #[test]
    fn toml_round_trip_preserves_every_value() {
        let p = VehicleParams::default();
        let text = p.to_toml_string();
        let q = VehicleParams::from_toml_str(&text, Path::new("t.toml"), Path::new(".")).unwrap();
        assert_eq!(text, q.to_toml_string());
        assert!((q.engine.spec().rated_power_w - 163e3).abs() < 1e-9);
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
