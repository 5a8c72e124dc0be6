//! Reading the studies to analyse: rows, manifest, label, and the features
//! of every row (the braking share from the study's input cycles).

use super::features::{braking_share, mission_of, MissionFeatures};
use super::AnalyseError;
use crate::parallel::try_map;
use crate::study::{read_result_set, Manifest, StudyDir, StudyRow};
use crate::vehicle::{Arch, VehicleSpec};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A study folder to read and, when given, its label.
#[derive(Clone, Debug, PartialEq)]
pub struct StudySource {
    /// The study folder.
    pub dir: PathBuf,
    /// Its label (`--label NAME=DIR`); else it is found from the rows.
    pub label: Option<String>,
}

/// A study read for the analysis.
#[derive(Clone, Debug)]
pub struct Study {
    /// City or name.
    pub label: String,
    /// The folder.
    pub dir: PathBuf,
    /// Its rows (mission-id order).
    pub rows: Vec<StudyRow>,
    /// The features of each row (same order).
    pub features: Vec<MissionFeatures>,
    /// Architectures of the study.
    pub archs: Vec<Arch>,
    /// Its manifest.
    pub manifest: Manifest,
}

impl Study {
    /// The rows of one architecture with their features.
    pub fn of_arch(&self, arch: Arch) -> impl Iterator<Item = (&StudyRow, &MissionFeatures)> {
        self.rows
            .iter()
            .zip(&self.features)
            .filter(move |(r, _)| r.key.arch == arch)
    }
}

/// The label of a study without `--label`: the network of its rows when
/// they share one, else the folder's name (its parent's when the folder is
/// called `study`).
fn default_label(dir: &Path, rows: &[StudyRow]) -> String {
    let mut families: Vec<&str> = rows.iter().map(|r| r.key.family.as_str()).collect();
    families.sort_unstable();
    families.dedup();
    if let [one] = families.as_slice() {
        if !one.is_empty() {
            return one.to_string();
        }
    }
    let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned());
    let abs = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    match name(&abs) {
        Some(n) if n == "study" => abs.parent().and_then(name).unwrap_or(n),
        Some(n) => n,
        None => abs.display().to_string(),
    }
}

/// The cycle file of a mission: `<dir>/<id>.csv` in the first of
/// `cycle_dirs` that has it, else the path the manifest recorded.
fn cycle_path(
    id: &str,
    manifest: &Manifest,
    cycle_dirs: &[PathBuf],
) -> Result<PathBuf, AnalyseError> {
    let mut tried: Vec<PathBuf> = cycle_dirs
        .iter()
        .map(|d| d.join(format!("{id}.csv")))
        .collect();
    if let Some(i) = manifest.inputs.iter().find(|i| i.mission_id == id) {
        tried.push(PathBuf::from(&i.path));
    }
    tried
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| AnalyseError::CycleMissing {
            mission: id.into(),
            tried: tried.iter().map(|p| p.display().to_string()).collect(),
        })
}

/// Refuses a row whose KPIs or features are not finite (a hand-edited or
/// foreign missions.csv): they would poison every mean and fit.
fn check_finite(path: &Path, rows: &[StudyRow]) -> Result<(), AnalyseError> {
    for r in rows {
        let (k, f) = (&r.kpis, &r.features);
        let values = [
            ("dh2_add", k.dh2_add),
            ("dh2", k.dh2),
            ("f_x", k.f_x),
            ("equal_nox_h2_saving", k.equal_nox_h2_saving),
            ("duration_s", f.duration_s),
            ("distance_m", f.distance_m),
            ("mean_speed_kmh", f.mean_speed_kmh),
            ("stops_per_km", f.stops_per_km),
            ("elevation_gain_per_km", f.elevation_gain_per_km),
            ("standstill_share", f.standstill_share),
            ("rpa_mps2", f.rpa_mps2),
        ];
        if let Some((column, value)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return Err(AnalyseError::NonFinite {
                path: path.display().to_string(),
                mission: r.key.mission_id.clone(),
                column: column.to_string(),
                value: *value,
            });
        }
    }
    Ok(())
}

