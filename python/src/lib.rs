//! The Python module `h2hev`: the library's cycles, base vehicle, H2–NOx
//! fronts and studies, with the numbers of the command line.
//!
//! Every function computes with the GIL released (`Python::detach`), so
//! Python threads run meanwhile; the library parallelises inside with rayon.
//! Results are plain dicts, lists and numpy arrays ([`convert`]); library
//! errors are Python exceptions with the library's message ([`error`]).

mod convert;
mod cycle;
mod error;
mod options;

use cycle::{Cycle, CycleArg};
use error::to_py;
use h2hev::evaluate::evaluate_arch;
use h2hev::mission::Mission;
use h2hev::simulate::simulate_base;
use h2hev::study::{collect_inputs, read_rows, run_study, Progress, Shard, StudyConfig, StudyDir};
use h2hev::vehicle::VehicleSpec;
use options::ArchArg;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::error::Error;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Mutex;

/// A library error of any module, as it crosses the GIL-free section.
type LibError = Box<dyn Error + Send + Sync>;

fn lib_err(e: LibError) -> PyErr {
    to_py(e.as_ref())
}

/// Issues `text` as a UserWarning.
fn warn(py: Python<'_>, text: &str) -> PyResult<()> {
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &CString::new(text)?, 1)
}

/// Simulates the base H2 vehicle on a cycle (a `Cycle` or a cycle file):
/// the dict of `h2hev simulate --json` (mission, h2_g, nox_g,
/// h2_kg_per_100km, nox_mg_per_km, distance_m, duration_s, energy) with
/// `trace`, the per-stage columns of `h2hev simulate --trace`.
///
/// `vehicle`: a vehicle TOML file (None: the defaults, `vehicle_toml()`);
/// `convention`: "fair" (default) or "paper"; `grade_window_m`: the
/// altitude smoothing window of the grade (default 30 m).
#[pyfunction]
#[pyo3(signature = (cycle, *, vehicle=None, convention=None, grade_window_m=None))]
fn simulate<'py>(
    py: Python<'py>,
    cycle: CycleArg,
    vehicle: Option<PathBuf>,
    convention: Option<String>,
    grade_window_m: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cycle = cycle.cycle(py)?;
    let params = options::params(vehicle.as_ref(), convention.as_deref())?;
    let settings = options::settings(grade_window_m, None)?;
    let sim = py
        .detach(|| -> Result<_, LibError> {
            let mission = Mission::from_cycle(&cycle, &settings.grade())?;
            Ok(simulate_base(&params, &mission)?)
        })
        .map_err(lib_err)?;
    convert::simulation(py, &sim)
}

/// The H2–NOx Pareto fronts of hybrids on a cycle (a `Cycle` or a cycle
/// file): one dict per architecture, as `h2hev front --json` prints it
/// (mission, arch, the KPIs h2_0_g, nox_0_g, h2_star_g, ..., dh2_add, dh2,
/// f_x, s_tri_reachable, equal_nox_h2_saving, `points` as columns,
/// candidates, transitions, wall_s).
///
/// `arch`: "all" (default: parallel, series, mixed), one name, a
/// comma-separated list or a list of names. `vehicle`, `convention` and
/// `grade_window_m` as for `simulate`. `**grid`: soc_step, torque_steps,
/// speed_steps, split_steps, points, prune, final_soc_window (the command
/// line's grid options; defaults those of the standard study).
#[pyfunction]
#[pyo3(signature = (cycle, arch=None, *, vehicle=None, convention=None, grade_window_m=None, **grid))]
fn front<'py>(
    py: Python<'py>,
    cycle: CycleArg,
    arch: Option<ArchArg>,
    vehicle: Option<PathBuf>,
    convention: Option<String>,
    grade_window_m: Option<f64>,
    grid: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyList>> {
    let archs = options::archs(arch)?;
    let cycle = cycle.cycle(py)?;
    let params = options::params(vehicle.as_ref(), convention.as_deref())?;
    let settings = options::settings(grade_window_m, grid)?;
    let (name, results) = py
        .detach(|| -> Result<_, LibError> {
            let mission = Mission::from_cycle(&cycle, &settings.grade())?;
            let base = simulate_base(&params, &mission)?;
            let results = archs
                .iter()
                .map(|&a| evaluate_arch(&params, &mission, &base, a, &settings))
                .collect::<Result<Vec<_>, _>>()?;
            Ok((mission.name, results))
        })
        .map_err(lib_err)?;
    let fronts = results
        .iter()
        .map(|r| convert::front(py, &name, r))
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, fronts)
}

