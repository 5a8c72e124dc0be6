//! The layout of a study folder, owned here for every reader and writer:
//!
//! ```text
//! <study>/.lock                  the lock of a running study (lock.rs)
//! <study>/manifest.json          the Manifest
//! <study>/missions.csv           every row, in mission-id order
//! <study>/failures.csv           mission_id,input,reason
//! <study>/rows/<mission>.csv     the rows of one mission (its commit marker)
//! <study>/fronts/<mission>_<arch>.csv   one front (Front::to_csv)
//! ```
//!
//! Readers also accept a folder of front files, or a `missions.csv` given
//! directly, where a study folder is expected.

use super::inputs::MissionInput;
use super::lock::LOCK_FILE;
use super::rows::read_rows;
use super::{io_err, StudyError};
use crate::fsutil::fnv1a64_hex;
use crate::vehicle::Arch;
use std::path::{Path, PathBuf};

/// The file name of the front of mission `id` and architecture `arch`.
pub fn front_file_name(id: &str, arch: Arch) -> String {
    format!("{id}_{arch}.csv")
}

/// Paths inside a study folder.
#[derive(Clone, Debug)]
pub struct StudyDir(pub PathBuf);

impl StudyDir {
    /// `rows/`.
    pub fn rows(&self) -> PathBuf {
        self.0.join("rows")
    }
    /// `rows/<id>.csv`.
    pub fn row_file(&self, id: &str) -> PathBuf {
        self.rows().join(format!("{id}.csv"))
    }
    /// `fronts/`.
    pub fn fronts(&self) -> PathBuf {
        self.0.join("fronts")
    }
    /// `fronts/<id>_<arch>.csv`.
    pub fn front_file(&self, id: &str, arch: Arch) -> PathBuf {
        self.fronts().join(front_file_name(id, arch))
    }
    /// `missions.csv`.
    pub fn missions(&self) -> PathBuf {
        self.0.join("missions.csv")
    }
    /// `failures.csv`.
    pub fn failures(&self) -> PathBuf {
        self.0.join("failures.csv")
    }
    /// `manifest.json`.
    pub fn manifest(&self) -> PathBuf {
        self.0.join("manifest.json")
    }

    /// The rows file of a path given for a study: `missions.csv` of a
    /// folder, or the path itself.
    pub fn missions_of(path: &Path) -> PathBuf {
        if path.is_dir() {
            StudyDir(path.to_path_buf()).missions()
        } else {
            path.to_path_buf()
        }
    }

    /// The folder of the front files: `fronts/` where it exists, else the
    /// folder itself (a folder of front files).
    pub fn fronts_or_self(&self) -> PathBuf {
        let f = self.fronts();
        if f.is_dir() {
            f
        } else {
            self.0.clone()
        }
    }

    /// Creates `rows/` and `fronts/` and removes the leftovers of interrupted
    /// writes (`*.tmp`; the caller holds the [lock](super::lock)). Refuses a
    /// folder with content other than the lock file unless `resume`; with
    /// `resume` and no manifest (a fresh start), refuses a folder that holds
    /// results.
    pub(super) fn prepare(&self, resume: bool) -> Result<(), StudyError> {
        let path = self.0.display().to_string();
        if !resume {
            let found = names(&self.0, |n| n != LOCK_FILE)?;
            if !found.is_empty() {
                let what = shown(found);
                return Err(StudyError::OutputNotEmpty { path, what });
            }
        } else if !self.manifest().exists() {
            let found = self.results()?;
            if !found.is_empty() {
                let what = shown(found);
                return Err(StudyError::NoManifest { path, what });
            }
        }
        for d in [self.rows(), self.fronts()] {
            std::fs::create_dir_all(&d).map_err(io_err(&d))?;
        }
        // Leftovers of an interrupted write are never results.
        for d in [self.0.clone(), self.rows(), self.fronts()] {
            for name in names(&d, is_leftover)? {
                let p = d.join(name);
                if p.is_file() {
                    std::fs::remove_file(&p).map_err(io_err(&p))?;
                }
            }
        }
        Ok(())
    }

