//! `manifest.json`: what is needed to reproduce a study, and the parts of it
//! that must agree for a study to be resumed or its shards merged.

use super::inputs::{family_from, MissionInput};
use super::shard::Shard;
use super::sources::VehicleSource;
use super::{io_err, StudyError};
use crate::evaluate::Settings;
use crate::fsutil::{fnv1a64_hex, sha256_hex};
use crate::vehicle::{Arch, VehicleParams};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One input in the manifest.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ManifestInput {
    /// Mission id.
    pub mission_id: String,
    /// The cycle file as given.
    pub path: String,
    /// FNV-1a 64-bit hash of its bytes (None when unreadable), as in the rows.
    pub fnv1a64: Option<String>,
    /// SHA-256 of its bytes, lower-case hex as `sha256sum` prints it (None
    /// when unreadable, or in a manifest of an older h2hev).
    #[serde(default)]
    pub sha256: Option<String>,
    /// Seed from its metadata.
    pub seed: Option<String>,
    /// Family of the mission ([`family_from`]), so that a failed mission is
    /// counted in its family; absent in manifests of older versions.
    #[serde(default)]
    pub family: Option<String>,
}

/// Grid sizes (derived from the settings, for readers of the manifest).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct GridSizes {
    /// SoC grid points.
    pub soc_points: usize,
    /// Engine torque levels.
    pub engine_torque_steps: usize,
    /// Engine speed levels (series).
    pub engine_speed_steps: usize,
    /// Split levels (mixed).
    pub split_steps: usize,
    /// Least points per front.
    pub min_front_points: usize,
}

/// `manifest.json`: what is needed to reproduce a study.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    /// Crate name and version.
    pub h2hev_version: String,
    /// Architectures.
    pub archs: Vec<Arch>,
    /// Shard.
    pub shard: Shard,
    /// Numerical settings.
    pub settings: Settings,
    /// Grid sizes.
    pub grid: GridSizes,
    /// Vehicle parameters.
    pub params: serde_json::Value,
    /// The files the vehicle parameters come from, with their SHA-256
    /// ([`VehicleSource::NotRecorded`] in a manifest of an older h2hev).
    #[serde(default)]
    pub vehicle: VehicleSource,
    /// Inputs of this shard.
    pub inputs: Vec<ManifestInput>,
    /// Distinct seeds of the inputs.
    pub seeds: Vec<String>,
    /// Missions in the inputs before sharding.
    pub missions_total: usize,
    /// FNV-1a 64-bit hash of the ids of all missions before sharding (id
    /// order, one per line): equal in every shard of one study; absent in
    /// manifests of older versions.
    #[serde(default)]
    pub all_missions_fnv1a64: Option<String>,
    /// The vehicle read from FCD exports (`--vehicle-id`), if one was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle_id: Option<String>,
}

/// The parts of a [`Manifest`] that make two studies one: shards with the
/// same identity can be merged into one table. The vehicle sources agree
/// when their files have the same hashes ([`VehicleSource::same_content`]),
/// wherever the files were.
#[derive(Clone, Copy, Debug)]
pub struct Identity<'a> {
    /// Architectures.
    pub archs: &'a [Arch],
    /// Numerical settings.
    pub settings: &'a Settings,
    /// Vehicle parameters.
    pub params: &'a serde_json::Value,
    /// The files of the vehicle parameters.
    pub vehicle: &'a VehicleSource,
    /// The vehicle read from FCD exports.
    pub vehicle_id: Option<&'a str>,
}

impl PartialEq for Identity<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.archs == other.archs
            && self.settings == other.settings
            && self.params == other.params
            && self.vehicle.same_content(other.vehicle)
            && self.vehicle_id == other.vehicle_id
    }
}

