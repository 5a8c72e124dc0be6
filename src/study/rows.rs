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
//!
//! The tables read rows leniently ([`table_rows_from_csv`]): a KPI column
//! ([`KpiColumn`]) may be missing and a KPI cell empty; the value is then
//! absent, marked in [`TableRow::absent`], not used and counted.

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
    crate::csv_text::finish(w)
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

/// A KPI column of the rows, as the tables report it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum KpiColumn {
    /// ΔH2_add = 1 − H2(S★)/H2(S▲).
    #[serde(rename = "dh2_add")]
    Dh2Add,
    /// ΔH2 = 1 − H2(S▲)/H2₀.
    #[serde(rename = "dh2")]
    Dh2,
    /// f_x = 1 − NOx(S■)/NOx₀.
    #[serde(rename = "f_x")]
    FX,
    /// 1 − H2(S⁻⁻)/H2₀ with NOx(S⁻⁻) = NOx₀.
    #[serde(rename = "equal_nox_h2_saving")]
    EqualNoxSaving,
}

impl KpiColumn {
    /// Every KPI column, in table order.
    pub const ALL: [KpiColumn; 4] = [
        KpiColumn::Dh2Add,
        KpiColumn::Dh2,
        KpiColumn::FX,
        KpiColumn::EqualNoxSaving,
    ];

