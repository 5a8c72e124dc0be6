//! Rows for the tests of the tables.

use crate::kpi::Kpis;
use crate::study::{MissingRow, NoRow, RowFeatures, RowKey, StudyRow, TableRow};
use crate::vehicle::Arch;

/// A row of mission `id` in family `fam` with the given KPIs.
pub fn row(
    id: &str,
    fam: &str,
    arch: Arch,
    dh2_add: f64,
    dh2: f64,
    f_x: f64,
    reach: bool,
) -> StudyRow {
    StudyRow {
        key: RowKey {
            mission_id: id.into(),
            arch,
            family: fam.into(),
            seed: String::new(),
            input_fnv1a64: "0".into(),
        },
        features: RowFeatures {
            duration_s: 100.0,
            distance_m: 1000.0,
            mean_speed_kmh: 36.0,
            stops_per_km: 1.0,
            elevation_gain_per_km: 0.0,
            max_grade_pct: 0.0,
            standstill_share: 0.1,
            rpa_mps2: 0.1,
        },
        kpis: Kpis {
            h2_0_g: 20.0,
            nox_0_g: 0.1,
            h2_star_g: 10.0,
            nox_star_g: 0.1,
            nox_min_g: 0.01,
            h2_square_g: 12.0,
            h2_tri_g: 11.0,
            nox_tri_g: 0.01,
            dh2_add,
            dh2,
            f_x,
            s_tri_reachable: reach,
            h2_equal_nox_g: 9.0,
            equal_nox_h2_saving: 0.2,
        },
        front_points: 20,
    }
}

/// `row` as a table row with every value present.
pub fn trow(
    id: &str,
    fam: &str,
    arch: Arch,
    dh2_add: f64,
    dh2: f64,
    f_x: f64,
    reach: bool,
) -> TableRow {
    TableRow {
        row: row(id, fam, arch, dh2_add, dh2, f_x, reach),
        absent: Default::default(),
    }
}

/// A (mission, arch) without a row.
pub fn missing(id: &str, fam: &str, arch: Arch, why: NoRow, source: &str) -> MissingRow {
    MissingRow {
        mission_id: id.into(),
        arch,
        family: fam.into(),
        why,
        source: source.into(),
    }
}
