//! Driving cycles: the [`Cycle`] type, the readers of cycle files (h2hev's
//! CSV, FASTSim 2 and 3 CSVs, SUMO FCD exports, emissionsDrivingCycle
//! timelines: [`read_cycle`]) and CSV writing, validation, resampling, grade
//! from altitude, the standard cycles and the files of generated missions
//! ([`generated`]).
//!
//! A cycle is a time series of vehicle speed with an optional road profile
//! (altitude or grade). All values are SI (s, m/s, m) except `grade_pct`, which
//! is kept in percent (100 · rise / run). A `Cycle` is always valid: every
//! constructor validates (see [`validate`]).

mod csv_io;
mod error;
mod fcd;
pub mod generated;
mod grade;
mod header;
pub mod index;
mod input;
#[cfg(test)]
mod limits_tests;
pub mod out_dir;
mod pyfmt;
mod read;
#[cfg(test)]
mod read_tests;
mod resample;
pub mod standard;
mod stops;
mod timeline;
mod units;
pub mod validate;
mod warning;

pub use error::{CycleError, Location, VehicleIds};
pub use fcd::MAX_TRACKED_IDS;
pub use grade::{cumulative_distance_m, GradeOptions, GradeProfile};
pub use index::{IndexError, IndexRow, INDEX_FILE};
pub use read::{
    folder_entry, read_cycle, read_cycle_from, CycleFormat, ReadCycle, ReadOptions,
    CYCLE_EXTENSIONS,
};
pub use standard::{standard_cycles, write_standard_cycles};
pub use stops::{count_stops, STANDSTILL_MPS};
pub use units::{
    SpeedUnit, ALTITUDE_RANGE_M, MAX_ABS_GRADE_PCT, MAX_ABS_SLOPE_DEG, MAX_ABS_TIME_S,
    MAX_ACCEL_MPS2, MAX_COLUMNS, MAX_DURATION_S, MAX_FILE_BYTES, MAX_METADATA, MAX_SAMPLES,
    MAX_SPEED_KMH, MAX_TIME_STEP_S, MIN_DISTANCE_M, MIN_SAMPLES,
};
pub use validate::{ProfileKind, ProfileUnit};
pub use warning::ReadWarning;

use validate::{Columns, Profile};

/// A validated driving cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// File stem or given name.
    pub name: String,
    /// `(key, value)` pairs from `# key: value` comment lines, in file order.
    pub metadata: Vec<(String, String)>,
    /// Time in s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Speed in m/s, in [0, 250/3.6].
    pub speed_mps: Vec<f64>,
    /// Altitude in m, one per sample, if the cycle has an altitude profile.
    pub altitude_m: Option<Vec<f64>>,
    /// Grade in percent, one per sample, as given in a `grade_pct` column.
    pub grade_pct: Option<Vec<f64>>,
}

impl Cycle {
    /// Builds and validates a cycle from SI columns (no metadata).
    ///
    /// At most one of `altitude_m` and `grade_pct` may be given; every column
    /// must have one value per time sample. Errors name the cycle and the sample
    /// index.
    pub fn new(
        name: impl Into<String>,
        time_s: Vec<f64>,
        speed_mps: Vec<f64>,
        altitude_m: Option<Vec<f64>>,
        grade_pct: Option<Vec<f64>>,
    ) -> Result<Cycle, CycleError> {
        let cycle = Cycle {
            name: name.into(),
            metadata: Vec::new(),
            time_s,
            speed_mps,
            altitude_m,
            grade_pct,
        };
        cycle.check()?;
        Ok(cycle)
    }

    /// Adds one metadata entry (builder style).
    pub fn with_metadata(mut self, key: impl Into<String>, value: impl Into<String>) -> Cycle {
        self.metadata.push((key.into(), value.into()));
        self
    }