    /// The column name in the row files (the field of [`Kpis`]).
    pub fn column(self) -> &'static str {
        match self {
            KpiColumn::Dh2Add => "dh2_add",
            KpiColumn::Dh2 => "dh2",
            KpiColumn::FX => "f_x",
            KpiColumn::EqualNoxSaving => "equal_nox_h2_saving",
        }
    }

    /// The name in tables.
    pub fn label(self) -> &'static str {
        match self {
            KpiColumn::Dh2Add => "ΔH2_add",
            KpiColumn::Dh2 => "ΔH2",
            KpiColumn::FX => "f_x",
            KpiColumn::EqualNoxSaving => "H2 saving at NOx₀",
        }
    }

    /// The value of this KPI in `k` (a fraction).
    pub fn of(self, k: &Kpis) -> f64 {
        match self {
            KpiColumn::Dh2Add => k.dh2_add,
            KpiColumn::Dh2 => k.dh2,
            KpiColumn::FX => k.f_x,
            KpiColumn::EqualNoxSaving => k.equal_nox_h2_saving,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The KPI values of a row that its file did not hold (a missing column or
/// an empty cell).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Absent([bool; 4]);

impl Absent {
    /// Whether the value of `k` is absent.
    pub fn has(self, k: KpiColumn) -> bool {
        self.0[k.index()]
    }
    /// Marks the value of `k` absent.
    pub fn set(&mut self, k: KpiColumn) {
        self.0[k.index()] = true;
    }
    /// The absent KPIs.
    pub fn columns(self) -> Vec<KpiColumn> {
        KpiColumn::ALL
            .into_iter()
            .filter(|&k| self.has(k))
            .collect()
    }
}

/// A row as the tables read it: an absent KPI value is NaN in `row` and
/// marked in `absent`.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// The row.
    pub row: StudyRow,
    /// Its absent KPI values.
    pub absent: Absent,
}

/// Parses rows like [`rows_from_csv`], except that a KPI column
/// ([`KpiColumn`]) may be missing and a KPI cell empty: such a value reads
/// as NaN and is marked absent. Every other column must be there.
pub fn table_rows_from_csv(source: &str, text: &str) -> Result<Vec<TableRow>, StudyError> {
    let bad = |i: usize, e: csv::Error| StudyError::Corrupt {
        path: source.to_string(),
        reason: format!("row {}: {e}", i + 2),
    };
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let mut headers = rdr.headers().map_err(|e| bad(0, e))?.clone();
    let kpis: Vec<&str> = KpiColumn::ALL.iter().map(|k| k.column()).collect();
    let expected = row_header();
    if let Some(c) = expected
        .split(',')
        .find(|c| !kpis.contains(c) && !headers.iter().any(|h| h == *c))
    {
        return Err(StudyError::Corrupt {
            path: source.to_string(),
            reason: format!(
                "no column `{c}` in the header; expected the columns of a missions.csv of `h2hev study`: {expected}"
            ),
        });
    }
    let at: Vec<(KpiColumn, usize)> = KpiColumn::ALL
        .iter()
        .map(|&k| match headers.iter().position(|h| h == k.column()) {
            Some(i) => (k, i),
            None => {
                headers.push_field(k.column());
                (k, headers.len() - 1)
            }
        })
        .collect();
    rdr.records()
        .enumerate()
        .map(|(i, r)| {
            let rec = r.map_err(|e| bad(i, e))?;
            let mut fields: Vec<&str> = rec.iter().collect();
            fields.resize(headers.len(), "");
            let mut absent = Absent::default();
            for &(k, j) in &at {
                if fields[j].trim().is_empty() {
                    fields[j] = "NaN";
                    absent.set(k);
                }
            }
            StudyRow::from_record(&csv::StringRecord::from(fields), &headers)
                .map(|row| TableRow { row, absent })
                .map_err(|e| bad(i, e))
        })
        .collect()
}

/// [`rows_to_csv`] of table rows, with the absent KPI values as empty cells.
pub fn table_rows_to_csv(rows: &[TableRow]) -> String {
    let plain: Vec<StudyRow> = rows.iter().map(|r| r.row.clone()).collect();
    let text = rows_to_csv(&plain);
    if rows.iter().all(|r| r.absent == Absent::default()) {
        return text;
    }
    let header = row_header();
    let names: Vec<&str> = header.split(',').collect();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&names)
        .expect("writing to memory cannot fail");
    for (rec, r) in rdr.records().zip(rows) {
        let rec = rec.expect("our own CSV parses");
        let fields = rec.iter().zip(&names).map(|(f, name)| {
            let blank = KpiColumn::ALL
                .iter()
                .any(|&k| k.column() == *name && r.absent.has(k));
            if blank {
                ""
            } else {
                f
            }
        });
        w.write_record(fields)
            .expect("writing to memory cannot fail");
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8")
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

    fn sample() -> StudyRow {
        let mut text = rows_to_csv(&[]);
        text.push_str("m1,mixed,net,7,ab,100,1000,36,1,0,0,0.1,0.1,20,0.1,10,0.1,0.01,12,11,0.01,0.1,0.2,0.9,true,9,0.2,20\n");
        rows_from_csv("s", &text).unwrap().remove(0)
    }

    #[test]
    fn every_kpi_column_is_a_column_of_the_rows() {
        let header = row_header();
        let r = sample();
        for k in KpiColumn::ALL {
            assert!(header.split(',').any(|c| c == k.column()), "{k:?}");
        }
        let values: Vec<f64> = KpiColumn::ALL.iter().map(|k| k.of(&r.kpis)).collect();
        assert_eq!(values, [0.1, 0.2, 0.9, 0.2]);
    }

    #[test]
    fn table_rows_mark_missing_kpi_columns_and_empty_cells_absent() {
        let r = sample();
        let full = rows_to_csv(&[r.clone(), r.clone()]);
        // Drop the f_x column and empty the dh2 cell of the second row.
        let mut lines: Vec<Vec<String>> = full
            .lines()
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect();
        let fx = lines[0].iter().position(|c| c == "f_x").unwrap();
        let dh2 = lines[0].iter().position(|c| c == "dh2").unwrap();
        lines[2][dh2].clear();
        for l in &mut lines {
            l.remove(fx);
        }
        let text: String = lines.iter().map(|l| format!("{}\n", l.join(","))).collect();
        let rows = table_rows_from_csv("t.csv", &text).unwrap();
        assert_eq!(rows[0].absent.columns(), [KpiColumn::FX]);
        assert_eq!(rows[1].absent.columns(), [KpiColumn::Dh2, KpiColumn::FX]);
        assert!(rows[1].row.kpis.dh2.is_nan() && rows[0].row.kpis.f_x.is_nan());
        assert!((rows[1].row.kpis.dh2_add - 0.1).abs() < 1e-12);
        // Written back, the absent values are empty cells; read again, absent again.
        let back = table_rows_to_csv(&rows);
        let again = table_rows_from_csv("b", &back).unwrap();
        assert_eq!(again[1].absent, rows[1].absent);
        assert!(
            back.lines().nth(2).unwrap().contains(",0.1,,,true,"),
            "{back}"
        );
        // Complete rows are written as rows_to_csv writes them.
        let plain = table_rows_from_csv("f", &full).unwrap();
        assert_eq!(table_rows_to_csv(&plain), full);
    }

    #[test]
    fn table_rows_need_every_column_but_the_kpis() {
        let text = rows_to_csv(&[sample()]).replace("duration_s", "duration");
        let e = table_rows_from_csv("t.csv", &text).unwrap_err().to_string();
        assert!(
            e.starts_with("t.csv: no column `duration_s` in the header"),
            "{e}"
        );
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
