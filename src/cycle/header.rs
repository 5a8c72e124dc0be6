//! The header of a cycle CSV: which columns hold the time, the speed and the
//! road profile, and in which units, for h2hev's own names and FASTSim's.
//!
//! - h2hev: names carry their unit: `time_s`; `speed_mps` or `speed_kmh`;
//!   `altitude_m` or `grade_pct`. `distance_m`, which h2hev's mission
//!   generator writes for information, is not read (distance is the integral
//!   of speed) and not warned about.
//! - FASTSim 3: `time_seconds` (s), `speed_meters_per_second` (m/s), `grade`
//!   (a fraction, rise / run).
//! - FASTSim 2: `cycSecs` (s), `cycMps` (m/s), `cycGrade` (a fraction).
//!
//! The time column decides the dialect; speed and profile are looked up in
//! the same dialect. Every other column is ignored with a [`ReadWarning`]. A
//! column that names a quantity without its unit (`time`, `speed`,
//! `altitude`, `grade` in h2hev's dialect, ...) is an error that lists the
//! accepted names, since reading it in a guessed unit (or not at all) would
//! change the result without a word.

use super::error::{CycleError, Location};
use super::units::{ProfileUnit, SpeedUnit};
use super::warning::ReadWarning;

/// The dialects of a cycle CSV header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dialect {
    /// h2hev's own names (units in the names).
    Native,
    /// FASTSim 2 (`cycSecs,cycMps,cycGrade,cycRoadType`).
    FastSim2,
    /// FASTSim 3 (`time_seconds,speed_meters_per_second,grade`).
    FastSim3,
}

/// The names of one dialect.
struct Names {
    dialect: Dialect,
    time: &'static str,
    speeds: &'static [(&'static str, SpeedUnit)],
    profiles: &'static [(&'static str, ProfileUnit)],
    /// Columns the dialect defines and h2hev does not read, with the reason;
    /// `None` for a column that is not warned about.
    known: &'static [(&'static str, Option<&'static str>)],
    /// The accepted profile names, for messages.
    profile_help: &'static str,
}

const NATIVE: Names = Names {
    dialect: Dialect::Native,
    time: "time_s",
    speeds: &[
        ("speed_mps", SpeedUnit::MetresPerSecond),
        ("speed_kmh", SpeedUnit::KilometresPerHour),
    ],
    profiles: &[
        ("altitude_m", ProfileUnit::Metres),
        ("grade_pct", ProfileUnit::Percent),
    ],
    known: &[("distance_m", None)],
    profile_help: "`altitude_m` (m) or `grade_pct` (%)",
};

const FASTSIM3: Names = Names {
    dialect: Dialect::FastSim3,
    time: "time_seconds",
    speeds: &[("speed_meters_per_second", SpeedUnit::MetresPerSecond)],
    profiles: &[("grade", ProfileUnit::Fraction)],
    known: &[("road_type", Some("FASTSim's road type is not used"))],
    profile_help: "`grade` (a fraction, FASTSim 3)",
};

const FASTSIM2: Names = Names {
    dialect: Dialect::FastSim2,
    time: "cycSecs",
    speeds: &[("cycMps", SpeedUnit::MetresPerSecond)],
    profiles: &[("cycGrade", ProfileUnit::Fraction)],
    known: &[("cycRoadType", Some("FASTSim's road type is not used"))],
    profile_help: "`cycGrade` (a fraction, FASTSim 2)",
};

const DIALECTS: [&Names; 3] = [&NATIVE, &FASTSIM3, &FASTSIM2];

/// Names (lower case) of a time or speed column without a unit.
const UNITLESS_TIME: [&str; 5] = ["time", "t", "seconds", "sec", "secs"];
const UNITLESS_SPEED: [&str; 3] = ["speed", "velocity", "vel"];

/// Starts of column names (lower case) that look like a road profile; one of
/// them in a file without a profile column is an error, not a flat road.
const PROFILE_LIKE: [&str; 6] = ["alt", "elevation", "height", "grade", "slope", "gradient"];

const NOT_READ: &str = "h2hev reads time, speed and one road profile column";

