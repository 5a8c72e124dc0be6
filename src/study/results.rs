//! The results behind one path given to a table: its rows, the missions
//! without rows (failed, or not run yet) and whether the study there is
//! finished.
//!
//! A study folder is finished when its `missions.csv` holds, for every
//! mission of its manifest, one row per architecture computed from the input
//! the manifest names (same FNV-1a hash), or `failures.csv` lists the
//! mission. A folder with a manifest but no `missions.csv`, or with rows
//! missing, is unfinished: the study there is still running or was stopped.
//! Of an unfinished folder only the committed row files (`rows/`) count.

use super::dir::StudyDir;
use super::manifest::{Manifest, ManifestInput};
use super::rows::{read_rows, table_rows_from_csv, Failure, TableRow};
use super::{io_err, StudyError};
use crate::vehicle::Arch;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Why a mission has no row for an architecture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoRow {
    /// The study listed it in `failures.csv`.
    Failed,
    /// Its shard is unfinished and has no result for it yet.
    NotRun,
}

/// A (mission, architecture) without a row.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct MissingRow {
    /// Mission id.
    pub mission_id: String,
    /// Architecture.
    pub arch: Arch,
    /// Family of the mission as the manifest records it ("" when unknown).
    pub family: String,
    /// Why there is no row.
    pub why: NoRow,
    /// Where that is recorded: the `failures.csv`, or the unfinished folder.
    pub source: String,
}

/// What one path given to a table holds.
#[derive(Clone, Debug)]
pub struct ResultSet {
    /// The path as given.
    pub path: PathBuf,
    /// The file the rows come from (for messages).
    pub source: String,
    /// The manifest of a study folder (None for a bare `missions.csv`).
    pub manifest: Option<Manifest>,
    /// The rows.
    pub rows: Vec<TableRow>,
    /// The (mission, architecture) pairs of this set without a row.
    pub missing: Vec<MissingRow>,
    /// Why the study here is unfinished (None when it is finished).
    pub unfinished: Option<String>,
}

fn corrupt(path: &Path, reason: String) -> StudyError {
    StudyError::Corrupt {
        path: path.display().to_string(),
        reason,
    }
}

/// Reads the results of a study folder or of a `missions.csv` file.
pub fn read_result_set(path: &Path) -> Result<ResultSet, StudyError> {
    if !path.exists() {
        return Err(StudyError::NotAStudy {
            path: path.display().to_string(),
            reason: "not found".into(),
        });
    }
    if path.is_file() {
        return Ok(ResultSet {
            path: path.to_path_buf(),
            source: path.display().to_string(),
            manifest: None,
            rows: read_table_rows(path)?,
            missing: Vec::new(),
            unfinished: None,
        });
    }
    let dir = StudyDir(path.to_path_buf());
    let manifest = match dir.manifest().exists() {
        true => Some(Manifest::read(&dir.manifest())?),
        false => None,
    };
    match (manifest, dir.missions().exists()) {
        (None, false) => Err(StudyError::NotAStudy {
            path: path.display().to_string(),
            reason: "it holds neither manifest.json nor missions.csv; expected the --out folder \
                     of `h2hev study` or a missions.csv"
                .into(),
        }),
        (None, true) => bare_folder(&dir),
        (Some(m), true) => study_folder(&dir, m),
        (Some(m), false) => {
            let why = "manifest.json is there but missions.csv is not (it is written at the end)";
            Ok(unfinished_folder(&dir, m, why.into()))
        }
    }
}

fn read_table_rows(path: &Path) -> Result<Vec<TableRow>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    table_rows_from_csv(&path.display().to_string(), &text)
}

/// The failures of a folder (none when it has no `failures.csv`).
fn read_failures(dir: &StudyDir) -> Result<Vec<Failure>, StudyError> {
    let path = dir.failures();
    if !path.exists() {
        return Ok(Vec::new());
    }
    let mut rdr = csv::Reader::from_path(&path).map_err(|e| corrupt(&path, e.to_string()))?;
    rdr.deserialize()
        .enumerate()
        .map(|(i, r)| r.map_err(|e| corrupt(&path, format!("row {}: {e}", i + 2))))
        .collect()
}

fn failed_rows(
    dir: &StudyDir,
    failures: &[Failure],
    archs: &[Arch],
    family: &dyn Fn(&str) -> String,
) -> Vec<MissingRow> {
    let source = dir.failures().display().to_string();
    failures
        .iter()
        .flat_map(|f| {
            archs.iter().map(|&arch| MissingRow {
                mission_id: f.mission_id.clone(),
                arch,
                family: family(&f.mission_id),
                why: NoRow::Failed,
                source: source.clone(),
            })
        })
        .collect()
}

