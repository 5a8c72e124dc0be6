//! SUMO FCD exports (`sumo --fcd-output`): the trajectory of one vehicle.
//!
//! ```text
//! <fcd-export>
//!   <timestep time="0.00">
//!     <vehicle id="veh0" x=".." y=".." z=".." angle=".." type=".." speed=".." pos=".." lane=".." slope=".."/>
//! ```
//!
//! Time is the timestep's `time` (s), speed the vehicle's `speed` (m/s).
//! The road profile is the altitude `z` (m; SUMO writes it when the network
//! has elevation), else the `slope` θ (degrees; grade = tan θ), else none
//! (flat). The vehicle is the one asked for, or the only one of the file: a
//! file of several vehicles without an id is an error that lists them. Every
//! other attribute of that vehicle gives one warning, and so do the other
//! elements (persons, containers), counted by name. The file is read as a
//! stream: only the chosen vehicle's samples are kept, and at most
//! [`MAX_TRACKED_IDS`] distinct ids are counted.

use std::collections::HashSet;

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

use super::error::{CycleError, Location, VehicleIds};
use super::input::{self, parse_number, Layout, RawColumns};
use super::units::{ProfileUnit, SpeedUnit, MAX_SAMPLES};
use super::warning::ReadWarning;
use super::Cycle;

/// Distinct vehicle ids counted at most (beyond, messages say "more than").
pub const MAX_TRACKED_IDS: usize = 100_000;
/// Vehicle ids named in messages.
const IDS_SHOWN: usize = 10;

/// A cycle read from an FCD export and the warnings about what was not read.
pub(super) struct ParsedFcd {
    pub cycle: Cycle,
    pub warnings: Vec<ReadWarning>,
}

/// The distinct vehicle ids of a file, the first few in file order.
#[derive(Default)]
struct Ids {
    seen: HashSet<String>,
    first: Vec<String>,
    more: bool,
}

impl Ids {
    fn note(&mut self, id: &str) {
        if self.seen.contains(id) {
            return;
        }
        if self.seen.len() == MAX_TRACKED_IDS {
            self.more = true;
            return;
        }
        if self.first.len() < IDS_SHOWN {
            self.first.push(id.to_string());
        }
        self.seen.insert(id.to_string());
    }

    fn report(&self) -> VehicleIds {
        VehicleIds {
            first: self.first.clone(),
            count: self.seen.len(),
            more: self.more,
        }
    }
}

/// Which attribute gives the road profile, fixed by the first sample.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Source {
    Altitude,
    Slope,
    Flat,
}

impl Source {
    /// `z` if the sample has it, else `slope`, else none.
    fn of(used: &Used) -> Source {
        match (&used.z, &used.slope) {
            (Some(_), _) => Source::Altitude,
            (None, Some(_)) => Source::Slope,
            (None, None) => Source::Flat,
        }
    }

    /// The profile attributes of a sample that this source does not read.
    fn unused(self, used: &Used) -> [Option<&'static str>; 2] {
        let (z, slope) = (used.z.is_some(), used.slope.is_some());
        match self {
            Source::Altitude => [slope.then_some("slope"), None],
            Source::Slope => [z.then_some("z"), None],
            Source::Flat => [z.then_some("z"), slope.then_some("slope")],
        }
    }
}

/// The attributes of a vehicle element the reader uses, as text.
#[derive(Default)]
struct Used {
    speed: Option<String>,
    z: Option<String>,
    slope: Option<String>,
}

/// The reader's state between events.
struct Fcd<'a> {
    source_name: &'a str,
    wanted: Option<&'a str>,
    first_id: Option<String>,
    root_seen: bool,
    time: Option<f64>,
    ids: Ids,
    profile: Option<Source>,
    raw: RawColumns,
    ignored: Vec<String>,
    others: Vec<(String, usize)>,
}

/// Byte offsets to 1-based lines, for offsets that only grow.
struct LineCounter<'a> {
    text: &'a str,
    offset: usize,
    line: usize,
}

impl LineCounter<'_> {
    fn at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset > self.offset {
            let chunk = &self.text.as_bytes()[self.offset..offset];
            self.line += chunk.iter().filter(|&&b| b == b'\n').count();
            self.offset = offset;
        }
        self.line
    }
}

