//! The urban mission: the rule that picks it from a generated set's
//! `index.csv`, and the committed, embedded cycle.

use super::*;
use crate::cycle::index::{self, IndexError};
use crate::cycle::{Cycle, CycleError};
use serde::Serialize;
use std::path::Path;

/// Path of the committed urban cycle (relative to the repository root).
pub const URBAN_FILE: &str = "cycles/urban_monaco.csv";
const URBAN_CSV: &str = include_str!("../../cycles/urban_monaco.csv");

/// Shortest urban mission the rule accepts, s (15 min).
pub const URBAN_MIN_DURATION_S: f64 = 900.0;
/// Longest urban mission the rule accepts, s (30 min).
pub const URBAN_MAX_DURATION_S: f64 = 1800.0;

/// The selection rule of the urban mission, as documented in cycles/PROVENANCE.md.
///
/// The median, not the extreme: over the 200 Monaco missions ΔH2 correlates
/// with the climb per km at r = −0.40, so picking the steepest mission selects
/// against ΔH2; the median mission is the typical one of the admissible set.
pub const URBAN_RULE: &str = "of the missions of `h2hev cycles generate --network monaco \
     --missions 50 --seed 1` that last 15 to 30 min (900 s <= duration_s <= 1800 s), the one \
     with the median elevation gain per km (elevation_gain_m / (distance_m / 1000) from \
     index.csv; the lower median for an even count; ties by mission id)";

/// The command that generates the candidate missions of the rule.
pub const URBAN_COMMAND: &str =
    "h2hev cycles generate --network monaco --missions 50 --seed 1 --out <dir>";

/// One row of a generated `index.csv` (the columns the rule needs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IndexEntry {
    /// Mission id.
    pub mission_id: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Cumulative ascent, m.
    pub elevation_gain_m: f64,
}

impl IndexEntry {
    /// Elevation gain per km, m/km (0 for a mission without distance).
    pub fn gain_per_km(&self) -> f64 {
        if self.distance_m > 0.0 {
            self.elevation_gain_m / (self.distance_m / 1e3)
        } else {
            0.0
        }
    }
}

/// Parses a generated `index.csv` ([`crate::cycle::index`]; the columns
/// `mission_id,duration_s,distance_m,elevation_gain_m` are needed).
pub fn parse_index(source: &str, text: &str) -> Result<Vec<IndexEntry>, PaperError> {
    let bad = |reason: String| PaperError::Index {
        path: source.to_string(),
        reason,
    };
    const NEEDED: [&str; 4] = ["mission_id", "duration_s", "distance_m", "elevation_gain_m"];
    let rows = index::parse_index(text, &NEEDED).map_err(|e| match e {
        IndexError::MissingColumn(name) => bad(format!(
            "no `{name}` column; expected a generated index.csv"
        )),
        e => bad(e.to_string()),
    })?;
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.into_iter().enumerate() {
        let num = |v: Option<f64>, name: &str| {
            v.filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("row {}: `{name}` is not a number", i + 2)))
        };
        out.push(IndexEntry {
            duration_s: num(r.duration_s, "duration_s")?,
            distance_m: num(r.distance_m, "distance_m")?,
            elevation_gain_m: num(r.elevation_gain_m, "elevation_gain_m")?,
            mission_id: r.mission_id,
        });
    }
    Ok(out)
}

/// Reads a generated `index.csv`.
pub fn read_index(path: &Path) -> Result<Vec<IndexEntry>, PaperError> {
    let text = std::fs::read_to_string(path).map_err(|cause| PaperError::Io {
        path: path.display().to_string(),
        cause,
    })?;
    parse_index(&path.display().to_string(), &text)
}

/// The urban mission of [`URBAN_RULE`]: among the missions of 15–30 min,
/// sorted by elevation gain per km (then id), the lower median. None when
/// no mission has an admissible duration.
pub fn select_urban(entries: &[IndexEntry]) -> Option<&IndexEntry> {
    let mut admissible: Vec<&IndexEntry> = entries
        .iter()
        .filter(|e| (URBAN_MIN_DURATION_S..=URBAN_MAX_DURATION_S).contains(&e.duration_s))
        .collect();
    admissible.sort_by(|a, b| {
        a.gain_per_km()
            .total_cmp(&b.gain_per_km())
            .then_with(|| a.mission_id.cmp(&b.mission_id))
    });
    let n = admissible.len();
    (n > 0).then(|| admissible[(n - 1) / 2])
}

/// The committed urban cycle (`cycles/urban_monaco.csv`, embedded).
pub fn urban_cycle() -> Result<Cycle, CycleError> {
    Cycle::from_reader(URBAN_FILE, URBAN_CSV.as_bytes())
}

// ---------------------------------------------------------------------------
// The paper's numbers (MODEL.md §9)
// ---------------------------------------------------------------------------
