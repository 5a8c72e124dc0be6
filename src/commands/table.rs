//! `h2hev table`.

use super::print_json;
use crate::cli::{TableArgs, TableFormat, TableKind};
use anyhow::{Context, Result};
use h2hev::report::tables::{
    coverage, group_stats, json_report, kpi_table, merge_results, stats_table, unused_notes,
    Format, Merged,
};
use h2hev::study::{load_results, table_rows_to_csv, Completeness, StudyRow};
use std::path::PathBuf;
use std::process::ExitCode;

/// Reads, checks and merges study folders (shards); also returns what is
/// missing (only with [`Completeness::Partial`]), in words.
fn merged(dirs: &[PathBuf], completeness: Completeness) -> Result<(Merged, Vec<String>)> {
    let loaded = load_results(dirs, completeness)?;
    let gaps = loaded.gaps.iter().map(ToString::to_string).collect();
    Ok((merge_results(loaded.sets)?, gaps))
}

/// The merged rows of whole, finished studies.
pub fn merged_rows(dirs: &[PathBuf]) -> Result<Vec<StudyRow>> {
    let (m, _) = merged(dirs, Completeness::Whole)?;
    Ok(m.rows.into_iter().map(|r| r.row).collect())
}

/// The notes under a table: a title line, then one line per note.
fn print_notes(notes: &[String], format: Format) {
    if notes.is_empty() {
        return;
    }
    let title = "Rows not used (n = rows used of rows expected, over all missions):";
    match format {
        Format::Markdown => {
            println!("\n{title}\n");
            notes.iter().for_each(|n| println!("- {n}"));
        }
        Format::Tex => {
            println!("% {title}");
            notes.iter().for_each(|n| println!("% {n}"));
        }
        Format::Csv => notes.iter().for_each(|n| eprintln!("table: note: {n}")),
    }
}

pub fn run(a: TableArgs) -> Result<ExitCode> {
    let completeness = match a.allow_partial {
        true => Completeness::Partial,
        false => Completeness::Whole,
    };
    let (m, gaps) = merged(&a.dirs, completeness)?;
    for g in &gaps {
        eprintln!("table: warning: the results are partial: {g}");
    }
    if let Some(p) = &a.merged {
        std::fs::write(p, table_rows_to_csv(&m.rows))
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let mut missions: Vec<&str> = m
        .rows
        .iter()
        .map(|r| r.row.key.mission_id.as_str())
        .collect();
    missions.dedup();
    let show_kpis = a.table != TableKind::Stats;
    let show_stats =
        a.table == TableKind::Stats || (a.table == TableKind::Both && missions.len() > 1);
    let stats = show_stats.then(|| group_stats(&m));
    let cov = coverage(&m);
    let format = match a.format {
        TableFormat::Md => Format::Markdown,
        TableFormat::Csv => Format::Csv,
        TableFormat::Tex => Format::Tex,
        TableFormat::Json => {
            print_json(&json_report(&m, show_kpis, stats.as_deref(), &cov, &gaps))?;
            return Ok(ExitCode::SUCCESS);
        }
    };
    if show_kpis {
        print!("{}", kpi_table(&m.rows).render(format));
    }
    if let Some(s) = &stats {
        if show_kpis {
            println!();
        }
        print!("{}", stats_table(s).render(format));
    }
    let mut notes = unused_notes(&cov);
    if format != Format::Csv {
        // In CSV the gaps are the warnings above.
        notes.extend(gaps.iter().map(|g| format!("not in the table: {g}")));
    }
    print_notes(&notes, format);
    Ok(ExitCode::SUCCESS)
}
