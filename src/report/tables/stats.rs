//! Statistics of the KPIs per (family, arch) group, the counts of the rows
//! each KPI could not use, and the statistics table.
//!
//! Over the n finite values x of a group: mean = Σx/n, sample standard
//! deviation √(Σ(x − mean)²/(n − 1)), and percentiles linear between order
//! statistics. A group's rows expected are its rows plus its failed and
//! not-yet-run missions; n of a KPI is the rows with a finite value.

use super::merge::Merged;
use super::render::{Cell, Column, Table};
use crate::study::{KpiColumn, MissingRow, NoRow, TableRow};
use crate::vehicle::Arch;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// Summary statistics of one KPI over a set of missions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Number of finite values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1); NaN for n < 2.
    pub std: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 25th percentile.
    pub p25: f64,
    /// Median.
    pub p50: f64,
    /// 75th percentile.
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Summary {
    /// The cells of the spread, in percent: std, p5, p25, p50, p75, p95.
    pub fn spread_cells(&self) -> [Cell; 6] {
        [self.std, self.p5, self.p25, self.p50, self.p75, self.p95].map(|x| Cell::Pct(x, false))
    }
}

/// The p-quantile (p in [0, 1]) of sorted values, linear between order
/// statistics at rank (n − 1)·p; NaN for no values.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
            let i = (h.floor() as usize).min(n - 2);
            sorted[i] + (h - i as f64) * (sorted[i + 1] - sorted[i])
        }
    }
}

/// Statistics of the finite values.
pub fn summarize(values: &[f64]) -> Summary {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let mean = if n == 0 {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / n as f64
    };
    let std = if n < 2 {
        f64::NAN
    } else {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    };
    Summary {
        n,
        mean,
        std,
        p5: percentile(&v, 0.05),
        p25: percentile(&v, 0.25),
        p50: percentile(&v, 0.50),
        p75: percentile(&v, 0.75),
        p95: percentile(&v, 0.95),
    }
}

/// The rows of a group for one KPI: used, or why not.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Rows with a finite value: the n of the statistics.
    pub used: usize,
    /// Rows whose value is NaN or infinite.
    pub non_finite: usize,
    /// Rows whose file does not hold the value (no column, or an empty cell).
    pub absent: usize,
    /// Missions that failed (listed in failures.csv), so without a row.
    pub failed: usize,
    /// Missions of an unfinished shard without a result yet.
    pub not_run: usize,
}

impl Counts {
    /// Rows expected: every row and every mission without one.
    pub fn expected(&self) -> usize {
        self.used + self.unused()
    }
    /// Rows not used.
    pub fn unused(&self) -> usize {
        self.non_finite + self.absent + self.failed + self.not_run
    }
}

/// The counts of `kpi` over `rows` and the pairs `missing` of a group.
pub fn counts(rows: &[&TableRow], missing: &[&MissingRow], kpi: KpiColumn) -> Counts {
    let mut c = Counts::default();
    for r in rows {
        if r.absent.has(kpi) {
            c.absent += 1;
        } else if kpi.of(&r.row.kpis).is_finite() {
            c.used += 1;
        } else {
            c.non_finite += 1;
        }
    }
    c.failed = missing.iter().filter(|m| m.why == NoRow::Failed).count();
    c.not_run = missing.iter().filter(|m| m.why == NoRow::NotRun).count();
    c
}

/// Statistics and counts of one KPI in a group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KpiStats {
    /// The KPI.
    pub kpi: KpiColumn,
    /// Statistics of its finite values.
    pub summary: Summary,
    /// Its rows, used or not.
    pub counts: Counts,
}

/// KPI statistics of one (family, arch) group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupStats {
    /// Network/family ("all" for every mission when there are several families).
    pub family: String,
    /// Architecture.
    pub arch: Arch,
    /// Rows of the group.
    pub missions: usize,
    /// Share of the rows where S▲ is reachable (NaN without rows).
    pub s_tri_share: f64,
    /// One entry per KPI, in [`KpiColumn::ALL`] order.
    pub kpis: Vec<KpiStats>,
}

impl GroupStats {
    /// The statistics of `k`.
    pub fn kpi(&self, k: KpiColumn) -> &KpiStats {
        &self.kpis[KpiColumn::ALL.iter().position(|&x| x == k).unwrap_or(0)]
    }
}

