//! The report: `README.md`, CSV tables, front files, plots and the manifest.

use super::*;
use crate::evaluate::Settings;
use crate::report::figure::write_figure;
use crate::report::plots::FrontSeries;
use crate::report::tables::{pct, Format};
use crate::report::tradeoff::Tradeoff;
use crate::study::{front_file_name, write_atomic};
use crate::vehicle::Arch;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Version of the layout of the paper's `manifest.json`.
pub const PAPER_MANIFEST_SCHEMA_VERSION: u32 = 1;

/// `manifest.json` of the paper study.
#[derive(Serialize)]
pub struct PaperManifest<'a> {
    /// Version of this file's layout ([`PAPER_MANIFEST_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Crate name and version.
    pub h2hev_version: String,
    /// The modelling convention of the main tables.
    pub convention: crate::vehicle::Convention,
    /// Numerical settings.
    pub settings: &'a Settings,
    /// Vehicle parameters.
    pub params: serde_json::Value,
    /// The urban selection rule.
    pub urban_rule: &'static str,
    /// The command that generates the urban candidates.
    pub urban_command: &'static str,
    /// Cycles with features, base values and timing.
    pub cycles: &'a [CycleRun],
    /// Per cycle and hybrid: front points, DP transitions and wall time.
    pub fronts: Vec<FrontTiming>,
    /// Mission sets and their KPIs.
    pub sets: &'a [SetRun],
    /// Total wall time, s.
    pub wall_s: f64,
    /// Files written, relative to the output folder.
    pub files: Vec<String>,
}

/// Cost of one front.
#[derive(Serialize)]
pub struct FrontTiming {
    /// Cycle key.
    pub cycle: &'static str,
    /// Architecture.
    pub arch: Arch,
    /// Solved points.
    pub points: usize,
    /// Candidates after pruning, summed over stages.
    pub candidates: usize,
    /// DP transitions.
    pub transitions: u64,
    /// Wall time (candidates, front, KPIs), s.
    pub wall_s: f64,
}

fn mkdir(p: &Path) -> Result<(), PaperError> {
    std::fs::create_dir_all(p).map_err(|cause| PaperError::Io {
        path: p.display().to_string(),
        cause,
    })
}

/// Writes the report into `out`: `README.md`, `table5.csv`,
/// `equal_nox_wltc.csv`, `cycles.csv` (and `conventions.csv`,
/// `distributions.csv`, `before_after.csv` where computed),
/// `fronts/<cycle>_<arch>.csv`, `plots/<cycle>_tradeoff.svg` and `.png`, and
/// `manifest.json`. Returns the files written (relative to `out`).
pub fn write_report(
    study: &PaperStudy,
    out: &Path,
    command: &str,
) -> Result<Vec<PathBuf>, PaperError> {
    let res = &study.main;
    mkdir(&out.join("fronts"))?;
    mkdir(&out.join("plots"))?;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut put = |rel: PathBuf, bytes: &[u8]| -> Result<(), PaperError> {
        write_atomic(&out.join(&rel), bytes)?;
        files.push(rel);
        Ok(())
    };
    let t = ReportTables {
        table5: table5(res),
        equal_nox: equal_nox_table(res),
        cycles: cycles_table(res),
        conventions: study.fair.as_ref().map(|f| convention_table(res, f)),
        distributions: (!study.sets.is_empty()).then(|| distribution_table(&study.sets)),
        before_after: study.before.as_ref().map(|b| before_after_table(res, b)),
    };
    let named = [
        ("table5.csv", Some(&t.table5)),
        ("equal_nox_wltc.csv", Some(&t.equal_nox)),
        ("cycles.csv", Some(&t.cycles)),
        ("conventions.csv", t.conventions.as_ref()),
        ("distributions.csv", t.distributions.as_ref()),
        ("before_after.csv", t.before_after.as_ref()),
    ];
    for (name, table) in named {
        if let Some(table) = table {
            put(PathBuf::from(name), table.render(Format::Csv).as_bytes())?;
        }
    }
    for run in &res.runs {
        for r in &run.archs {
            let rel = PathBuf::from("fronts").join(front_file_name(run.which.key(), r.arch));
            put(
                rel,
                r.front.to_csv(run.base.h2_g, run.base.nox_g).as_bytes(),
            )?;
        }
    }
    let mut plots = Vec::new();
    for run in &res.runs {
        let stem = PathBuf::from("plots").join(format!("{}_tradeoff", run.which.key()));
        let series: Vec<FrontSeries> = [Arch::Parallel, Arch::Series, Arch::Mixed]
            .iter()
            .filter_map(|&a| run.arch(a))
            .map(|r| FrontSeries::from_front(r.arch, &r.front, run.base.h2_g, run.base.nox_g))
            .collect();
        let title = format!("H2–NOx trade-off, {} ({})", run.which.label(), run.name);
        write_figure(&out.join(&stem), &Tradeoff::new(title, series)?)?;
        plots.extend(["svg", "png"].map(|e| stem.with_extension(e)));
    }
    let readme = render_readme(study, command, &t);
    put(PathBuf::from("README.md"), readme.as_bytes())?;
    files.extend(plots);
    let manifest = PaperManifest {
        schema_version: PAPER_MANIFEST_SCHEMA_VERSION,
        h2hev_version: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        convention: res.convention,
        settings: &res.settings,
        params: serde_json::to_value(res.params.spec()).unwrap_or(serde_json::Value::Null),
        urban_rule: URBAN_RULE,
        urban_command: URBAN_COMMAND,
        cycles: &res.runs,
        fronts: res
            .runs
            .iter()
            .flat_map(|run| {
                run.archs.iter().map(|r| FrontTiming {
                    cycle: run.which.key(),
                    arch: r.arch,
                    points: r.front.points.len(),
                    candidates: r.candidates,
                    transitions: r.transitions,
                    wall_s: r.wall_s,
                })
            })
            .collect(),
        sets: &study.sets,
        wall_s: study.wall_s,
        files: files
            .iter()
            .chain([&PathBuf::from("manifest.json")])
            .map(|p| p.display().to_string())
            .collect(),
    };
    let json = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    write_atomic(&out.join("manifest.json"), json.as_bytes())?;
    files.push(PathBuf::from("manifest.json"));
    Ok(files)
}

/// One-line summary of a run (for progress output).
pub fn run_summary(run: &CycleRun) -> String {
    let mut s = format!(
        "{}: H2₀ {:.1} g, NOx₀ {:.3} g;",
        run.which.label(),
        run.base.h2_g,
        run.base.nox_g
    );
    for r in &run.archs {
        let k = &r.kpis;
        let _ = write!(
            s,
            " {} ΔH2_add {}% ΔH2 {}% f_x {}% S⁻⁻ saving {}%;",
            r.arch,
            pct(k.dh2_add),
            pct(k.dh2),
            pct(k.f_x),
            pct(k.equal_nox_h2_saving)
        );
    }
    let _ = write!(s, " {:.1} s", run.wall_s);
    s
}
