//! SUMO-coupled mission generation (feature `sumo`).
//!
//! One call simulates a network with libsumo, in one run per block of missions
//! (16, 32, 64, ...: mission n of a seed is the same whatever the count), and
//! returns every completed mission trip at 1 Hz ([`Generated`]). The
//! simulation itself, the demand model and the rules by which trips are
//! dropped live in `scripts/sumo_bridge.py`
//! (see `sumo-networks/README.md`); this module embeds Python (pyo3), prepares
//! it and calls the bridge's `generate`:
//!
//! 1. The repository root is `$H2HEV_ROOT` when set, else the nearest folder at
//!    or above the current directory holding `scripts/sumo_bridge.py`, else the
//!    folder this crate was built from.
//! 2. The Python environment is `$H2HEV_VENV` when set, else `<root>/.venv`
//!    (what `scripts/setup.sh` creates) when it exists, else `$VIRTUAL_ENV`.
//!    Its `lib/pythonX.Y/site-packages` must match the version of the embedded
//!    interpreter (the libpython this binary links); it is put first on
//!    `sys.path` (its `.pth` files processed) and, unless the environment
//!    includes the system site-packages, the interpreter's own site-packages
//!    are removed, as a virtual environment's `python` would do.
//! 3. `SUMO_HOME` is set to the installed `eclipse-sumo` package's `sumo.SUMO_HOME`,
//!    `PROJ_LIB` and `PROJ_DATA` to its `data/proj`, then libsumo is imported.
//! 4. `<root>/scripts/sumo_bridge.py` is loaded from its path and
//!    `generate(network, seed, missions, demand, duration_s, log_path, repo_root,
//!    origin=, via=, destination=, car_following=, sigma=, tau=, accel=, decel=,
//!    progress=)` is called (places as `(lon, lat, radius_m)` tuples, see
//!    [`Place`]; the driver as in [`Driver`], `None` for what it leaves at SUMO's
//!    default; `progress` a Python callable wrapping a [`ProgressFn`], or `None`);
//!    the returned float arrays are copied through the buffer protocol.
//!
//! Errors from the bridge (a `ValueError` for an unknown network or an
//! impossible request) keep the Python message.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyCFunction, PyDict, PyList, PyTraceback, PyTuple};

mod convert;
mod driver;
mod network;
mod own;
mod places;

pub use crate::cycle::generated::{Generated, GeneratedMission};
pub use driver::{CarFollowing, Driver, DriverError};
pub use network::{BuiltNetwork, GradeStats, NetworkError, NetworkRequest, TypeMap};
pub use own::{parse_vehicle_ids, OwnDemand, OwnError, OwnSource, VehicleType};
pub use places::{parse_places, Place, PlaceError, MAX_RADIUS_M};

/// Environment variable naming the repository root (holds `scripts/sumo_bridge.py`).
pub const ROOT_ENV: &str = "H2HEV_ROOT";
/// Environment variable naming the Python environment with SUMO.
pub const VENV_ENV: &str = "H2HEV_VENV";
/// The bridge script, relative to the repository root.
pub const BRIDGE_SCRIPT: &str = "scripts/sumo_bridge.py";

