//! The mission features a KPI is regressed on.
//!
//! Seven come from the study rows ([`RowFeatures`], computed by
//! [`crate::mission::Features`] when the study ran); the braking share is
//! computed here from the mission's cycle, read back from the study's
//! inputs and checked against the row's input hash:
//!
//! braking share = Σ max(0, −F_k·v̄_k)·Δt / Σ max(0, F_k·v̄_k)·Δt,
//!
//! with F_k the traction force of paper eqs. 5–7 for the row's vehicle
//! mass: the energy the wheels must shed while braking, as a share of the
//! positive wheel work (what a hybrid can at most recover).

use super::AnalyseError;
use crate::components::Road;
use crate::cycle::{Cycle, GradeOptions};
use crate::fsutil::fnv1a64_hex;
use crate::mission::Mission;
use crate::study::RowFeatures;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A mission feature of the regressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Feature {
    /// Positive elevation gain per km, m/km.
    ClimbPerKm,
    /// Stops per km.
    StopsPerKm,
    /// Mean speed (distance/duration), km/h.
    MeanSpeed,
    /// Braking energy / positive wheel work.
    BrakingShare,
    /// Duration, min.
    Duration,
    /// Distance, km.
    Distance,
    /// Share of time at standstill.
    IdleShare,
    /// Relative positive acceleration, m/s².
    Rpa,
}

impl Feature {
    /// Every feature, in table order.
    pub const ALL: [Feature; 8] = [
        Feature::ClimbPerKm,
        Feature::StopsPerKm,
        Feature::MeanSpeed,
        Feature::BrakingShare,
        Feature::Duration,
        Feature::Distance,
        Feature::IdleShare,
        Feature::Rpa,
    ];

    /// Machine name (CSV and JSON).
    pub fn key(self) -> &'static str {
        match self {
            Feature::ClimbPerKm => "climb_m_per_km",
            Feature::StopsPerKm => "stops_per_km",
            Feature::MeanSpeed => "mean_speed_kmh",
            Feature::BrakingShare => "braking_share",
            Feature::Duration => "duration_min",
            Feature::Distance => "distance_km",
            Feature::IdleShare => "idle_share",
            Feature::Rpa => "rpa_mps2",
        }
    }

    /// Name with unit (tables and axes).
    pub fn label(self) -> &'static str {
        match self {
            Feature::ClimbPerKm => "climb (m/km)",
            Feature::StopsPerKm => "stops per km",
            Feature::MeanSpeed => "mean speed (km/h)",
            Feature::BrakingShare => "braking energy / positive wheel work",
            Feature::Duration => "duration (min)",
            Feature::Distance => "distance (km)",
            Feature::IdleShare => "idle share",
            Feature::Rpa => "RPA (m/s²)",
        }
    }

    /// Where the value comes from.
    pub fn source(self) -> &'static str {
        match self {
            Feature::ClimbPerKm => "row elevation_gain_per_km",
            Feature::StopsPerKm => "row stops_per_km",
            Feature::MeanSpeed => "row mean_speed_kmh",
            Feature::BrakingShare => "cycle: Σ max(0, −F·v)·Δt / Σ max(0, F·v)·Δt",
            Feature::Duration => "row duration_s / 60",
            Feature::Distance => "row distance_m / 1000",
            Feature::IdleShare => "row standstill_share",
            Feature::Rpa => "row rpa_mps2",
        }
    }
}

/// The features of one (mission, architecture) row.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MissionFeatures {
    /// Climb per km, m/km.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub climb_m_per_km: f64,
    /// Stops per km.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub stops_per_km: f64,
    /// Mean speed, km/h.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub mean_speed_kmh: f64,
    /// Braking energy / positive wheel work.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub braking_share: f64,
    /// Duration, min.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub duration_min: f64,
    /// Distance, km.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub distance_km: f64,
    /// Share of time at standstill.
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub idle_share: f64,
    /// Relative positive acceleration, m/s².
    #[serde(serialize_with = "crate::numfmt::finite")]
    pub rpa_mps2: f64,
}

impl MissionFeatures {
    /// The features of a row and the braking share of its mission.
    pub fn new(row: &RowFeatures, braking_share: f64) -> Self {
        Self {
            climb_m_per_km: row.elevation_gain_per_km,
            stops_per_km: row.stops_per_km,
            mean_speed_kmh: row.mean_speed_kmh,
            braking_share,
            duration_min: row.duration_s / 60.0,
            distance_km: row.distance_m / 1000.0,
            idle_share: row.standstill_share,
            rpa_mps2: row.rpa_mps2,
        }
    }

