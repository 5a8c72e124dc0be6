//! The real-driving cycles, from two recorded drives of the same car and
//! driver on 2019-10-01 (TU Munich trips 1400000034698 and 1400000034713; see
//! `cycles/PROVENANCE.md`).
//!
//! - [`real_driving`]: an RDE-ordered trip composed of eight pieces of the two
//!   recordings (urban, then rural, then motorway, then the exit to a stop).
//! - [`real_driving_motorway`]: recording 34713 as it is (88 min, 69 % of the
//!   distance on the motorway; it ends at 114 km/h).
//!
//! Pieces are joined where both recordings drive the same speed (within
//! [`JOIN_TOLERANCE_KMH`], both samples measured, not interpolated) or stand
//! still; the altitude of every piece is shifted to start where the previous
//! one ended, z'_k = z_k − z_first + z'_end(previous).

use crate::cycle::grade::{ALTITUDE_SOURCE_KEY, RECORDED_ALTITUDE};
use crate::cycle::{Cycle, CycleError, Location};
use crate::numfmt::Num;

const TRIP_34698_FILE: &str = "cycles/source/tum_trip34698_2019-10-01.csv";
const TRIP_34698_CSV: &str = include_str!("../../../cycles/source/tum_trip34698_2019-10-01.csv");
const TRIP_34713_FILE: &str = "cycles/source/tum_trip34713_2019-10-01.csv";
const TRIP_34713_CSV: &str = include_str!("../../../cycles/source/tum_trip34713_2019-10-01.csv");

/// Largest speed difference at a join, km/h (the recordings' speed resolution
/// is 0.9 km/h).
pub const JOIN_TOLERANCE_KMH: f64 = 0.5;

const SOURCE: &str = "TUMFTM/Vehicle-specific-Driving-Cycles- commit \
                      e2f27d4737c6b9f70bcb75cc5f54d42cbc1c30c6, trips 1400000034698 and \
                      1400000034713 (2019-10-01), cleaned; see cycles/PROVENANCE.md";
const LICENCE: &str =
    "LGPL-2.1 (repository licence); redistribution not confirmed, see cycles/PROVENANCE.md";

/// One of the two recorded drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drive {
    /// Kirchzarten → Friedrichshafen across the Black Forest (102 min).
    Trip34698,
    /// Friedrichshafen → Landsberg am Lech, urban, rural, motorway (88 min).
    Trip34713,
}

impl Drive {
    fn id(self) -> &'static str {
        match self {
            Drive::Trip34698 => "34698",
            Drive::Trip34713 => "34713",
        }
    }

    fn load(self) -> Result<Cycle, CycleError> {
        let (file, text) = match self {
            Drive::Trip34698 => (TRIP_34698_FILE, TRIP_34698_CSV),
            Drive::Trip34713 => (TRIP_34713_FILE, TRIP_34713_CSV),
        };
        Cycle::from_reader(file, text.as_bytes())
    }

    /// Speed (m/s) and altitude (m) of the recording.
    fn recording(self) -> Result<(Vec<f64>, Vec<f64>), CycleError> {
        let c = self.load()?;
        match c.altitude_m {
            Some(z) => Ok((c.speed_mps, z)),
            None => Err(CycleError::MissingColumn {
                at: Location {
                    source_name: c.name,
                    line: None,
                    sample: 0,
                },
                what: "altitude",
                accepted: vec!["altitude_m"],
                found: vec!["time_s".into(), "speed_kmh".into()],
            }),
        }
    }
}

/// A piece of a recording: samples `first..=last` (1 Hz, so also seconds).
struct Piece {
    drive: Drive,
    first: usize,
    last: usize,
}

/// The pieces of [`real_driving`], in driving order.
const PIECES: [Piece; 8] = [
    // Urban start near Friedrichshafen, from standstill, five stops.
    piece(Drive::Trip34713, 0, 681),
    // Urban arrival in Friedrichshafen-Fischbach, two stops, ends standing.
    piece(Drive::Trip34698, 5934, 6118),
    // Urban departure from a stop.
    piece(Drive::Trip34713, 712, 815),
    // A town passage at 16-45 km/h, then onto a rural road.
    piece(Drive::Trip34698, 5517, 5656),
    // Rural road at 60-88 km/h through a village.
    piece(Drive::Trip34713, 1825, 2275),
    // Motorway from the slip road, up to 137 km/h, descending.
    piece(Drive::Trip34698, 3473, 3853),
    // Trunk road slowing from 101 to 41 km/h on a climb.
    piece(Drive::Trip34698, 723, 836),
    // The final stop.
    piece(Drive::Trip34713, 698, 712),
];

const fn piece(drive: Drive, first: usize, last: usize) -> Piece {
    Piece { drive, first, last }
}

