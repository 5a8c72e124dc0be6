//! The rows that the KPIs could not use, per architecture and KPI over all
//! missions, as counts ([`Coverage`]) and in words, e.g.
//! "mixed, ΔH2: n = 198 of 200; 2 missions failed (see s3/failures.csv)".

use super::merge::Merged;
use super::stats::{counts, Counts};
use crate::study::{KpiColumn, MissingRow, NoRow, TableRow};
use crate::vehicle::Arch;
use serde::Serialize;
use std::collections::BTreeSet;

/// How many ids a note names before "…".
const IDS_SHOWN: usize = 3;

/// The rows of one (arch, KPI) over all missions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Coverage {
    /// Architecture.
    pub arch: Arch,
    /// KPI.
    pub kpi: KpiColumn,
    /// Its rows, used or not.
    pub counts: Counts,
    /// Why rows are not used, in words ("" when all are used).
    pub detail: String,
}

/// The coverage of every (arch, KPI) present, architectures in table order.
pub fn coverage(m: &Merged) -> Vec<Coverage> {
    let archs: BTreeSet<Arch> = m
        .rows
        .iter()
        .map(|r| r.row.key.arch)
        .chain(m.missing.iter().map(|x| x.arch))
        .collect();
    let mut out = Vec::new();
    for arch in archs {
        let rows: Vec<&TableRow> = m.rows.iter().filter(|r| r.row.key.arch == arch).collect();
        let missing: Vec<&MissingRow> = m.missing.iter().filter(|x| x.arch == arch).collect();
        for kpi in KpiColumn::ALL {
            out.push(Coverage {
                arch,
                kpi,
                counts: counts(&rows, &missing, kpi),
                detail: detail(&rows, &missing, kpi),
            });
        }
    }
    out
}

/// Up to [`IDS_SHOWN`] ids, then "…".
fn some(ids: &[&str]) -> String {
    let mut s = ids[..ids.len().min(IDS_SHOWN)].join(", ");
    if ids.len() > IDS_SHOWN {
        s.push_str(", …");
    }
    s
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Why rows of one (arch, KPI) are not used, in words.
fn detail(rows: &[&TableRow], missing: &[&MissingRow], kpi: KpiColumn) -> String {
    let mut parts = Vec::new();
    for (why, words) in [
        (NoRow::Failed, ("mission failed", "missions failed")),
        (
            NoRow::NotRun,
            ("mission not run yet", "missions not run yet"),
        ),
    ] {
        let of: Vec<&&MissingRow> = missing.iter().filter(|x| x.why == why).collect();
        if !of.is_empty() {
            let sources: BTreeSet<&str> = of.iter().map(|x| x.source.as_str()).collect();
            let sources: Vec<&str> = sources.into_iter().collect();
            let see = match why {
                NoRow::Failed => format!("see {}", some(&sources)),
                NoRow::NotRun => format!("unfinished: {}", some(&sources)),
            };
            parts.push(format!("{} ({see})", plural(of.len(), words.0, words.1)));
        }
    }
    let ids = |f: &dyn Fn(&TableRow) -> bool| -> Vec<&str> {
        rows.iter()
            .filter(|r| f(r))
            .map(|r| r.row.key.mission_id.as_str())
            .collect()
    };
    let non_finite = ids(&|r| !r.absent.has(kpi) && !kpi.of(&r.row.kpis).is_finite());
    if !non_finite.is_empty() {
        let n = plural(non_finite.len(), "value", "values");
        parts.push(format!("{n} not finite ({})", some(&non_finite)));
    }
    let absent = ids(&|r| r.absent.has(kpi));
    if !absent.is_empty() {
        let n = plural(absent.len(), "value", "values");
        parts.push(format!(
            "{n} absent: no `{}` value ({})",
            kpi.column(),
            some(&absent)
        ));
    }
    parts.join("; ")
}

/// One line per (arch, KPI) with rows not used:
/// "arch, KPI: n = used of expected; why".
pub fn unused_notes(cov: &[Coverage]) -> Vec<String> {
    cov.iter()
        .filter(|c| c.counts.unused() > 0)
        .map(|c| {
            format!(
                "{}, {}: n = {} of {}; {}",
                c.arch,
                c.kpi.label(),
                c.counts.used,
                c.counts.expected(),
                c.detail
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{missing, trow};
    use super::*;

    #[test]
    fn notes_name_the_counts_the_causes_and_the_files() {
        let mut rows: Vec<TableRow> = (0..5)
            .map(|i| trow(&format!("m{i}"), "", Arch::Mixed, 0.1, 0.2, 0.9, true))
            .collect();
        for r in &mut rows[..4] {
            r.row.kpis.f_x = f64::NAN;
        }
        rows[4].absent.set(KpiColumn::Dh2);
        rows[4].row.kpis.dh2 = f64::NAN;
        let m = Merged {
            rows,
            missing: vec![
                missing("m5", "", Arch::Mixed, NoRow::Failed, "s3/failures.csv"),
                missing("m6", "", Arch::Mixed, NoRow::Failed, "s3/failures.csv"),
            ],
        };
        let cov = coverage(&m);
        assert_eq!(cov.len(), 4);
        let notes = unused_notes(&cov);
        assert_eq!(
            notes,
            [
                "mixed, ΔH2_add: n = 5 of 7; 2 missions failed (see s3/failures.csv)",
                "mixed, ΔH2: n = 4 of 7; 2 missions failed (see s3/failures.csv); \
                 1 value absent: no `dh2` value (m4)",
                "mixed, f_x: n = 1 of 7; 2 missions failed (see s3/failures.csv); \
                 4 values not finite (m0, m1, m2, …)",
                "mixed, H2 saving at NOx₀: n = 5 of 7; 2 missions failed (see s3/failures.csv)",
            ]
        );
        assert!(unused_notes(&coverage(&Merged::default())).is_empty());
    }
}
