//! Result tables: the per-mission KPI table (paper Table 5 style) and
//! statistics per network/family and architecture, as Markdown, CSV or LaTeX.
//!
//! KPIs are shown in percent with one decimal. Where S▲ is unreachable,
//! ΔH2_add and ΔH2 are computed with S■ (MODEL.md §8) and marked "■"; the
//! statistics include those values and report the share of missions where
//! S▲ is reachable. Percentiles interpolate linearly between order
//! statistics: p-quantile at rank h = (n − 1)·p of the sorted values.

use crate::study::{rows_to_csv, StudyRow};
use crate::vehicle::Arch;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::str::FromStr;

/// Errors of the table module.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// Two result sets disagree on a (mission, arch) row.
    #[error("mission `{mission}`, {arch}: {first} and {second} hold different results for it; they come from different studies")]
    Conflict {
        /// Mission id.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// First source.
        first: String,
        /// Second source.
        second: String,
    },
}

/// Output format of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// GitHub-flavoured Markdown.
    Markdown,
    /// CSV with machine-readable column names.
    Csv,
    /// LaTeX `tabular` with booktabs rules.
    Tex,
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "md" | "markdown" => Ok(Format::Markdown),
            "csv" => Ok(Format::Csv),
            "tex" | "latex" => Ok(Format::Tex),
            _ => Err(format!(
                "unknown table format `{s}`; expected md, csv or tex"
            )),
        }
    }
}

/// One cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A count.
    Int(usize),
    /// A fraction shown in percent with one decimal; `true` marks "■".
    Pct(f64, bool),
}

/// One column: its headers per format, and whether only CSV shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Markdown header.
    pub md: String,
    /// LaTeX header.
    pub tex: String,
    /// CSV header.
    pub csv: String,
    /// Shown in CSV only (e.g. a flag that the other formats show as a mark).
    pub csv_only: bool,
    /// Right-aligned (numbers).
    pub numeric: bool,
}

fn col(md: &str, tex: &str, csv: &str, numeric: bool) -> Column {
    Column {
        md: md.into(),
        tex: tex.into(),
        csv: csv.into(),
        csv_only: false,
        numeric,
    }
}

/// A table with a caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Caption (a comment line in CSV).
    pub caption: String,
    /// Columns.
    pub columns: Vec<Column>,
    /// Rows of cells, one per column.
    pub rows: Vec<Vec<Cell>>,
}

/// `x` (a fraction) in percent with one decimal; "-" when not finite; no "-0.0".
pub fn pct(x: f64) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let s = format!("{:.1}", x * 100.0);
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

fn tex_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            _ => out.push(c),
        }
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Cell {
    fn render(&self, f: Format) -> String {
        match self {
            Cell::Text(s) => match f {
                Format::Tex => tex_escape(s),
                Format::Csv => csv_field(s),
                Format::Markdown => s.replace('|', "\\|"),
            },
            Cell::Int(n) => n.to_string(),
            Cell::Pct(x, mark) => {
                let v = pct(*x);
                match (f, mark) {
                    (Format::Markdown, true) => format!("{v}■"),
                    (Format::Tex, true) => format!("{v}\\(^\\blacksquare\\)"),
                    _ => v,
                }
            }
        }
    }
}

