//! `h2hev.Cycle`: a validated driving cycle, read from a file of any format
//! the command line reads or built from arrays.

use crate::error::to_py;
use h2hev::cycle::{read_cycle, CycleFormat, ReadOptions};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ffi::CString;
use std::path::PathBuf;

/// A validated driving cycle: time (s), speed (m/s) and an optional road
/// profile, altitude (m) or grade (%).
///
/// Read one with `h2hev.read_cycle(path)` or build one with
/// `h2hev.Cycle.from_arrays(time_s, speed_mps, altitude_m=..., grade_pct=...)`.
/// The arrays it returns are copies.
#[pyclass(module = "h2hev", frozen)]
pub struct Cycle {
    /// The validated cycle.
    pub inner: h2hev::cycle::Cycle,
    /// The file format (None when built from arrays).
    format: Option<CycleFormat>,
    /// What of the file was not read.
    warnings: Vec<String>,
}

#[pymethods]
impl Cycle {
    /// Builds and validates a cycle from arrays (anything `numpy.asarray`
    /// takes): strictly increasing `time_s` in s, `speed_mps` in m/s and at
    /// most one of `altitude_m` (m) and `grade_pct` (%), one value per time.
    /// The limits are those of cycle files (README "Formats"); a value
    /// outside them raises ValueError naming the sample.
    #[staticmethod]
    #[pyo3(signature = (time_s, speed_mps, *, altitude_m=None, grade_pct=None, name="cycle"))]
    fn from_arrays(
        time_s: PyArrayLike1<'_, f64, AllowTypeChange>,
        speed_mps: PyArrayLike1<'_, f64, AllowTypeChange>,
        altitude_m: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        grade_pct: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        name: &str,
    ) -> PyResult<Self> {
        let column = |a: &PyArrayLike1<'_, f64, AllowTypeChange>| a.as_array().to_vec();
        let inner = h2hev::cycle::Cycle::new(
            name,
            column(&time_s),
            column(&speed_mps),
            altitude_m.as_ref().map(column),
            grade_pct.as_ref().map(column),
        )
        .map_err(|e| to_py(&e))?;
        Ok(Self {
            inner,
            format: None,
            warnings: Vec::new(),
        })
    }

    /// Name (the file stem, or the name given).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Time, s.
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.time_s)
    }

    /// Speed, m/s.
    #[getter]
    fn speed_mps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.speed_mps)
    }

    /// Altitude, m (None without an altitude profile).
    #[getter]
    fn altitude_m<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner
            .altitude_m
            .as_deref()
            .map(|z| PyArray1::from_slice(py, z))
    }

    /// Grade, % (None without a grade column).
    #[getter]
    fn grade_pct<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner
            .grade_pct
            .as_deref()
            .map(|g| PyArray1::from_slice(py, g))
    }

    /// The `# key: value` metadata of the file, in file order.
    #[getter]
    fn metadata<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.inner.metadata {
            if !d.contains(k)? {
                d.set_item(k, v)?;
            }
        }
        Ok(d)
    }

    /// The format the cycle was read from: "h2hev", "fastsim2", "fastsim3",
    /// "sumo_fcd" or "timeline" (None when built from arrays).
    #[getter]
    fn format(&self) -> Option<&'static str> {
        self.format.map(|f| match f {
            CycleFormat::Native => "h2hev",
            CycleFormat::FastSim2 => "fastsim2",
            CycleFormat::FastSim3 => "fastsim3",
            CycleFormat::SumoFcd => "sumo_fcd",
            CycleFormat::Timeline => "timeline",
        })
    }

    /// What of the file was not read (also issued as UserWarning).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Duration t_last − t_first, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s()
    }

    /// Distance by the trapezoid rule, Σ ½(v_i + v_{i−1})(t_i − t_{i−1}), m.
    #[getter]
    fn distance_m(&self) -> f64 {
        self.inner.distance_m()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Cycle({:?}, {} samples, {:.0} s, {:.3} km)",
            self.inner.name,
            self.inner.len(),
            self.inner.duration_s(),
            self.inner.distance_m() / 1e3
        )
    }
}

/// Reads a cycle file of any format the command line reads: h2hev CSV,
/// FASTSim 2/3 CSV, SUMO FCD XML (`vehicle_id` picks the vehicle of an
/// export that holds several) or emissionsDrivingCycle timeline. What the
/// file holds but the reader does not use is issued as UserWarning.
#[pyfunction]
#[pyo3(name = "read_cycle", signature = (path, *, vehicle_id=None))]
pub fn read(py: Python<'_>, path: PathBuf, vehicle_id: Option<String>) -> PyResult<Cycle> {
    let opts = ReadOptions { vehicle_id };
    let read = py
        .detach(|| read_cycle(&path, &opts))
        .map_err(|e| to_py(&e))?;
    let warnings: Vec<String> = read.warnings.iter().map(ToString::to_string).collect();
    for w in &warnings {
        let text = CString::new(format!("{}: {w}", path.display()))?;
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    Ok(Cycle {
        inner: read.cycle,
        format: Some(read.format),
        warnings,
    })
}

/// A cycle argument: a `Cycle` or the path of a cycle file.
#[derive(FromPyObject)]
pub enum CycleArg {
    /// A cycle already read or built.
    Cycle(Py<Cycle>),
    /// A cycle file, read with the default options.
    Path(PathBuf),
}

impl CycleArg {
    /// The cycle (read from its file for a path).
    pub fn cycle(self, py: Python<'_>) -> PyResult<h2hev::cycle::Cycle> {
        match self {
            CycleArg::Cycle(c) => Ok(c.get().inner.clone()),
            CycleArg::Path(p) => Ok(read(py, p, None)?.inner),
        }
    }
}
