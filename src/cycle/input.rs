//! What every cycle reader shares: bounded reading and decoding of the
//! bytes, numbers and metadata from text, and the validated build of a
//! [`Cycle`] from the columns as a file gives them.

use std::io::Read;
use std::path::Path;

use super::error::{CycleError, Location};
use super::units::{ProfileKind, ProfileUnit, SpeedUnit, MAX_FILE_BYTES};
use super::validate::{self, Columns, Profile};
use super::Cycle;
use crate::textfile;

/// Columns as read, in file units, with the physical line of every sample.
#[derive(Default)]
pub(super) struct RawColumns {
    pub lines: Vec<usize>,
    pub time_s: Vec<f64>,
    pub speed: Vec<f64>,
    pub profile: Vec<f64>,
}

/// Names and units of the columns of a file.
pub(super) struct Layout {
    /// Line for messages about the whole file (the header, or the first line).
    pub line: usize,
    pub time_name: &'static str,
    pub speed: (SpeedUnit, &'static str),
    pub profile: Option<(ProfileUnit, &'static str)>,
}

/// At most [`MAX_FILE_BYTES`] of `reader`, else an error naming the source.
pub(super) fn read_bytes<R: Read>(source_name: &str, reader: R) -> Result<Vec<u8>, CycleError> {
    textfile::read_limited(reader, MAX_FILE_BYTES)
        .map_err(|cause| CycleError::Io {
            path: source_name.to_string(),
            cause,
        })?
        .ok_or_else(|| CycleError::TooLarge {
            source_name: source_name.to_string(),
        })
}

/// The bytes as UTF-8 text without a byte order mark, else an error naming
/// the line and byte of the first bad byte.
pub(super) fn decode<'a>(source_name: &str, bytes: &'a [u8]) -> Result<&'a str, CycleError> {
    let text = textfile::decode(bytes).map_err(|at| CycleError::NotUtf8 {
        source_name: source_name.to_string(),
        at,
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// `key: value` metadata from a line starting with `#` (after it), `None`
/// for a plain comment.
pub(super) fn parse_metadata(comment: &str) -> Option<(String, String)> {
    let (key, value) = comment.split_once(':')?;
    let key = key.trim();
    if key.is_empty() {
        return None;
    }
    Some((key.to_string(), value.trim().to_string()))
}

/// A decimal number, else an error naming the location, column and text.
pub(super) fn parse_number(
    at: &Location,
    column: &'static str,
    text: &str,
) -> Result<f64, CycleError> {
    text.parse::<f64>().map_err(|_| CycleError::NotANumber {
        at: at.clone(),
        column,
        text: text.to_string(),
    })
}

/// Validates the raw columns in file units, then converts them to the
/// cycle's units (speed in m/s, altitude in m or grade in %).
pub(super) fn build(
    source_name: &str,
    metadata: Vec<(String, String)>,
    layout: &Layout,
    raw: RawColumns,
) -> Result<Cycle, CycleError> {
    let (unit, speed_name) = layout.speed;
    let cols = Columns {
        time_s: &raw.time_s,
        time_name: layout.time_name,
        speed: &raw.speed,
        speed_unit: unit,
        speed_name,
        profile: layout.profile.map(|(unit, name)| Profile {
            unit,
            name,
            values: raw.profile.as_slice(),
        }),
    };
    let at = |i: usize| Location {
        source_name: source_name.to_string(),
        line: Some(raw.lines.get(i).copied().unwrap_or(layout.line)),
        sample: i,
    };
    validate::validate(&cols, &at)?;
    validate::check_distance(&cols, &at)?;
    let speed_mps = match unit {
        SpeedUnit::MetresPerSecond => raw.speed,
        SpeedUnit::KilometresPerHour => raw.speed.iter().map(|v| v / 3.6).collect(),
    };
    let (altitude_m, grade_pct) = split_profile(layout.profile.map(|p| p.0), raw.profile);
    Ok(Cycle {
        name: stem(source_name),
        metadata,
        time_s: raw.time_s,
        speed_mps,
        altitude_m,
        grade_pct,
    })
}

/// The profile column in the cycle's units, as `(altitude_m, grade_pct)`;
/// metres and percent are kept as read.
fn split_profile(
    unit: Option<ProfileUnit>,
    values: Vec<f64>,
) -> (Option<Vec<f64>>, Option<Vec<f64>>) {
    let Some(unit) = unit else {
        return (None, None);
    };
    let stored = match unit {
        ProfileUnit::Metres | ProfileUnit::Percent => values,
        _ => values.into_iter().map(|x| unit.to_stored(x)).collect(),
    };
    match unit.kind() {
        ProfileKind::AltitudeM => (Some(stored), None),
        ProfileKind::GradePct => (None, Some(stored)),
    }
}

/// The file stem of a source name (the name of its cycle).
fn stem(source_name: &str) -> String {
    Path::new(source_name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| source_name.to_string())
}
