//! Trajectory folders: one CSV per architecture and strategy
//! ([`super::trajectory_file_name`]) and one manifest per mission
//! ([`super::manifest_file_name`]), as `h2hev front --out DIR` writes them
//! into `DIR/trajectories/` and `h2hev plot trajectories` reads them.

use super::rows::{parse_csv, to_csv, TrajectoryRow};
use super::{manifest_file_name, trajectory_file_name, Trajectory, TrajectoryManifest};
use std::path::{Path, PathBuf};

/// Errors of reading or writing trajectory folders (each names its file).
#[derive(Debug, thiserror::Error)]
pub enum FilesError {
    /// Reading or writing failed.
    #[error("{path}: {cause}")]
    Io {
        /// The file or folder.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// A file's content is malformed.
    #[error("{path}: {reason}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The folder holds no manifest.
    #[error("{0}: no *_trajectories.json (write trajectories with `h2hev front CYCLE --trajectories star,tri --out DIR`, then pass DIR or DIR/trajectories)")]
    Empty(String),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> FilesError + '_ {
    move |cause| FilesError::Io {
        path: path.display().to_string(),
        cause,
    }
}

/// A manifest with the rows of each of its trajectories.
#[derive(Clone, Debug)]
pub struct TrajectoryFolder {
    /// The manifest.
    pub manifest: TrajectoryManifest,
    /// The rows of `manifest.trajectories[i]`.
    pub rows: Vec<Vec<TrajectoryRow>>,
}

/// Writes the trajectories of one mission into `dir` (created if need be):
/// their CSVs and the manifest (whose entries name the files). Returns the
/// written paths.
pub fn write(
    dir: &Path,
    mut manifest: TrajectoryManifest,
    trajectories: &[Trajectory],
) -> Result<Vec<PathBuf>, FilesError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut written = Vec::new();
    manifest.trajectories.clear();
    for t in trajectories {
        let name = trajectory_file_name(&manifest.mission, t.info.arch, &t.info.strategy);
        let p = dir.join(&name);
        std::fs::write(&p, to_csv(&t.rows)).map_err(io(&p))?;
        written.push(p);
        let mut info = t.info.clone();
        info.file = Some(name);
        manifest.trajectories.push(info);
    }
    let p = dir.join(manifest_file_name(&manifest.mission));
    let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
    std::fs::write(&p, text + "\n").map_err(io(&p))?;
    written.push(p);
    Ok(written)
}

/// Reads every `*_trajectories.json` of `dir` (or of `dir/trajectories`)
/// and the CSVs they name, by file name; each CSV must have one row per
/// stage of the manifest's mission.
pub fn read(dir: &Path) -> Result<Vec<TrajectoryFolder>, FilesError> {
    let sub = dir.join("trajectories");
    let dir = if sub.is_dir() { sub } else { dir.to_path_buf() };
    let mut manifests: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(io(&dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.ends_with("_trajectories.json"))
        })
        .collect();
    manifests.sort();
    if manifests.is_empty() {
        return Err(FilesError::Empty(dir.display().to_string()));
    }
    manifests.iter().map(|m| read_one(&dir, m)).collect()
}

fn read_one(dir: &Path, path: &Path) -> Result<TrajectoryFolder, FilesError> {
    let format = |p: &Path, reason: String| FilesError::Format {
        path: p.display().to_string(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let manifest: TrajectoryManifest =
        serde_json::from_str(&text).map_err(|e| format(path, e.to_string()))?;
    let mut rows = Vec::with_capacity(manifest.trajectories.len());
    for t in &manifest.trajectories {
        let Some(name) = &t.file else {
            return Err(format(
                path,
                format!("trajectory {} {} names no file", t.arch, t.strategy),
            ));
        };
        let p = dir.join(name);
        let text = std::fs::read_to_string(&p).map_err(io(&p))?;
        let r = parse_csv(&text).map_err(|e| format(&p, e))?;
        if r.len() != manifest.stages {
            return Err(format(
                &p,
                format!(
                    "{} rows; expected one per stage of {} ({} stages, {})",
                    r.len(),
                    manifest.mission,
                    manifest.stages,
                    path.display()
                ),
            ));
        }
        rows.push(r);
    }
    Ok(TrajectoryFolder { manifest, rows })
}
