//! The row files of a study: `rows/<mission>.csv` and `missions.csv` hold
//! [`StudyRow`]s, one per (mission, architecture); `failures.csv` holds
//! [`Failure`]s.
//!
//! A row is its key, the mission's features and the [`Kpis`] of the front.
//! The csv crate writes a tuple of flat structs as one record (and reads
//! each struct back by its column names), so the parts keep their own types
//! and the columns are `mission_id … input_fnv1a64`, the features
//! `duration_s … rpa_mps2`, the KPIs `h2_0_g … equal_nox_h2_saving` and
//! `front_points`.

use super::{io_err, StudyError};
use crate::kpi::Kpis;
use crate::mission::Features;
use crate::vehicle::Arch;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What a row is about: the mission, its input and the architecture.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RowKey {
    /// Mission id.
    pub mission_id: String,
    /// Architecture.
    pub arch: Arch,
    /// Network (cycle metadata `network`, else `family`, else the parent folder name).
    pub family: String,
    /// Seed from the cycle metadata (empty when absent).
    pub seed: String,
    /// FNV-1a 64-bit hash of the cycle file.
    pub input_fnv1a64: String,
}

/// The features of a mission that a row carries (from [`Features`]).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct RowFeatures {
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Mean speed, km/h.
    pub mean_speed_kmh: f64,
    /// Stops per km.
    pub stops_per_km: f64,
    /// Elevation gain per km, m/km.
    pub elevation_gain_per_km: f64,
    /// Largest |grade|, %.
    pub max_grade_pct: f64,
    /// Share of time at standstill.
    pub standstill_share: f64,
    /// Relative positive acceleration, m/s².
    pub rpa_mps2: f64,
}

impl From<&Features> for RowFeatures {
    fn from(f: &Features) -> Self {
        Self {
            duration_s: f.duration_s,
            distance_m: f.distance_m,
            mean_speed_kmh: f.mean_speed_kmh,
            stops_per_km: f.stops_per_km,
            elevation_gain_per_km: f.elevation_gain_per_km,
            max_grade_pct: f.max_grade_pct,
            standstill_share: f.standstill_share,
            rpa_mps2: f.rpa_mps2,
        }
    }
}

/// The last column of a row.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
struct FrontSize {
    front_points: usize,
}

/// One result row: one mission and one architecture. KPIs are fractions.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyRow {
    /// Mission, input and architecture.
    pub key: RowKey,
    /// Features of the mission.
    pub features: RowFeatures,
    /// KPIs of the front against the base vehicle.
    pub kpis: Kpis,
    /// Number of solved points on the front.
    pub front_points: usize,
}

impl StudyRow {
    /// The row as one CSV record: the tuple of its flat parts.
    fn record(&self) -> (&RowKey, &RowFeatures, &Kpis, FrontSize) {
        let size = FrontSize {
            front_points: self.front_points,
        };
        (&self.key, &self.features, &self.kpis, size)
    }

    /// The row of `record` under `headers` (each part read by its column names).
    fn from_record(rec: &csv::StringRecord, headers: &csv::StringRecord) -> csv::Result<Self> {
        let size: FrontSize = rec.deserialize(Some(headers))?;
        Ok(Self {
            key: rec.deserialize(Some(headers))?,
            features: rec.deserialize(Some(headers))?,
            kpis: rec.deserialize(Some(headers))?,
            front_points: size.front_points,
        })
    }
}

/// The header line of a row file (without the line break).
pub fn row_header() -> String {
    let probe = StudyRow {
        key: RowKey {
            mission_id: String::new(),
            arch: Arch::Base,
            family: String::new(),
            seed: String::new(),
            input_fnv1a64: String::new(),
        },
        features: RowFeatures::default(),
        kpis: Kpis::default(),
        front_points: 0,
    };
    let text = rows_to_csv(std::slice::from_ref(&probe));
    text.lines().next().unwrap_or_default().to_string()
}

/// Rows as CSV text with a header (the format of `missions.csv` and of the row files).
pub fn rows_to_csv(rows: &[StudyRow]) -> String {
    if rows.is_empty() {
        // The header of an empty file.
        return format!("{}\n", row_header());
    }
    let mut w = csv::WriterBuilder::new()
        .has_headers(true)
        .from_writer(Vec::new());
    for r in rows {
        w.serialize(r.record())
            .expect("serialising to memory cannot fail");
    }
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Parses rows written by [`rows_to_csv`]; `source` names the text in errors.
pub fn rows_from_csv(source: &str, text: &str) -> Result<Vec<StudyRow>, StudyError> {
    let bad = |i: usize, e: csv::Error| StudyError::Corrupt {
        path: source.to_string(),
        reason: format!("row {}: {e}", i + 2),
    };
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let headers = rdr.headers().map_err(|e| bad(0, e))?.clone();
    rdr.records()
        .enumerate()
        .map(|(i, r)| {
            r.and_then(|rec| StudyRow::from_record(&rec, &headers))
                .map_err(|e| bad(i, e))
        })
        .collect()
}

/// Reads a `missions.csv` or a row file.
pub fn read_rows(path: &Path) -> Result<Vec<StudyRow>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    rows_from_csv(&path.display().to_string(), &text)
}

/// A mission that failed.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct Failure {
    /// Mission id.
    pub mission_id: String,
    /// The cycle file.
    pub input: String,
    /// Why it failed.
    pub reason: String,
}

/// Failures as CSV (`mission_id,input,reason`).
pub fn failures_to_csv(failures: &[Failure]) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(["mission_id", "input", "reason"])
        .expect("writing to memory cannot fail");
    for f in failures {
        w.serialize(f).expect("writing to memory cannot fail");
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_rows_csv_has_the_full_header() {
        let text = rows_to_csv(&[]);
        assert_eq!(text.trim_end().split(',').count(), 28);
        assert!(text.starts_with("mission_id,arch,family,seed,input_fnv1a64,duration_s,"));
        assert!(text.trim_end().ends_with(",h2_0_g,nox_0_g,h2_star_g,nox_star_g,nox_min_g,h2_square_g,h2_tri_g,nox_tri_g,dh2_add,dh2,f_x,s_tri_reachable,h2_equal_nox_g,equal_nox_h2_saving,front_points"));
        assert!(rows_from_csv("x", &text).unwrap().is_empty());
    }

    #[test]
    fn a_bad_value_names_the_source_and_the_row() {
        let mut text = rows_to_csv(&[]);
        text.push_str(&vec!["x"; 28].join(","));
        text.push('\n');
        let e = rows_from_csv("s.csv", &text).unwrap_err().to_string();
        assert!(e.starts_with("s.csv: row 2:"), "{e}");
    }
}