/// A folder with a `missions.csv` and no manifest: failed missions count for
/// the architectures its rows have, in an unknown family.
fn bare_folder(dir: &StudyDir) -> Result<ResultSet, StudyError> {
    let rows = read_table_rows(&dir.missions())?;
    let archs: BTreeSet<Arch> = rows.iter().map(|r| r.row.key.arch).collect();
    let archs: Vec<Arch> = archs.into_iter().collect();
    let missing = failed_rows(dir, &read_failures(dir)?, &archs, &|_| String::new());
    Ok(ResultSet {
        path: dir.0.clone(),
        source: dir.missions().display().to_string(),
        manifest: None,
        rows,
        missing,
        unfinished: None,
    })
}

/// The family that the manifest records for mission `id` ("" when none).
fn family_in(m: &Manifest, id: &str) -> String {
    m.inputs
        .iter()
        .find(|i| i.mission_id == id)
        .and_then(|i| i.family.clone())
        .unwrap_or_default()
}

/// Whether `rows` are the complete rows of `input` for `archs`.
fn complete(rows: &[&TableRow], input: &ManifestInput, archs: &[Arch]) -> bool {
    rows.len() == archs.len()
        && rows.iter().zip(archs).all(|(r, a)| {
            r.row.key.arch == *a
                && input
                    .fnv1a64
                    .as_ref()
                    .is_none_or(|h| *h == r.row.key.input_fnv1a64)
        })
}

/// A folder with a manifest and a `missions.csv`: finished when every
/// mission of the manifest has its rows or a failure entry.
fn study_folder(dir: &StudyDir, m: Manifest) -> Result<ResultSet, StudyError> {
    let rows = read_table_rows(&dir.missions())?;
    let failures = read_failures(dir)?;
    let failed: BTreeSet<&str> = failures.iter().map(|f| f.mission_id.as_str()).collect();
    let mut by_id: BTreeMap<&str, Vec<&TableRow>> = BTreeMap::new();
    for r in &rows {
        by_id
            .entry(r.row.key.mission_id.as_str())
            .or_default()
            .push(r);
    }
    let uncovered = m
        .inputs
        .iter()
        .filter(|i| {
            let own = by_id.get(i.mission_id.as_str()).map_or(&[][..], |v| v);
            !failed.contains(i.mission_id.as_str()) && !complete(own, i, &m.archs)
        })
        .count();
    let listed: BTreeSet<&str> = m.inputs.iter().map(|i| i.mission_id.as_str()).collect();
    let foreign = by_id.keys().filter(|id| !listed.contains(**id)).count();
    if uncovered > 0 || foreign > 0 {
        let why = format!(
            "{uncovered} of the {} missions of shard {} have neither their rows in missions.csv \
             nor an entry in failures.csv{}",
            m.inputs.len(),
            m.shard,
            match foreign {
                0 => String::new(),
                n => format!(", and missions.csv holds rows of {n} missions that manifest.json does not list"),
            }
        );
        return Ok(unfinished_folder(dir, m, why));
    }
    let missing = failed_rows(dir, &failures, &m.archs, &|id| family_in(&m, id));
    Ok(ResultSet {
        path: dir.0.clone(),
        source: dir.missions().display().to_string(),
        manifest: Some(m),
        rows,
        missing,
        unfinished: None,
    })
}

/// An unfinished folder: the rows of its committed row files; every other
/// mission of the manifest is not run yet.
fn unfinished_folder(dir: &StudyDir, m: Manifest, why: String) -> ResultSet {
    let mut rows = Vec::new();
    let mut missing = Vec::new();
    for input in &m.inputs {
        let own: Option<Vec<TableRow>> =
            read_rows(&dir.row_file(&input.mission_id)).ok().map(|v| {
                v.into_iter()
                    .map(|row| TableRow {
                        row,
                        absent: Default::default(),
                    })
                    .collect()
            });
        match own {
            Some(v) if complete(&v.iter().collect::<Vec<_>>(), input, &m.archs) => rows.extend(v),
            _ => missing.extend(m.archs.iter().map(|&arch| MissingRow {
                mission_id: input.mission_id.clone(),
                arch,
                family: family_in(&m, &input.mission_id),
                why: NoRow::NotRun,
                source: dir.0.display().to_string(),
            })),
        }
    }
    let done = m.inputs.len() - missing.len() / m.archs.len().max(1);
    let unfinished = format!(
        "{why}; {done} of its {} missions have results in rows/ (the study there is still \
         running or was stopped; finish it with `h2hev study` and the same inputs and options, \
         --out {} --resume)",
        m.inputs.len(),
        dir.0.display()
    );
    ResultSet {
        path: dir.0.clone(),
        source: dir.0.display().to_string(),
        manifest: Some(m),
        rows,
        missing,
        unfinished: Some(unfinished),
    }
}
