//! The table report as one JSON object: the per-mission KPIs, the
//! statistics, the coverage of every (arch, KPI) and what is missing.
//! Values are fractions (not percent); a value that is absent or not finite
//! is `null`.

use super::merge::Merged;
use super::notes::Coverage;
use super::stats::GroupStats;
use crate::study::KpiColumn;
use crate::vehicle::Arch;
use serde::Serialize;

/// One (mission, arch) of the JSON report.
#[derive(Serialize)]
struct MissionKpis<'a> {
    mission_id: &'a str,
    arch: Arch,
    family: &'a str,
    dh2_add: f64,
    dh2: f64,
    f_x: f64,
    equal_nox_h2_saving: f64,
    s_tri_reachable: bool,
    absent: Vec<KpiColumn>,
}

/// The table report, serialisable as one JSON object ([`json_report`]).
#[derive(Serialize)]
pub struct TableReport<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    missions: Option<Vec<MissionKpis<'a>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stats: Option<&'a [GroupStats]>,
    coverage: &'a [Coverage],
    missing: &'a [String],
}

/// The report: `missions` when `with_missions`, `stats` when given, always
/// `coverage` and `missing` (the gaps of partial results, in words).
pub fn json_report<'a>(
    m: &'a Merged,
    with_missions: bool,
    stats: Option<&'a [GroupStats]>,
    coverage: &'a [Coverage],
    missing: &'a [String],
) -> TableReport<'a> {
    let missions = with_missions.then(|| {
        m.rows
            .iter()
            .map(|t| {
                let (k, v) = (&t.row.key, &t.row.kpis);
                MissionKpis {
                    mission_id: &k.mission_id,
                    arch: k.arch,
                    family: &k.family,
                    dh2_add: v.dh2_add,
                    dh2: v.dh2,
                    f_x: v.f_x,
                    equal_nox_h2_saving: v.equal_nox_h2_saving,
                    s_tri_reachable: v.s_tri_reachable,
                    absent: t.absent.columns(),
                }
            })
            .collect()
    });
    TableReport {
        missions,
        stats,
        coverage,
        missing,
    }
}

#[cfg(test)]
mod tests {
    use super::super::notes::coverage;
    use super::super::stats::group_stats;
    use super::super::testutil::{missing, trow};
    use super::*;
    use crate::study::NoRow;

    #[test]
    fn json_holds_counts_and_null_for_missing_values() {
        let mut r = trow("a", "net", Arch::Mixed, 0.1, 0.2, f64::NAN, true);
        r.absent.set(KpiColumn::FX);
        let m = Merged {
            rows: vec![r],
            missing: vec![missing("b", "net", Arch::Mixed, NoRow::Failed, "f.csv")],
        };
        let stats = group_stats(&m);
        let cov = coverage(&m);
        let gaps = ["shard 2/2".to_string()];
        let v = serde_json::to_value(json_report(&m, true, Some(&stats), &cov, &gaps)).unwrap();
        assert_eq!(v["missions"][0]["f_x"], serde_json::Value::Null);
        assert_eq!(v["missions"][0]["absent"], serde_json::json!(["f_x"]));
        assert!((v["missions"][0]["dh2"].as_f64().unwrap() - 0.2).abs() < 1e-12);
        let fx = &v["coverage"][2];
        assert_eq!(fx["kpi"], "f_x");
        assert_eq!(fx["counts"]["used"], 0);
        assert_eq!(fx["counts"]["absent"], 1);
        assert_eq!(fx["counts"]["failed"], 1);
        assert_eq!(v["stats"][0]["kpis"][0]["counts"]["used"], 1);
        assert_eq!(v["missing"][0], "shard 2/2");
        let bare = serde_json::to_value(json_report(&m, false, None, &cov, &[])).unwrap();
        assert!(bare.get("missions").is_none() && bare.get("stats").is_none());
    }
}
