//! The missions of a study's inputs: cycle files, folders of cycle files and
//! `index.csv` files, as [`MissionInput`]s sorted by id.

use super::{io_err, StudyError};
use crate::cycle::index::parse_index_lines;
use crate::cycle::{folder_entry, CYCLE_EXTENSIONS, INDEX_FILE};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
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

/// A file or folder of a folder input that is not read, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// The path.
    pub path: PathBuf,
    /// Why it is not a mission.
    pub reason: String,
}

/// The missions of a study's inputs and what their folders hold besides.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Inputs {
    /// The missions, sorted by id.
    pub missions: Vec<MissionInput>,
    /// Entries of folder inputs that are not read, by path.
    pub skipped: Vec<Skipped>,
}

fn stem(path: &Path) -> Option<String> {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(str::to_string)
}

/// Missions of an `index.csv` ([`crate::cycle::index`]): column
/// `mission_id`, each id once; the cycle of mission `m` is the file `m.csv`
/// next to the index (not a link to a file elsewhere, [`check_inside`]).
pub fn read_index(path: &Path) -> Result<Vec<MissionInput>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let bad = |reason: String| StudyError::Index {
        path: path.display().to_string(),
        reason,
    };
    let rows = parse_index_lines(&text, &["mission_id"]).map_err(|e| bad(e.to_string()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut lines: HashMap<String, u64> = HashMap::with_capacity(rows.len());
    let mut out = Vec::with_capacity(rows.len());
    for (line, row) in rows {
        let id = row.mission_id;
        check_id(&id).map_err(|r| bad(format!("line {line}: {r}")))?;
        if let Some(first) = lines.insert(id.clone(), line) {
            return Err(bad(format!(
                "mission id `{id}` is on line {first} and on line {line}; list every mission once"
            )));
        }
        let file = dir.join(format!("{id}.csv"));
        check_inside(dir, &file)?;
        out.push(MissionInput { path: file, id });
    }
    Ok(out)
}

/// Refuses a cycle file of a folder (or of an index) that is a symbolic
/// link to a file outside that folder, or to nothing: a folder's missions
/// are the files in it. Links within the folder are followed.
fn check_inside(dir: &Path, file: &Path) -> Result<(), StudyError> {
    let is_link = std::fs::symlink_metadata(file).is_ok_and(|m| m.file_type().is_symlink());
    if !is_link {
        return Ok(());
    }
    let folder = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let target = file.canonicalize();
    if let (Ok(t), Ok(d)) = (&target, folder.canonicalize()) {
        if t.starts_with(&d) {
            return Ok(());
        }
    }
    Err(StudyError::LinkOutside {
        path: file.display().to_string(),
        target: target.map_or_else(
            |_| "a file that does not exist".into(),
            |t| t.display().to_string(),
        ),
        folder: folder.display().to_string(),
    })
}

/// The missions of the inputs, sorted by id: cycle files, folders (every
/// cycle file in it, see [`folder_entry`], except `index.csv`; the other
/// entries are listed in [`Inputs::skipped`]) or `index.csv` files. The same
/// file given twice counts once; two files with the same stem are an error.
pub fn collect_inputs(paths: &[PathBuf]) -> Result<Inputs, StudyError> {
    let mut all = Vec::new();
    let mut skipped = Vec::new();
    for p in paths {
        if p.is_dir() {
            let (missions, rest) = folder_inputs(p)?;
            all.extend(missions);
            skipped.extend(rest);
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
        return Err(StudyError::NoInputs { skipped });
    }
    skipped.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(Inputs {
        missions: out,
        skipped,
    })
}

/// The cycle files of a folder (by file name) and its other entries; a
/// link to a file outside the folder is refused ([`check_inside`]).
fn folder_inputs(dir: &Path) -> Result<(Vec<MissionInput>, Vec<Skipped>), StudyError> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for path in entries.iter().filter(|p| has_cycle_extension(p)) {
        check_inside(dir, path)?;
    }
    let mut missions = Vec::new();
    let mut skipped = Vec::new();
    for path in entries {
        match folder_mission(&path) {
            Ok(m) => missions.push(m),
            Err(reason) => skipped.push(Skipped { path, reason }),
        }
    }
    Ok((missions, skipped))
}

/// Whether a path ends in one of the [`CYCLE_EXTENSIONS`] and is not an index.
fn has_cycle_extension(path: &Path) -> bool {
    let ext = path.extension().and_then(|e| e.to_str());
    let is_index = path.file_name().and_then(|n| n.to_str()) == Some(INDEX_FILE);
    !is_index && ext.is_some_and(|e| CYCLE_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}

/// The mission of one entry of a folder, or why it is none.
fn folder_mission(path: &Path) -> Result<MissionInput, String> {
    let name = path.file_name().and_then(|n| n.to_str());
    if path.is_dir() {
        return Err("a folder (folders are not searched recursively)".into());
    }
    if name == Some(INDEX_FILE) {
        return Err(format!(
            "the folder's {INDEX_FILE} (give it as an input to evaluate the missions it lists)"
        ));
    }
    if !path.is_file() {
        return Err("not a regular file".into());
    }
    folder_entry(path)?;
    let id = stem(path).ok_or("the file name is not valid UTF-8")?;
    check_id(&id)?;
    Ok(MissionInput {
        id,
        path: path.to_path_buf(),
    })
}

/// The family of a mission: the metadata value `network`, else `family`
/// (looked up by `meta`), else the name of the folder holding its cycle file.
pub fn family_from(meta: impl Fn(&str) -> Option<String>, path: &Path) -> String {
    meta("network")
        .or_else(|| meta("family"))
        .or_else(|| {
            path.canonicalize()
                .ok()
                .and_then(|p| p.parent().and_then(|d| d.file_name()).map(|n| n.to_owned()))
                .and_then(|n| n.to_str().map(str::to_string))
        })
        .unwrap_or_default()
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
    fn a_folder_reads_csv_and_fcd_files_and_lists_the_rest_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
        write("a.csv", "time_s,speed_mps\n0,0\n1,1\n");
        write(
            "b.fcd.xml",
            "<?xml version=\"1.0\"?>\n<fcd-export>\n</fcd-export>\n",
        );
        write(
            "net.net.xml",
            "<?xml version=\"1.0\"?>\n<net version=\"1.20\">\n</net>\n",
        );
        write("notes.txt", "x");
        write(".hidden.csv", "x");
        write(INDEX_FILE, "mission_id\na\n");
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        let inputs = collect_inputs(&[dir.path().to_path_buf()]).unwrap();
        let ids: Vec<&str> = inputs.missions.iter().map(|m| m.id.as_str()).collect();
        assert_eq!(ids, ["a", "b.fcd"]);
        let skipped: Vec<(String, &str)> = inputs
            .skipped
            .iter()
            .map(|s| {
                let name = s.path.file_name().unwrap().to_string_lossy().into_owned();
                (name, s.reason.as_str())
            })
            .collect();
        assert_eq!(skipped.len(), 5, "{skipped:?}");
        let reason = |n: &str| skipped.iter().find(|(name, _)| name == n).unwrap().1;
        assert!(reason(".hidden.csv").contains("cannot name a file"));
        assert!(reason(INDEX_FILE).contains("give it as an input"));
        assert!(reason("net.net.xml").contains("root element is <net>"));
        assert!(reason("notes.txt").contains("extension `.txt` is not a cycle format"));
        assert!(reason("sub").contains("not searched recursively"));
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
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn a_mission_listed_twice_in_an_index_names_both_lines() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(INDEX_FILE);
        std::fs::write(&p, "# set\nmission_id\nm1\nm2\nm1\n").unwrap();
        let e = read_index(&p).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: mission id `m1` is on line 3 and on line 5; list every mission once",
                p.display()
            )
        );
    }

    #[cfg(unix)]
    #[test]
    fn links_to_files_outside_the_folder_are_refused() {
        use std::os::unix::fs::symlink;
        let tmp = tempfile::tempdir().unwrap();
        let (set, elsewhere) = (tmp.path().join("set"), tmp.path().join("elsewhere"));
        std::fs::create_dir_all(&set).unwrap();
        std::fs::create_dir_all(&elsewhere).unwrap();
        std::fs::write(set.join("a.csv"), "x").unwrap();
        std::fs::write(elsewhere.join("secret.csv"), "x").unwrap();
        symlink(set.join("a.csv"), set.join("b.csv")).unwrap();
        let ids: Vec<String> = folder_inputs(&set)
            .unwrap()
            .0
            .into_iter()
            .map(|m| m.id)
            .collect();
        assert_eq!(ids, ["a", "b"], "a link inside the folder is a mission");
        symlink(elsewhere.join("secret.csv"), set.join("c.csv")).unwrap();
        let e = folder_inputs(&set).unwrap_err().to_string();
        let target = elsewhere.join("secret.csv").canonicalize().unwrap();
        assert!(
            e.starts_with(&format!(
                "{} is a symbolic link to {}, outside {}",
                set.join("c.csv").display(),
                target.display(),
                set.display()
            )),
            "{e}"
        );
        std::fs::remove_file(set.join("c.csv")).unwrap();
        symlink(tmp.path().join("gone.csv"), set.join("d.csv")).unwrap();
        let e = folder_inputs(&set).unwrap_err().to_string();
        assert!(e.contains("a file that does not exist"), "{e}");
        std::fs::remove_file(set.join("d.csv")).unwrap();
        symlink(elsewhere.join("secret.csv"), set.join("secret.csv")).unwrap();
        std::fs::write(set.join(INDEX_FILE), "mission_id\na\nsecret\n").unwrap();
        let e = read_index(&set.join(INDEX_FILE)).unwrap_err().to_string();
        assert!(e.contains("secret.csv is a symbolic link"), "{e}");
    }
}
