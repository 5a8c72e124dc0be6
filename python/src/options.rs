//! Keyword options of the module's functions, validated into the library's
//! types (the command line's `--arch`, `--vehicle`, `--convention`,
//! `--grade-window-m` and grid options).

use crate::error::to_py;
use clap::ValueEnum;
use h2hev::evaluate::Settings;
use h2hev::vehicle::{Arch, Convention, VehicleParams};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The grid options (`**grid` of `front` and `study`) with their defaults,
/// those of the standard study.
pub fn grid_options() -> String {
    let s = Settings::standard();
    let prune = if s.candidates.prune { "True" } else { "False" };
    format!(
        "soc_step={}, torque_steps={}, speed_steps={}, split_steps={}, points={}, prune={prune}, \
         final_soc_window={}",
        s.dp.soc_step,
        s.candidates.engine_torque_steps,
        s.candidates.engine_speed_steps,
        s.candidates.split_steps,
        s.sweep.min_points,
        s.dp.final_soc_window
    )
}

/// `arch`: "all", one hybrid, a comma-separated list or a list of names.
#[derive(FromPyObject)]
pub enum ArchArg {
    /// "all", "mixed" or "mixed,series".
    Text(String),
    /// ["mixed", "series"].
    List(Vec<String>),
}

/// The hybrids of an `arch` argument (None: all of them).
pub fn archs(arch: Option<ArchArg>) -> PyResult<Vec<Arch>> {
    arch.map_or(Ok(Arch::HYBRIDS.to_vec()), |a| a.hybrids())
}

impl ArchArg {
    /// The hybrids named, in the order given.
    pub fn hybrids(&self) -> PyResult<Vec<Arch>> {
        let names: Vec<&str> = match self {
            ArchArg::Text(t) if t == "all" => return Ok(Arch::HYBRIDS.to_vec()),
            ArchArg::Text(t) => t.split(',').map(str::trim).collect(),
            ArchArg::List(l) => l.iter().map(String::as_str).collect(),
        };
        if names.is_empty() {
            return Err(PyValueError::new_err(
                "arch=[]: name at least one of mixed, series, parallel (or \"all\")",
            ));
        }
        names
            .into_iter()
            .map(|n| match n.parse::<Arch>() {
                Ok(Arch::Base) => Err(PyValueError::new_err(
                    "arch='base': the base vehicle has no front; choose mixed, series, parallel or \"all\"",
                )),
                Ok(a) => Ok(a),
                Err(e) => Err(PyValueError::new_err(format!("arch='{n}': {e}"))),
            })
            .collect()
    }
}

/// The vehicle of `vehicle` (a TOML file; None: the defaults) under
/// `convention` ("fair", the default, or "paper").
pub fn params(vehicle: Option<&PathBuf>, convention: Option<&str>) -> PyResult<VehicleParams> {
    let raw = match vehicle {
        Some(p) => VehicleParams::load(p).map_err(|e| to_py(&e))?,
        None => VehicleParams::default(),
    };
    Ok(self::convention(convention)?.apply(&raw))
}

fn convention(name: Option<&str>) -> PyResult<Convention> {
    let Some(name) = name else {
        return Ok(Convention::Fair);
    };
    Convention::from_str(name, false).map_err(|_| {
        let names: Vec<String> = Convention::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| format!("'{}'", p.get_name())))
            .collect();
        PyValueError::new_err(format!(
            "convention='{name}': expected one of {}",
            names.join(", ")
        ))
    })
}

/// The settings of the standard study with the grade window and the grid
/// options given; unknown options are a TypeError, invalid grids a
/// ValueError.
pub fn settings(
    grade_window_m: Option<f64>,
    grid: Option<&Bound<'_, PyDict>>,
) -> PyResult<Settings> {
    let mut s = Settings::standard();
    if let Some(w) = grade_window_m {
        s.grade_window_m = w;
    }
    for (key, value) in grid.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        set_grid_option(&mut s, &key, &value)
            .map_err(|e| PyTypeError::new_err(format!("{key}: {}", e.value(value.py()))))?;
    }
    s.validate().map_err(|e| to_py(&e))?;
    Ok(s)
}

fn set_grid_option(s: &mut Settings, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    match key {
        "soc_step" => s.dp.soc_step = value.extract()?,
        "torque_steps" => s.candidates.engine_torque_steps = value.extract()?,
        "speed_steps" => s.candidates.engine_speed_steps = value.extract()?,
        "split_steps" => s.candidates.split_steps = value.extract()?,
        "points" => s.sweep.min_points = value.extract()?,
        "prune" => s.candidates.prune = value.extract()?,
        "final_soc_window" => s.dp.final_soc_window = value.extract()?,
        _ => {
            return Err(PyTypeError::new_err(format!(
                "unknown grid option; the options are {}",
                grid_options()
            )))
        }
    }
    Ok(())
}
