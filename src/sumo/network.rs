//! `h2hev network build`: a SUMO network with elevation from a user's OSM
//! extract and DEM files, by `scripts/network_build.py` in the embedded Python.
//!
//! The pipeline is the one of the committed networks (`sumo-networks/README.md`):
//! netconvert samples the DEM (SRTM3 `.hgt`/`.hgt.zip` tiles void-filled into
//! GeoTIFFs; GeoTIFFs in WGS 84 as they are), tunnels and bridges are
//! interpolated between their portals, heights are smoothed along the roads
//! with a Gaussian of σ = `smooth_sigma_m` and limited to `max_grade_pct` by
//! z = (U + L)/2 of the grade-limited upper and lower envelopes. The outputs
//! are `<out>/<name>.net.xml.gz`, `<out>/grades.md` and `<out>/PROVENANCE.md`.

use std::collections::HashMap;
use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::{load_script, py_error, SumoEnv, SumoError};

/// The builder script, relative to the repository root.
pub const BUILDER_SCRIPT: &str = "scripts/network_build.py";
/// Largest smoothing σ in m (`MAX_SIGMA_M` in the builder).
pub const MAX_SIGMA_M: f64 = 500.0;
/// Largest grade limit in % (`MAX_GRADE_PCT` in the builder).
pub const MAX_GRADE_PCT: f64 = 50.0;

/// netconvert type map of the OSM road classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TypeMap {
    /// SUMO's `osmNetconvert.typ.xml` (OSM `maxspeed` tags override it).
    Default,
    /// With `osmNetconvertUrbanDe.typ.xml`: 50 km/h on the main road classes
    /// without a `maxspeed` tag (as for Monaco).
    Urban,
}

impl TypeMap {
    /// The name the builder takes.
    pub fn as_str(self) -> &'static str {
        match self {
            TypeMap::Default => "default",
            TypeMap::Urban => "urban",
        }
    }
}

/// One network build.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkRequest {
    /// OSM XML extract (`.osm`, `.osm.gz`).
    pub osm: PathBuf,
    /// DEM files covering the extract's roads.
    pub dems: Vec<PathBuf>,
    /// Output folder.
    pub out_dir: PathBuf,
    /// Network name; `None` = the name of `out_dir`.
    pub name: Option<String>,
    /// σ of the Gaussian smoothing along the roads, m, in (0, [`MAX_SIGMA_M`]].
    pub smooth_sigma_m: f64,
    /// Grade limit along the roads, %, in (0, [`MAX_GRADE_PCT`]].
    pub max_grade_pct: f64,
    /// Type map of the road classes.
    pub type_map: TypeMap,
    /// Replace the outputs in `out_dir`.
    pub force: bool,
}

/// A build option out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// A setting outside its admissible range.
    #[error("--{name} {value}: must be in {range}")]
    OutOfRange {
        /// The option name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The admissible range, as text.
        range: String,
    },
}

impl NetworkRequest {
    /// Checks the ranges of the settings (see the fields).
    pub fn validated(self) -> Result<NetworkRequest, NetworkError> {
        for (name, value, hi, unit) in [
            ("smooth-sigma-m", self.smooth_sigma_m, MAX_SIGMA_M, "m"),
            ("max-grade-pct", self.max_grade_pct, MAX_GRADE_PCT, "%"),
        ] {
            if !(value > 0.0 && value <= hi) {
                return Err(NetworkError::OutOfRange {
                    name,
                    value,
                    range: format!("(0, {hi}] {unit}"),
                });
            }
        }
        Ok(self)
    }
}

/// Length-weighted |grade| of the car lanes, % (and their length, km).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeStats {
    /// Length of the car lanes, km.
    pub lane_km: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value.
    pub max: f64,
}

/// What a build wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltNetwork {
    /// Network name.
    pub network: String,
    /// `<out>/<name>.net.xml.gz`.
    pub net_file: PathBuf,
    /// `<out>/grades.md`.
    pub grades_file: PathBuf,
    /// `<out>/PROVENANCE.md`.
    pub provenance_file: PathBuf,
    /// File names of the DEM inputs.
    pub dems: Vec<String>,
    /// West, south, east, north of the extract's roads, degrees.
    pub extent: [f64; 4],
    /// Lowest and highest height of the car lanes, m.
    pub heights_m: [f64; 2],
    /// Grades with netconvert's DEM heights.
    pub before: GradeStats,
    /// Grades of the repaired network.
    pub after: GradeStats,
}

