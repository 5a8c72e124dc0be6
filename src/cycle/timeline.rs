//! Timelines of SUMO's emissionsDrivingCycle (its `--timeline-file`):
//! `;`-separated lines `time;speed[;acceleration[;slope]]`.
//!
//! Time in s; speed in m/s, the tool's default (km/h when it runs with
//! `--kmh`, which the file does not record); the acceleration (m/s²) is not
//! read, h2hev computes it from the speed as the tool does with
//! `--compute-a`; the slope θ in degrees (the tool's `--have-slope`), grade =
//! tan θ. An optional first line names the columns; it is the only way to
//! state km/h:
//!
//! - column 1: `time_s` (or `time`, `t`: the format defines seconds);
//! - column 2: `speed_mps` or `speed_kmh` (a bare `speed` is an error: its
//!   unit is ambiguous);
//! - column 3: any name (not read);
//! - column 4: `slope_deg` (or `slope`);
//! - further columns: not read.
//!
//! Without that line the speeds are read in m/s, with a warning that says
//! how to state km/h, and a validation error then carries the same hint.
//! Lines starting with `#` are comments (`# key: value` is metadata), blank
//! lines are skipped, as in h2hev's CSV.

use super::error::{CycleError, Location};
use super::input::{self, parse_metadata, parse_number, Layout, RawColumns};
use super::units::{ProfileUnit, SpeedUnit, MAX_COLUMNS, MAX_METADATA, MAX_SAMPLES};
use super::warning::ReadWarning;
use super::Cycle;
use crate::textfile;

const SEPARATOR: char = ';';
const TIME_NAMES: [&str; 3] = ["time_s", "time", "t"];
const UNITLESS_SPEED: [&str; 3] = ["speed", "velocity", "v"];
const SLOPE_NAMES: [&str; 2] = ["slope_deg", "slope"];

/// A cycle read from a timeline and the warnings about what was not read.
pub(super) struct ParsedTimeline {
    pub cycle: Cycle,
    pub warnings: Vec<ReadWarning>,
}

/// The columns of a timeline, from its header or its first line.
struct Columns {
    width: usize,
    speed_unit: SpeedUnit,
    speed_name: &'static str,
    /// Whether the speed unit was stated by a header.
    stated: bool,
    names: Vec<String>,
}

/// Whether `text` looks like a timeline: its first line that is neither
/// blank nor a comment has a `;` and no `,`.
pub(super) fn looks_like_timeline(text: &str) -> bool {
    textfile::lines(text)
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(|l| l.contains(SEPARATOR) && !l.contains(','))
}

/// Parses and validates a timeline.
pub(super) fn parse(source_name: &str, text: &str) -> Result<ParsedTimeline, CycleError> {
    let mut metadata = Vec::new();
    let mut columns: Option<Columns> = None;
    let mut raw = RawColumns::default();
    let mut first_line = 1;
    for (index, line) in textfile::lines(text).enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        let at = Location {
            source_name: source_name.to_string(),
            line: Some(index + 1),
            sample: raw.lines.len(),
        };
        if let Some(comment) = trimmed.strip_prefix('#') {
            metadata.extend(parse_metadata(comment));
            if metadata.len() > MAX_METADATA {
                return Err(CycleError::TooManyMetadata { at });
            }
            continue;
        }
        let found = trimmed.matches(SEPARATOR).count() + 1;
        match &columns {
            Some(c) if found != c.width => {
                let expected = c.width;
                return Err(CycleError::FieldCount {
                    at,
                    expected,
                    found,
                });
            }
            None if found > MAX_COLUMNS => return Err(CycleError::TooManyColumns { at, found }),
            _ => {}
        }
        let fields: Vec<&str> = trimmed.split(SEPARATOR).map(str::trim).collect();
        match &columns {
            Some(c) => row(c, &at, &fields, &mut raw)?,
            None => {
                first_line = index + 1;
                let c = head(&at, &fields)?;
                if !c.stated {
                    row(&c, &at, &fields, &mut raw)?;
                }
                columns = Some(c);
            }
        }
    }
    let Some(c) = columns else {
        return Err(CycleError::NoHeader {
            source_name: source_name.to_string(),
        });
    };
    let layout = Layout {
        line: first_line,
        time_name: "time",
        speed: (c.speed_unit, c.speed_name),
        profile: (c.width >= 4).then_some((ProfileUnit::Degrees, "slope")),
    };
    let warnings = warnings(source_name, &c);
    let cycle =
        input::build(source_name, metadata, &layout, raw).map_err(|cause| match c.stated {
            true => cause,
            false => CycleError::AssumedSpeedUnit {
                cause: Box::new(cause),
            },
        })?;
    Ok(ParsedTimeline { cycle, warnings })
}

