//! Whether the paths given to a table make whole studies: one identity
//! ([`super::Identity`]) for all of them, every shard i of n of each sharded study
//! present, every study finished ([`super::results`]).
//!
//! Shards belong to one study when their manifests agree on the shard count,
//! the number of missions and the hash of the whole mission list
//! ([`Manifest::all_missions_fnv1a64`]). Shard i of a study of T missions in
//! n shards holds ⌊(T − i)/n⌋ + 1 of them (positions i − 1, i − 1 + n, …).

use super::manifest::Manifest;
use super::results::{read_result_set, ResultSet};
use super::StudyError;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::PathBuf;

/// What a table accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Completeness {
    /// Whole studies only: a missing shard or an unfinished study is an error.
    Whole,
    /// Whatever is there; what is missing is reported as [`Gap`]s.
    Partial,
}

/// Something missing from the given results.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Gap {
    /// Shards of a study that no given folder holds.
    MissingShards {
        /// The given folders of that study.
        folders: Vec<String>,
        /// Shards of the study.
        count: usize,
        /// The missing shard numbers.
        missing: Vec<usize>,
        /// Missions in the missing shards.
        missions: usize,
        /// Missions of the study.
        total: usize,
        /// Other mission lists run with the same shard count (a hint that
        /// the shards were not given the same inputs).
        other_lists: usize,
    },
    /// A study folder whose run has not finished.
    Unfinished {
        /// The folder.
        folder: String,
        /// What is missing there.
        detail: String,
    },
}

impl fmt::Display for Gap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Gap::MissingShards {
                folders,
                count,
                missing,
                missions,
                total,
                other_lists,
            } => {
                let names: Vec<String> = missing.iter().map(|i| format!("{i}/{count}")).collect();
                write!(
                    f,
                    "shard{} {} of the study in {} {} missing ({missions} of its {total} missions)",
                    if missing.len() == 1 { "" } else { "s" },
                    names.join(", "),
                    folders.join(", "),
                    if missing.len() == 1 { "is" } else { "are" },
                )?;
                if *other_lists > 0 {
                    write!(
                        f,
                        "; other folders hold shards of {count} of {other_lists} other mission \
                         list(s): every shard of a study must be run on the same inputs"
                    )?;
                }
                Ok(())
            }
            Gap::Unfinished { folder, detail } => write!(f, "{folder} is unfinished: {detail}"),
        }
    }
}

/// The checked results of the given paths.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// One result set per path, in the given order.
    pub sets: Vec<ResultSet>,
    /// What is missing (empty unless [`Completeness::Partial`]).
    pub gaps: Vec<Gap>,
}

/// Reads `paths` and checks that they make whole, finished studies of one
/// identity; with [`Completeness::Partial`] the gaps are returned instead.
pub fn load_results(paths: &[PathBuf], completeness: Completeness) -> Result<Loaded, StudyError> {
    let sets = paths
        .iter()
        .map(|p| read_result_set(p))
        .collect::<Result<Vec<_>, _>>()?;
    check_identity(&sets)?;
    let mut gaps = shard_gaps(&sets)?;
    gaps.extend(sets.iter().filter_map(|s| {
        s.unfinished.as_ref().map(|d| Gap::Unfinished {
            folder: s.path.display().to_string(),
            detail: d.clone(),
        })
    }));
    if completeness == Completeness::Whole && !gaps.is_empty() {
        let list: Vec<String> = gaps.iter().map(|g| format!("  - {g}")).collect();
        return Err(StudyError::Incomplete {
            gaps: list.join("\n"),
        });
    }
    Ok(Loaded { sets, gaps })
}

fn with_manifest(sets: &[ResultSet]) -> impl Iterator<Item = (&ResultSet, &Manifest)> {
    sets.iter()
        .filter_map(|s| s.manifest.as_ref().map(|m| (s, m)))
}

/// All manifests must have one identity.
fn check_identity(sets: &[ResultSet]) -> Result<(), StudyError> {
    let mut all = with_manifest(sets);
    let Some((first, m0)) = all.next() else {
        return Ok(());
    };
    for (s, m) in all {
        if let Some(what) = m0.identity().mismatch(&m.identity()) {
            return Err(StudyError::Inconsistent {
                first: first.path.display().to_string(),
                second: s.path.display().to_string(),
                what: what.into(),
            });
        }
    }
    Ok(())
}

/// Missions of shard `index` of `count` in a study of `total` missions.
fn shard_size(index: usize, count: usize, total: usize) -> usize {
    if total < index {
        0
    } else {
        (total - index) / count + 1
    }
}

type StudyKey = (usize, usize, Option<String>);

/// The missing shards of every sharded study among `sets`; a manifest whose
/// shard does not hold the missions it should is an error.
fn shard_gaps(sets: &[ResultSet]) -> Result<Vec<Gap>, StudyError> {
    let mut studies: BTreeMap<StudyKey, (BTreeSet<usize>, Vec<String>)> = BTreeMap::new();
    for (s, m) in with_manifest(sets) {
        let (i, n, total) = (m.shard.index, m.shard.count, m.missions_total);
        if m.inputs.len() != shard_size(i, n, total) {
            return Err(StudyError::Corrupt {
                path: s.path.join("manifest.json").display().to_string(),
                reason: format!(
                    "shard {} lists {} missions, but shard {} of a study of {total} missions \
                     holds {}; the manifest does not belong to this study folder",
                    m.shard,
                    m.inputs.len(),
                    m.shard,
                    shard_size(i, n, total)
                ),
            });
        }
        let key = (n, total, m.all_missions_fnv1a64.clone());
        let entry = studies.entry(key).or_default();
        entry.0.insert(i);
        entry.1.push(s.path.display().to_string());
    }
    let mut gaps = Vec::new();
    for ((count, total, _), (present, folders)) in &studies {
        let missing: Vec<usize> = (1..=*count).filter(|i| !present.contains(i)).collect();
        if missing.is_empty() {
            continue;
        }
        let other_lists = studies.keys().filter(|k| k.0 == *count).count() - 1;
        gaps.push(Gap::MissingShards {
            folders: folders.clone(),
            count: *count,
            missions: missing.iter().map(|&i| shard_size(i, *count, *total)).sum(),
            missing,
            total: *total,
            other_lists,
        });
    }
    Ok(gaps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_sizes_add_up_to_the_study() {
        for total in 0..20 {
            for n in 1..6 {
                let sum: usize = (1..=n).map(|i| shard_size(i, n, total)).sum();
                assert_eq!(sum, total, "{total} in {n}");
                let ids: Vec<usize> = (0..total).collect();
                for i in 1..=n {
                    let s = super::super::Shard::new(i, n).unwrap();
                    assert_eq!(s.select(&ids).len(), shard_size(i, n, total));
                }
            }
        }
    }

    #[test]
    fn a_gap_names_the_missing_shards_and_their_missions() {
        let g = Gap::MissingShards {
            folders: vec!["s/1".into(), "s/2".into()],
            count: 4,
            missing: vec![3, 4],
            missions: 5,
            total: 10,
            other_lists: 0,
        };
        assert_eq!(
            g.to_string(),
            "shards 3/4, 4/4 of the study in s/1, s/2 are missing (5 of its 10 missions)"
        );
    }
}
