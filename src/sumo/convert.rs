//! Copies the bridge's returned dict into [`Generated`].

use pyo3::buffer::PyBuffer;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use super::{describe, Generated, GeneratedMission, SumoError};

fn bad(what: impl Into<String>) -> SumoError {
    SumoError::BadResult { what: what.into() }
}

fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> Result<Bound<'py, PyAny>, SumoError> {
    d.get_item(key)
        .ok()
        .flatten()
        .ok_or_else(|| bad(format!("no `{key}`")))
}

fn extract<'py, T>(d: &Bound<'py, PyDict>, key: &str) -> Result<T, SumoError>
where
    T: pyo3::conversion::FromPyObjectOwned<'py>,
{
    item(d, key)?
        .extract::<T>()
        .map_err(|_| bad(format!("`{key}` has the wrong type")))
}

/// Copies a float array (anything with the buffer protocol and format `d`).
fn floats(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> Result<Vec<f64>, SumoError> {
    let obj = item(d, key)?;
    PyBuffer::<f64>::get(&obj)
        .and_then(|b| b.to_vec(py))
        .map_err(|e| {
            bad(format!(
                "`{key}` is not a float64 buffer: {}",
                describe(py, &e)
            ))
        })
}

pub(super) fn convert(
    py: Python<'_>,
    result: &Bound<'_, PyAny>,
    sumo_version: String,
) -> Result<Generated, SumoError> {
    let d = result.cast::<PyDict>().map_err(|_| bad("not a dict"))?;
    let list = item(d, "missions")?;
    let list = list
        .cast::<PyList>()
        .map_err(|_| bad("`missions` is not a list"))?;
    let mut missions = Vec::with_capacity(list.len());
    for m in list.iter() {
        let m = m
            .cast::<PyDict>()
            .map_err(|_| bad("a mission is not a dict"))?;
        let mission = GeneratedMission {
            vehicle_id: extract(m, "vehicle_id")?,
            route: extract(m, "route")?,
            depart_s: extract(m, "depart_s")?,
            time_s: floats(py, m, "time_s")?,
            speed_mps: floats(py, m, "speed_mps")?,
            x_m: floats(py, m, "x_m")?,
            y_m: floats(py, m, "y_m")?,
            altitude_m: floats(py, m, "altitude_m")?,
            slope_deg: floats(py, m, "slope_deg")?,
            distance_m: floats(py, m, "distance_m")?,
        };
        let n = mission.time_s.len();
        let lengths = [
            mission.speed_mps.len(),
            mission.x_m.len(),
            mission.y_m.len(),
            mission.altitude_m.len(),
            mission.slope_deg.len(),
            mission.distance_m.len(),
        ];
        if n == 0 || lengths.iter().any(|&l| l != n) {
            return Err(bad(format!(
                "mission {} has columns of different or zero length",
                mission.vehicle_id
            )));
        }
        missions.push(mission);
    }
    Ok(Generated {
        network: extract(d, "network")?,
        seed: extract(d, "seed")?,
        sumo_version,
        dropped_teleported: extract(d, "dropped_teleported")?,
        dropped_unfinished: extract(d, "dropped_unfinished")?,
        dropped_hard_braking: extract(d, "dropped_hard_braking")?,
        simulated_s: extract(d, "simulated_s")?,
        runs: extract(d, "runs")?,
        metadata: extract(d, "metadata")?,
        missions,
    })
}
