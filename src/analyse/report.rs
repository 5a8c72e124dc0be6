//! The files of an analysis in `--out`:
//!
//! ```text
//! analysis.md       the report: studies, KPI statistics, which features matter, figures
//! kpi_stats.csv     one row per (scope, arch, KPI); KPIs as fractions
//! regression.csv    one row per (scope, arch, KPI, feature), by rank
//! features.csv      the design: every row's features and KPIs
//! analysis.json     all of it, with schema_version
//! figures/*.svg|png
//! ```

use super::bootstrap::Z_95;
use super::charts::draw_all;
use super::features::Feature;
use super::stats::{groups, kpi_stats, regressions, KpiStats, Regression};
use super::studies::Study;
use super::{AnalyseConfig, AnalyseError};
use crate::csv_text::to_csv;
use crate::fsutil::write_atomic;
use crate::report::tables::{pct, Cell, Column, Format, Table};
use crate::study::KpiColumn;
use crate::vehicle::Arch;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The version of the layout of `analysis.json` (and of the CSV columns).
pub const SCHEMA_VERSION: u32 = 1;

/// How the analysis was run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettingsOut {
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Seed.
    pub seed: u64,
    /// Coverage of the intervals.
    pub confidence: f64,
    /// Half-width of the mean's interval for the needed missions, fraction.
    pub half_width: f64,
}

/// One study of the analysis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyOut {
    /// Label.
    pub label: String,
    /// Folder.
    pub path: String,
    /// Rows.
    pub rows: usize,
    /// Architectures.
    pub archs: Vec<Arch>,
}

/// One feature's definition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FeatureOut {
    /// Machine name.
    pub key: &'static str,
    /// Name with unit.
    pub label: &'static str,
    /// Where it comes from.
    pub source: &'static str,
}

/// Whether the studies were run with one model: the same settings,
/// vehicle parameters and architectures (the manifest identity).
fn one_model(studies: &[Study]) -> bool {
    studies
        .windows(2)
        .all(|w| w[0].manifest.identity() == w[1].manifest.identity())
}

/// Everything the analysis found (`analysis.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Settings.
    pub settings: SettingsOut,
    /// Studies.
    pub studies: Vec<StudyOut>,
    /// Whether every study was run with the same settings, vehicle
    /// parameters and architectures.
    pub same_model: bool,
    /// Features.
    pub features: Vec<FeatureOut>,
    /// KPI statistics.
    pub kpi_stats: Vec<KpiStats>,
    /// Regressions.
    pub regressions: Vec<Regression>,
    /// Figure files, relative to the output folder.
    pub figures: Vec<String>,
}

/// Computes the statistics of `studies`, draws the figures and writes the
/// files into `cfg.out`.
pub fn write(cfg: &AnalyseConfig, studies: &[Study]) -> Result<Analysis, AnalyseError> {
    let out = &cfg.out;
    std::fs::create_dir_all(out).map_err(|cause| AnalyseError::Io {
        path: out.display().to_string(),
        cause,
    })?;
    let g = groups(studies);
    let stats = kpi_stats(&g, &cfg.bootstrap, cfg.half_width);
    let regs = regressions(&g, &cfg.bootstrap);
    let figures = draw_all(out, studies, &stats, &regs, cfg.fronts)?;
    let b = &cfg.bootstrap;
    let analysis = Analysis {
        schema_version: SCHEMA_VERSION,
        settings: SettingsOut {
            resamples: b.resamples,
            seed: b.seed,
            confidence: b.confidence,
            half_width: cfg.half_width,
        },
        studies: studies
            .iter()
            .map(|s| StudyOut {
                label: s.label.clone(),
                path: s.dir.display().to_string(),
                rows: s.rows.len(),
                archs: s.archs.clone(),
            })
            .collect(),
        same_model: one_model(studies),
        features: Feature::ALL
            .iter()
            .map(|f| FeatureOut {
                key: f.key(),
                label: f.label(),
                source: f.source(),
            })
            .collect(),
        kpi_stats: stats,
        regressions: regs,
        figures,
    };
    let json = serde_json::to_string_pretty(&analysis).expect("the analysis serialises");
    let files: [(&str, String); 5] = [
        ("analysis.md", markdown(&analysis)),
        ("kpi_stats.csv", stats_csv(&analysis)),
        ("regression.csv", regression_csv(&analysis.regressions)),
        ("features.csv", features_csv(studies)),
        ("analysis.json", format!("{json}\n")),
    ];
    for (name, text) in files {
        put(out, name, &text)?;
    }
    Ok(analysis)
}