fn stats_of(family: &str, arch: Arch, rows: &[&TableRow], missing: &[&MissingRow]) -> GroupStats {
    let n = rows.len();
    let reachable = rows.iter().filter(|r| r.row.kpis.s_tri_reachable).count();
    GroupStats {
        family: family.into(),
        arch,
        missions: n,
        s_tri_share: if n == 0 {
            f64::NAN
        } else {
            reachable as f64 / n as f64
        },
        kpis: KpiColumn::ALL
            .iter()
            .map(|&kpi| {
                let values: Vec<f64> = rows.iter().map(|r| kpi.of(&r.row.kpis)).collect();
                KpiStats {
                    kpi,
                    summary: summarize(&values),
                    counts: counts(rows, missing, kpi),
                }
            })
            .collect(),
    }
}

/// A family as the tables show it: "-" for none.
fn shown(family: &str) -> String {
    if family.is_empty() {
        "-".to_string()
    } else {
        family.to_string()
    }
}

type Groups<'a> = BTreeMap<(String, Arch), (Vec<&'a TableRow>, Vec<&'a MissingRow>)>;

/// Statistics per family and architecture (families sorted, an empty family
/// shown as "-"), then over all missions per architecture when there is more
/// than one family. Architectures in table order (parallel, series, mixed).
/// A failed mission counts in the family its manifest records.
pub fn group_stats(m: &Merged) -> Vec<GroupStats> {
    let mut groups: Groups = BTreeMap::new();
    for r in &m.rows {
        let key = (shown(&r.row.key.family), r.row.key.arch);
        groups.entry(key).or_default().0.push(r);
    }
    for x in &m.missing {
        groups
            .entry((shown(&x.family), x.arch))
            .or_default()
            .1
            .push(x);
    }
    let families: BTreeSet<&String> = groups.keys().map(|(f, _)| f).collect();
    let mut out: Vec<GroupStats> = groups
        .iter()
        .map(|((f, a), (rows, missing))| stats_of(f, *a, rows, missing))
        .collect();
    if families.len() > 1 {
        let mut by_arch: Groups = BTreeMap::new();
        for ((_, a), (rows, missing)) in &groups {
            let e = by_arch.entry(("all".into(), *a)).or_default();
            e.0.extend(rows);
            e.1.extend(missing);
        }
        out.extend(
            by_arch
                .iter()
                .map(|((f, a), (rows, missing))| stats_of(f, *a, rows, missing)),
        );
    }
    out
}

