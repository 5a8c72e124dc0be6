//! Errors of the cycle module.
//!
//! Every variant names where the problem is (file and 1-based physical line, or
//! cycle name and sample index for cycles built in memory), the offending column
//! and value, and what was expected instead.

use std::fmt;

use super::units::{
    SpeedUnit, MAX_ACCEL_MPS2, MAX_COLUMNS, MAX_DURATION_S, MAX_FILE_BYTES, MAX_METADATA,
    MAX_SAMPLES, MAX_TIME_STEP_S, MIN_DISTANCE_M,
};
use crate::numfmt::{Approx, Num};

/// Where a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// File name as given by the caller, or the cycle name for in-memory data.
    pub source_name: String,
    /// 1-based physical line in the file (comment and blank lines count), or
    /// `None` for data that did not come from a file.
    pub line: Option<usize>,
    /// 0-based index of the sample the problem belongs to.
    pub sample: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{} line {}", self.source_name, line),
            None => write!(f, "cycle {} sample {}", self.source_name, self.sample),
        }
    }
}

/// Vehicle ids of an FCD export, for messages: the first few and how many
/// there are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VehicleIds {
    /// The first ids, in the order of the file.
    pub first: Vec<String>,
    /// Distinct ids counted.
    pub count: usize,
    /// Whether counting stopped at a limit (then there are more than `count`).
    pub more: bool,
}

impl VehicleIds {
    /// How many vehicles there are: the count, or "more than" it.
    pub fn count_text(&self) -> String {
        match self.more {
            false => self.count.to_string(),
            true => format!("more than {}", self.count),
        }
    }
}