fn put(out: &Path, name: &str, text: &str) -> Result<(), AnalyseError> {
    write_atomic(&out.join(name), text.as_bytes()).map_err(|e| AnalyseError::Io {
        path: e.path,
        cause: e.cause,
    })
}

/// `x` with two decimals, "-" when not finite.
fn fixed2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2}")
    } else {
        "-".into()
    }
}

/// The KPI statistics table (Markdown; percent).
pub fn stats_table(a: &Analysis) -> Table {
    let h = pct(a.settings.half_width);
    let columns = vec![
        Column::new("city", "scope", false),
        Column::new("arch", "arch", false),
        Column::new("KPI", "kpi", false),
        Column::new("n", "n", true),
        Column::new("mean %", "mean", true),
        Column::new("95 % CI of the mean", "ci", true),
        Column::new("std %", "std", true),
        Column::new("p5 %", "p5", true),
        Column::new("p25 %", "p25", true),
        Column::new("median %", "p50", true),
        Column::new("p75 %", "p75", true),
        Column::new("p95 %", "p95", true),
        Column::new("S▲ reachable %", "s_tri", true),
        Column::new(&format!("n for ±{h} pp"), "needed", true),
    ];
    let rows = a
        .kpi_stats
        .iter()
        .map(|k| {
            let s = &k.summary;
            let mut row = vec![
                Cell::text(&k.scope),
                Cell::text(k.arch.name()),
                Cell::text(k.kpi.label()),
                Cell::Int(s.n),
                Cell::Pct(s.mean, false),
                Cell::text(format!("[{}, {}]", pct(k.mean_ci_lo), pct(k.mean_ci_hi))),
            ];
            row.extend(s.spread_cells());
            row.extend([
                Cell::Pct(k.s_tri_reachable_share, false),
                Cell::text(k.needed_missions.map_or("-".into(), |n| n.to_string())),
            ]);
            row
        })
        .collect();
    Table {
        caption: format!(
            "KPIs per mission in %: mean with its {}-resample percentile-bootstrap 95 % interval \
             (seed {}), spread, and the missions n = ⌈({Z_95:.2}·s/h)²⌉ for an interval of \
             ±{h} percentage points",
            a.settings.resamples, a.settings.seed
        ),
        columns,
        rows,
    }
}

/// The ranked terms of one regression (Markdown).
fn terms_table(r: &Regression) -> Table {
    let columns = vec![
        Column::new("rank", "rank", true),
        Column::new("feature", "feature", false),
        Column::new("β (std.)", "beta", true),
        Column::new("95 % CI of β", "ci", true),
        Column::new("t", "t", true),
        Column::new("ΔR² if dropped", "r2_drop", true),
        Column::new("VIF", "vif", true),
        Column::new("r alone", "r", true),
        Column::new("pp per unit", "raw", true),
        Column::new("matters", "matters", false),
    ];
    let rows = r
        .terms
        .iter()
        .map(|t| {
            vec![
                Cell::Int(t.rank),
                Cell::text(t.feature.label()),
                Cell::text(fixed2(t.beta)),
                Cell::text(format!(
                    "[{}, {}]",
                    fixed2(t.beta_ci_lo),
                    fixed2(t.beta_ci_hi)
                )),
                Cell::text(format!("{:.1}", t.t)),
                Cell::text(format!("{:.3}", t.r2_drop)),
                Cell::text(format!("{:.1}", t.vif)),
                Cell::text(fixed2(t.r)),
                Cell::text(format!("{:.3}", t.raw * 100.0)),
                Cell::text(if t.matters { "yes" } else { "no" }),
            ]
        })
        .collect();
    Table {
        caption: format!(
            "{}, {}, {}: n = {}, R² = {}, adjusted R² = {}",
            r.scope,
            r.arch,
            r.kpi.label(),
            r.n,
            r.r2.map_or("-".into(), fixed2),
            r.adj_r2.map_or("-".into(), fixed2)
        ),
        columns,
        rows,
    }
}

