//! The output folder of `cycles generate`: a generated set never mixes with
//! older files. The folder must be absent or empty; with `force`, the set
//! generated there before (its `index.csv` and the cycles it lists) is
//! removed once the new set has been simulated, and files that set did not
//! write stay and are named.

use super::index::{parse_index, INDEX_FILE};
use std::path::{Path, PathBuf};

/// How many entries an error names before it counts the rest.
const NAMED_ENTRIES: usize = 5;

/// Why an output folder cannot take a new set.
#[derive(Debug, thiserror::Error)]
pub enum OutDirError {
    /// The folder holds files and `force` was not given.
    #[error(
        "{path} is not empty ({count} entries: {names}); a new set would mix with them. \
         Choose a new --out, or pass --force to replace the set generated there before"
    )]
    NotEmpty {
        /// The folder.
        path: String,
        /// How many entries it holds.
        count: usize,
        /// The first entries' names.
        names: String,
    },
    /// `force` was given, but the folder holds no generated set.
    #[error(
        "{path} holds no {INDEX_FILE}, so it is not a set `cycles generate` wrote and \
         --force removes nothing from it; choose a new --out"
    )]
    NotAGeneratedSet {
        /// The folder.
        path: String,
    },
    /// The folder or one of its files could not be read or removed.
    #[error("{path}: {cause}")]
    Io {
        /// The file or folder.
        path: String,
        /// The cause.
        cause: String,
    },
}

/// What a new set does to its output folder ([`plan_generation_out`]).
#[derive(Debug, Default, PartialEq)]
pub struct OutPlan {
    /// Files of the old set to remove (its cycles and index.csv).
    pub remove: Vec<PathBuf>,
    /// Files that stay because the old index does not list them.
    pub kept: Vec<PathBuf>,
}

impl OutPlan {
    /// Removes the old set's files.
    pub fn apply(&self) -> Result<(), OutDirError> {
        for path in &self.remove {
            std::fs::remove_file(path).map_err(|e| io(path, e))?;
        }
        Ok(())
    }
}

fn io(path: &Path, e: std::io::Error) -> OutDirError {
    OutDirError::Io {
        path: path.display().to_string(),
        cause: e.to_string(),
    }
}

/// Checks that `out` can take a new set: absent or empty is fine;
/// otherwise an error, unless `force`, whose plan removes the old set (see
/// the module docs). Nothing is removed before [`OutPlan::apply`].
pub fn plan_generation_out(out: &Path, force: bool) -> Result<OutPlan, OutDirError> {
    if !out.exists() {
        return Ok(OutPlan::default());
    }
    let entries = sorted_entries(out).map_err(|e| io(out, e))?;
    if entries.is_empty() {
        return Ok(OutPlan::default());
    }
    if !force {
        let mut names: Vec<String> = entries
            .iter()
            .take(NAMED_ENTRIES)
            .map(|p| p.file_name().unwrap_or_default().to_string_lossy().into())
            .collect();
        if entries.len() > NAMED_ENTRIES {
            names.push("…".into());
        }
        return Err(OutDirError::NotEmpty {
            path: out.display().to_string(),
            count: entries.len(),
            names: names.join(", "),
        });
    }
    let index = out.join(INDEX_FILE);
    if !index.is_file() {
        return Err(OutDirError::NotAGeneratedSet {
            path: out.display().to_string(),
        });
    }
    let text = std::fs::read_to_string(&index).map_err(|e| io(&index, e))?;
    let rows = parse_index(&text, &["mission_id"]).map_err(|e| OutDirError::Io {
        path: index.display().to_string(),
        cause: e.to_string(),
    })?;
    let mut old: Vec<PathBuf> = rows
        .iter()
        .map(|r| out.join(format!("{}.csv", r.mission_id)))
        .collect();
    old.push(index);
    let (remove, kept) = entries.into_iter().partition(|p| old.contains(p));
    Ok(OutPlan { remove, kept })
}

fn sorted_entries(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<Vec<_>>>()?;
    v.sort();
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(dir: &Path, ids: &[&str]) {
        std::fs::create_dir_all(dir).unwrap();
        let mut index = String::from("mission_id,network\n");
        for id in ids {
            std::fs::write(dir.join(format!("{id}.csv")), "time_s,speed_mps\n").unwrap();
            index.push_str(&format!("{id},monaco\n"));
        }
        std::fs::write(dir.join(INDEX_FILE), index).unwrap();
    }

    #[test]
    fn an_absent_or_empty_folder_is_ready() {
        let tmp = tempfile::tempdir().unwrap();
        assert_eq!(
            plan_generation_out(&tmp.path().join("new"), false).unwrap(),
            OutPlan::default()
        );
        assert_eq!(
            plan_generation_out(tmp.path(), false).unwrap(),
            OutPlan::default()
        );
    }

    #[test]
    fn a_folder_with_files_is_refused_naming_them() {
        let tmp = tempfile::tempdir().unwrap();
        set(tmp.path(), &["a", "b", "c", "d", "e", "f"]);
        let m = plan_generation_out(tmp.path(), false)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("7 entries: a.csv, b.csv, c.csv, d.csv, e.csv, …"),
            "{m}"
        );
        assert!(m.contains("--force"), "{m}");
        assert!(tmp.path().join("a.csv").exists(), "nothing is removed");
    }

    #[test]
    fn force_removes_the_old_set_and_keeps_other_files() {
        let tmp = tempfile::tempdir().unwrap();
        set(tmp.path(), &["a", "b"]);
        std::fs::write(tmp.path().join("notes.txt"), "mine").unwrap();
        let plan = plan_generation_out(tmp.path(), true).unwrap();
        assert_eq!(plan.remove.len(), 3);
        assert_eq!(plan.kept, vec![tmp.path().join("notes.txt")]);
        assert!(tmp.path().join(INDEX_FILE).exists(), "not before apply");
        plan.apply().unwrap();
        assert!(!tmp.path().join(INDEX_FILE).exists());
        assert!(!tmp.path().join("a.csv").exists());
        assert!(tmp.path().join("notes.txt").exists());
    }

    #[test]
    fn force_on_a_folder_without_an_index_removes_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("data.csv"), "x").unwrap();
        let m = plan_generation_out(tmp.path(), true)
            .unwrap_err()
            .to_string();
        assert!(m.contains("holds no index.csv"), "{m}");
        assert!(tmp.path().join("data.csv").exists());
    }
}