/// Errors of SUMO mission generation.
#[derive(Debug, thiserror::Error)]
pub enum SumoError {
    /// `$H2HEV_ROOT` is set to a folder without the bridge script.
    #[error("{ROOT_ENV}={root} has no {BRIDGE_SCRIPT}; point {ROOT_ENV} at the h2hev repository")]
    BadRoot {
        /// The value of the variable.
        root: PathBuf,
    },
    /// No folder with the bridge script was found.
    #[error(
        "cannot find the h2hev repository ({BRIDGE_SCRIPT}) at or above {start} nor at {built_from}; \
         run from inside the repository or set {ROOT_ENV}"
    )]
    NoRoot {
        /// Where the upward search started.
        start: PathBuf,
        /// The folder the crate was built from.
        built_from: PathBuf,
    },
    /// The Python environment is missing or has no SUMO.
    #[error("no Python environment with SUMO found at {path} ({reason}); run scripts/setup.sh")]
    NoVenv {
        /// The environment folder that was checked.
        path: PathBuf,
        /// What is missing.
        reason: String,
    },
    /// The environment was made for another Python version than the embedded one.
    #[error(
        "the Python environment at {path} is for Python {found}, but this binary embeds Python \
         {embedded}; remove it and recreate it with `PYTHON=python{embedded} bash scripts/setup.sh`, \
         or rebuild h2hev with PYO3_PYTHON set to a Python {found}"
    )]
    VersionMismatch {
        /// The environment folder.
        path: PathBuf,
        /// Python version(s) of the environment's site-packages.
        found: String,
        /// Version of the embedded interpreter (`major.minor`).
        embedded: String,
    },
    /// The bridge refused the request (`ValueError`: unknown network, bad or
    /// impossible parameters).
    #[error("mission generation refused: {message}")]
    Rejected {
        /// The Python message.
        message: String,
    },
    /// The network builder refused the request (`ValueError`: missing or
    /// unreadable inputs, DEM files that do not cover the roads, outputs that
    /// exist).
    #[error("network build refused: {message}")]
    BuildRefused {
        /// The Python message.
        message: String,
    },
    /// Any other Python exception.
    #[error("{context}: Python {kind}: {message}{at}")]
    Python {
        /// What was being done.
        context: String,
        /// Exception type name.
        kind: String,
        /// Exception message.
        message: String,
        /// `" (at <file>, line <n>, in <function>)"` of the innermost frame, or empty.
        at: String,
    },
    /// The bridge returned something of an unexpected shape.
    #[error("{BRIDGE_SCRIPT} returned an unexpected result: {what}")]
    BadResult {
        /// What was wrong.
        what: String,
    },
}

/// Parameters of one simulation run (the arguments of the bridge's `generate`).
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Network name (`sumo-networks/<name>`) or path to a `.net.xml(.gz)` file
    /// (not used with [`OwnSource::Config`], whose net-file is the network).
    pub network: String,
    /// Seed of the demand and of SUMO, in [0, 2³¹).
    pub seed: u64,
    /// Completed missions wanted; with [`Request::own`] at most this many, and
    /// 0 = every selected vehicle.
    pub missions: usize,
    /// Background traffic multiplier, in (0, 5].
    pub demand: f64,
    /// Simulated time limit in s; 0 = automatic.
    pub duration_s: f64,
    /// SUMO log file; `h2hev-sumo-<pid>.log` in the temporary folder when `None`.
    pub log_path: Option<PathBuf>,
    /// Missions start at this place (`None`: a random car edge).
    pub origin: Option<Place>,
    /// Missions pass these places, in order.
    pub via: Vec<Place>,
    /// Missions end at this place (`None`: a random car edge).
    pub destination: Option<Place>,
    /// Car-following model and vType parameters of every vehicle.
    pub driver: Driver,
    /// The vehicle type of the missions (`None`: SUMO's default type).
    pub vtype: Option<VehicleType>,
    /// A user's route files or SUMO configuration instead of the built-in demand.
    pub own: Option<OwnDemand>,
}

impl Request {
    /// A request with demand 1, automatic duration and a temporary log.
    pub fn new(network: impl Into<String>, seed: u64, missions: usize) -> Request {
        Request {
            network: network.into(),
            seed,
            missions,
            demand: 1.0,
            duration_s: 0.0,
            log_path: None,
            origin: None,
            via: Vec::new(),
            destination: None,
            driver: Driver::default(),
            vtype: None,
            own: None,
        }
    }
}

/// How far a generation request is; reported every 60 simulated seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerateProgress {
    /// Missions completed so far (at most `wanted`).
    pub kept: usize,
    /// Missions wanted.
    pub wanted: usize,
    /// Simulated time so far, s, summed over the runs.
    pub simulated_s: f64,
}

/// A progress callback of [`SumoEnv::generate_with_progress`].
pub type ProgressFn = Arc<dyn Fn(GenerateProgress) + Send + Sync>;

