//! `h2hev table`.

use crate::cli::{TableArgs, TableFormat, TableKind};
use anyhow::{Context, Result};
use h2hev::report::tables::{group_stats, kpi_table, merge_rows, stats_table, Format};
use h2hev::study::{read_rows, rows_to_csv, Manifest, StudyDir, StudyRow};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The manifest of a study folder, if it has one (a `missions.csv` given
/// directly has none).
fn manifest_of(dir: &Path) -> Result<Option<Manifest>> {
    let m = StudyDir(dir.to_path_buf()).manifest();
    if !dir.is_dir() || !m.exists() {
        return Ok(None);
    }
    Ok(Some(Manifest::read(&m)?))
}

/// Reads and merges the rows of study folders (shards); studies with
/// different settings, parameters or architectures are not merged.
pub fn merged_rows(dirs: &[PathBuf]) -> Result<Vec<StudyRow>> {
    let mut first: Option<(PathBuf, Manifest)> = None;
    let mut sets = Vec::new();
    for d in dirs {
        if let Some(m) = manifest_of(d)? {
            match &first {
                Some((f, v)) if v.identity() != m.identity() => anyhow::bail!(
                    "{} and {} were run with different settings, vehicle parameters or architectures; they cannot be merged",
                    f.display(),
                    d.display()
                ),
                Some(_) => {}
                None => first = Some((d.clone(), m)),
            }
        }
        let p = StudyDir::missions_of(d);
        let rows = read_rows(&p).with_context(|| {
            format!(
                "reading the results of {} (is it a study folder?)",
                d.display()
            )
        })?;
        sets.push((p.display().to_string(), rows));
    }
    Ok(merge_rows(sets)?)
}

pub fn run(a: TableArgs) -> Result<ExitCode> {
    let rows = merged_rows(&a.dirs)?;
    if let Some(p) = &a.merged {
        std::fs::write(p, rows_to_csv(&rows))
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let format = match a.format {
        TableFormat::Md => Format::Markdown,
        TableFormat::Csv => Format::Csv,
        TableFormat::Tex => Format::Tex,
    };
    let mut missions: Vec<&str> = rows.iter().map(|r| r.key.mission_id.as_str()).collect();
    missions.dedup();
    let show_kpis = a.table != TableKind::Stats;
    let show_stats =
        a.table == TableKind::Stats || (a.table == TableKind::Both && missions.len() > 1);
    if show_kpis {
        print!("{}", kpi_table(&rows).render(format));
    }
    if show_kpis && show_stats {
        println!();
    }
    if show_stats {
        print!("{}", stats_table(&group_stats(&rows)).render(format));
    }
    Ok(ExitCode::SUCCESS)
}
