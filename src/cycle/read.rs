//! Reading a cycle file of any supported format, with its warnings.
//!
//! The format is told by the content, not the name: XML (the first
//! character that is not blank is `<`) is a SUMO FCD export
//! ([`super::fcd`]); text whose first line that is not blank or a comment
//! has a `;` and no `,` is an emissionsDrivingCycle timeline
//! ([`super::timeline`]); anything else is a CSV with h2hev's or FASTSim's
//! header ([`super::header`]). Folders of cycles take the files whose
//! extension is one of [`CYCLE_EXTENSIONS`] ([`folder_entry`]).

use std::io::Read;
use std::path::Path;

use quick_xml::events::Event;
use quick_xml::Reader;

use super::error::CycleError;
use super::header::Dialect;
use super::warning::ReadWarning;
use super::{csv_io, fcd, input, timeline, Cycle};

/// Extensions (lower case) of the files a folder of cycles is read from.
pub const CYCLE_EXTENSIONS: [&str; 2] = ["csv", "xml"];
/// Bytes of an XML file read to find its root element.
const XML_SNIFF_BYTES: u64 = 64 << 10;

/// The format a cycle was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleFormat {
    /// h2hev's CSV (units in the column names).
    Native,
    /// A FASTSim 2 cycle CSV.
    FastSim2,
    /// A FASTSim 3 cycle CSV.
    FastSim3,
    /// A SUMO FCD export (XML).
    SumoFcd,
    /// A timeline of SUMO's emissionsDrivingCycle (`;`-separated).
    Timeline,
}

/// How to read a cycle file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// The vehicle of an FCD export (needed when it holds several).
    pub vehicle_id: Option<String>,
}

/// A cycle, the format it was read from and what of the file was not read.
#[derive(Debug, Clone)]
pub struct ReadCycle {
    /// The validated cycle (named after the file stem).
    pub cycle: Cycle,
    /// The format of the file.
    pub format: CycleFormat,
    /// Columns, attributes and elements that were not read, and units taken
    /// from the format's definition.
    pub warnings: Vec<ReadWarning>,
}

/// Reads a cycle file of any supported format.
pub fn read_cycle(path: &Path, opts: &ReadOptions) -> Result<ReadCycle, CycleError> {
    let source_name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|cause| CycleError::Io {
        path: source_name.clone(),
        cause,
    })?;
    read_cycle_from(&source_name, file, opts)
}

/// Reads a cycle of any supported format from `reader` (at most
/// [`super::MAX_FILE_BYTES`]); `source_name` names it in messages and its
/// stem names the cycle.
pub fn read_cycle_from<R: Read>(
    source_name: &str,
    reader: R,
    opts: &ReadOptions,
) -> Result<ReadCycle, CycleError> {
    let bytes = input::read_bytes(source_name, reader)?;
    let text = input::decode(source_name, &bytes)?;
    let (cycle, format, mut warnings) = if text.trim_start().starts_with('<') {
        let parsed = fcd::parse(source_name, text, opts.vehicle_id.as_deref())?;
        (parsed.cycle, CycleFormat::SumoFcd, parsed.warnings)
    } else if timeline::looks_like_timeline(text) {
        let parsed = timeline::parse(source_name, text)?;
        (parsed.cycle, CycleFormat::Timeline, parsed.warnings)
    } else {
        let parsed = csv_io::parse(source_name, text)?;
        let format = match parsed.dialect {
            Dialect::Native => CycleFormat::Native,
            Dialect::FastSim2 => CycleFormat::FastSim2,
            Dialect::FastSim3 => CycleFormat::FastSim3,
        };
        (parsed.cycle, format, parsed.warnings)
    };
    if let (Some(id), false) = (&opts.vehicle_id, format == CycleFormat::SumoFcd) {
        warnings.push(ReadWarning::UnusedVehicleId {
            source_name: source_name.to_string(),
            vehicle_id: id.clone(),
        });
    }
    Ok(ReadCycle {
        cycle,
        format,
        warnings,
    })
}

/// Whether a file of a folder is read as a cycle: `Ok` for a file with one
/// of the [`CYCLE_EXTENSIONS`] (an XML file only when its root element is
/// `<fcd-export>` or cannot be told from its start), else why it is skipped.
pub fn folder_entry(path: &Path) -> Result<(), String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let Some(ext) = ext.filter(|e| CYCLE_EXTENSIONS.contains(&e.as_str())) else {
        let what = match path.extension() {
            Some(e) => format!("extension `.{}`", e.to_string_lossy()),
            None => "no extension".to_string(),
        };
        return Err(format!(
            "{what} is not a cycle format (cycle files end in .csv or .xml)"
        ));
    };
    if ext != "xml" {
        return Ok(());
    }
    match xml_root(path) {
        Some(root) if root != "fcd-export" => Err(format!(
            "an XML file whose root element is <{root}>, not a SUMO FCD export <fcd-export>"
        )),
        _ => Ok(()),
    }
}

/// The name of the root element of an XML file, read from its first bytes
/// (`None` when they do not tell).
fn xml_root(path: &Path) -> Option<String> {
    let file = std::fs::File::open(path).ok()?;
    let mut head = Vec::new();
    file.take(XML_SNIFF_BYTES).read_to_end(&mut head).ok()?;
    let text = String::from_utf8_lossy(&head);
    let mut reader = Reader::from_str(&text);
    loop {
        match reader.read_event().ok()? {
            Event::Start(e) | Event::Empty(e) => {
                return Some(String::from_utf8_lossy(e.name().as_ref()).into_owned())
            }
            Event::Eof => return None,
            _ => {}
        }
    }
}