/// Where the bridge and the Python environment are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SumoEnv {
    /// Repository root (holds `scripts/sumo_bridge.py` and `sumo-networks/`).
    pub repo_root: PathBuf,
    /// The Python environment folder.
    pub venv: PathBuf,
}

impl SumoEnv {
    /// Finds the repository root and the Python environment (see the module
    /// documentation). The environment's content is checked when it is used.
    pub fn locate() -> Result<SumoEnv, SumoError> {
        let repo_root = find_repo_root()?;
        let venv = find_venv(&repo_root);
        Ok(SumoEnv { repo_root, venv })
    }

    /// Path of the bridge script.
    pub fn bridge_path(&self) -> PathBuf {
        self.repo_root.join(BRIDGE_SCRIPT)
    }

    /// Simulates the request and returns its completed missions.
    pub fn generate(&self, request: &Request) -> Result<Generated, SumoError> {
        self.run(request, None)
    }

    /// As [`SumoEnv::generate`], calling `progress` every 60 simulated seconds.
    pub fn generate_with_progress(
        &self,
        request: &Request,
        progress: ProgressFn,
    ) -> Result<Generated, SumoError> {
        self.run(request, Some(progress))
    }

    fn run(&self, request: &Request, progress: Option<ProgressFn>) -> Result<Generated, SumoError> {
        self.with_python(|py| {
            let bridge = load_bridge(py, &self.bridge_path())?;
            run_bridge(py, &bridge, request, &self.repo_root, progress)
        })
    }

    /// Runs `f` in the embedded interpreter, prepared with the environment
    /// (steps 2 and 3 of the module documentation).
    fn with_python<T>(
        &self,
        f: impl FnOnce(Python<'_>) -> Result<T, SumoError>,
    ) -> Result<T, SumoError> {
        if !self.venv.join("pyvenv.cfg").is_file() {
            return Err(SumoError::NoVenv {
                path: self.venv.clone(),
                reason: "no pyvenv.cfg".into(),
            });
        }
        Python::attach(|py| {
            let site_packages = self.site_packages(py)?;
            prepare_interpreter(py, &self.venv, &site_packages)?;
            f(py)
        })
    }

    /// `lib/pythonX.Y/site-packages` of the environment for the embedded X.Y.
    fn site_packages(&self, py: Python<'_>) -> Result<PathBuf, SumoError> {
        let v = py.version_info();
        let embedded = format!("{}.{}", v.major, v.minor);
        let lib = self.venv.join("lib");
        let wanted = lib.join(format!("python{embedded}")).join("site-packages");
        if !wanted.is_dir() {
            let mut found: Vec<String> = std::fs::read_dir(&lib)
                .into_iter()
                .flatten()
                .flatten()
                .filter_map(|e| {
                    e.file_name()
                        .to_str()?
                        .strip_prefix("python")
                        .map(String::from)
                })
                .filter(|name| has_site_packages(&lib, name))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(SumoError::NoVenv {
                    path: self.venv.clone(),
                    reason: format!("no {} folder", wanted.display()),
                });
            }
            return Err(SumoError::VersionMismatch {
                path: self.venv.clone(),
                found: found.join(", "),
                embedded,
            });
        }
        for package in ["sumo", "libsumo"] {
            if !wanted.join(package).is_dir() {
                return Err(SumoError::NoVenv {
                    path: self.venv.clone(),
                    reason: format!(
                        "package `{package}` is not installed in {}",
                        wanted.display()
                    ),
                });
            }
        }
        Ok(wanted)
    }
}

fn has_site_packages(lib: &Path, version: &str) -> bool {
    lib.join(format!("python{version}"))
        .join("site-packages")
        .is_dir()
}

/// Simulates the request with the located environment ([`SumoEnv::locate`]).
pub fn generate(request: &Request) -> Result<Generated, SumoError> {
    SumoEnv::locate()?.generate(request)
}

fn is_repo_root(dir: &Path) -> bool {
    dir.join(BRIDGE_SCRIPT).is_file()
}

