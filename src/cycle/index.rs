//! `index.csv`, the list of a mission set: one [`IndexRow`] per mission.
//!
//! A generated set ([`super::generated`]) writes every column,
//! `mission_id,network,seed,duration_s,distance_m,elevation_gain_m,stops`,
//! formatted as `scripts/sumo_bridge.py` writes them (`%.0f` for the
//! duration, `%.3f` for the distances, no quoting); a hand-written index may
//! hold only `mission_id`. Readers name the columns they need
//! ([`parse_index`]); the cycle of mission `m` is the file `m.csv` next to
//! the index.

use super::pyfmt::fixed;
use serde::{Deserialize, Serialize, Serializer};

/// Name of the index file of a mission set.
pub const INDEX_FILE: &str = "index.csv";

/// Header of a generated `index.csv` (the columns of [`IndexRow`]).
pub const INDEX_HEADER: &str =
    "mission_id,network,seed,duration_s,distance_m,elevation_gain_m,stops";

/// One row of `index.csv`. Every column but `mission_id` may be absent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IndexRow {
    /// Mission id (the stem of its cycle file).
    pub mission_id: String,
    /// Network name.
    pub network: Option<String>,
    /// Seed of the run that generated the mission.
    pub seed: Option<u64>,
    /// Duration t_last − t_first, s.
    #[serde(serialize_with = "fixed_or_empty::<0, _>")]
    pub duration_s: Option<f64>,
    /// Distance recorded at the last sample, m.
    #[serde(serialize_with = "fixed_or_empty::<3, _>")]
    pub distance_m: Option<f64>,
    /// Positive elevation gain, m.
    #[serde(serialize_with = "fixed_or_empty::<3, _>")]
    pub elevation_gain_m: Option<f64>,
    /// Number of stops.
    pub stops: Option<usize>,
}

/// `Some(v)` with `N` decimals as Python's `%.Nf`, `None` as an empty field.
fn fixed_or_empty<const N: usize, S: Serializer>(
    value: &Option<f64>,
    s: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => s.serialize_str(&fixed(*v, N)),
        None => s.serialize_none(),
    }
}

/// What is wrong with an index text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IndexError {
    /// The header lacks a column the reader needs.
    #[error("no `{0}` column in the header")]
    MissingColumn(String),
    /// The header cannot be read.
    #[error("{0}")]
    Header(String),
    /// A row cannot be read (`row` counts the header as row 1).
    #[error("row {row}: {reason}")]
    Row {
        /// Row number.
        row: usize,
        /// What is wrong.
        reason: String,
    },
}

/// The rows of an index text (`#` comment lines skipped, fields trimmed),
/// once its header is checked to hold every column of `required`.
pub fn parse_index(text: &str, required: &[&str]) -> Result<Vec<IndexRow>, IndexError> {
    Ok(parse_index_lines(text, required)?
        .into_iter()
        .map(|(_, row)| row)
        .collect())
}

/// [`parse_index`] with the 1-based line of the text each row is on
/// (comment lines counted).
pub fn parse_index_lines(
    text: &str,
    required: &[&str],
) -> Result<Vec<(u64, IndexRow)>, IndexError> {
    // Comment lines (first byte `#`) emptied, the CSV reader skips empty
    // lines but counts them, so the lines are those of the text (its own
    // comment handling miscounts them).
    let lines: Vec<&str> = crate::textfile::lines(text)
        .map(|l| if l.starts_with('#') { "" } else { l })
        .collect();
    let text = lines.join("\n");
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| IndexError::Header(e.to_string()))?
        .clone();
    if let Some(c) = required.iter().find(|c| !headers.iter().any(|h| h == **c)) {
        return Err(IndexError::MissingColumn(c.to_string()));
    }
    rdr.records()
        .enumerate()
        .map(|(i, r)| {
            let bad = |reason: String| IndexError::Row { row: i + 2, reason };
            let record = r.map_err(|e| bad(e.to_string()))?;
            let after = record.position().map_or(1, |p| p.line());
            let line = first_filled_line(&lines, after);
            let row = record
                .deserialize(Some(&headers))
                .map_err(|e| bad(format!("{e} (line {line})")))?;
            Ok((line, row))
        })
        .collect()
}

