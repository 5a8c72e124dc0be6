//! Results as plain Python objects: dicts, lists and numpy arrays.
//!
//! Tables are dicts of equal-length columns (`pandas.DataFrame(columns)`
//! takes them as they are): numbers as float64 or int64 arrays, flags as
//! bool arrays, text as lists of str.

use h2hev::evaluate::ArchResult;
use h2hev::simulate::Simulation;
use h2hev::study::{row_header, StudyRow};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList};
use pythonize::pythonize;
use serde::Serialize;

/// A serde value as Python objects (structs as dicts, in field order).
fn py_value<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A serde struct as a dict.
fn py_dict<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyDict>> {
    Ok(py_value(py, value)?.cast_into::<PyDict>()?)
}

/// Records (dicts with the keys of the first) as a dict of columns.
fn columns<'py>(py: Python<'py>, records: &[Bound<'py, PyDict>]) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let Some(first) = records.first() else {
        return Ok(out);
    };
    for key in first.keys() {
        let values = records
            .iter()
            .map(|r| r.get_item(&key)?.ok_or_else(|| missing(&key)))
            .collect::<PyResult<Vec<_>>>()?;
        out.set_item(key, column(py, &values)?)?;
    }
    Ok(out)
}

fn missing(key: &Bound<'_, PyAny>) -> PyErr {
    PyValueError::new_err(format!("a record has no field {key}"))
}

/// What a column holds, from the narrowest kind to the widest.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Bool,
    Int,
    Float,
    Other,
}

fn kind(v: &Bound<'_, PyAny>) -> Kind {
    if v.is_instance_of::<PyBool>() {
        Kind::Bool
    } else if v.is_instance_of::<PyInt>() {
        Kind::Int
    } else if v.is_instance_of::<PyFloat>() {
        Kind::Float
    } else {
        Kind::Other
    }
}

/// One column: a bool, int64 or float64 array when every value is of that
/// kind (ints among floats are floats), else a list.
fn column<'py>(py: Python<'py>, values: &[Bound<'py, PyAny>]) -> PyResult<Bound<'py, PyAny>> {
    let kinds: Vec<Kind> = values.iter().map(kind).collect();
    let widest = kinds.iter().copied().max().unwrap_or(Kind::Other);
    let mixed_bool = widest != Kind::Bool && kinds.contains(&Kind::Bool);
    Ok(match widest {
        _ if mixed_bool => PyList::new(py, values)?.into_any(),
        Kind::Bool => PyArray1::from_vec(py, extract::<bool>(values)?).into_any(),
        Kind::Int => PyArray1::from_vec(py, extract::<i64>(values)?).into_any(),
        Kind::Float => PyArray1::from_vec(py, extract::<f64>(values)?).into_any(),
        Kind::Other => PyList::new(py, values)?.into_any(),
    })
}

fn extract<'py, T: for<'a> FromPyObject<'a, 'py>>(
    values: &[Bound<'py, PyAny>],
) -> PyResult<Vec<T>> {
    values
        .iter()
        .map(|v| v.extract::<T>().map_err(Into::into))
        .collect()
}

/// `h2hev simulate --json` as a dict, with `trace`: the per-stage trace
/// (the columns of `--trace`).
pub fn simulation<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let d = py_dict(py, sim)?;
    let rows = sim
        .trace
        .iter()
        .map(|r| py_dict(py, r))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("trace", columns(py, &rows)?)?;
    Ok(d)
}

/// One front of `h2hev front --json` as a dict: mission, arch, the KPIs,
/// `points` (columns weight, h2_g, nox_g, h2_norm, nox_norm, final_soc,
/// j0_g, forward_cost_g, pareto), candidates, transitions, wall_s.
pub fn front<'py>(py: Python<'py>, mission: &str, r: &ArchResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mission", mission)?;
    d.set_item("arch", r.arch.name())?;
    d.update(py_dict(py, &r.kpis)?.as_mapping())?;
    d.set_item("points", points(py, r)?)?;
    d.set_item("candidates", r.candidates)?;
    d.set_item("transitions", r.transitions)?;
    d.set_item("wall_s", r.wall_s)?;
    Ok(d)
}

/// The solved points of a front, by increasing weight, normalised by the
/// base vehicle (H2/H2₀, NOx/NOx₀); `pareto` marks the non-dominated ones.
fn points<'py>(py: Python<'py>, r: &ArchResult) -> PyResult<Bound<'py, PyDict>> {
    let rows = r.front.rows(r.kpis.h2_0_g, r.kpis.nox_0_g);
    let pts = &r.front.points;
    let d = PyDict::new(py);
    let f = |values: Vec<f64>| PyArray1::from_vec(py, values);
    d.set_item("weight", f(pts.iter().map(|p| p.weight).collect()))?;
    d.set_item("h2_g", f(pts.iter().map(|p| p.h2_g).collect()))?;
    d.set_item("nox_g", f(pts.iter().map(|p| p.nox_g).collect()))?;
    d.set_item("h2_norm", f(rows.iter().map(|q| q.h2_norm).collect()))?;
    d.set_item("nox_norm", f(rows.iter().map(|q| q.nox_norm).collect()))?;
    d.set_item("final_soc", f(pts.iter().map(|p| p.final_soc).collect()))?;
    d.set_item("j0_g", f(pts.iter().map(|p| p.j0_g).collect()))?;
    d.set_item(
        "forward_cost_g",
        f(pts.iter().map(|p| p.forward_cost_g).collect()),
    )?;
    let pareto: Vec<bool> = rows.iter().map(|q| q.pareto).collect();
    d.set_item("pareto", PyArray1::from_vec(py, pareto))?;
    Ok(d)
}

/// Study rows as the columns of `missions.csv`, in its column order (empty
/// lists when there is no row).
pub fn study_rows<'py>(py: Python<'py>, rows: &[StudyRow]) -> PyResult<Bound<'py, PyDict>> {
    if rows.is_empty() {
        let d = PyDict::new(py);
        for name in row_header().split(',') {
            d.set_item(name, PyList::empty(py))?;
        }
        return Ok(d);
    }
    let records = rows
        .iter()
        .map(|r| {
            let d = py_dict(py, &r.key)?;
            d.update(py_dict(py, &r.features)?.as_mapping())?;
            d.update(py_dict(py, &r.kpis)?.as_mapping())?;
            d.set_item("front_points", r.front_points)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    columns(py, &records)
}

/// A list of serde records as a list of dicts.
pub fn records<'py, T: Serialize>(py: Python<'py>, items: &[T]) -> PyResult<Bound<'py, PyAny>> {
    py_value(py, &items)
}