fn find_repo_root() -> Result<PathBuf, SumoError> {
    if let Some(root) = std::env::var_os(ROOT_ENV).filter(|v| !v.is_empty()) {
        let root = PathBuf::from(root);
        return if is_repo_root(&root) {
            Ok(root)
        } else {
            Err(SumoError::BadRoot { root })
        };
    }
    let start = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    if let Some(dir) = start.ancestors().find(|d| is_repo_root(d)) {
        return Ok(dir.to_path_buf());
    }
    let built_from = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if is_repo_root(&built_from) {
        return Ok(built_from);
    }
    Err(SumoError::NoRoot { start, built_from })
}

fn find_venv(repo_root: &Path) -> PathBuf {
    if let Some(v) = std::env::var_os(VENV_ENV).filter(|v| !v.is_empty()) {
        return PathBuf::from(v);
    }
    let local = repo_root.join(".venv");
    if local.exists() {
        return local;
    }
    match std::env::var_os("VIRTUAL_ENV").filter(|v| !v.is_empty()) {
        Some(v) => PathBuf::from(v),
        None => local,
    }
}

/// Turns a Python exception into a [`SumoError`]; `ValueError` becomes
/// [`SumoError::Rejected`].
fn py_error(py: Python<'_>, context: &str, err: PyErr) -> SumoError {
    let message = err
        .value(py)
        .str()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "<unprintable message>".into());
    if err.is_instance_of::<PyValueError>(py) {
        return SumoError::Rejected { message };
    }
    let kind = err
        .get_type(py)
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "exception".into());
    let at = err
        .traceback(py)
        .and_then(|tb: Bound<'_, PyTraceback>| tb.format().ok())
        .and_then(|text| {
            text.lines()
                .rev()
                .find(|l| l.trim_start().starts_with("File "))
                .map(|l| format!(" (at {})", l.trim().trim_start_matches("File ")))
        })
        .unwrap_or_default();
    SumoError::Python {
        context: context.to_string(),
        kind,
        message,
        at,
    }
}

/// Puts the environment's site-packages on `sys.path`, sets `SUMO_HOME`,
/// `PROJ_LIB` and `PROJ_DATA` from the installed SUMO and imports libsumo.
fn prepare_interpreter(py: Python<'_>, venv: &Path, site_packages: &Path) -> Result<(), SumoError> {
    let context = format!("setting up the Python environment {}", venv.display());
    let wrap = |e: PyErr| py_error(py, &context, e);
    let sys = py.import("sys").map_err(wrap)?;
    let site = py.import("site").map_err(wrap)?;
    let path = sys
        .getattr("path")
        .and_then(|p| p.cast_into::<PyList>().map_err(PyErr::from))
        .map_err(wrap)?;
    let sp = site_packages.to_string_lossy().into_owned();
    if !includes_system_site_packages(venv) {
        let mut base: Vec<String> = site
            .call_method0("getsitepackages")
            .and_then(|v| v.extract())
            .unwrap_or_default();
        if let Ok(user) = site
            .call_method0("getusersitepackages")
            .and_then(|v| v.extract::<String>())
        {
            base.push(user);
        }
        for dir in base.iter().filter(|d| **d != sp) {
            while path.contains(dir.as_str()).map_err(wrap)? {
                path.call_method1("remove", (dir.as_str(),)).map_err(wrap)?;
            }
        }
    }
    if !path.contains(sp.as_str()).map_err(wrap)? {
        path.insert(0, sp.as_str()).map_err(wrap)?;
        site.call_method1("addsitedir", (sp.as_str(),))
            .map_err(wrap)?;
    }
    let sumo_home: String = py
        .import("sumo")
        .and_then(|m| m.getattr("SUMO_HOME"))
        .and_then(|h| h.extract())
        .map_err(|e| SumoError::NoVenv {
            path: venv.to_path_buf(),
            reason: format!("cannot read sumo.SUMO_HOME: {}", describe(py, &e)),
        })?;
    let proj = Path::new(&sumo_home).join("data").join("proj");
    let environ = py
        .import("os")
        .and_then(|os| os.getattr("environ"))
        .map_err(wrap)?;
    let proj = proj.to_string_lossy().into_owned();
    for (key, value) in [
        ("SUMO_HOME", sumo_home.as_str()),
        ("PROJ_LIB", proj.as_str()),
        ("PROJ_DATA", proj.as_str()),
    ] {
        environ.set_item(key, value).map_err(wrap)?;
    }
    py.import("libsumo").map_err(|e| SumoError::NoVenv {
        path: venv.to_path_buf(),
        reason: format!("libsumo does not import: {}", describe(py, &e)),
    })?;
    Ok(())
}