/// The columns from the first line: a header when its first field is not a
/// number, else SUMO's defaults (m/s).
fn head(at: &Location, fields: &[&str]) -> Result<Columns, CycleError> {
    if fields.len() < 2 {
        let found = fields.len();
        return Err(CycleError::TimelineFields {
            at: at.clone(),
            found,
        });
    }
    let names: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    if fields[0].parse::<f64>().is_ok() {
        return Ok(Columns {
            width: fields.len(),
            speed_unit: SpeedUnit::MetresPerSecond,
            speed_name: "speed",
            stated: false,
            names,
        });
    }
    check_name(at, 1, fields[0], &TIME_NAMES, "`time_s` (s)")?;
    let (speed_unit, speed_name) = speed_column(at, fields[1])?;
    if let Some(slope) = fields.get(3) {
        check_name(
            at,
            4,
            slope,
            &SLOPE_NAMES,
            "`slope_deg` (the slope in degrees)",
        )?;
    }
    Ok(Columns {
        width: fields.len(),
        speed_unit,
        speed_name,
        stated: true,
        names,
    })
}

fn check_name(
    at: &Location,
    column: usize,
    name: &str,
    accepted: &[&str],
    expected: &'static str,
) -> Result<(), CycleError> {
    if accepted.contains(&name.to_ascii_lowercase().as_str()) {
        return Ok(());
    }
    Err(CycleError::TimelineHeader {
        at: at.clone(),
        column,
        name: name.to_string(),
        expected,
    })
}

fn speed_column(at: &Location, name: &str) -> Result<(SpeedUnit, &'static str), CycleError> {
    for unit in [SpeedUnit::MetresPerSecond, SpeedUnit::KilometresPerHour] {
        if name == unit.column() {
            return Ok((unit, unit.column()));
        }
    }
    let accepted = vec!["speed_mps", "speed_kmh"];
    if UNITLESS_SPEED.contains(&name.to_ascii_lowercase().as_str()) {
        return Err(CycleError::NoUnit {
            at: at.clone(),
            name: name.to_string(),
            what: "speed",
            accepted,
        });
    }
    Err(CycleError::TimelineHeader {
        at: at.clone(),
        column: 2,
        name: name.to_string(),
        expected: "`speed_mps` (m/s) or `speed_kmh` (km/h)",
    })
}

fn row(
    c: &Columns,
    at: &Location,
    fields: &[&str],
    raw: &mut RawColumns,
) -> Result<(), CycleError> {
    if raw.lines.len() >= MAX_SAMPLES {
        return Err(CycleError::TooManySamples { at: at.clone() });
    }
    raw.time_s.push(parse_number(at, "time", fields[0])?);
    raw.speed.push(parse_number(at, c.speed_name, fields[1])?);
    if c.width >= 4 {
        raw.profile.push(parse_number(at, "slope", fields[3])?);
    }
    raw.lines.push(at.line.unwrap_or(0));
    Ok(())
}

fn warnings(source_name: &str, c: &Columns) -> Vec<ReadWarning> {
    let mut out = Vec::new();
    if !c.stated {
        out.push(ReadWarning::AssumedUnit {
            source_name: source_name.to_string(),
            assumption: "the timeline has no header line, so its speeds are read in m/s \
                         (emissionsDrivingCycle's default)",
            fix: "if they are in km/h (emissionsDrivingCycle --kmh), make the first line \
                  `time_s;speed_kmh;acceleration`",
        });
    }
    for (col, name) in c.names.iter().enumerate().skip(2) {
        if col == 3 {
            continue;
        }
        let column = match c.stated {
            true => name.clone(),
            false => format!("number {}", col + 1),
        };
        let reason = match col {
            2 => "h2hev computes the acceleration from the speed, as emissionsDrivingCycle --compute-a does",
            _ => "a timeline has at most four columns: time;speed;acceleration;slope",
        };
        out.push(ReadWarning::IgnoredColumn {
            source_name: source_name.to_string(),
            column,
            reason,
        });
    }
    out
}
