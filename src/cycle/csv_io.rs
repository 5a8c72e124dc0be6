//! Cycle CSV reading and writing.
//!
//! Format: lines starting with `#` are comments; `# key: value` comments are
//! metadata (kept in order, wherever they appear; other comments are ignored).
//! Blank lines are skipped. The first other line is the header, in h2hev's
//! names (units in the names: `time_s` (required), exactly one of `speed_mps`
//! / `speed_kmh` (required), at most one of `altitude_m` / `grade_pct`) or
//! FASTSim's (see [`super::header`]). Other columns are not read; each gives
//! a [`ReadWarning`]. Fields are separated by commas and may be wrapped in
//! double quotes (`""` inside quotes is a quote); a field cannot span lines.

use std::io::Read;
use std::path::Path;

use super::error::{CycleError, Location};
use super::header::{self, Dialect, Header};
use super::input::{self, parse_metadata, parse_number, Layout, RawColumns};
use super::units::{MAX_COLUMNS, MAX_METADATA, MAX_SAMPLES};
use super::warning::ReadWarning;
use super::Cycle;
use crate::textfile;

/// A cycle read from CSV text, its dialect and the warnings of its header.
pub(super) struct ParsedCsv {
    pub cycle: Cycle,
    pub dialect: Dialect,
    pub warnings: Vec<ReadWarning>,
}

impl Cycle {
    /// Reads and validates a cycle CSV file; the name is the file stem.
    pub fn read_csv(path: &Path) -> Result<Cycle, CycleError> {
        let source_name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|cause| CycleError::Io {
            path: source_name.clone(),
            cause,
        })?;
        Cycle::from_reader(&source_name, file)
    }

    /// Reads and validates a cycle CSV (h2hev's or FASTSim's header) from
    /// `reader`. `source_name` appears in every error message; its file stem
    /// becomes the cycle name. At most [`MAX_FILE_BYTES`](super::MAX_FILE_BYTES) are read, so memory
    /// stays bounded whatever the input. The warnings about columns that are
    /// not read are dropped: files from users go through
    /// [`super::read_cycle`], which returns them.
    pub fn from_reader<R: Read>(source_name: &str, reader: R) -> Result<Cycle, CycleError> {
        let bytes = input::read_bytes(source_name, reader)?;
        Ok(parse(source_name, input::decode(source_name, &bytes)?)?.cycle)
    }

    /// Writes the cycle as CSV (see [`Cycle::to_csv_string`]).
    pub fn write_csv(&self, path: &Path) -> Result<(), CycleError> {
        std::fs::write(path, self.to_csv_string()).map_err(|cause| CycleError::Io {
            path: path.display().to_string(),
            cause,
        })
    }

    /// The cycle as CSV text: metadata as `# key: value` lines, then the header
    /// `time_s,speed_mps[,altitude_m|grade_pct]` and one line per sample.
    ///
    /// Numbers use Rust's shortest round-trip formatting, so reading the text
    /// back gives the same `f64` values. Line breaks in metadata become spaces
    /// and `:` in keys becomes `_`, so that every entry reads back as written
    /// (up to surrounding whitespace).
    pub fn to_csv_string(&self) -> String {
        let mut out = String::new();
        for (key, value) in &self.metadata {
            let key = one_line(key).replace(':', "_");
            out.push_str(&format!("# {}: {}\n", key.trim(), one_line(value).trim()));
        }
        let profile = self.profile();
        out.push_str("time_s,speed_mps");
        if let Some((kind, _)) = profile {
            out.push(',');
            out.push_str(kind.column());
        }
        out.push('\n');
        for i in 0..self.len() {
            out.push_str(&format!("{},{}", self.time_s[i], self.speed_mps[i]));
            if let Some((_, values)) = profile {
                out.push_str(&format!(",{}", values[i]));
            }
            out.push('\n');
        }
        out
    }
}

fn one_line(s: &str) -> String {
    s.replace(['\r', '\n'], " ")
}

/// Parses and validates CSV text.
pub(super) fn parse(source_name: &str, text: &str) -> Result<ParsedCsv, CycleError> {
    let mut metadata = Vec::new();
    let mut header: Option<(Header, Vec<ReadWarning>)> = None;
    let mut raw = RawColumns::default();
    for (index, line) in textfile::lines(text).enumerate() {
        let line_no = index + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        let at = Location {
            source_name: source_name.to_string(),
            line: Some(line_no),
            sample: raw.lines.len(),
        };
        if let Some(comment) = trimmed.strip_prefix('#') {
            metadata.extend(parse_metadata(comment));
            if metadata.len() > MAX_METADATA {
                return Err(CycleError::TooManyMetadata { at });
            }
            continue;
        }
        match &header {
            None => header = Some(parse_header(at, trimmed)?),
            Some((h, _)) => parse_row(h, at, trimmed, &mut raw)?,
        }
    }
    let (header, warnings) = header.ok_or_else(|| CycleError::NoHeader {
        source_name: source_name.to_string(),
    })?;
    let layout = Layout {
        line: header.line,
        time_name: header.time.1,
        speed: (header.speed.1, header.speed.2),
        profile: header.profile.map(|(_, unit, name)| (unit, name)),
    };
    Ok(ParsedCsv {
        cycle: input::build(source_name, metadata, &layout, raw)?,
        dialect: header.dialect,
        warnings,
    })
}