fn describe(py: Python<'_>, err: &PyErr) -> String {
    let kind = err
        .get_type(py)
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    let message = err
        .value(py)
        .str()
        .map(|s| s.to_string())
        .unwrap_or_default();
    format!("{kind}: {message}")
}

/// `include-system-site-packages = true` in the environment's `pyvenv.cfg`.
fn includes_system_site_packages(venv: &Path) -> bool {
    std::fs::read_to_string(venv.join("pyvenv.cfg"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.split_once('='))
        .any(|(k, v)| {
            k.trim() == "include-system-site-packages" && v.trim().eq_ignore_ascii_case("true")
        })
}

/// Loads the bridge script from its path as module `sumo_bridge`.
fn load_bridge<'py>(py: Python<'py>, script: &Path) -> Result<Bound<'py, PyModule>, SumoError> {
    load_script(py, script, "sumo_bridge")
}

/// Loads a Python script from its path as module `name`.
fn load_script<'py>(
    py: Python<'py>,
    script: &Path,
    name: &str,
) -> Result<Bound<'py, PyModule>, SumoError> {
    let context = format!("loading {}", script.display());
    let wrap = |e: PyErr| py_error(py, &context, e);
    let util = py.import("importlib.util").map_err(wrap)?;
    let file = script.to_string_lossy().into_owned();
    let spec = util
        .call_method1("spec_from_file_location", (name, file.as_str()))
        .map_err(wrap)?;
    let module = util
        .call_method1("module_from_spec", (&spec,))
        .map_err(wrap)?;
    let modules = py
        .import("sys")
        .and_then(|s| s.getattr("modules"))
        .map_err(wrap)?;
    modules.set_item(name, &module).map_err(wrap)?;
    spec.getattr("loader")
        .and_then(|l| l.call_method1("exec_module", (&module,)))
        .map_err(wrap)?;
    module.cast_into::<PyModule>().map_err(|e| wrap(e.into()))
}

fn run_bridge(
    py: Python<'_>,
    bridge: &Bound<'_, PyModule>,
    r: &Request,
    repo_root: &Path,
    progress: Option<ProgressFn>,
) -> Result<Generated, SumoError> {
    let log_path = r.log_path.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("h2hev-sumo-{}.log", std::process::id()))
    });
    let context = format!(
        "simulating {} with SUMO (log: {})",
        r.network,
        log_path.display()
    );
    let wrap = |e: PyErr| py_error(py, &context, e);
    let sumo_version: String = bridge
        .getattr("SUMO_VERSION")
        .and_then(|v| v.extract())
        .map_err(wrap)?;
    let log = log_path.to_string_lossy().into_owned();
    let root = repo_root.to_string_lossy().into_owned();
    let result = kwargs(py, r, progress)
        .and_then(|kwargs| {
            bridge.getattr("generate")?.call(
                (
                    r.network_arg(),
                    r.seed,
                    r.missions,
                    r.demand,
                    r.duration_s,
                    log,
                    root,
                ),
                Some(&kwargs),
            )
        })
        .map_err(wrap)?;
    convert::convert(py, &result, sumo_version)
}