/// Reads a study folder: its manifest (vehicle parameters and grade
/// settings), its rows and, from its input cycles, the features.
pub fn read_study(src: &StudySource, cycle_dirs: &[PathBuf]) -> Result<Study, AnalyseError> {
    let dir = StudyDir(src.dir.clone());
    let manifest_path = dir.manifest();
    if !manifest_path.is_file() {
        return Err(AnalyseError::NotAStudy {
            path: src.dir.display().to_string(),
        });
    }
    // The study's rows as `h2hev table` reads them: an unfinished study
    // (still running, or stopped) is refused.
    let set = read_result_set(&src.dir)?;
    if let Some(why) = set.unfinished {
        return Err(AnalyseError::Unfinished {
            path: src.dir.display().to_string(),
            why,
        });
    }
    let manifest = set.manifest.ok_or_else(|| AnalyseError::NotAStudy {
        path: src.dir.display().to_string(),
    })?;
    // Only the road load and the masses are needed: the spec, not the model.
    let params: VehicleSpec =
        serde_json::from_value(manifest.params.clone()).map_err(|e| AnalyseError::Corrupt {
            path: manifest_path.display().to_string(),
            reason: format!("params: {e}"),
        })?;
    if let Some(t) = set.rows.iter().find(|t| !t.absent.columns().is_empty()) {
        let cols: Vec<&str> = t.absent.columns().iter().map(|k| k.column()).collect();
        return Err(AnalyseError::Corrupt {
            path: set.source.clone(),
            reason: format!(
                "mission `{}` has no value in {}; every KPI is needed",
                t.row.key.mission_id,
                cols.join(", ")
            ),
        });
    }
    let rows: Vec<StudyRow> = set.rows.into_iter().map(|t| t.row).collect();
    if rows.is_empty() {
        return Err(AnalyseError::NoRows {
            path: dir.missions().display().to_string(),
        });
    }
    check_finite(&dir.missions(), &rows)?;
    let grade = manifest.settings.grade();
    // One mission per id (its rows share the cycle), in parallel; the
    // results come in id order, and so does the error.
    let mut ids: BTreeMap<&str, &str> = BTreeMap::new();
    for r in &rows {
        ids.insert(&r.key.mission_id, &r.key.input_fnv1a64);
    }
    let ids: Vec<(&str, &str)> = ids.into_iter().collect();
    let missions: BTreeMap<&str, crate::mission::Mission> = try_map(&ids, |(id, hash)| {
        let path = cycle_path(id, &manifest, cycle_dirs)?;
        Ok::<_, AnalyseError>((*id, mission_of(&path, id, hash, &grade)?))
    })?
    .into_iter()
    .collect();
    let features = rows
        .iter()
        .map(|r| {
            let m = &missions[r.key.mission_id.as_str()];
            let share = braking_share(m, &params.road, params.masses.of(r.key.arch));
            MissionFeatures::new(&r.features, share)
        })
        .collect();
    let mut archs: Vec<Arch> = rows.iter().map(|r| r.key.arch).collect();
    archs.sort();
    archs.dedup();
    Ok(Study {
        label: src
            .label
            .clone()
            .unwrap_or_else(|| default_label(&src.dir, &rows)),
        dir: src.dir.clone(),
        rows,
        features,
        archs,
        manifest,
    })
}

/// Reads every study; two studies may not share a label.
pub fn read_studies(
    sources: &[StudySource],
    cycle_dirs: &[PathBuf],
) -> Result<Vec<Study>, AnalyseError> {
    let mut out: Vec<Study> = Vec::with_capacity(sources.len());
    for s in sources {
        let st = read_study(s, cycle_dirs)?;
        if let Some(o) = out.iter().find(|o| o.label == st.label) {
            return Err(AnalyseError::SameLabel {
                label: st.label,
                first: o.dir.display().to_string(),
                second: st.dir.display().to_string(),
            });
        }
        out.push(st);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_label_is_the_network_else_the_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let study = tmp.path().join("berlin-50").join("study");
        std::fs::create_dir_all(&study).unwrap();
        assert_eq!(default_label(&study, &[]), "berlin-50");
        let other = tmp.path().join("runA");
        std::fs::create_dir_all(&other).unwrap();
        assert_eq!(default_label(&other, &[]), "runA");
    }
}