/// One line per regression: R² and the features whose interval excludes 0.
pub fn headline(r: &Regression) -> String {
    let head = format!("{}, {}, {}", r.scope, r.arch, r.kpi.label());
    match (&r.not_fitted, r.r2) {
        (Some(why), _) => format!("{head}: not fitted ({why})"),
        (None, Some(r2)) => {
            let top: Vec<String> = r
                .terms
                .iter()
                .filter(|t| t.matters)
                .take(3)
                .map(|t| {
                    let (b, t_) = (fixed2(t.beta), t.t);
                    format!("{} (β = {b}, t = {t_:.1})", t.feature.key())
                })
                .collect();
            let top = if top.is_empty() {
                "no feature's β excludes 0".into()
            } else {
                top.join(", ")
            };
            format!("{head}: R² = {}; {top}", fixed2(r2))
        }
        (None, None) => format!("{head}: not fitted"),
    }
}

/// The text the command prints: the KPI table and the regression headlines.
pub fn summary_text(a: &Analysis) -> String {
    let mut s = stats_table(a).render(Format::Markdown);
    s.push_str(
        "\nWhich features matter (bootstrap 95 % interval of the standardised β excludes 0; \
         by |t|, the R² each explains alone among the features):\n",
    );
    for r in &a.regressions {
        let _ = writeln!(s, "- {}", headline(r));
    }
    s
}

fn markdown(a: &Analysis) -> String {
    let mut s = String::from("# Analysis of studies\n\n");
    let st = &a.settings;
    let _ = writeln!(
        s,
        "Percentile bootstrap with {} resamples (seed {}), {} % intervals; needed missions for \
         a half-width of {} percentage points. Written by `h2hev analyse` (schema version {}).\n",
        st.resamples,
        st.seed,
        st.confidence * 100.0,
        pct(st.half_width),
        a.schema_version
    );
    s.push_str("## Studies\n\n| label | folder | rows | architectures |\n|---|---|---:|---|\n");
    for x in &a.studies {
        let archs: Vec<&str> = x.archs.iter().map(|a| a.name()).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            x.label,
            x.path,
            x.rows,
            archs.join(", ")
        );
    }
    if !a.same_model {
        s.push_str(
            "\nThe studies were run with different settings, vehicle parameters or \
             architectures (their manifests differ): their KPIs differ by model as well as by \
             mission.\n",
        );
    }
    s.push_str("\n## KPI statistics\n\n");
    s.push_str(&stats_table(a).render(Format::Markdown));
    s.push_str(
        "\nΔH2_add and ΔH2 use S■ where S▲ is unreachable (MODEL.md §8); the interval of the \
         mean is the 2.5 % and 97.5 % quantiles of the resampled means.\n\n## Which features matter\n\n\
         Least squares of each KPI on the standardised features (β: standard deviations of the \
         KPI per standard deviation of the feature, the others held fixed); the 95 % interval \
         of β is a pairs bootstrap, and a feature matters when it excludes 0. Features are \
         ranked by |t| = |β|/SE, which orders them as the R² lost when each is dropped \
         (ΔR² = t²·(1 − R²)/(n − p − 1): what it explains that no other feature does). VIF > 10 \
         flags a feature that the others nearly determine (its β is then unstable); `r alone` \
         is its correlation with the KPI by itself, `pp per unit` the raw coefficient.\n\n",
    );
    for r in &a.regressions {
        let _ = writeln!(s, "- {}", headline(r));
    }
    s.push('\n');
    for r in a.regressions.iter().filter(|r| r.not_fitted.is_none()) {
        s.push_str(&terms_table(r).render(Format::Markdown));
        if !r.constant_features.is_empty() {
            let c: Vec<&str> = r.constant_features.iter().map(|f| f.key()).collect();
            let _ = writeln!(s, "\nLeft out (constant here): {}.", c.join(", "));
        }
        s.push('\n');
    }
    s.push_str("## Features\n\n| feature | source |\n|---|---|\n");
    for f in &a.features {
        let _ = writeln!(s, "| {} | {} |", f.label, f.source);
    }
    s.push_str("\n## Figures\n\n");
    for f in a.figures.iter().filter(|f| f.ends_with(".png")) {
        let _ = writeln!(s, "![{f}]({f})\n");
    }
    s
}

#[derive(Serialize)]
struct StatsCsv<'a> {
    scope: &'a str,
    arch: Arch,
    kpi: &'static str,
    n: usize,
    #[serde(serialize_with = "crate::numfmt::finite")]
    mean: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    mean_ci_lo: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    mean_ci_hi: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    std: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    p5: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    p25: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    p50: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    p75: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    p95: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    s_tri_reachable_share: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    half_width: f64,
    needed_missions: Option<u64>,
}