    /// The value of one feature.
    pub fn get(&self, f: Feature) -> f64 {
        match f {
            Feature::ClimbPerKm => self.climb_m_per_km,
            Feature::StopsPerKm => self.stops_per_km,
            Feature::MeanSpeed => self.mean_speed_kmh,
            Feature::BrakingShare => self.braking_share,
            Feature::Duration => self.duration_min,
            Feature::Distance => self.distance_km,
            Feature::IdleShare => self.idle_share,
            Feature::Rpa => self.rpa_mps2,
        }
    }
}

/// Braking energy over positive wheel work of `mission` for a vehicle of
/// `mass_kg` (see the module documentation).
pub fn braking_share(mission: &Mission, road: &Road, mass_kg: f64) -> f64 {
    let demand = mission.wheel_demand(road, mass_kg);
    let (mut positive, mut braking) = (0.0, 0.0);
    for (f, s) in demand.force_n.iter().zip(&mission.stages) {
        let p = f * s.speed_mps * mission.dt_s;
        if p > 0.0 {
            positive += p;
        } else {
            braking -= p;
        }
    }
    braking / positive
}

/// The mission of the cycle file `path`, which must be the input the row
/// of `mission_id` was computed from (FNV-1a 64 `hash`).
pub fn mission_of(
    path: &Path,
    mission_id: &str,
    hash: &str,
    grade: &GradeOptions,
) -> Result<Mission, AnalyseError> {
    let bytes = std::fs::read(path).map_err(|cause| AnalyseError::Io {
        path: path.display().to_string(),
        cause,
    })?;
    let found = fnv1a64_hex(&bytes);
    if found != hash {
        return Err(AnalyseError::InputChanged {
            mission: mission_id.into(),
            path: path.display().to_string(),
            expected: hash.into(),
            found,
        });
    }
    let mut cycle = Cycle::from_reader(&path.display().to_string(), bytes.as_slice())?;
    cycle.name = mission_id.into();
    Ok(Mission::from_cycle(&cycle, grade)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn braking_share_of_a_flat_trapezoid_without_losses_is_one() {
        // No rolling resistance or drag: the kinetic energy of the
        // acceleration comes back entirely in the braking.
        let v = [0.0, 2.0, 4.0, 6.0, 6.0, 6.0, 4.0, 2.0, 0.0];
        let t: Vec<f64> = (0..v.len()).map(|i| i as f64).collect();
        let c = Cycle::new("t", t, v.to_vec(), None, None).unwrap();
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        let road = Road {
            rolling_resistance: 0.0,
            drag_area_m2: 0.0,
            ..Road::default()
        };
        assert!((braking_share(&m, &road, 1500.0) - 1.0).abs() < 1e-12);
        // With road load, less comes back.
        let lossy = braking_share(&m, &Road::default(), 1500.0);
        assert!(lossy < 0.95 && lossy > 0.3, "{lossy}");
    }

    #[test]
    fn features_take_the_row_values_in_their_units() {
        let row = RowFeatures {
            duration_s: 600.0,
            distance_m: 5000.0,
            mean_speed_kmh: 30.0,
            stops_per_km: 1.2,
            elevation_gain_per_km: 8.0,
            max_grade_pct: 6.0,
            standstill_share: 0.2,
            rpa_mps2: 0.15,
        };
        let f = MissionFeatures::new(&row, 0.4);
        let want = [8.0, 1.2, 30.0, 0.4, 10.0, 5.0, 0.2, 0.15];
        for (k, w) in Feature::ALL.iter().zip(want) {
            assert!((f.get(*k) - w).abs() < 1e-12, "{}", k.key());
        }
    }

    #[test]
    fn a_changed_input_is_refused_with_both_hashes() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("m.csv");
        std::fs::write(&p, "time_s,speed_mps\n0,0\n1,5\n2,5\n3,0\n").unwrap();
        let e = mission_of(&p, "m", "0000000000000000", &GradeOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("m.csv") && e.contains("0000000000000000"), "{e}");
        let good = fnv1a64_hex(&std::fs::read(&p).unwrap());
        assert!(mission_of(&p, "m", &good, &GradeOptions::default()).is_ok());
    }
}