impl Manifest {
    /// The manifest of the run of `shard` of `all` (the id-sorted missions
    /// of the study), with parameters `params` from `vehicle`: the shard's
    /// inputs are hashed and their seeds read here.
    pub fn new(
        archs: &[Arch],
        shard: Shard,
        settings: &Settings,
        params: &VehicleParams,
        vehicle: VehicleSource,
        all: &[MissionInput],
    ) -> Self {
        let inputs: Vec<ManifestInput> = shard.select(all).iter().map(ManifestInput::of).collect();
        let ids: String = all.iter().map(|m| format!("{}\n", m.id)).collect();
        let mut seeds: Vec<String> = inputs.iter().filter_map(|i| i.seed.clone()).collect();
        seeds.sort();
        seeds.dedup();
        let s = settings;
        let soc_points = crate::ocp::soc_grid(&params.battery, &s.dp)
            .map(|g| g.len())
            .unwrap_or(0);
        Manifest {
            h2hev_version: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
            archs: archs.to_vec(),
            shard,
            settings: s.clone(),
            grid: GridSizes {
                soc_points,
                engine_torque_steps: s.candidates.engine_torque_steps,
                engine_speed_steps: s.candidates.engine_speed_steps,
                split_steps: s.candidates.split_steps,
                min_front_points: s.sweep.min_points,
            },
            params: serde_json::to_value(params.spec()).unwrap_or(serde_json::Value::Null),
            vehicle,
            inputs,
            seeds,
            missions_total: all.len(),
            all_missions_fnv1a64: Some(fnv1a64_hex(ids.as_bytes())),
            vehicle_id: None,
        }
    }

    /// Reads a `manifest.json`.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(io_err(path))?;
        serde_json::from_str(&text).map_err(|e| StudyError::Corrupt {
            path: path.display().to_string(),
            reason: e.to_string(),
        })
    }

    /// The text of `manifest.json` (pretty JSON and a line break).
    pub fn to_json(&self) -> String {
        let json = serde_json::to_string_pretty(self).expect("manifest serialises");
        format!("{json}\n")
    }

    /// What must agree between shards of one study.
    pub fn identity(&self) -> Identity<'_> {
        Identity {
            archs: &self.archs,
            settings: &self.settings,
            params: &self.params,
            vehicle: &self.vehicle,
            vehicle_id: self.vehicle_id.as_deref(),
        }
    }

    /// The first part in which a resumed run (`self`) differs from the run
    /// that wrote `old`, as the words of an error message: the files of the
    /// vehicle parameters are compared by their SHA-256 before the values.
    pub fn resume_mismatch(&self, old: &Manifest) -> Option<String> {
        let part = if old.archs != self.archs {
            "architecture list (--arch)"
        } else if old.shard != self.shard {
            "shard (--shard)"
        } else if old.settings != self.settings {
            "grid or DP settings"
        } else if let Some(files) = self.vehicle.resume_mismatch(&old.vehicle) {
            return Some(files);
        } else if old.params != self.params {
            "vehicle parameter set (--vehicle)"
        } else if old.vehicle_id != self.vehicle_id {
            "FCD vehicle (--vehicle-id)"
        } else {
            return None;
        };
        Some(part.into())
    }
}

impl Identity<'_> {
    /// The first part in which `self` and `other` differ, as the words of an
    /// error message; None when they are one study.
    pub fn mismatch(&self, other: &Identity) -> Option<&'static str> {
        if self.archs != other.archs {
            Some("architecture list (--arch)")
        } else if self.settings != other.settings {
            Some("grid or DP settings")
        } else if !self.vehicle.same_content(other.vehicle) {
            Some("vehicle file or maps (--vehicle; their SHA-256 differ)")
        } else if self.params != other.params {
            Some("vehicle parameter set (--vehicle)")
        } else if self.vehicle_id != other.vehicle_id {
            Some("FCD vehicle (--vehicle-id)")
        } else {
            None
        }
    }
}

impl ManifestInput {
    /// The entry of one input: its hash and the seed of its metadata.
    fn of(m: &MissionInput) -> Self {
        let bytes = std::fs::read(&m.path).ok();
        let text = bytes.as_deref().map(String::from_utf8_lossy);
        let meta = |key: &str| text.as_deref().and_then(|t| header_metadata(t, key));
        ManifestInput {
            mission_id: m.id.clone(),
            path: m.path.display().to_string(),
            fnv1a64: bytes.as_deref().map(fnv1a64_hex),
            sha256: bytes.as_deref().map(sha256_hex),
            seed: meta("seed"),
            family: Some(family_from(meta, &m.path)),
        }
    }
}