impl Table {
    /// The table as text in format `f` (ends with a newline).
    pub fn render(&self, f: Format) -> String {
        let shown: Vec<usize> = (0..self.columns.len())
            .filter(|&i| f == Format::Csv || !self.columns[i].csv_only)
            .collect();
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| shown.iter().map(|&i| r[i].render(f)).collect())
            .collect();
        let mut out = String::new();
        match f {
            Format::Csv => {
                let head: Vec<String> = shown
                    .iter()
                    .map(|&i| csv_field(&self.columns[i].csv))
                    .collect();
                let _ = writeln!(out, "{}", head.join(","));
                for r in &cells {
                    let _ = writeln!(out, "{}", r.join(","));
                }
            }
            Format::Markdown => {
                let head: Vec<String> = shown.iter().map(|&i| self.columns[i].md.clone()).collect();
                let width = |j: usize| {
                    cells
                        .iter()
                        .map(|r| r[j].chars().count())
                        .chain([head[j].chars().count(), 3])
                        .max()
                        .unwrap_or(3)
                };
                let widths: Vec<usize> = (0..shown.len()).map(width).collect();
                let pad = |s: &str, j: usize| {
                    let n = widths[j].saturating_sub(s.chars().count());
                    if self.columns[shown[j]].numeric {
                        format!("{}{s}", " ".repeat(n))
                    } else {
                        format!("{s}{}", " ".repeat(n))
                    }
                };
                let _ = writeln!(out, "{}\n", self.caption);
                let line = |r: &[String]| {
                    let c: Vec<String> = r.iter().enumerate().map(|(j, s)| pad(s, j)).collect();
                    format!("| {} |", c.join(" | "))
                };
                let _ = writeln!(out, "{}", line(&head));
                let rule: Vec<String> = (0..shown.len())
                    .map(|j| {
                        let d = "-".repeat(widths[j]);
                        if self.columns[shown[j]].numeric {
                            format!("{}:", &d[1..])
                        } else {
                            d
                        }
                    })
                    .collect();
                let _ = writeln!(out, "| {} |", rule.join(" | "));
                for r in &cells {
                    let _ = writeln!(out, "{}", line(r));
                }
            }
            Format::Tex => {
                let spec: String = shown
                    .iter()
                    .map(|&i| if self.columns[i].numeric { 'r' } else { 'l' })
                    .collect();
                let head: Vec<String> =
                    shown.iter().map(|&i| self.columns[i].tex.clone()).collect();
                let _ = writeln!(out, "% {}", self.caption);
                let _ = writeln!(out, "\\begin{{tabular}}{{{spec}}}\n\\toprule");
                let _ = writeln!(out, "{} \\\\\n\\midrule", head.join(" & "));
                for r in &cells {
                    let _ = writeln!(out, "{} \\\\", r.join(" & "));
                }
                let _ = writeln!(out, "\\bottomrule\n\\end{{tabular}}");
            }
        }
        out
    }
}

/// Merges result sets (e.g. shards): rows sorted by mission id, each
/// mission's architectures in their order of appearance. The same (mission,
/// arch) in two sets must hold byte-identical values; it then appears once.
pub fn merge_rows(sets: Vec<(String, Vec<StudyRow>)>) -> Result<Vec<StudyRow>, TableError> {
    let mut seen: BTreeMap<(String, Arch), (String, String)> = BTreeMap::new();
    let mut out: Vec<StudyRow> = Vec::new();
    for (source, rows) in sets {
        for r in rows {
            let text = rows_to_csv(std::slice::from_ref(&r));
            let key = (r.key.mission_id.clone(), r.key.arch);
            match seen.get(&key) {
                Some((first, t)) if *t == text => {
                    let _ = first;
                }
                Some((first, _)) => {
                    return Err(TableError::Conflict {
                        mission: r.key.mission_id,
                        arch: r.key.arch,
                        first: first.clone(),
                        second: source,
                    })
                }
                None => {
                    seen.insert(key, (source.clone(), text));
                    out.push(r);
                }
            }
        }
    }
    out.sort_by(|a, b| a.key.mission_id.cmp(&b.key.mission_id));
    Ok(out)
}

/// The per-mission KPI table (paper Table 5): mission, arch, ΔH2_add, ΔH2, f_x.
pub fn kpi_table(rows: &[StudyRow]) -> Table {
    let mut reach = col("S▲ reachable", "S reachable", "s_tri_reachable", false);
    reach.csv_only = true;
    Table {
        caption:
            "KPIs per mission in %; ■: S▲ (NOx = 0.1·NOx₀) is unreachable and S■ stands in for it"
                .into(),
        columns: vec![
            col("mission", "mission", "mission_id", false),
            col("arch", "arch", "arch", false),
            col(
                "ΔH2_add %",
                "$\\Delta H_{2,\\mathrm{add}}$ (\\%)",
                "dh2_add_pct",
                true,
            ),
            col("ΔH2 %", "$\\Delta H_2$ (\\%)", "dh2_pct", true),
            col("f_x %", "$f_x$ (\\%)", "f_x_pct", true),
            reach,
        ],
        rows: rows
            .iter()
            .map(|r| {
                let m = !r.kpis.s_tri_reachable;
                vec![
                    Cell::Text(r.key.mission_id.clone()),
                    Cell::Text(r.key.arch.name().into()),
                    Cell::Pct(r.kpis.dh2_add, m),
                    Cell::Pct(r.kpis.dh2, m),
                    Cell::Pct(r.kpis.f_x, false),
                    Cell::Text(r.kpis.s_tri_reachable.to_string()),
                ]
            })
            .collect(),
    }
}