/// The first line from `from` (1-based) on that is not empty: where a
/// record starts, as the CSV reader reports the line after the previous
/// record, before the empty lines it skips.
fn first_filled_line(lines: &[&str], from: u64) -> u64 {
    let start = from.saturating_sub(1) as usize;
    let skipped = lines
        .iter()
        .skip(start)
        .take_while(|l| l.is_empty())
        .count();
    from + skipped as u64
}

/// The text of `index.csv`: [`INDEX_HEADER`] and one line per row, the lines
/// sorted as strings.
pub fn index_csv(rows: &[IndexRow]) -> String {
    let mut lines: Vec<String> = rows.iter().map(IndexRow::line).collect();
    lines.sort();
    let mut out = String::from(INDEX_HEADER);
    out.push('\n');
    for line in lines {
        out.push_str(&line);
    }
    out
}

impl IndexRow {
    /// This row as one line of `index.csv` (with its line break).
    fn line(&self) -> String {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .quote_style(csv::QuoteStyle::Never)
            .from_writer(Vec::new());
        w.serialize(self)
            .expect("serialising to memory cannot fail");
        crate::csv_text::finish(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: &str) -> IndexRow {
        IndexRow {
            mission_id: id.into(),
            network: Some("monaco".into()),
            seed: Some(7),
            duration_s: Some(4.5),
            distance_m: Some(3.0),
            elevation_gain_m: Some(1.0104),
            stops: Some(2),
        }
    }

    #[test]
    fn rows_are_written_sorted_in_the_bridge_format_and_read_back() {
        let text = index_csv(&[row("m2"), row("m1")]);
        assert_eq!(
            text,
            format!("{INDEX_HEADER}\nm1,monaco,7,4,3.000,1.010,2\nm2,monaco,7,4,3.000,1.010,2\n")
        );
        let back = parse_index(&text, &["mission_id", "duration_s"]).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[0].mission_id, "m1");
        assert!((back[0].duration_s.unwrap() - 4.0).abs() < 1e-12);
        assert!((back[1].elevation_gain_m.unwrap() - 1.010).abs() < 1e-12);
    }

    #[test]
    fn the_header_constant_is_the_serialised_header() {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(row("m")).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text.lines().next(), Some(INDEX_HEADER));
    }

    #[test]
    fn a_hand_written_index_needs_only_the_ids() {
        let rows = parse_index(
            "# comment\nmission_id, network\n m2 ,hilly\nm0,flat\n",
            &["mission_id"],
        )
        .unwrap();
        assert_eq!(rows[0].mission_id, "m2");
        assert_eq!(rows[1].network.as_deref(), Some("flat"));
        assert_eq!(rows[1].duration_s, None);
    }

    #[test]
    fn missing_columns_and_bad_rows_are_named() {
        let e = parse_index("network\nx\n", &["mission_id"]).unwrap_err();
        assert_eq!(e, IndexError::MissingColumn("mission_id".into()));
        let e = parse_index("mission_id,duration_s\na,1\nb,fast\n", &["mission_id"]).unwrap_err();
        assert!(matches!(e, IndexError::Row { row: 3, .. }), "{e}");
        assert!(e.to_string().ends_with("(line 3)"), "{e}");
        let text = "# a set\nmission_id\r\n# more\ra\n\nb\n# last, no line break";
        let lines: Vec<u64> = parse_index_lines(text, &["mission_id"])
            .unwrap()
            .into_iter()
            .map(|(line, _)| line)
            .collect();
        assert_eq!(lines, [4, 6], "comment and blank lines are counted");
    }
}