/// The value of the `# key:` comment line in the header of a cycle file.
fn header_metadata(text: &str, key: &str) -> Option<String> {
    text.lines()
        .take_while(|l| l.trim_start().starts_with('#') || l.trim().is_empty())
        .filter_map(|l| l.trim_start().strip_prefix('#'))
        .filter_map(|l| l.split_once(':'))
        .find(|(k, _)| k.trim() == key)
        .map(|(_, v)| v.trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_metadata_reads_header_comments_only() {
        let text = "# network: x\n# seed: 7\ntime_s,speed_mps\n";
        assert_eq!(header_metadata(text, "seed"), Some("7".into()));
        assert_eq!(header_metadata(text, "network"), Some("x".into()));
        assert_eq!(
            header_metadata("time_s,speed_mps\n# seed: 7\n", "seed"),
            None
        );
    }

    #[test]
    fn every_shard_records_the_family_and_the_whole_mission_list() {
        let dir = tempfile::tempdir().unwrap();
        let all: Vec<MissionInput> = ["a", "b", "c"]
            .iter()
            .map(|id| {
                let path = dir.path().join(format!("{id}.csv"));
                std::fs::write(&path, "# network: net1\ntime_s,speed_mps\n0,0\n").unwrap();
                MissionInput {
                    id: id.to_string(),
                    path,
                }
            })
            .collect();
        let (p, s) = (VehicleParams::default(), Settings::standard());
        let shard = |i| {
            let v = VehicleSource::BuiltInDefaults;
            Manifest::new(&[Arch::Mixed], Shard::new(i, 2).unwrap(), &s, &p, v, &all)
        };
        let (m1, m2) = (shard(1), shard(2));
        assert_eq!(
            (m1.inputs.len(), m2.inputs.len(), m1.missions_total),
            (2, 1, 3)
        );
        assert_eq!(m1.inputs[0].family.as_deref(), Some("net1"));
        assert!(m1.all_missions_fnv1a64.is_some());
        assert_eq!(m1.all_missions_fnv1a64, m2.all_missions_fnv1a64);
        let v = VehicleSource::BuiltInDefaults;
        let other = Manifest::new(&[Arch::Mixed], Shard::ALL, &s, &p, v, &all[..2]);
        assert_ne!(other.all_missions_fnv1a64, m1.all_missions_fnv1a64);
        assert_eq!(m1.identity().mismatch(&m2.identity()), None);
        assert_eq!(
            m1.identity().mismatch(
                &Manifest {
                    archs: vec![Arch::Series],
                    ..m2
                }
                .identity()
            ),
            Some("architecture list (--arch)")
        );
    }

    #[test]
    fn resume_names_the_first_differing_part() {
        let params = VehicleParams::default();
        let settings = Settings::standard();
        let source = VehicleSource::BuiltInDefaults;
        let m = Manifest::new(&[Arch::Mixed], Shard::ALL, &settings, &params, source, &[]);
        assert_eq!(m.resume_mismatch(&m), None);
        let mut other = m.clone();
        other.shard = Shard::new(1, 2).unwrap();
        assert_eq!(
            m.resume_mismatch(&other).as_deref(),
            Some("shard (--shard)")
        );
        assert_eq!(m.identity(), other.identity());
        other.archs = vec![Arch::Series];
        assert_ne!(m.identity(), other.identity());
        let mut fcd = m.clone();
        fcd.vehicle_id = Some("veh1".into());
        assert_eq!(
            m.resume_mismatch(&fcd).as_deref(),
            Some("FCD vehicle (--vehicle-id)")
        );
        assert_eq!(
            m.identity().mismatch(&fcd.identity()),
            Some("FCD vehicle (--vehicle-id)")
        );
        assert_ne!(m.identity(), fcd.identity());
        assert!(!m.to_json().contains("vehicle_id") && fcd.to_json().contains("\"veh1\""));
        let back: Manifest = serde_json::from_str(&m.to_json()).unwrap();
        assert_eq!(back.identity(), m.identity());
    }

    #[test]
    fn a_manifest_without_hashes_reads_as_not_recorded() {
        let m = Manifest::new(
            &[Arch::Mixed],
            Shard::ALL,
            &Settings::standard(),
            &VehicleParams::default(),
            VehicleSource::BuiltInDefaults,
            &[],
        );
        let mut json: serde_json::Value = serde_json::from_str(&m.to_json()).unwrap();
        json.as_object_mut().unwrap().remove("vehicle");
        let old: Manifest = serde_json::from_value(json).unwrap();
        assert_eq!(old.vehicle, VehicleSource::NotRecorded);
        assert_eq!(m.resume_mismatch(&old), None, "the defaults name no file");
        assert_eq!(old.identity(), m.identity());
    }
}