/// RDE-ordered real drive composed of eight pieces of the recordings 34698 and
/// 34713 (see the module documentation and `cycles/PROVENANCE.md`): 34.4 min,
/// 32.8 km, from standstill to standstill; urban/rural/motorway 30.5/29.1/40.4 %
/// of the distance; GPS speed, GPS altitude (marked as recorded, so the grade
/// step despikes it).
pub fn real_driving() -> Result<Cycle, CycleError> {
    let (d98, d13) = (Drive::Trip34698.recording()?, Drive::Trip34713.recording()?);
    let (mut speed, mut altitude) = (Vec::new(), Vec::new());
    for p in &PIECES {
        let (v, z) = if p.drive == Drive::Trip34698 {
            &d98
        } else {
            &d13
        };
        append_piece((v, z), p, &mut speed, &mut altitude)?;
    }
    let time = (0..speed.len()).map(|k| k as f64).collect();
    let pieces: Vec<String> = PIECES
        .iter()
        .map(|p| format!("{}:{}-{}", p.drive.id(), p.first, p.last))
        .collect();
    let description = "real drive composed of 8 recorded pieces in RDE order: urban \
                       (stop-and-go), rural, motorway, exit to a stop; 1 Hz, 34.4 min, \
                       32.8 km, 10 stops, from standstill to standstill; GPS speed; GPS \
                       altitude (likely ellipsoidal), continuous across the joins";
    Ok(
        Cycle::new("real_driving", time, speed, Some(altitude), None)?
            .with_metadata("source", SOURCE)
            .with_metadata("licence", LICENCE)
            .with_metadata("description", description)
            .with_metadata("pieces", pieces.join(" "))
            .with_metadata(ALTITUDE_SOURCE_KEY, RECORDED_ALTITUDE),
    )
}

/// Appends a piece: the first piece whole; every later one from its second
/// sample, after checking that its first sample drives the speed the previous
/// piece ended with, and with its altitude shifted to continue the previous one.
fn append_piece(
    (v, z): (&[f64], &[f64]),
    p: &Piece,
    speed: &mut Vec<f64>,
    altitude: &mut Vec<f64>,
) -> Result<(), CycleError> {
    let (v_first, z_first) = (v[p.first], z[p.first]);
    let (skip, offset) = match (speed.last(), altitude.last()) {
        (Some(&v_end), Some(&z_end)) => {
            if ((v_first - v_end) * 3.6).abs() > JOIN_TOLERANCE_KMH {
                return Err(CycleError::InvalidValue {
                    at: Location {
                        source_name: format!("real_driving (piece {})", p.drive.id()),
                        line: None,
                        sample: p.first,
                    },
                    column: "speed_mps",
                    value: v_first,
                    problem: "does not continue the previous piece",
                    expected: format!("{} m/s within {JOIN_TOLERANCE_KMH} km/h", Num(v_end)),
                });
            }
            (1, z_end - z_first)
        }
        _ => (0, 0.0),
    };
    speed.extend_from_slice(&v[p.first + skip..=p.last]);
    altitude.extend(z[p.first + skip..=p.last].iter().map(|zi| zi + offset));
    Ok(())
}

/// The recorded drive TUM trip 1400000034713 (2019-10-01) as it is: urban,
/// rural and motorway, 1 Hz, 5267 samples, GPS speed and smoothed GPS
/// altitude; 87.8 min, 133.1 km, ends at 114.3 km/h.
pub fn real_driving_motorway() -> Result<Cycle, CycleError> {
    let mut c = Drive::Trip34713.load()?;
    c.name = "real_driving_motorway".into();
    c.metadata = vec![
        (
            "source".into(),
            SOURCE.replace("trips 1400000034698 and ", "trip "),
        ),
        ("licence".into(), LICENCE.into()),
        (
            "description".into(),
            "recorded drive, urban then rural then motorway, 1 Hz, 87.8 min, 133.1 km; \
             GPS speed; GPS altitude (likely ellipsoidal), despiked and smoothed; \
             ends at 114.3 km/h"
                .into(),
        ),
        (ALTITUDE_SOURCE_KEY.into(), RECORDED_ALTITUDE.into()),
    ];
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::GradeOptions;

    #[test]
    fn composed_drive_starts_and_ends_standing_and_joins_continuously() {
        let c = real_driving().unwrap();
        let expected: usize = PIECES.iter().map(|p| p.last - p.first).sum::<usize>() + 1;
        assert_eq!(c.len(), expected);
        assert!(c.speed_mps[0] == 0.0 && c.speed_mps[c.len() - 1] == 0.0);
        assert!(
            (c.distance_m() - 32_750.0).abs() < 10.0,
            "{}",
            c.distance_m()
        );
        assert!(c.altitude_is_recorded());
        // Every step, joins included, keeps the recordings' bounds.
        let z = c.altitude_m.as_ref().unwrap();
        for k in 1..c.len() {
            assert!((c.speed_mps[k] - c.speed_mps[k - 1]).abs() <= 4.5 + 1e-9);
            assert!((z[k] - z[k - 1]).abs() < 10.0, "altitude step at {k}");
        }
    }

    #[test]
    fn a_join_at_unequal_speeds_is_refused_with_the_piece_named() {
        let (dv, dz) = Drive::Trip34713.recording().unwrap();
        let d = (dv.as_slice(), dz.as_slice());
        let (mut v, mut z) = (Vec::new(), Vec::new());
        append_piece(d, &piece(Drive::Trip34713, 0, 100), &mut v, &mut z).unwrap();
        let err = append_piece(d, &piece(Drive::Trip34713, 2000, 2100), &mut v, &mut z)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("piece 34713") && err.contains("sample 2000"),
            "{err}"
        );
    }

    #[test]
    fn motorway_drive_is_recording_34713() {
        let c = real_driving_motorway().unwrap();
        assert_eq!(c.len(), 5267);
        assert!(
            (c.distance_m() - 133_100.0).abs() < 200.0,
            "{}",
            c.distance_m()
        );
        let p = c.grade_profile(&GradeOptions::default());
        assert!(p.despiked > 0 && p.clipped == 0);
    }
}
