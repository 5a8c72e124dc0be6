//! The missions of a study's inputs: cycle files, folders of cycle files and
//! `index.csv` files, as [`MissionInput`]s sorted by id.

use super::{io_err, StudyError};
use crate::cycle::index::parse_index;
use crate::cycle::INDEX_FILE;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One mission to evaluate: its id (the file stem) and its cycle file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MissionInput {
    /// Mission id.
    pub id: String,
    /// Cycle file.
    pub path: PathBuf,
}

/// Whether a mission id can name files in the output folder.
pub(super) fn check_id(id: &str) -> Result<(), String> {
    if id.is_empty() {
        return Err("empty mission id".into());
    }
    if id.starts_with('.') || id.contains(['/', '\\', '\0']) {
        return Err(format!(
            "mission id `{id}` cannot name a file (it starts with `.` or contains a path separator)"
        ));
    }
    Ok(())
}

fn stem(path: &Path) -> Option<String> {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(str::to_string)
}

fn is_csv(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

/// Missions of an `index.csv` ([`crate::cycle::index`]): column
/// `mission_id`; the cycle of mission `m` is the file `m.csv` next to the index.
pub fn read_index(path: &Path) -> Result<Vec<MissionInput>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let bad = |reason: String| StudyError::Index {
        path: path.display().to_string(),
        reason,
    };
    let rows = parse_index(&text, &["mission_id"]).map_err(|e| bad(e.to_string()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.into_iter().enumerate() {
        check_id(&row.mission_id).map_err(|r| bad(format!("row {}: {r}", i + 2)))?;
        out.push(MissionInput {
            path: dir.join(format!("{}.csv", row.mission_id)),
            id: row.mission_id,
        });
    }
    Ok(out)
}

/// The missions of the inputs, sorted by id: cycle files, folders (every
/// `*.csv` in it except `index.csv`) or `index.csv` files. The same file
/// given twice counts once; two files with the same stem are an error.
pub fn collect_inputs(paths: &[PathBuf]) -> Result<Vec<MissionInput>, StudyError> {
    let mut all = Vec::new();
    for p in paths {
        if p.is_dir() {
            all.extend(folder_inputs(p)?);
        } else if p.file_name().and_then(|n| n.to_str()) == Some(INDEX_FILE) {
            all.extend(read_index(p)?);
        } else if p.exists() {
            let id = stem(p).ok_or_else(|| StudyError::MissingInput {
                path: p.display().to_string(),
            })?;
            check_id(&id).map_err(|reason| StudyError::Index {
                path: p.display().to_string(),
                reason,
            })?;
            all.push(MissionInput {
                id,
                path: p.clone(),
            });
        } else {
            return Err(StudyError::MissingInput {
                path: p.display().to_string(),
            });
        }
    }
    all.sort_by(|a, b| a.id.cmp(&b.id));
    let mut out: Vec<MissionInput> = Vec::with_capacity(all.len());
    for m in all {
        if let Some(last) = out.last() {
            if last.id == m.id {
                if same_file(&last.path, &m.path) {
                    continue;
                }
                return Err(StudyError::DuplicateId {
                    id: m.id,
                    first: last.path.display().to_string(),
                    second: m.path.display().to_string(),
                });
            }
        }
        out.push(m);
    }
    if out.is_empty() {
        return Err(StudyError::NoInputs);
    }
    Ok(out)
}

/// Every `*.csv` of a folder but its `index.csv`, by file name.
fn folder_inputs(dir: &Path) -> Result<Vec<MissionInput>, StudyError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.is_file() && is_csv(f))
        .filter(|f| f.file_name().and_then(|n| n.to_str()) != Some(INDEX_FILE))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let id = stem(&f).ok_or_else(|| StudyError::Index {
                path: f.display().to_string(),
                reason: "the file name is not valid UTF-8".into(),
            })?;
            Ok(MissionInput { id, path: f })
        })
        .collect()
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_that_cannot_name_files_are_rejected() {
        assert!(check_id("a-s1-veh_3").is_ok());
        for bad in ["", ".hidden", "a/b", "a\\b"] {
            assert!(check_id(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn an_index_names_the_cycle_files_next_to_it() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(INDEX_FILE);
        std::fs::write(&p, "mission_id,network\nm2,x\nm1,y\n").unwrap();
        let m = read_index(&p).unwrap();
        assert_eq!(m[0].path, dir.path().join("m2.csv"));
        std::fs::write(&p, "network\nx\n").unwrap();
        let e = read_index(&p).unwrap_err().to_string();
        assert!(e.contains("no `mission_id` column in the header"), "{e}");
        std::fs::write(&p, "mission_id\nok\n.hidden\n").unwrap();
        let e = read_index(&p).unwrap_err().to_string();
        assert!(e.contains("row 3"), "{e}");
    }
}