/// Number of fields of one line (commas outside double quotes, plus one),
/// counted without allocating.
fn count_fields(line: &str) -> usize {
    let mut quoted = false;
    1 + line
        .chars()
        .filter(|&c| {
            if c == '"' {
                quoted = !quoted;
            }
            c == ',' && !quoted
        })
        .count()
}

/// Splits one line into fields, honouring double quotes.
fn split_fields(line: &str) -> Vec<String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            _ => field.push(c),
        }
    }
    fields.push(field);
    fields.into_iter().map(|f| f.trim().to_string()).collect()
}

fn parse_header(at: Location, line: &str) -> Result<(Header, Vec<ReadWarning>), CycleError> {
    let found = count_fields(line);
    if found > MAX_COLUMNS {
        return Err(CycleError::TooManyColumns { at, found });
    }
    header::resolve(&at, &split_fields(line))
}

fn parse_row(h: &Header, at: Location, line: &str, raw: &mut RawColumns) -> Result<(), CycleError> {
    if raw.lines.len() >= MAX_SAMPLES {
        return Err(CycleError::TooManySamples { at });
    }
    let found = count_fields(line);
    if found != h.width {
        return Err(CycleError::FieldCount {
            at,
            expected: h.width,
            found,
        });
    }
    let fields = split_fields(line);
    let number = |col: usize, name| parse_number(&at, name, &fields[col]);
    raw.time_s.push(number(h.time.0, h.time.1)?);
    raw.speed.push(number(h.speed.0, h.speed.2)?);
    if let Some((col, _, name)) = h.profile {
        raw.profile.push(number(col, name)?);
    }
    raw.lines.push(at.line.unwrap_or(0));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const FILE: &str = "cycles/x.csv";

    fn read(text: &str) -> Result<Cycle, CycleError> {
        Cycle::from_reader(FILE, text.as_bytes())
    }

    /// Asserts the error message names the file, `line <n>` and contains all `parts`.
    fn assert_error(text: &str, line: usize, parts: &[&str]) -> CycleError {
        let err = read(text).expect_err("input must be rejected");
        let msg = err.to_string();
        assert!(msg.contains(FILE), "no file name in: {msg}");
        assert!(
            msg.contains(&format!("line {line}")),
            "no line {line} in: {msg}"
        );
        for part in parts {
            assert!(msg.contains(part), "no `{part}` in: {msg}");
        }
        err
    }

    #[test]
    fn reads_metadata_units_profile_and_ignores_extra_columns() {
        let text = "# source: test\n# plain comment\n\ntime_s,speed_kmh,note,altitude_m\n\
                    0,0,\"a, b\",100\n1,18,x,101.5\n";
        let c = read(text).unwrap();
        assert_eq!(c.name, "x");
        assert_eq!(c.metadata, vec![("source".into(), "test".into())]);
        assert!((c.speed_mps[1] - 5.0).abs() < 1e-12);
        assert!((c.altitude_m.as_ref().unwrap()[1] - 101.5).abs() < 1e-12);
        assert!(c.grade_pct.is_none());
    }

    #[test]
    fn error_missing_time_column_lists_found_and_accepted() {
        let text = "# a: b\nstamp,speed_kmh\n0,0\n1,1\n";
        assert_error(text, 2, &["no time column", "[stamp, speed_kmh]", "time_s"]);
        let text = "t,speed_kmh\n0,0\n1,1\n";
        assert_error(
            text,
            1,
            &["column `t` holds the time without a unit", "time_s"],
        );
    }

    #[test]
    fn error_missing_speed_column_lists_found_and_accepted() {
        let text = "time_s,v\n0,0\n1,1\n";
        assert_error(
            text,
            1,
            &["no speed column", "[time_s, v]", "speed_mps, speed_kmh"],
        );
    }

    #[test]
    fn error_both_speed_columns() {
        let text = "time_s,speed_kmh,speed_mps\n0,0,0\n";
        assert_error(text, 1, &["speed_kmh and speed_mps", "only one"]);
    }

    #[test]
    fn error_both_altitude_and_grade() {
        let text = "# a: b\n# c: d\ntime_s,speed_mps,grade_pct,altitude_m\n0,0,1,2\n";
        assert_error(text, 3, &["grade_pct and altitude_m", "only one"]);
    }

    #[test]
    fn error_non_monotone_time() {
        let text = "time_s,speed_kmh\n0,0\n1,1\n1,2\n";
        assert_error(
            text,
            4,
            &["column time_s", "value 1", "previous time 1", "increasing"],
        );
    }

    #[test]
    fn error_nan_value() {
        let text = "time_s,speed_mps,altitude_m\n0,0,1\n1,1,NaN\n";
        assert_error(text, 3, &["column altitude_m", "value NaN", "not finite"]);
    }

    #[test]
    fn error_non_numeric_text_is_quoted() {
        let text = "# source: s\ntime_s,speed_kmh\n0,0\n1,fast\n";
        assert_error(text, 4, &["column speed_kmh", "\"fast\"", "not a number"]);
    }

    #[test]
    fn error_negative_speed_matches_documented_message() {
        let mut text = String::from("# source: s\n");
        text.push_str("time_s,speed_kmh\n");
        for t in 0..14 {
            text.push_str(&format!("{t},0\n"));
        }
        text.push_str("14,-3\n");
        let err = assert_error(&text, 17, &[]);
        assert_eq!(
            err.to_string(),
            "cycles/x.csv line 17, column speed_kmh: value -3 is negative; \
             expected a speed in [0, 250] km/h"
        );
    }

    #[test]
    fn error_speed_above_250_kmh() {
        let text = "time_s,speed_mps\n0,70\n1,70\n";
        assert_error(
            text,
            2,
            &[
                "column speed_mps",
                "value 70",
                "above the maximum",
                "69.444] m/s",
            ],
        );
    }

    #[test]
    fn error_impossible_acceleration_names_times_and_speeds() {
        let text = "time_s,speed_kmh\n0,0\n1,10\n2,40\n";
        assert_error(
            text,
            4,
            &[
                "from 10 to 40 km/h",
                "t = 1 s and t = 2 s",
                "8.33333 m/s²",
                "<= 6 m/s²",
            ],
        );
    }

    #[test]
    fn error_wrong_field_count() {
        let text = "time_s,speed_kmh\n0,0\n1\n";
        assert_error(text, 3, &["found 1 fields", "expected 2"]);
    }

    #[test]
    fn error_too_few_samples_and_no_header() {
        assert_error("time_s,speed_kmh\n0,0\n", 2, &["1 sample", "at least 2"]);
        let err = read("# only: comments\n").unwrap_err();
        assert!(err.to_string().contains(FILE) && err.to_string().contains("no header"));
    }

    fn assert_same(a: &Cycle, b: &Cycle) {
        let close = |x: &[f64], y: &[f64]| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| (p - q).abs() <= 1e-9)
        };
        assert_eq!(a.metadata, b.metadata);
        assert!(close(&a.time_s, &b.time_s));
        assert!(close(&a.speed_mps, &b.speed_mps));
        let opt = |x: &Option<Vec<f64>>, y: &Option<Vec<f64>>| match (x, y) {
            (Some(x), Some(y)) => close(x, y),
            (None, None) => true,
            _ => false,
        };
        assert!(opt(&a.altitude_m, &b.altitude_m));
        assert!(opt(&a.grade_pct, &b.grade_pct));
    }

    #[test]
    fn round_trip_through_file() {
        let c = Cycle::new(
            "rt",
            vec![0.0, 0.5, 1.7],
            vec![1.0, 4.0 / 3.0, 9.0 / 7.0],
            None,
            Some(vec![0.1, -2.5, 1e-7]),
        )
        .unwrap()
        .with_metadata("source", "unit test")
        .with_metadata("seed", "42");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rt.csv");
        c.write_csv(&path).unwrap();
        let back = Cycle::read_csv(&path).unwrap();
        assert_eq!(back.name, "rt");
        assert_same(&c, &back);
    }

    fn valid_cycle() -> impl Strategy<Value = Cycle> {
        let steps = prop::collection::vec((0.05f64..5.0, -5.9f64..5.9, -100f64..3000.0), 1..60);
        let meta = prop::collection::vec(("[a-z_]{1,8}", "[A-Za-z0-9 ,._/-]{0,20}"), 0..4);
        let start = (0.0f64..100.0, 0.0f64..40.0);
        (start, steps, 0u8..3, meta)
            .prop_map(|((t0, v0), steps, profile, meta)| {
                let (mut t, mut v, mut z) = (vec![t0], vec![v0], vec![500.0]);
                for (dt, a, alt) in steps {
                    t.push(t[t.len() - 1] + dt);
                    v.push((v[v.len() - 1] + a * dt).clamp(0.0, 69.0));
                    z.push(alt);
                }
                let (alt, grade) = match profile {
                    0 => (None, None),
                    1 => (Some(z), None),
                    _ => (None, Some(z.iter().map(|x| x / 100.0).collect())),
                };
                let mut c = Cycle::new("p", t, v, alt, grade).unwrap();
                c.metadata = meta
                    .into_iter()
                    .map(|(k, v)| (k, v.trim().to_string()))
                    .collect();
                c
            })
            .prop_filter("a file must cover a distance", |c| {
                c.distance_m() >= super::super::units::MIN_DISTANCE_M
            })
    }

    proptest! {
        #[test]
        fn any_valid_cycle_round_trips(c in valid_cycle()) {
            let back = Cycle::from_reader("p.csv", c.to_csv_string().as_bytes()).unwrap();
            assert_same(&c, &back);
        }
    }
}
