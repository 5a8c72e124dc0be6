//! Merging result sets (e.g. shards) into one: every (mission, arch) once.

use crate::study::{rows_to_csv, MissingRow, ResultSet, TableRow};
use crate::vehicle::Arch;
use std::collections::BTreeMap;

/// Errors of merging result sets.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// Two result sets disagree on a (mission, arch) row.
    #[error("mission `{mission}`, {arch}: {first} and {second} hold different results for it; they come from different studies")]
    Conflict {
        /// Mission id.
        mission: String,
        /// Architecture.
        arch: Arch,
        /// First source.
        first: String,
        /// Second source.
        second: String,
    },
}

/// Merged result sets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Merged {
    /// Rows sorted by mission id, each mission's architectures in their
    /// order of appearance.
    pub rows: Vec<TableRow>,
    /// The (mission, arch) pairs that no set has a row for, sorted, each once.
    pub missing: Vec<MissingRow>,
}

/// Merges result sets. The same (mission, arch) in two sets must hold
/// byte-identical values; it then appears once. A pair that one set lacks
/// (a failed mission) and another holds counts as held.
pub fn merge_results(sets: Vec<ResultSet>) -> Result<Merged, TableError> {
    let mut seen: BTreeMap<(String, Arch), (String, String)> = BTreeMap::new();
    let mut out = Merged::default();
    for set in sets {
        for r in set.rows {
            let text = rows_to_csv(std::slice::from_ref(&r.row));
            let key = (r.row.key.mission_id.clone(), r.row.key.arch);
            match seen.get(&key) {
                Some((_, t)) if *t == text => {}
                Some((first, _)) => {
                    return Err(TableError::Conflict {
                        mission: key.0,
                        arch: key.1,
                        first: first.clone(),
                        second: set.source,
                    })
                }
                None => {
                    seen.insert(key, (set.source.clone(), text));
                    out.rows.push(r);
                }
            }
        }
        out.missing.extend(set.missing);
    }
    out.rows
        .sort_by(|a, b| a.row.key.mission_id.cmp(&b.row.key.mission_id));
    out.missing
        .retain(|m| !seen.contains_key(&(m.mission_id.clone(), m.arch)));
    out.missing.sort();
    out.missing
        .dedup_by(|a, b| a.mission_id == b.mission_id && a.arch == b.arch);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{missing, trow};
    use super::*;
    use crate::study::NoRow;

    fn set(source: &str, rows: Vec<TableRow>, missing: Vec<MissingRow>) -> ResultSet {
        ResultSet {
            path: source.into(),
            source: source.into(),
            manifest: None,
            rows,
            missing,
            unfinished: None,
        }
    }

    #[test]
    fn merge_dedupes_equal_rows_and_rejects_conflicts() {
        let a = trow("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true);
        let b = trow("b", "", Arch::Mixed, 0.1, 0.2, 0.9, true);
        let merged = merge_results(vec![
            set("s2", vec![b.clone()], vec![]),
            set("s1", vec![a.clone(), b.clone()], vec![]),
        ])
        .unwrap();
        assert_eq!(merged.rows, vec![a.clone(), b]);
        let mut a2 = a.clone();
        a2.row.kpis.dh2 = 0.25;
        let err =
            merge_results(vec![set("x", vec![a], vec![]), set("y", vec![a2], vec![])]).unwrap_err();
        assert!(
            err.to_string().contains("mission `a`, mixed: x and y"),
            "{err}"
        );
    }

    #[test]
    fn a_missing_pair_counts_once_and_not_where_another_set_has_its_row() {
        let a = trow("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true);
        let fail = |id: &str, src: &str| missing(id, "", Arch::Mixed, NoRow::Failed, src);
        let merged = merge_results(vec![
            set("s1", vec![], vec![fail("a", "s1/f"), fail("b", "s1/f")]),
            set("s2", vec![a], vec![fail("b", "s2/f")]),
        ])
        .unwrap();
        assert_eq!(merged.missing, vec![fail("b", "s1/f")]);
    }
}