/// The statistics table: one row per (family, arch, KPI); `n` of `of` rows
/// used, and in CSV also why the others are not.
pub fn stats_table(stats: &[GroupStats]) -> Table {
    let num = |md: &str, tex: &str, csv: &str| Column::with_tex(md, tex, csv, true);
    let csv_only = |csv: &str| num(csv, csv, csv).csv_only();
    let columns = vec![
        Column::with_tex("family", "family", "family", false),
        Column::with_tex("arch", "arch", "arch", false),
        Column::with_tex("KPI", "KPI", "kpi", false),
        num("n", "$n$", "n"),
        num("of", "of", "n_expected"),
        num("mean %", "mean (\\%)", "mean_pct"),
        num("std %", "std (\\%)", "std_pct"),
        num("p5 %", "p5 (\\%)", "p5_pct"),
        num("p25 %", "p25 (\\%)", "p25_pct"),
        num("median %", "median (\\%)", "median_pct"),
        num("p75 %", "p75 (\\%)", "p75_pct"),
        num("p95 %", "p95 (\\%)", "p95_pct"),
        num(
            "S▲ reachable %",
            "S$_\\blacktriangle$ reachable (\\%)",
            "s_tri_reachable_pct",
        ),
        csv_only("failed"),
        csv_only("not_run"),
        csv_only("non_finite"),
        csv_only("absent"),
    ];
    let mut rows = Vec::new();
    for g in stats {
        for k in &g.kpis {
            let (s, c) = (&k.summary, &k.counts);
            let mut row = vec![
                Cell::Text(g.family.clone()),
                Cell::Text(g.arch.name().into()),
                Cell::Text(k.kpi.label().into()),
                Cell::Int(s.n),
                Cell::Int(c.expected()),
                Cell::Pct(s.mean, false),
            ];
            row.extend(s.spread_cells());
            row.extend([
                Cell::Pct(g.s_tri_share, false),
                Cell::Int(c.failed),
                Cell::Int(c.not_run),
                Cell::Int(c.non_finite),
                Cell::Int(c.absent),
            ]);
            rows.push(row);
        }
    }
    Table {
        caption: "KPI statistics per network/family and architecture in %; n of the rows expected (of) have a value; ΔH2_add and ΔH2 use S■ where S▲ is unreachable".into(),
        columns,
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::super::render::Format;
    use super::super::testutil::{missing, trow};
    use super::*;

    #[test]
    fn percentile_interpolates_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert!((percentile(&v, 0.5) - 3.0).abs() < 1e-12);
        assert!((percentile(&v, 0.25) - 2.0).abs() < 1e-12);
        // rank 4·0.95 = 3.8: 4 + 0.8·6
        assert!((percentile(&v, 0.95) - 8.8).abs() < 1e-12);
        assert!((percentile(&v, 0.05) - 1.2).abs() < 1e-12);
        assert!(percentile(&[], 0.5).is_nan());
    }

    #[test]
    fn summarize_known_values_and_skips_nan() {
        let s = summarize(&[0.1, 0.2, 0.3, 0.4, f64::NAN]);
        assert_eq!(s.n, 4);
        assert!((s.mean - 0.25).abs() < 1e-12);
        // sample variance of 0.1..0.4: 0.05/3
        assert!((s.std - (0.05f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((s.p50 - 0.25).abs() < 1e-12);
        assert!((s.p25 - 0.175).abs() < 1e-12);
        assert!(summarize(&[0.5]).std.is_nan());
    }

    #[test]
    fn group_stats_per_family_and_overall() {
        let rows = vec![
            trow("a", "n1", Arch::Mixed, 0.1, 0.2, 0.9, true),
            trow("b", "n1", Arch::Mixed, 0.3, 0.4, 0.8, false),
            trow("c", "n2", Arch::Mixed, 0.5, 0.6, 0.7, true),
        ];
        let g = group_stats(&Merged {
            rows,
            missing: vec![],
        });
        assert_eq!(g.len(), 3);
        assert_eq!((g[0].family.as_str(), g[0].missions), ("n1", 2));
        assert!((g[0].kpi(KpiColumn::Dh2Add).summary.mean - 0.2).abs() < 1e-12);
        assert!((g[0].s_tri_share - 0.5).abs() < 1e-12);
        assert_eq!(g[2].family, "all");
        assert!((g[2].kpi(KpiColumn::FX).summary.p50 - 0.8).abs() < 1e-12);
        assert!((g[2].s_tri_share - 2.0 / 3.0).abs() < 1e-12);
        let csv = stats_table(&g).render(Format::Csv);
        assert!(
            csv.contains("n1,mixed,ΔH2_add,2,2,20.0,14.1,11.0,15.0,20.0,25.0,29.0,50.0,0,0,0,0"),
            "{csv}"
        );
    }

    #[test]
    fn unusable_rows_are_counted_per_kpi_and_family() {
        let mut nan = trow("b", "n1", Arch::Mixed, f64::NAN, 0.4, 0.8, true);
        nan.absent.set(KpiColumn::FX);
        nan.row.kpis.f_x = f64::NAN;
        let m = Merged {
            rows: vec![trow("a", "n1", Arch::Mixed, 0.1, 0.2, 0.9, true), nan],
            missing: vec![
                missing("c", "n1", Arch::Mixed, NoRow::Failed, "f.csv"),
                missing("d", "n2", Arch::Mixed, NoRow::NotRun, "s2"),
            ],
        };
        let g = group_stats(&m);
        let n1 = &g[0];
        let c = |k| n1.kpi(k).counts;
        assert_eq!(
            c(KpiColumn::Dh2Add),
            Counts {
                used: 1,
                non_finite: 1,
                absent: 0,
                failed: 1,
                not_run: 0
            }
        );
        assert_eq!((c(KpiColumn::FX).used, c(KpiColumn::FX).absent), (1, 1));
        assert_eq!(
            (c(KpiColumn::Dh2).used, c(KpiColumn::Dh2).expected()),
            (2, 3)
        );
        // n2 holds only a mission that did not run: no values, one expected.
        assert_eq!((g[1].family.as_str(), g[1].missions), ("n2", 0));
        assert_eq!(g[1].kpi(KpiColumn::Dh2).counts.expected(), 1);
        assert!(g[1].s_tri_share.is_nan());
        let all = &g[2];
        assert_eq!(all.kpi(KpiColumn::Dh2).counts.expected(), 4);
        let csv = stats_table(&g).render(Format::Csv);
        assert!(csv.contains("\nn1,mixed,f_x,1,3,90.0,,90.0,"), "{csv}");
        assert!(csv.contains(",1,0,0,1\n"), "{csv}");
        assert!(
            csv.contains("\nn2,mixed,ΔH2,0,1,,,,,,,,,0,1,0,0\n"),
            "{csv}"
        );
    }
}
