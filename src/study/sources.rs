//! Where the vehicle parameters of a study come from, by content: the
//! SHA-256 of the parameter file and of every measured map it names, so that
//! a study is never resumed or merged over files whose content changed while
//! their names stayed the same.

use super::StudyError;
use crate::fsutil::sha256_file;
use crate::vehicle::VehicleParams;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The key of the parameter file itself in [`VehicleSource::File`].
pub const VEHICLE_KEY: &str = "vehicle";

/// One file a study depends on, identified by the SHA-256 of its bytes.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct HashedFile {
    /// What the file is: [`VEHICLE_KEY`] or the parameter naming a map
    /// (`engine.fuel_map_csv`, `engine.nox_map_csv`, `machine.loss_map_csv`).
    pub key: String,
    /// The path as read.
    pub path: String,
    /// SHA-256 of its bytes, lower-case hex (what `sha256sum` prints).
    pub sha256: String,
}

/// Where the vehicle parameters of a study come from (`vehicle` in
/// `manifest.json`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum VehicleSource {
    /// No `--vehicle`: the built-in parameter set (`h2hev vehicle dump`),
    /// which names no map file.
    BuiltInDefaults,
    /// A parameter file (first, key [`VEHICLE_KEY`]) and the measured maps
    /// it names.
    File {
        /// The files with their hashes.
        files: Vec<HashedFile>,
    },
    /// A manifest written before sources were recorded.
    #[default]
    NotRecorded,
}

impl VehicleSource {
    /// The source of `params`, loaded from `file` (`None`: the built-in
    /// defaults): every file is hashed as it is now.
    pub fn of(file: Option<&Path>, params: &VehicleParams) -> Result<Self, StudyError> {
        let Some(file) = file else {
            return Ok(VehicleSource::BuiltInDefaults);
        };
        let maps = params.map_files(file);
        let named = std::iter::once((VEHICLE_KEY, file.to_path_buf())).chain(maps);
        let files = named
            .map(|(key, path)| {
                Ok(HashedFile {
                    key: key.into(),
                    sha256: sha256_file(&path)?,
                    path: path.display().to_string(),
                })
            })
            .collect::<Result<_, StudyError>>()?;
        Ok(VehicleSource::File { files })
    }

    /// The keys and hashes: what must agree; `None` when not recorded.
    fn content(&self) -> Option<Vec<(&str, &str)>> {
        match self {
            VehicleSource::BuiltInDefaults => Some(Vec::new()),
            VehicleSource::File { files } => Some(
                files
                    .iter()
                    .map(|f| (f.key.as_str(), f.sha256.as_str()))
                    .collect(),
            ),
            VehicleSource::NotRecorded => None,
        }
    }

    /// Whether two studies used the same files (the same keys with the same
    /// hashes, wherever the files were); an unrecorded source agrees with
    /// any, the parameter set then decides.
    pub fn same_content(&self, other: &Self) -> bool {
        match (self.content(), other.content()) {
            (Some(a), Some(b)) => a == b,
            _ => true,
        }
    }

    /// How a resumed run (`self`) differs from the run that wrote `old`, as
    /// words that follow "run with a different". An unrecorded `old` agrees
    /// with the built-in defaults only, where no file could have changed.
    pub fn resume_mismatch(&self, old: &Self) -> Option<String> {
        let describe = |s: &Self| match s {
            VehicleSource::BuiltInDefaults => "the built-in defaults".to_string(),
            VehicleSource::File { files } => files
                .first()
                .map_or_else(|| "a vehicle file".into(), |f| f.path.clone()),
            VehicleSource::NotRecorded => {
                "a source not recorded (a manifest of an older h2hev, without SHA-256 hashes)"
                    .to_string()
            }
        };
        let source_differs = || {
            Some(format!(
                "vehicle parameter source (--vehicle): {} when the study was run, {} now",
                describe(old),
                describe(self)
            ))
        };
        match (old, self) {
            (VehicleSource::NotRecorded, VehicleSource::BuiltInDefaults) => None,
            (VehicleSource::File { files: was }, VehicleSource::File { files: now }) => {
                first_change(was, now)
            }
            _ if old == self => None,
            _ => source_differs(),
        }
    }
}