impl fmt::Display for VehicleIds {
    /// The first ids, quoted, and `…` when there are more.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let quoted: Vec<String> = self.first.iter().map(|id| format!("`{id}`")).collect();
        write!(f, "{}", quoted.join(", "))?;
        if self.more || self.count > self.first.len() {
            write!(f, ", …")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong when reading, building or writing a cycle.
#[derive(Debug, thiserror::Error)]
pub enum CycleError {
    /// The file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// File (or stream) name.
        path: String,
        /// Underlying I/O error.
        cause: std::io::Error,
    },
    /// The file is larger than a cycle file can be.
    #[error(
        "{source_name}: the file has more than {} bytes; expected a cycle file of at most \
         {} MiB (about a million samples)",
        MAX_FILE_BYTES,
        MAX_FILE_BYTES >> 20
    )]
    TooLarge {
        /// File (or stream) name.
        source_name: String,
    },
    /// The file is not UTF-8 text.
    #[error("{source_name} {at}")]
    NotUtf8 {
        /// File (or stream) name.
        source_name: String,
        /// Where the first bad byte is.
        at: crate::textfile::BadByte,
    },
    /// The header has more columns than a cycle file can have.
    #[error("{at}: found {found} columns; expected at most {}", MAX_COLUMNS)]
    TooManyColumns {
        /// Location of the header.
        at: Location,
        /// Number of columns found.
        found: usize,
    },
    /// More metadata lines than a cycle file can have.
    #[error(
        "{at}: more than {} `# key: value` metadata lines; expected at most that many",
        MAX_METADATA
    )]
    TooManyMetadata {
        /// Location of the first line over the limit.
        at: Location,
    },
    /// A column looks like a road profile under a name that is not read
    /// (`altitude`, `elevation_ft`, `slope`, ...), which would make the road flat.
    #[error(
        "{at}: column `{name}` looks like a road profile but is not read; expected \
         {expected}: rename it (or drop it for a flat road)"
    )]
    UnreadProfile {
        /// Location of the header.
        at: Location,
        /// The column name.
        name: String,
        /// The accepted profile columns of the file's dialect.
        expected: &'static str,
    },
    /// A column names a time or speed without its unit (`time`, `speed`).
    #[error(
        "{at}: column `{name}` holds the {what} without a unit; name it with its unit, one \
         of: {}",
        .accepted.join(", ")
    )]
    NoUnit {
        /// Location of the header.
        at: Location,
        /// The column name.
        name: String,
        /// What the column holds ("time", "speed").
        what: &'static str,
        /// Accepted column names.
        accepted: Vec<&'static str>,
    },
    /// The input holds no header line.
    #[error("{source_name}: no header line found; expected a header such as `time_s,speed_kmh`")]
    NoHeader {
        /// File (or stream) name.
        source_name: String,
    },
    /// A required column is missing from the header.
    #[error(
        "{at}: no {what} column; found columns [{}]; expected one of: {}",
        .found.join(", "),
        .accepted.join(", ")
    )]
    MissingColumn {
        /// Location of the header.
        at: Location,
        /// What the column holds ("time", "speed").
        what: &'static str,
        /// Accepted column names.
        accepted: Vec<&'static str>,
        /// Column names found in the header.
        found: Vec<String>,
    },
    /// Two columns that exclude each other are both present (or one twice).
    #[error("{at}: columns {first} and {second} are both present; expected only one of them")]
    ConflictingColumns {
        /// Location of the header.
        at: Location,
        /// First column name.
        first: String,
        /// Second column name.
        second: String,
    },
    /// A data line has a different number of fields than the header.
    #[error("{at}: found {found} fields; expected {expected} fields as in the header")]
    FieldCount {
        /// Location of the data line.
        at: Location,
        /// Number of header columns.
        expected: usize,
        /// Number of fields on the line.
        found: usize,
    },
    /// A field is not a number.
    #[error("{at}, column {column}: text \"{text}\" is not a number; expected a decimal number")]
    NotANumber {
        /// Location of the field.
        at: Location,
        /// Column name.
        column: &'static str,
        /// The text found.
        text: String,
    },
    /// A number is out of range or not finite.
    #[error("{at}, column {column}: value {} {problem}; expected {expected}", Num(*.value))]
    InvalidValue {
        /// Location of the value.
        at: Location,
        /// Column name.
        column: &'static str,
        /// The value, in the column's unit.
        value: f64,
        /// What is wrong with it ("is negative", "is not finite", ...).
        problem: &'static str,
        /// What was expected.
        expected: String,
    },
    /// Time does not increase from one sample to the next.
    #[error(
        "{at}, column {column}: value {} is not greater than the previous time \
         {}; expected strictly increasing time in s",
        Num(*.time_s),
        Num(*.previous_s)
    )]
    TimeNotIncreasing {
        /// Location of the second sample.
        at: Location,
        /// Name of the time column.
        column: &'static str,
        /// Time of this sample in s.
        time_s: f64,
        /// Time of the previous sample in s.
        previous_s: f64,
    },
    /// Two consecutive samples are too far apart in time.
    #[error(
        "{at}, column {column}: time jumps from {} s to {} s, a gap of {} s; expected steps \
         of at most {} s (shorter gaps are interpolated linearly; split the recording at \
         longer ones)",
        Num(*.time_prev_s),
        Num(*.time_s),
        Approx(.time_s - .time_prev_s),
        MAX_TIME_STEP_S
    )]
    TimeStep {
        /// Location of the second sample.
        at: Location,
        /// Name of the time column.
        column: &'static str,
        /// Time of the first sample in s.
        time_prev_s: f64,
        /// Time of the second sample in s.
        time_s: f64,
    },
    /// The cycle lasts longer than a mission can.
    #[error(
        "{at}, column {column}: value {} s is {} s after the first sample; expected a cycle \
         of at most {} s (24 h)",
        Num(*.time_s),
        Approx(*.duration_s),
        MAX_DURATION_S
    )]
    TooLong {
        /// Location of the first sample past the limit.
        at: Location,
        /// Name of the time column.
        column: &'static str,
        /// Its time in s.
        time_s: f64,
        /// Its time after the first sample, s.
        duration_s: f64,
    },
    /// More samples than a cycle can have.
    #[error("{at}: more than {} samples; expected at most that many", MAX_SAMPLES)]
    TooManySamples {
        /// Location of the first sample over the limit.
        at: Location,
    },
    /// The vehicle (almost) does not move.
    #[error(
        "{at} (last sample): the cycle covers {} m in {} s (a parked vehicle); expected \
         at least {} m, without which fuel per km and savings are undefined",
        Approx(*.distance_m),
        Approx(*.duration_s),
        MIN_DISTANCE_M
    )]
    NoDistance {
        /// Location of the last sample.
        at: Location,
        /// Trapezoid distance, m.
        distance_m: f64,
        /// Duration, s.
        duration_s: f64,
    },
    /// Two consecutive samples imply an impossible acceleration.
    #[error(
        "{at}, column {column}: speed changes from {} to {} {} between \
         t = {} s and t = {} s, an acceleration of {} m/s²; \
         expected |acceleration| <= {} m/s²",
        Num(*.speed_prev),
        Num(*.speed),
        .unit.symbol(),
        Num(*.time_prev_s),
        Num(*.time_s),
        Approx(*.accel_mps2),
        MAX_ACCEL_MPS2
    )]
    Acceleration {
        /// Location of the second sample.
        at: Location,
        /// Name of the speed column.
        column: &'static str,
        /// Unit (and so column) of the speeds.
        unit: SpeedUnit,
        /// Time of the first sample in s.
        time_prev_s: f64,
        /// Time of the second sample in s.
        time_s: f64,
        /// Speed of the first sample, in the column's unit.
        speed_prev: f64,
        /// Speed of the second sample, in the column's unit.
        speed: f64,
        /// Implied acceleration in m/s².
        accel_mps2: f64,
    },
    /// Fewer samples than a cycle needs.
    #[error("{at}: the cycle has {found} sample(s); expected at least {min}")]
    TooFewSamples {
        /// Location of the last line read (or last sample).
        at: Location,
        /// Number of samples found.
        found: usize,
        /// Minimum number of samples.
        min: usize,
    },
    /// An in-memory column has the wrong length.
    #[error("cycle {cycle}: column {column} has {found} values; expected {expected} (one per time sample)")]
    LengthMismatch {
        /// Cycle name.
        cycle: String,
        /// Column name.
        column: &'static str,
        /// Number of time samples.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// An FCD file is not well-formed XML.
    #[error("{at}: malformed XML ({reason}); expected a SUMO FCD export (sumo --fcd-output)")]
    Xml {
        /// Where the parser stopped.
        at: Location,
        /// The parser's message.
        reason: String,
    },
    /// An XML file whose root element is not `<fcd-export>`.
    #[error(
        "{at}: the root element is <{root}>; expected <fcd-export> (a SUMO FCD export, \
         sumo --fcd-output)"
    )]
    NotFcd {
        /// Location of the root element.
        at: Location,
        /// Its name.
        root: String,
    },
    /// An FCD element lacks an attribute the reader needs.
    #[error("{at}: <{element}> has no `{attribute}` attribute; expected {expected}")]
    MissingAttribute {
        /// Location of the element.
        at: Location,
        /// The element.
        element: &'static str,
        /// The attribute.
        attribute: &'static str,
        /// What was expected.
        expected: &'static str,
    },
    /// A `<vehicle>` outside a `<timestep>`.
    #[error("{at}: <vehicle> outside a <timestep>; expected every <vehicle> inside a <timestep time=\"..\">")]
    OutsideTimestep {
        /// Location of the vehicle.
        at: Location,
    },
    /// An FCD export without any vehicle.
    #[error(
        "{source_name}: the FCD export holds no <vehicle>; expected the trajectory of one vehicle"
    )]
    NoVehicle {
        /// File (or stream) name.
        source_name: String,
    },
    /// An FCD export of several vehicles and no vehicle chosen.
    #[error(
        "{source_name}: the FCD export holds {} vehicles ({ids}); choose one with \
         --vehicle-id ID",
        .ids.count_text()
    )]
    SeveralVehicles {
        /// File (or stream) name.
        source_name: String,
        /// The vehicles found.
        ids: VehicleIds,
    },
    /// The chosen vehicle is not in the FCD export.
    #[error(
        "{source_name}: no vehicle `{id}` in the FCD export; it holds {} vehicle(s): {ids}",
        .ids.count_text()
    )]
    UnknownVehicle {
        /// File (or stream) name.
        source_name: String,
        /// The id asked for.
        id: String,
        /// The vehicles found.
        ids: VehicleIds,
    },
    /// A timeline header names a column the timeline format does not have there.
    #[error("{at}: column {column} of the timeline header is `{name}`; expected {expected}")]
    TimelineHeader {
        /// Location of the header.
        at: Location,
        /// 1-based column.
        column: usize,
        /// The name found.
        name: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A timeline line with fewer than two fields.
    #[error(
        "{at}: found {found} field(s); expected time;speed[;acceleration[;slope]] separated by `;`"
    )]
    TimelineFields {
        /// Location of the line.
        at: Location,
        /// Fields found.
        found: usize,
    },
    /// A timeline without header, read in m/s, failed validation.
    #[error(
        "{cause}; the speeds of a timeline without a header line are read in m/s \
         (emissionsDrivingCycle's default): if they are in km/h (emissionsDrivingCycle \
         --kmh), make the first line `time_s;speed_kmh;acceleration` (the tool skips it \
         with --timeline-file.skip 1)"
    )]
    AssumedSpeedUnit {
        /// The validation error.
        cause: Box<CycleError>,
    },
}