/// Keyword arguments: `origin`, `via`, `destination` as `(lon, lat, radius_m)`
/// tuples; `car_following`, `sigma`, `tau`, `accel`, `decel` (`None` = default);
/// the own demand and the vType ([`own`]); `progress` a callable
/// `(kept, wanted, simulated_s)` or `None`.
fn kwargs<'py>(
    py: Python<'py>,
    r: &Request,
    progress: Option<ProgressFn>,
) -> PyResult<Bound<'py, PyDict>> {
    let tuple = |p: &Place| (p.lon, p.lat, p.radius_m);
    let kwargs = PyDict::new(py);
    kwargs.set_item("origin", r.origin.as_ref().map(tuple))?;
    kwargs.set_item("via", r.via.iter().map(tuple).collect::<Vec<_>>())?;
    kwargs.set_item("destination", r.destination.as_ref().map(tuple))?;
    let d = &r.driver;
    kwargs.set_item("car_following", d.model.map(|m| m.as_str()))?;
    for (key, value) in [
        ("sigma", d.sigma),
        ("tau", d.tau),
        ("accel", d.accel),
        ("decel", d.decel),
    ] {
        kwargs.set_item(key, value)?;
    }
    own::own_kwargs(&kwargs, r)?;
    match progress {
        Some(f) => kwargs.set_item("progress", progress_callable(py, f)?)?,
        None => kwargs.set_item("progress", py.None())?,
    }
    Ok(kwargs)
}

/// A Python callable `(kept, wanted, simulated_s)` that forwards to `f`.
fn progress_callable(py: Python<'_>, f: ProgressFn) -> PyResult<Bound<'_, PyCFunction>> {
    PyCFunction::new_closure(
        py,
        Some(c"progress"),
        None,
        move |args: &Bound<'_, PyTuple>, _kwargs: Option<&Bound<'_, PyDict>>| -> PyResult<()> {
            let (kept, wanted, simulated_s): (usize, usize, f64) = args.extract()?;
            f(GenerateProgress {
                kept,
                wanted,
                simulated_s,
            });
            Ok(())
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pyvenv_cfg_flag_is_read() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("pyvenv.cfg"),
            "home = /usr/bin\ninclude-system-site-packages = false\n",
        )
        .unwrap();
        assert!(!includes_system_site_packages(dir.path()));
        std::fs::write(
            dir.path().join("pyvenv.cfg"),
            "include-system-site-packages = True\n",
        )
        .unwrap();
        assert!(includes_system_site_packages(dir.path()));
    }

    /// A fake environment in a temp folder with `lib/python<version>/site-packages`.
    fn fake_venv(version: &str, packages: &[&str]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("pyvenv.cfg"), "version = 0\n").unwrap();
        let sp = dir
            .path()
            .join(format!("lib/python{version}/site-packages"));
        for p in packages {
            std::fs::create_dir_all(sp.join(p)).unwrap();
        }
        std::fs::create_dir_all(sp).unwrap();
        dir
    }

    fn env_at(venv: &Path) -> SumoEnv {
        SumoEnv {
            repo_root: PathBuf::from(env!("CARGO_MANIFEST_DIR")),
            venv: venv.to_path_buf(),
        }
    }

    #[test]
    fn venv_of_another_python_version_is_a_version_mismatch() {
        let venv = fake_venv("3.2", &["sumo", "libsumo"]);
        let err = env_at(venv.path())
            .generate(&Request::new("monaco", 1, 1))
            .unwrap_err();
        assert!(
            matches!(&err, SumoError::VersionMismatch { found, .. } if found == "3.2"),
            "{err}"
        );
        assert!(err.to_string().contains("scripts/setup.sh"), "{err}");
    }

    #[test]
    fn venv_without_libsumo_points_to_setup_script() {
        let embedded = Python::attach(|py| {
            let v = py.version_info();
            format!("{}.{}", v.major, v.minor)
        });
        let venv = fake_venv(&embedded, &["sumo"]);
        let msg = env_at(venv.path())
            .generate(&Request::new("monaco", 1, 1))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("`libsumo` is not installed") && msg.contains("scripts/setup.sh"),
            "{msg}"
        );
    }

    #[test]
    fn missing_venv_names_path_and_setup_script() {
        let dir = tempfile::tempdir().unwrap();
        let env = SumoEnv {
            repo_root: PathBuf::from(env!("CARGO_MANIFEST_DIR")),
            venv: dir.path().join(".venv"),
        };
        let msg = env
            .generate(&Request::new("monaco", 1, 1))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("scripts/setup.sh") && msg.contains(".venv"),
            "{msg}"
        );
    }
}