/// Study inputs: one path or several.
#[derive(FromPyObject)]
enum InputsArg {
    One(PathBuf),
    Many(Vec<PathBuf>),
}

/// Runs (or resumes) a study as `h2hev study` does and writes its folder
/// `out` (rows/, fronts/, missions.csv, failures.csv, manifest.json).
///
/// `inputs`: cycle files, folders of cycle files or index.csv files (one
/// path or a list). Returns a dict: `rows`, the columns of missions.csv
/// (one row per mission and hybrid); `failures`, a list of dicts
/// (mission_id, input, reason); `selected`, `evaluated`, `skipped` (done
/// before, with `resume`); `missions_csv`, its path. `arch`, `vehicle`,
/// `convention`, `grade_window_m` and `**grid` as for `front`; `resume`,
/// `shard` ("i/n"), `threads` (0: one per core) and `vehicle_id` (of FCD
/// exports) as the command line's options.
#[pyfunction]
#[pyo3(signature = (inputs, out, *, arch=None, vehicle=None, convention=None, grade_window_m=None,
                    resume=false, shard=None, threads=0, vehicle_id=None, **grid))]
#[allow(clippy::too_many_arguments)]
fn study<'py>(
    py: Python<'py>,
    inputs: InputsArg,
    out: PathBuf,
    arch: Option<ArchArg>,
    vehicle: Option<PathBuf>,
    convention: Option<String>,
    grade_window_m: Option<f64>,
    resume: bool,
    shard: Option<String>,
    threads: usize,
    vehicle_id: Option<String>,
    grid: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let paths = match inputs {
        InputsArg::One(p) => vec![p],
        InputsArg::Many(ps) => ps,
    };
    let shard = match shard.as_deref() {
        None => Shard::new(1, 1),
        Some(s) => s.parse(),
    }
    .map_err(|e| PyValueError::new_err(format!("shard: {e}")))?;
    let cfg = StudyConfig {
        out_dir: out.clone(),
        archs: options::archs(arch)?,
        params: options::params(vehicle.as_ref(), convention.as_deref())?,
        vehicle_file: vehicle,
        settings: options::settings(grade_window_m, grid)?,
        resume,
        shard,
        threads,
        read: h2hev::cycle::ReadOptions { vehicle_id },
    };
    let inputs = collect_inputs(&paths).map_err(|e| to_py(&e))?;
    for s in &inputs.skipped {
        warn(
            py,
            &format!("study: skipped {}: {}", s.path.display(), s.reason),
        )?;
    }
    let warnings = Mutex::new(Vec::new());
    let on_progress = |p: Progress| {
        if let Progress::Finished {
            id, warnings: w, ..
        } = p
        {
            let mut all = warnings.lock().unwrap_or_else(|e| e.into_inner());
            all.extend(w.iter().map(|w| format!("{id}: {w}")));
        }
    };
    let dir = StudyDir(out);
    let (summary, rows) = py
        .detach(|| -> Result<_, LibError> {
            let summary = run_study(&cfg, &inputs.missions, &on_progress)?;
            Ok((summary, read_rows(&dir.missions())?))
        })
        .map_err(lib_err)?;
    for w in warnings.into_inner().unwrap_or_else(|e| e.into_inner()) {
        warn(py, &w)?;
    }
    let d = PyDict::new(py);
    d.set_item("rows", convert::study_rows(py, &rows)?)?;
    d.set_item("failures", convert::records(py, &summary.failures)?)?;
    d.set_item("selected", summary.selected)?;
    d.set_item("evaluated", summary.evaluated)?;
    d.set_item("skipped", summary.skipped)?;
    d.set_item("missions_csv", dir.missions())?;
    Ok(d)
}

/// The default vehicle parameter set as documented TOML (what `h2hev
/// vehicle dump` writes): edit a copy and pass its path as `vehicle=`.
#[pyfunction]
fn vehicle_toml() -> String {
    VehicleSpec::default().to_documented_toml()
}

/// h2hev: optimal H2–NOx trade-off of hydrogen hybrid electric vehicles.
///
/// read_cycle(path) and Cycle.from_arrays(...) give cycles; simulate(cycle)
/// the base vehicle; front(cycle, arch) the Pareto fronts and KPIs of the
/// hybrids; study(inputs, out) a study over many missions; vehicle_toml()
/// the default vehicle file.
#[pymodule]
#[pyo3(name = "h2hev")]
fn h2hev_py(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Cycle>()?;
    m.add_function(wrap_pyfunction!(cycle::read, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(front, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_toml, m)?)?;
    Ok(())
}
