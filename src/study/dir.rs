//! The layout of a study folder, owned here for every reader and writer:
//!
//! ```text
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

    /// Creates `rows/` and `fronts/`, refusing a folder with other content
    /// unless `resume`, and removes the leftovers of interrupted writes.
    pub(super) fn prepare(&self, resume: bool) -> Result<(), StudyError> {
        let out = &self.0;
        if out.exists() && !resume {
            let entries: Vec<String> = std::fs::read_dir(out)
                .map_err(io_err(out))?
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            if !entries.is_empty() {
                let mut shown: Vec<String> = entries.into_iter().take(4).collect();
                shown.sort();
                return Err(StudyError::OutputNotEmpty {
                    path: out.display().to_string(),
                    what: shown.join(", "),
                });
            }
        }
        for d in [self.rows(), self.fronts()] {
            std::fs::create_dir_all(&d).map_err(io_err(&d))?;
        }
        // Leftovers of an interrupted write are never results.
        for d in [self.rows(), self.fronts()] {
            for e in std::fs::read_dir(&d).map_err(io_err(&d))?.flatten() {
                let p = e.path();
                if p.extension().and_then(|x| x.to_str()) == Some("tmp") {
                    std::fs::remove_file(&p).map_err(io_err(&p))?;
                }
            }
        }
        Ok(())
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
        d.prepare(false).unwrap();
        assert_eq!(d.fronts_or_self(), d.fronts());
        assert!(d.prepare(false).is_err());
        d.prepare(true).unwrap();
    }
}