/// Parses and validates an FCD export; `vehicle_id` chooses the vehicle.
pub(super) fn parse(
    source_name: &str,
    text: &str,
    vehicle_id: Option<&str>,
) -> Result<ParsedFcd, CycleError> {
    let mut fcd = Fcd {
        source_name,
        wanted: vehicle_id,
        first_id: None,
        root_seen: false,
        time: None,
        ids: Ids::default(),
        profile: None,
        raw: RawColumns::default(),
        ignored: Vec::new(),
        others: Vec::new(),
    };
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut lines = LineCounter {
        text,
        offset: 0,
        line: 1,
    };
    loop {
        let event = reader.read_event().map_err(|e| {
            let line = lines.at(reader.error_position() as usize);
            CycleError::Xml {
                at: fcd.location(line),
                reason: e.to_string(),
            }
        })?;
        let line = lines.at(reader.buffer_position() as usize);
        match event {
            Event::Start(e) => fcd.element(&e, true, line)?,
            Event::Empty(e) => fcd.element(&e, false, line)?,
            Event::End(e) if e.name().as_ref() == b"timestep" => fcd.time = None,
            Event::Eof => break,
            _ => {}
        }
    }
    fcd.finish()
}

impl Fcd<'_> {
    fn location(&self, line: usize) -> Location {
        Location {
            source_name: self.source_name.to_string(),
            line: Some(line),
            sample: self.raw.lines.len(),
        }
    }

    /// One start (`open`) or empty element.
    fn element(&mut self, e: &BytesStart, open: bool, line: usize) -> Result<(), CycleError> {
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        if !self.root_seen {
            self.root_seen = true;
            if name != "fcd-export" {
                let at = self.location(line);
                return Err(CycleError::NotFcd { at, root: name });
            }
            return Ok(());
        }
        match name.as_str() {
            "timestep" => {
                let time = self.attribute(e, "time", line)?;
                let at = self.location(line);
                let Some(text) = time else {
                    return Err(missing(at, "timestep", "time", "the time in s"));
                };
                let t = parse_number(&at, "time", &text)?;
                self.time = open.then_some(t);
                Ok(())
            }
            "vehicle" => self.vehicle(e, line),
            _ => {
                match self.others.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => *count += 1,
                    None => self.others.push((name, 1)),
                }
                Ok(())
            }
        }
    }

    /// The value of attribute `key`, unescaped.
    fn attribute(
        &self,
        e: &BytesStart,
        key: &str,
        line: usize,
    ) -> Result<Option<String>, CycleError> {
        for a in e.attributes() {
            let a = a.map_err(|err| self.xml_error(line, err.to_string()))?;
            if a.key.as_ref() == key.as_bytes() {
                let value = a
                    .normalized_value(XmlVersion::Implicit1_0)
                    .map_err(|err| self.xml_error(line, err.to_string()))?;
                return Ok(Some(value.into_owned()));
            }
        }
        Ok(None)
    }

    fn xml_error(&self, line: usize, reason: String) -> CycleError {
        CycleError::Xml {
            at: self.location(line),
            reason,
        }
    }

    /// One `<vehicle>`: its id is counted; the chosen one's sample is kept.
    fn vehicle(&mut self, e: &BytesStart, line: usize) -> Result<(), CycleError> {
        let at = self.location(line);
        let Some(time) = self.time else {
            return Err(CycleError::OutsideTimestep { at });
        };
        let Some(id) = self.attribute(e, "id", line)? else {
            return Err(missing(at, "vehicle", "id", "the vehicle's id"));
        };
        self.ids.note(&id);
        let first_id = self.first_id.get_or_insert_with(|| id.clone());
        let is_chosen = match self.wanted {
            Some(wanted) => wanted == id,
            None => *first_id == id,
        };
        if !is_chosen {
            return Ok(());
        }
        if self.raw.lines.len() >= MAX_SAMPLES {
            return Err(CycleError::TooManySamples { at });
        }
        self.sample(e, time, line)
    }

    /// The sample of the chosen vehicle: speed and the profile attribute.
    fn sample(&mut self, e: &BytesStart, time: f64, line: usize) -> Result<(), CycleError> {
        let at = self.location(line);
        let used = self.used_attributes(e, line)?;
        let source = *self.profile.get_or_insert(Source::of(&used));
        for key in source.unused(&used).into_iter().flatten() {
            self.note_ignored(key);
        }
        let Some(speed) = used.speed else {
            return Err(missing(at, "vehicle", "speed", "the speed in m/s"));
        };
        let speed = parse_number(&at, "speed", &speed)?;
        let profile = match source {
            Source::Altitude => Some((used.z, "z", "the altitude in m, as in the earlier samples")),
            Source::Slope => Some((used.slope, "slope", "the slope in degrees, as earlier")),
            Source::Flat => None,
        };
        if let Some((value, name, expected)) = profile {
            let Some(text) = value else {
                return Err(missing(at, "vehicle", name, expected));
            };
            self.raw.profile.push(parse_number(&at, name, &text)?);
        }
        self.raw.speed.push(speed);
        self.raw.time_s.push(time);
        self.raw.lines.push(line);
        Ok(())
    }

    /// The attributes the reader uses; the others are noted as ignored.
    fn used_attributes(&mut self, e: &BytesStart, line: usize) -> Result<Used, CycleError> {
        let mut used = Used::default();
        for a in e.attributes() {
            let a = a.map_err(|err| self.xml_error(line, err.to_string()))?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = Some(String::from_utf8_lossy(&a.value).into_owned());
            match key.as_str() {
                "speed" => used.speed = value,
                "z" => used.z = value,
                "slope" => used.slope = value,
                "id" => {}
                _ => self.note_ignored(&key),
            }
        }
        Ok(used)
    }

    fn note_ignored(&mut self, key: &str) {
        if !self.ignored.iter().any(|k| k == key) {
            self.ignored.push(key.to_string());
        }
    }

    /// The chosen vehicle's cycle, or why there is none.
    fn finish(self) -> Result<ParsedFcd, CycleError> {
        let source_name = self.source_name.to_string();
        if !self.root_seen {
            return Err(CycleError::NoHeader { source_name });
        }
        let ids = self.ids.report();
        let vehicle = match (self.wanted, &self.first_id) {
            (_, None) => return Err(CycleError::NoVehicle { source_name }),
            (Some(wanted), _) if self.raw.lines.is_empty() => {
                let id = wanted.to_string();
                return Err(CycleError::UnknownVehicle {
                    source_name,
                    id,
                    ids,
                });
            }
            (None, Some(_)) if ids.count > 1 => {
                return Err(CycleError::SeveralVehicles { source_name, ids })
            }
            (Some(wanted), _) => wanted.to_string(),
            (None, Some(first_id)) => first_id.clone(),
        };
        let profile = match self.profile {
            Some(Source::Altitude) => Some((ProfileUnit::Metres, "z")),
            Some(Source::Slope) => Some((ProfileUnit::Degrees, "slope")),
            _ => None,
        };
        let layout = Layout {
            line: self.raw.lines.first().copied().unwrap_or(1),
            time_name: "time",
            speed: (SpeedUnit::MetresPerSecond, "speed"),
            profile,
        };
        let warnings = self.warnings(profile.is_some());
        let metadata = vec![
            ("source".to_string(), "SUMO FCD export".to_string()),
            ("vehicle".to_string(), vehicle),
        ];
        let cycle = input::build(&source_name, metadata, &layout, self.raw)?;
        Ok(ParsedFcd { cycle, warnings })
    }

    fn warnings(&self, has_profile: bool) -> Vec<ReadWarning> {
        let source_name = || self.source_name.to_string();
        let attributes = self.ignored.iter().map(|attribute| {
            let reason = match attribute.as_str() {
                "slope" if has_profile => "the road profile comes from z",
                "z" | "slope" => "the first samples of the vehicle had no such attribute",
                "acceleration" => "the acceleration is computed from the speed",
                _ => "h2hev reads time, speed and z or slope",
            };
            ReadWarning::IgnoredAttribute {
                source_name: source_name(),
                attribute: attribute.clone(),
                reason,
            }
        });
        let elements = self
            .others
            .iter()
            .map(|(element, count)| ReadWarning::IgnoredElements {
                source_name: source_name(),
                element: element.clone(),
                count: *count,
            });
        attributes.chain(elements).collect()
    }
}

fn missing(
    at: Location,
    element: &'static str,
    attribute: &'static str,
    expected: &'static str,
) -> CycleError {
    CycleError::MissingAttribute {
        at,
        element,
        attribute,
        expected,
    }
}