    /// What the folder holds besides what a study writes before its
    /// manifest (the lock file, `rows/`, `fronts/`) and leftovers: other
    /// entries, and the files in `rows/` and `fronts/`, sorted.
    fn results(&self) -> Result<Vec<String>, StudyError> {
        let scaffold = |n: &str| n == LOCK_FILE || n == "rows" || n == "fronts" || is_leftover(n);
        let mut found = names(&self.0, |n| !scaffold(n))?;
        for (sub, d) in [("rows", self.rows()), ("fronts", self.fronts())] {
            if d.is_dir() {
                let inner = names(&d, |n| !is_leftover(n))?;
                found.extend(inner.into_iter().map(|n| format!("{sub}/{n}")));
            }
        }
        found.sort();
        Ok(found)
    }

    /// Whether the mission has a complete row file for the current input.
    pub(super) fn has_result(&self, m: &MissionInput, archs: &[Arch]) -> bool {
        let Ok(rows) = read_rows(&self.row_file(&m.id)) else {
            return false;
        };
        let Ok(bytes) = std::fs::read(&m.path) else {
            return false;
        };
        let hash = fnv1a64_hex(&bytes);
        rows.len() == archs.len()
            && rows.iter().zip(archs).all(|(r, a)| {
                r.key.mission_id == m.id && r.key.arch == *a && r.key.input_fnv1a64 == hash
            })
    }
}

/// Whether a file name is the leftover of an interrupted atomic write.
fn is_leftover(name: &str) -> bool {
    name.ends_with(".tmp")
}

/// The names of the entries of `dir` (absent: none) that `keep`, sorted.
fn names(dir: &Path, keep: impl Fn(&str) -> bool) -> Result<Vec<String>, StudyError> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut found: Vec<String> = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| keep(n))
        .collect();
    found.sort();
    Ok(found)
}

/// The first few of `names`, for a message.
fn shown(names: Vec<String>) -> String {
    let n = names.len();
    let mut text = names.into_iter().take(4).collect::<Vec<_>>().join(", ");
    if n > 4 {
        text.push_str(&format!(" and {} more", n - 4));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_and_its_fallbacks() {
        let tmp = tempfile::tempdir().unwrap();
        let d = StudyDir(tmp.path().to_path_buf());
        assert_eq!(
            d.front_file("m1", Arch::Mixed),
            tmp.path().join("fronts").join("m1_mixed.csv")
        );
        assert_eq!(d.fronts_or_self(), tmp.path());
        assert_eq!(StudyDir::missions_of(tmp.path()), d.missions());
        let f = tmp.path().join("x.csv");
        assert_eq!(StudyDir::missions_of(&f), f);
        std::fs::write(tmp.path().join(LOCK_FILE), "").unwrap();
        d.prepare(false).unwrap();
        assert_eq!(d.fronts_or_self(), d.fronts());
        assert!(d.prepare(false).is_err());
        d.prepare(true).unwrap();
    }

    #[test]
    fn resume_without_manifest_is_a_fresh_start_unless_results_are_there() {
        let tmp = tempfile::tempdir().unwrap();
        let d = StudyDir(tmp.path().join("absent"));
        d.prepare(true).unwrap();
        std::fs::write(d.row_file("m1").with_extension("csv.7.tmp"), "x").unwrap();
        std::fs::write(d.0.join("manifest.json.7.tmp"), "x").unwrap();
        d.prepare(true).unwrap();
        assert_eq!(names(&d.rows(), |_| true).unwrap(), Vec::<String>::new());
        assert_eq!(names(&d.0, is_leftover).unwrap(), Vec::<String>::new());
        std::fs::write(d.row_file("m1"), "x").unwrap();
        let e = d.prepare(true).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "{} holds results (rows/m1.csv) but no manifest.json",
                d.0.display()
            )),
            "{e}"
        );
        assert!(e.contains("start a new --out, or remove them"), "{e}");
        std::fs::write(d.manifest(), "{}").unwrap();
        d.prepare(true).unwrap();
    }
}