impl SumoEnv {
    /// Builds a network (see the module documentation). A `ValueError` of the
    /// builder (missing or unreadable inputs, DEM files that do not cover the
    /// roads, outputs that exist) is [`SumoError::BuildRefused`].
    pub fn build_network(&self, r: &NetworkRequest) -> Result<BuiltNetwork, SumoError> {
        self.with_python(|py| {
            let script = self.repo_root.join(BUILDER_SCRIPT);
            let builder = load_script(py, &script, "network_build")?;
            let context = format!("building a network from {}", r.osm.display());
            let refused = |e: PyErr| match py_error(py, &context, e) {
                SumoError::Rejected { message } => SumoError::BuildRefused { message },
                other => other,
            };
            let result = builder
                .getattr("build_network")
                .and_then(|f| {
                    f.call(
                        (
                            &r.osm,
                            r.dems.clone(),
                            &r.out_dir,
                            r.name.as_deref(),
                            r.smooth_sigma_m,
                            r.max_grade_pct,
                            r.type_map.as_str(),
                            r.force,
                        ),
                        None,
                    )
                })
                .map_err(refused)?;
            built(&result)
        })
    }
}

fn bad(what: impl Into<String>) -> SumoError {
    SumoError::BadResult { what: what.into() }
}

fn field<'py, T>(d: &Bound<'py, PyDict>, key: &str) -> Result<T, SumoError>
where
    T: pyo3::conversion::FromPyObjectOwned<'py>,
{
    d.get_item(key)
        .ok()
        .flatten()
        .ok_or_else(|| bad(format!("no `{key}`")))?
        .extract::<T>()
        .map_err(|_| bad(format!("`{key}` has the wrong type")))
}

fn stats(
    grades: &HashMap<String, HashMap<String, f64>>,
    when: &str,
) -> Result<GradeStats, SumoError> {
    let s = grades
        .get(when)
        .ok_or_else(|| bad(format!("no `grades.{when}`")))?;
    let get = |k: &str| {
        s.get(k)
            .copied()
            .ok_or_else(|| bad(format!("no `grades.{when}.{k}`")))
    };
    Ok(GradeStats {
        lane_km: get("lane_km")?,
        p50: get("p50")?,
        p95: get("p95")?,
        p99: get("p99")?,
        max: get("max")?,
    })
}

fn built(result: &Bound<'_, PyAny>) -> Result<BuiltNetwork, SumoError> {
    let d = result.cast::<PyDict>().map_err(|_| bad("not a dict"))?;
    let grades: HashMap<String, HashMap<String, f64>> = field(d, "grades")?;
    let extent: Vec<f64> = field(d, "extent")?;
    let heights: Vec<f64> = field(d, "heights_m")?;
    Ok(BuiltNetwork {
        network: field(d, "network")?,
        net_file: field::<String>(d, "net_file")?.into(),
        grades_file: field::<String>(d, "grades_file")?.into(),
        provenance_file: field::<String>(d, "provenance_file")?.into(),
        dems: field(d, "dems")?,
        extent: extent
            .try_into()
            .map_err(|_| bad("`extent` is not 4 numbers"))?,
        heights_m: heights
            .try_into()
            .map_err(|_| bad("`heights_m` is not 2 numbers"))?,
        before: stats(&grades, "before")?,
        after: stats(&grades, "after")?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> NetworkRequest {
        NetworkRequest {
            osm: "town.osm".into(),
            dems: vec!["N43E007.hgt".into()],
            out_dir: "out".into(),
            name: None,
            smooth_sigma_m: 40.0,
            max_grade_pct: 14.0,
            type_map: TypeMap::Default,
            force: false,
        }
    }

    #[test]
    fn settings_out_of_range_are_named() {
        assert_eq!(request().validated(), Ok(request()));
        let msg = NetworkRequest {
            smooth_sigma_m: 0.0,
            ..request()
        }
        .validated()
        .unwrap_err()
        .to_string();
        assert!(
            msg.contains("--smooth-sigma-m 0") && msg.contains("(0, 500] m"),
            "{msg}"
        );
        let msg = NetworkRequest {
            max_grade_pct: f64::NAN,
            ..request()
        }
        .validated()
        .unwrap_err()
        .to_string();
        assert!(msg.contains("--max-grade-pct NaN"), "{msg}");
    }
}