/// The first file whose hash changed between two lists of one parameter
/// file, or a map named in one list only.
fn first_change(was: &[HashedFile], now: &[HashedFile]) -> Option<String> {
    for n in now {
        match was.iter().find(|w| w.key == n.key) {
            Some(w) if w.sha256 != n.sha256 => {
                return Some(format!(
                    "{}: {} has SHA-256 {} now, {} when the study was run",
                    n.key, n.path, n.sha256, w.sha256
                ))
            }
            Some(_) => {}
            None => return Some(format!("{}: {} is named now, not before", n.key, n.path)),
        }
    }
    was.iter()
        .find(|w| !now.iter().any(|n| n.key == w.key))
        .map(|w| {
            format!(
                "{}: {} was named when the study was run, not now",
                w.key, w.path
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fsutil::sha256_hex;

    fn file_source(dir: &Path, map: &[u8]) -> VehicleSource {
        let map_path = dir.join("loss.csv");
        std::fs::write(&map_path, map).unwrap();
        let toml = VehicleParams::default()
            .to_toml_string()
            .replace("[machine]", "[machine]\nloss_map_csv = \"loss.csv\"");
        let vehicle = dir.join("v.toml");
        std::fs::write(&vehicle, &toml).unwrap();
        let params = VehicleParams::load(&vehicle).unwrap();
        VehicleSource::of(Some(&vehicle), &params).unwrap()
    }

    const MAP: &str = "speed_radps\\torque_nm,-10,10\n0,100,100\n1000,200,200\n";

    #[test]
    fn the_file_and_its_maps_are_hashed() {
        let tmp = tempfile::tempdir().unwrap();
        let s = file_source(tmp.path(), MAP.as_bytes());
        let VehicleSource::File { files } = &s else {
            panic!("{s:?}")
        };
        let keys: Vec<&str> = files.iter().map(|f| f.key.as_str()).collect();
        assert_eq!(keys, [VEHICLE_KEY, "machine.loss_map_csv"]);
        assert_eq!(files[1].sha256, sha256_hex(MAP.as_bytes()));
        assert_eq!(
            files[1].path,
            tmp.path().join("loss.csv").display().to_string()
        );
        let json = serde_json::to_string(&s).unwrap();
        assert!(
            json.starts_with(r#"{"source":"file","files":[{"key":"vehicle""#),
            "{json}"
        );
        let defaults = VehicleSource::of(None, &VehicleParams::default()).unwrap();
        assert_eq!(
            serde_json::to_string(&defaults).unwrap(),
            r#"{"source":"built_in_defaults"}"#
        );
    }

    #[test]
    fn a_changed_map_is_named_with_both_hashes() {
        let tmp = tempfile::tempdir().unwrap();
        let old = file_source(tmp.path(), MAP.as_bytes());
        assert_eq!(old.resume_mismatch(&old), None);
        let changed = MAP.replace("200,200", "200,250");
        let new = file_source(tmp.path(), changed.as_bytes());
        let m = new.resume_mismatch(&old).unwrap();
        let path = tmp.path().join("loss.csv").display().to_string();
        assert_eq!(
            m,
            format!(
                "machine.loss_map_csv: {path} has SHA-256 {} now, {} when the study was run",
                sha256_hex(changed.as_bytes()),
                sha256_hex(MAP.as_bytes())
            )
        );
        assert!(!new.same_content(&old));
    }

    #[test]
    fn defaults_files_and_unrecorded_sources_compare_as_documented() {
        let tmp = tempfile::tempdir().unwrap();
        let file = file_source(tmp.path(), MAP.as_bytes());
        let defaults = VehicleSource::BuiltInDefaults;
        let unknown = VehicleSource::NotRecorded;
        let m = file.resume_mismatch(&defaults).unwrap();
        assert!(
            m.contains("the built-in defaults when the study was run"),
            "{m}"
        );
        assert!(m.ends_with("v.toml now"), "{m}");
        assert_eq!(defaults.resume_mismatch(&unknown), None);
        let m = file.resume_mismatch(&unknown).unwrap();
        assert!(m.contains("older h2hev"), "{m}");
        assert!(unknown.same_content(&file) && !defaults.same_content(&file));
        let was: VehicleSource = serde_json::from_str(r#"{"source":"not_recorded"}"#).unwrap();
        assert_eq!(was, unknown);
    }
}
