//! Setting the parameters of a search point into a vehicle parameter set:
//! the set is written as TOML, the keys are changed, and it is read back,
//! so every point goes through the same validation as a `--vehicle` file.

use super::spec::{Mode, Parameter};
use crate::vehicle::VehicleParams;
use std::path::Path;

/// A dotted key split into its table path and an optional array index.
struct KeyPath<'a> {
    tables: Vec<&'a str>,
    leaf: &'a str,
    index: Option<usize>,
}

fn parse_key(key: &str) -> Result<KeyPath<'_>, String> {
    let (path, index) = match key.strip_suffix(']').and_then(|k| k.split_once('[')) {
        Some((p, i)) => (
            p,
            Some(
                i.parse::<usize>()
                    .map_err(|_| format!("key `{key}`: `[{i}]` is not an array index"))?,
            ),
        ),
        None => (key, None),
    };
    let mut parts: Vec<&str> = path.split('.').collect();
    let leaf = parts
        .pop()
        .filter(|l| !l.is_empty())
        .ok_or_else(|| format!("key `{key}` is empty"))?;
    Ok(KeyPath {
        tables: parts,
        leaf,
        index,
    })
}

fn lookup<'v>(root: &'v mut toml::Value, key: &str) -> Result<&'v mut toml::Value, String> {
    let kp = parse_key(key)?;
    let mut v = root;
    for t in kp.tables.iter().chain(std::iter::once(&kp.leaf)) {
        v = v.get_mut(*t).ok_or_else(|| {
            format!("key `{key}`: no `{t}` in the vehicle file (see `h2hev vehicle dump`)")
        })?;
    }
    match kp.index {
        None => Ok(v),
        Some(i) => {
            let arr = v
                .as_array_mut()
                .ok_or_else(|| format!("key `{key}`: `{}` is not an array", kp.leaf))?;
            let n = arr.len();
            arr.get_mut(i)
                .ok_or_else(|| format!("key `{key}`: index {i} is beyond the {n} elements"))
        }
    }
}

fn number(v: &toml::Value, key: &str) -> Result<f64, String> {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .ok_or_else(|| format!("key `{key}` is not a number"))
}

fn scale(v: &mut toml::Value, factor: f64, key: &str) -> Result<(), String> {
    match v {
        toml::Value::Array(a) => a.iter_mut().try_for_each(|e| scale(e, factor, key)),
        other => {
            let x = number(other, key)?;
            *other = toml::Value::Float(x * factor);
            Ok(())
        }
    }
}

/// Checks that every key exists and is numeric; returns each parameter's
/// value in `base` (1 for `scale`), the default start of the search.
pub fn base_values(base: &VehicleParams, parameters: &[Parameter]) -> Result<Vec<f64>, String> {
    let mut root = toml::Value::try_from(base.spec()).map_err(|e| e.to_string())?;
    parameters
        .iter()
        .map(|p| {
            let v = lookup(&mut root, &p.key)?;
            match p.mode {
                Mode::Set => number(v, &p.key),
                Mode::Scale => scale(&mut v.clone(), 1.0, &p.key).map(|_| 1.0),
            }
        })
        .collect()
}

/// `base` with every parameter set to (or scaled by) its value in `x`,
/// validated like a vehicle file; `base_dir` resolves measured-map paths.
pub fn apply(
    base: &VehicleParams,
    base_dir: &Path,
    parameters: &[Parameter],
    x: &[f64],
) -> Result<VehicleParams, String> {
    let mut root = toml::Value::try_from(base.spec()).map_err(|e| e.to_string())?;
    for (p, &value) in parameters.iter().zip(x) {
        let v = lookup(&mut root, &p.key)?;
        match p.mode {
            Mode::Set => {
                number(v, &p.key)?;
                *v = toml::Value::Float(value);
            }
            Mode::Scale => scale(v, value, &p.key)?,
        }
    }
    let text = toml::to_string(&root).map_err(|e| e.to_string())?;
    VehicleParams::from_toml_str(&text, Path::new("<calibration point>"), base_dir)
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn par(key: &str, mode: Mode) -> Parameter {
        Parameter {
            key: key.into(),
            min: 0.0,
            max: 10.0,
            start: None,
            mode,
        }
    }

    #[test]
    fn set_and_scale_reach_the_named_keys() {
        let base = VehicleParams::default();
        let ps = [
            par("engine.rich_efficiency_penalty", Mode::Set),
            par("engine.iso_torque_nm[4]", Mode::Set),
            par("driveline.upshift_speeds_kmh", Mode::Scale),
        ];
        let starts = base_values(&base, &ps).unwrap();
        assert!((starts[0] - base.engine.spec().rich_efficiency_penalty).abs() < 1e-12);
        assert!((starts[2] - 1.0).abs() < 1e-12);
        let p = apply(&base, Path::new("."), &ps, &[0.2, 90.0, 1.1]).unwrap();
        assert!((p.engine.spec().rich_efficiency_penalty - 0.2).abs() < 1e-12);
        assert!((p.engine.spec().iso_torque_nm[4] - 90.0).abs() < 1e-12);
        for (a, b) in p
            .driveline
            .upshift_speeds_kmh
            .iter()
            .zip(&base.driveline.upshift_speeds_kmh)
        {
            assert!((a - 1.1 * b).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_keys_are_named() {
        let base = VehicleParams::default();
        for (key, want) in [
            ("engine.no_such_key", "no_such_key"),
            ("engine.iso_torque_nm[9]", "index 9"),
            ("engine.willans_peak[0]", "not an array"),
        ] {
            let e = base_values(&base, &[par(key, Mode::Set)]).unwrap_err();
            assert!(e.contains(want), "{e}");
        }
    }

    #[test]
    fn an_invalid_value_is_refused_by_the_vehicle_validation() {
        let base = VehicleParams::default();
        let e = apply(
            &base,
            Path::new("."),
            &[par("battery.capacity_ah", Mode::Set)],
            &[-1.0],
        )
        .unwrap_err();
        assert!(e.contains("battery.capacity_ah"), "{e}");
    }
}