/// Summary statistics of one KPI over a set of missions.
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// KPI statistics of one (family, arch) group.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupStats {
    /// Network/family ("all" for every mission when there are several families).
    pub family: String,
    /// Architecture.
    pub arch: Arch,
    /// Missions.
    pub missions: usize,
    /// Share of missions where S▲ is reachable.
    pub s_tri_share: f64,
    /// ΔH2_add.
    pub dh2_add: Summary,
    /// ΔH2.
    pub dh2: Summary,
    /// f_x.
    pub f_x: Summary,
    /// Equal-NOx H2 saving 1 − H2(S⁻⁻)/H2₀.
    pub equal_nox: Summary,
}

fn stats_of(family: &str, arch: Arch, rows: &[&StudyRow]) -> GroupStats {
    let get = |f: fn(&StudyRow) -> f64| summarize(&rows.iter().map(|r| f(r)).collect::<Vec<_>>());
    let n = rows.len();
    GroupStats {
        family: family.into(),
        arch,
        missions: n,
        s_tri_share: rows.iter().filter(|r| r.kpis.s_tri_reachable).count() as f64
            / n.max(1) as f64,
        dh2_add: get(|r| r.kpis.dh2_add),
        dh2: get(|r| r.kpis.dh2),
        f_x: get(|r| r.kpis.f_x),
        equal_nox: get(|r| r.kpis.equal_nox_h2_saving),
    }
}

/// Statistics per family and architecture (families sorted, an empty family
/// shown as "-"), then over all missions per architecture when there is more
/// than one family. Architectures in table order (parallel, series, mixed).
pub fn group_stats(rows: &[StudyRow]) -> Vec<GroupStats> {
    let mut groups: BTreeMap<(String, Arch), Vec<&StudyRow>> = BTreeMap::new();
    for r in rows {
        let fam = if r.key.family.is_empty() {
            "-".to_string()
        } else {
            r.key.family.clone()
        };
        groups.entry((fam, r.key.arch)).or_default().push(r);
    }
    let families: std::collections::BTreeSet<&String> = groups.keys().map(|(f, _)| f).collect();
    let mut out: Vec<GroupStats> = groups
        .iter()
        .map(|((f, a), v)| stats_of(f, *a, v))
        .collect();
    if families.len() > 1 {
        let mut by_arch: BTreeMap<Arch, Vec<&StudyRow>> = BTreeMap::new();
        for r in rows {
            by_arch.entry(r.key.arch).or_default().push(r);
        }
        out.extend(by_arch.iter().map(|(a, v)| stats_of("all", *a, v)));
    }
    out
}