    /// Validates the in-memory columns.
    fn check(&self) -> Result<(), CycleError> {
        let at = |i: usize| Location {
            source_name: self.name.clone(),
            line: None,
            sample: i,
        };
        if self.altitude_m.is_some() && self.grade_pct.is_some() {
            return Err(CycleError::ConflictingColumns {
                at: at(0),
                first: ProfileKind::AltitudeM.column().into(),
                second: ProfileKind::GradePct.column().into(),
            });
        }
        self.check_lengths()?;
        let profile = self.profile().map(|(kind, values)| Profile {
            unit: match kind {
                ProfileKind::AltitudeM => ProfileUnit::Metres,
                ProfileKind::GradePct => ProfileUnit::Percent,
            },
            name: kind.column(),
            values,
        });
        let cols = Columns {
            time_s: &self.time_s,
            time_name: "time_s",
            speed: &self.speed_mps,
            speed_unit: SpeedUnit::MetresPerSecond,
            speed_name: SpeedUnit::MetresPerSecond.column(),
            profile,
        };
        validate::validate(&cols, &at)
    }

    fn check_lengths(&self) -> Result<(), CycleError> {
        let n = self.time_s.len();
        let columns = [
            ("speed_mps", Some(self.speed_mps.len())),
            ("altitude_m", self.altitude_m.as_ref().map(Vec::len)),
            ("grade_pct", self.grade_pct.as_ref().map(Vec::len)),
        ];
        for (column, len) in columns {
            match len {
                Some(found) if found != n => {
                    return Err(CycleError::LengthMismatch {
                        cycle: self.name.clone(),
                        column,
                        expected: n,
                        found,
                    })
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The road profile column, if any.
    pub fn profile(&self) -> Option<(ProfileKind, &[f64])> {
        match (&self.altitude_m, &self.grade_pct) {
            (Some(z), _) => Some((ProfileKind::AltitudeM, z.as_slice())),
            (None, Some(g)) => Some((ProfileKind::GradePct, g.as_slice())),
            (None, None) => None,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples (never for a cycle built by this module,
    /// which has at least [`MIN_SAMPLES`]).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Duration t_last − t_first in s.
    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    /// Travelled distance by the trapezoid rule,
    /// s = Σ_i ½ (v_i + v_{i−1}) (t_i − t_{i−1}), in m.
    pub fn distance_m(&self) -> f64 {
        self.time_s
            .windows(2)
            .zip(self.speed_mps.windows(2))
            .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
            .sum()
    }

    /// Value of the first metadata entry with this key.
    pub fn metadata_value(&self, key: &str) -> Option<&str> {
        self.metadata
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Cycle {
        Cycle::new("c", vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 4.0], None, None).unwrap()
    }

    #[test]
    fn distance_is_trapezoid_and_duration_is_span() {
        let c = sample();
        assert!((c.distance_m() - (1.0 + 6.0)).abs() < 1e-12);
        assert!((c.duration_s() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn metadata_value_returns_first_match() {
        let c = sample()
            .with_metadata("source", "a")
            .with_metadata("source", "b");
        assert_eq!(c.metadata_value("source"), Some("a"));
        assert_eq!(c.metadata_value("seed"), None);
    }

    #[test]
    fn new_rejects_length_mismatch() {
        let err = Cycle::new("c", vec![0.0, 1.0], vec![0.0], None, None).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("cycle c") && msg.contains("speed_mps"),
            "{msg}"
        );
    }

    #[test]
    fn new_rejects_both_profiles_and_names_sample() {
        let p = Some(vec![0.0, 0.0]);
        let err = Cycle::new("c", vec![0.0, 1.0], vec![0.0, 0.0], p.clone(), p).unwrap_err();
        assert!(matches!(err, CycleError::ConflictingColumns { .. }));
    }

    #[test]
    fn new_names_sample_of_bad_value() {
        let err = Cycle::new("c", vec![0.0, 1.0], vec![0.0, -1.0], None, None).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("cycle c sample 1") && msg.contains("value -1"),
            "{msg}"
        );
    }
}
