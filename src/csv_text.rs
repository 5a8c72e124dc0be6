//! CSV text in memory: rows of a serde type to a CSV string with a header,
//! and back. Every CSV that h2hev writes whole (fronts, trajectories, study
//! rows, analysis tables) goes through here, so they share one dialect:
//! comma-separated, a header line, fields trimmed on reading.

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The rows as CSV with a header line (the field names of `T`); floats in
/// their shortest round-trip form.
pub fn to_csv<T: Serialize>(rows: impl IntoIterator<Item = T>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).expect("serialising to memory cannot fail");
    }
    finish(w)
}

/// The CSV text of a writer that wrote to memory.
pub fn finish(w: csv::Writer<Vec<u8>>) -> String {
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Reads rows of `T` from CSV text with a header (fields trimmed); the error
/// says what is wrong with its line, for the caller to name the file.
pub fn parse_rows<T: DeserializeOwned>(text: &str) -> Result<Vec<T>, String> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    rdr.deserialize()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Serialize, Deserialize, Debug, PartialEq)]
    struct Row {
        name: String,
        value: f64,
    }

    #[test]
    fn rows_round_trip_and_bad_lines_are_named() {
        let rows = vec![
            Row {
                name: "a".into(),
                value: 0.1,
            },
            Row {
                name: "b, c".into(),
                value: -2.5e-7,
            },
        ];
        let text = to_csv(&rows);
        assert_eq!(text, "name,value\na,0.1\n\"b, c\",-2.5e-7\n");
        assert_eq!(parse_rows::<Row>(&text).unwrap(), rows);
        let err = parse_rows::<Row>("name,value\na, x \n").unwrap_err();
        assert!(err.contains("line 2") || err.contains("record 1"), "{err}");
    }
}