/// The statistics table: one row per (family, arch, KPI).
pub fn stats_table(stats: &[GroupStats]) -> Table {
    let num = |md: &str, tex: &str, csv: &str| col(md, tex, csv, true);
    let columns = vec![
        col("family", "family", "family", false),
        col("arch", "arch", "arch", false),
        col("KPI", "KPI", "kpi", false),
        num("n", "$n$", "n"),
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
    ];
    let mut rows = Vec::new();
    for g in stats {
        for (name, s) in [
            ("ΔH2_add", &g.dh2_add),
            ("ΔH2", &g.dh2),
            ("f_x", &g.f_x),
            ("H2 saving at NOx₀", &g.equal_nox),
        ] {
            rows.push(vec![
                Cell::Text(g.family.clone()),
                Cell::Text(g.arch.name().into()),
                Cell::Text(name.into()),
                Cell::Int(s.n),
                Cell::Pct(s.mean, false),
                Cell::Pct(s.std, false),
                Cell::Pct(s.p5, false),
                Cell::Pct(s.p25, false),
                Cell::Pct(s.p50, false),
                Cell::Pct(s.p75, false),
                Cell::Pct(s.p95, false),
                Cell::Pct(g.s_tri_share, false),
            ]);
        }
    }
    Table {
        caption: "KPI statistics per network/family and architecture in %; ΔH2_add and ΔH2 use S■ where S▲ is unreachable".into(),
        columns,
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kpi::Kpis;
    use crate::study::{RowFeatures, RowKey};

    fn row(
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
    fn kpi_table_marks_unreachable_triangle_and_rounds() {
        let rows = vec![
            row("hw", "", Arch::Mixed, 0.185, -0.17, 0.716, false),
            row("urban", "", Arch::Mixed, 0.02249, 0.612, 0.99, true),
        ];
        let md = kpi_table(&rows).render(Format::Markdown);
        assert!(
            md.contains("| hw      | mixed |     18.5■ | -17.0■ |  71.6 |"),
            "{md}"
        );
        assert!(md.contains("2.2 |"), "{md}");
        let csv = kpi_table(&rows).render(Format::Csv);
        assert_eq!(
            csv,
            "mission_id,arch,dh2_add_pct,dh2_pct,f_x_pct,s_tri_reachable\n\
             hw,mixed,18.5,-17.0,71.6,false\nurban,mixed,2.2,61.2,99.0,true\n"
        );
        let tex = kpi_table(&rows).render(Format::Tex);
        assert!(
            tex.contains(
                "hw & mixed & 18.5\\(^\\blacksquare\\) & -17.0\\(^\\blacksquare\\) & 71.6 \\\\"
            ),
            "{tex}"
        );
        assert!(tex.contains("\\begin{tabular}{llrrr}"), "{tex}");
    }

    #[test]
    fn group_stats_per_family_and_overall() {
        let rows = vec![
            row("a", "n1", Arch::Mixed, 0.1, 0.2, 0.9, true),
            row("b", "n1", Arch::Mixed, 0.3, 0.4, 0.8, false),
            row("c", "n2", Arch::Mixed, 0.5, 0.6, 0.7, true),
        ];
        let g = group_stats(&rows);
        assert_eq!(g.len(), 3);
        assert_eq!((g[0].family.as_str(), g[0].missions), ("n1", 2));
        assert!((g[0].dh2_add.mean - 0.2).abs() < 1e-12);
        assert!((g[0].s_tri_share - 0.5).abs() < 1e-12);
        assert_eq!(g[2].family, "all");
        assert!((g[2].f_x.p50 - 0.8).abs() < 1e-12);
        assert!((g[2].s_tri_share - 2.0 / 3.0).abs() < 1e-12);
        let csv = stats_table(&g).render(Format::Csv);
        assert!(
            csv.contains("n1,mixed,ΔH2_add,2,20.0,14.1,11.0,15.0,20.0,25.0,29.0,50.0"),
            "{csv}"
        );
    }

    #[test]
    fn merge_dedupes_equal_rows_and_rejects_conflicts() {
        let a = row("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true);
        let b = row("b", "", Arch::Mixed, 0.1, 0.2, 0.9, true);
        let merged = merge_rows(vec![
            ("s2".into(), vec![b.clone()]),
            ("s1".into(), vec![a.clone(), b.clone()]),
        ])
        .unwrap();
        assert_eq!(merged, vec![a.clone(), b]);
        let mut a2 = a.clone();
        a2.kpis.dh2 = 0.25;
        let err = merge_rows(vec![("x".into(), vec![a]), ("y".into(), vec![a2])]).unwrap_err();
        assert!(
            err.to_string().contains("mission `a`, mixed: x and y"),
            "{err}"
        );
    }

    #[test]
    fn row_header_constant_matches_the_serialised_header() {
        let text = rows_to_csv(&[row("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true)]);
        let header = crate::study::row_header();
        assert_eq!(text.lines().next(), Some(header.as_str()));
        let back = crate::study::rows_from_csv("t", &text).unwrap();
        assert_eq!(back[0], row("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true));
    }

    #[test]
    fn tex_escapes_specials_and_pct_avoids_negative_zero() {
        assert_eq!(tex_escape("a_b&c%"), "a\\_b\\&c\\%");
        assert_eq!(pct(-0.0001), "0.0");
        assert_eq!(pct(f64::NAN), "-");
    }
}