fn stats_csv(a: &Analysis) -> String {
    to_csv(a.kpi_stats.iter().map(|k| StatsCsv {
        scope: &k.scope,
        arch: k.arch,
        kpi: k.kpi.column(),
        n: k.summary.n,
        mean: k.summary.mean,
        mean_ci_lo: k.mean_ci_lo,
        mean_ci_hi: k.mean_ci_hi,
        std: k.summary.std,
        p5: k.summary.p5,
        p25: k.summary.p25,
        p50: k.summary.p50,
        p75: k.summary.p75,
        p95: k.summary.p95,
        s_tri_reachable_share: k.s_tri_reachable_share,
        half_width: a.settings.half_width,
        needed_missions: k.needed_missions,
    }))
}

#[derive(Serialize)]
struct RegressionCsv<'a> {
    scope: &'a str,
    arch: Arch,
    kpi: &'static str,
    n: usize,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    r2: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    adj_r2: Option<f64>,
    resamples_used: usize,
    rank: Option<usize>,
    feature: &'static str,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    beta: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    beta_ci_lo: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    beta_ci_hi: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    std_error: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    t: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    r2_drop: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    raw: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    vif: Option<f64>,
    #[serde(serialize_with = "crate::numfmt::finite_opt")]
    r: Option<f64>,
    matters: Option<bool>,
    note: &'a str,
}

fn regression_csv(regs: &[Regression]) -> String {
    let mut rows = Vec::new();
    for r in regs {
        let base = |note: &'static str| RegressionCsv {
            scope: &r.scope,
            arch: r.arch,
            kpi: r.kpi.column(),
            n: r.n,
            r2: r.r2,
            adj_r2: r.adj_r2,
            resamples_used: r.resamples_used,
            rank: None,
            feature: "",
            beta: None,
            beta_ci_lo: None,
            beta_ci_hi: None,
            std_error: None,
            t: None,
            r2_drop: None,
            raw: None,
            vif: None,
            r: None,
            matters: None,
            note,
        };
        if let Some(why) = &r.not_fitted {
            rows.push(RegressionCsv {
                note: why,
                ..base("")
            });
        }
        for t in &r.terms {
            rows.push(RegressionCsv {
                rank: Some(t.rank),
                feature: t.feature.key(),
                beta: Some(t.beta),
                beta_ci_lo: Some(t.beta_ci_lo),
                beta_ci_hi: Some(t.beta_ci_hi),
                std_error: Some(t.std_error),
                t: Some(t.t),
                r2_drop: Some(t.r2_drop),
                raw: Some(t.raw),
                vif: Some(t.vif),
                r: Some(t.r),
                matters: Some(t.matters),
                ..base("")
            });
        }
        for f in &r.constant_features {
            rows.push(RegressionCsv {
                feature: f.key(),
                ..base("constant in this group: left out")
            });
        }
    }
    to_csv(rows)
}

/// The leading columns of `features.csv`.
#[derive(Serialize)]
struct FeaturesKey<'a> {
    scope: &'a str,
    mission_id: &'a str,
    arch: Arch,
}

/// The trailing columns of `features.csv`.
#[derive(Serialize)]
struct KpiColumns {
    #[serde(serialize_with = "crate::numfmt::finite")]
    dh2_add: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    dh2: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    f_x: f64,
    #[serde(serialize_with = "crate::numfmt::finite")]
    equal_nox_h2_saving: f64,
}

/// One record per row: key, features, KPIs (a tuple of flat structs is
/// one CSV record).
fn features_csv(studies: &[Study]) -> String {
    to_csv(studies.iter().flat_map(|s| {
        s.rows.iter().zip(&s.features).map(|(r, f)| {
            let key = FeaturesKey {
                scope: &s.label,
                mission_id: &r.key.mission_id,
                arch: r.key.arch,
            };
            let k = KpiColumns {
                dh2_add: KpiColumn::Dh2Add.of(&r.kpis),
                dh2: KpiColumn::Dh2.of(&r.kpis),
                f_x: KpiColumn::FX.of(&r.kpis),
                equal_nox_h2_saving: KpiColumn::EqualNoxSaving.of(&r.kpis),
            };
            (key, f, k)
        })
    }))
}