/// Column indices, units and names resolved from the header.
pub(super) struct Header {
    /// 1-based line of the header.
    pub line: usize,
    /// Number of columns.
    pub width: usize,
    pub dialect: Dialect,
    pub time: (usize, &'static str),
    pub speed: (usize, SpeedUnit, &'static str),
    pub profile: Option<(usize, ProfileUnit, &'static str)>,
}

/// Resolves the header `names` (split and trimmed) found at `at`; the
/// warnings name every column that is not read.
pub(super) fn resolve(
    at: &Location,
    names: &[String],
) -> Result<(Header, Vec<ReadWarning>), CycleError> {
    let d = DIALECTS
        .into_iter()
        .find(|d| names.iter().any(|n| n == d.time))
        .unwrap_or(&NATIVE);
    let time = find_one(at, names, &[d.time])?;
    let speed_names: Vec<&'static str> = d.speeds.iter().map(|s| s.0).collect();
    let speed = find_one(at, names, &speed_names)?;
    let profile_names: Vec<&'static str> = d.profiles.iter().map(|p| p.0).collect();
    let profile = find_one(at, names, &profile_names)?;
    let Some((time, _)) = time else {
        let accepted = DIALECTS.iter().map(|d| d.time).collect();
        return Err(missing(at, names, "time", &UNITLESS_TIME, accepted));
    };
    let Some((speed, s)) = speed else {
        return Err(missing(at, names, "speed", &UNITLESS_SPEED, speed_names));
    };
    if profile.is_none() {
        check_no_unread_profile(at, names, d.profile_help)?;
    }
    let header = Header {
        line: at.line.unwrap_or(0),
        width: names.len(),
        dialect: d.dialect,
        time: (time, d.time),
        speed: (speed, d.speeds[s].1, d.speeds[s].0),
        profile: profile.map(|(col, k)| (col, d.profiles[k].1, d.profiles[k].0)),
    };
    let warnings = ignored(at, names, d, &header);
    Ok((header, warnings))
}

/// The warnings of the columns that are not read.
fn ignored(at: &Location, names: &[String], d: &Names, h: &Header) -> Vec<ReadWarning> {
    let used = [Some(h.time.0), Some(h.speed.0), h.profile.map(|p| p.0)];
    names
        .iter()
        .enumerate()
        .filter(|(col, _)| !used.contains(&Some(*col)))
        .filter_map(|(col, name)| {
            let reason = match d.known.iter().find(|k| k.0 == name) {
                Some((_, reason)) => (*reason)?,
                None if is_profile_like(name) => "the road profile is read from another column",
                None => NOT_READ,
            };
            let column = match name.is_empty() {
                true => format!("number {} (no name)", col + 1),
                false => name.clone(),
            };
            Some(ReadWarning::IgnoredColumn {
                source_name: at.source_name.clone(),
                column,
                reason,
            })
        })
        .collect()
}

/// The error of a missing time or speed column: a column with the
/// quantity's name but no unit, else none at all.
fn missing(
    at: &Location,
    names: &[String],
    what: &'static str,
    unitless: &[&str],
    accepted: Vec<&'static str>,
) -> CycleError {
    let bare = names
        .iter()
        .find(|n| unitless.contains(&n.to_ascii_lowercase().as_str()));
    match bare {
        Some(name) => CycleError::NoUnit {
            at: at.clone(),
            name: name.clone(),
            what,
            accepted,
        },
        None => CycleError::MissingColumn {
            at: at.clone(),
            what,
            accepted,
            found: names.to_vec(),
        },
    }
}

fn is_profile_like(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    PROFILE_LIKE.iter().any(|p| lower.starts_with(p))
}

/// Refuses a column that looks like a road profile (see [`PROFILE_LIKE`]).
fn check_no_unread_profile(
    at: &Location,
    names: &[String],
    expected: &'static str,
) -> Result<(), CycleError> {
    match names.iter().find(|n| is_profile_like(n)) {
        Some(name) => Err(CycleError::UnreadProfile {
            at: at.clone(),
            name: name.clone(),
            expected,
        }),
        None => Ok(()),
    }
}

/// Finds at most one of `accepted` in `names`: `(column index, index in accepted)`.
fn find_one(
    at: &Location,
    names: &[String],
    accepted: &[&'static str],
) -> Result<Option<(usize, usize)>, CycleError> {
    let mut hits = names
        .iter()
        .enumerate()
        .filter_map(|(col, name)| accepted.iter().position(|a| a == name).map(|k| (col, k)));
    let first = hits.next();
    if let (Some(a), Some(b)) = (first, hits.next()) {
        return Err(CycleError::ConflictingColumns {
            at: at.clone(),
            first: names[a.0].clone(),
            second: names[b.0].clone(),
        });
    }
    Ok(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at() -> Location {
        Location {
            source_name: "c.csv".into(),
            line: Some(1),
            sample: 0,
        }
    }

    fn names(line: &str) -> Vec<String> {
        line.split(',').map(str::to_string).collect()
    }

    #[test]
    fn fastsim_headers_read_seconds_metres_per_second_and_a_fraction() {
        let (h, w) = resolve(&at(), &names("cycSecs,cycMps,cycGrade,cycRoadType")).unwrap();
        assert_eq!(h.dialect, Dialect::FastSim2);
        assert_eq!(h.profile, Some((2, ProfileUnit::Fraction, "cycGrade")));
        assert_eq!(w.len(), 1);
        assert!(w[0]
            .to_string()
            .contains("`cycRoadType` is ignored (FASTSim's road type"));
        let (h, w) = resolve(&at(), &names("time_seconds,grade,speed_meters_per_second")).unwrap();
        assert_eq!(h.dialect, Dialect::FastSim3);
        assert_eq!(
            (h.time.0, h.speed.0, h.speed.1),
            (0, 2, SpeedUnit::MetresPerSecond)
        );
        assert!(w.is_empty());
    }

    #[test]
    fn every_unread_column_is_warned_about_but_distance_m() {
        let line = "time_s,speed_kmh,distance_m,note,,altitude_m,slope";
        let (h, w) = resolve(&at(), &names(line)).unwrap();
        assert_eq!(h.profile, Some((5, ProfileUnit::Metres, "altitude_m")));
        let text: Vec<String> = w.iter().map(|w| w.to_string()).collect();
        assert_eq!(text.len(), 3, "{text:?}");
        assert!(text[0].starts_with("c.csv: column `note` is ignored"));
        assert!(text[1].contains("column `number 5 (no name)`"));
        assert!(text[2].contains("`slope` is ignored (the road profile is read from another"));
    }

    #[test]
    fn a_time_or_speed_without_unit_is_an_error_listing_the_names() {
        let e = resolve(&at(), &names("time,speed_mps"))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("column `time`") && e.contains("time_s, time_seconds, cycSecs"),
            "{e}"
        );
        let e = resolve(&at(), &names("time_s,Speed"))
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("`Speed`") && e.contains("speed_mps, speed_kmh"),
            "{e}"
        );
        let e = resolve(
            &at(),
            &names("time_seconds,speed_meters_per_second,elevation"),
        )
        .err()
        .unwrap()
        .to_string();
        assert!(
            e.contains("`elevation`") && e.contains("`grade` (a fraction"),
            "{e}"
        );
    }
}
