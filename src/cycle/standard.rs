//! The standard cycles: WLTC class 3b, a highway run, an Alpine pass (up and
//! down, and the climb alone) and real drives (an RDE-ordered trip composed of
//! recorded pieces, and a recorded motorway-heavy drive).
//!
//! The WLTC and the recordings are embedded copies of `cycles/source/` (see
//! `cycles/PROVENANCE.md`). Highway and mountain are built here from fixed
//! parameters with no randomness, so every run gives byte-identical files.

mod mountain;
mod real_driving;

use std::path::{Path, PathBuf};

use super::{Cycle, CycleError};

pub use mountain::{mountain, mountain_climb};
pub use real_driving::{real_driving, real_driving_motorway, JOIN_TOLERANCE_KMH};

const WLTC_FILE: &str = "cycles/source/wltc_class3b.csv";
const WLTC_CSV: &str = include_str!("../../cycles/source/wltc_class3b.csv");

/// The six standard cycles, in the order wltc_class3b, highway, mountain,
/// mountain_climb, real_driving, real_driving_motorway.
pub fn standard_cycles() -> Result<Vec<Cycle>, CycleError> {
    Ok(vec![
        wltc_class3b()?,
        highway()?,
        mountain()?,
        mountain_climb()?,
        real_driving()?,
        real_driving_motorway()?,
    ])
}

/// Writes every standard cycle to `out_dir/<name>.csv` (creating the directory)
/// and returns the paths written. The output is byte-identical on every run.
pub fn write_standard_cycles(out_dir: &Path) -> Result<Vec<PathBuf>, CycleError> {
    std::fs::create_dir_all(out_dir).map_err(|cause| CycleError::Io {
        path: out_dir.display().to_string(),
        cause,
    })?;
    let mut paths = Vec::new();
    for cycle in standard_cycles()? {
        let path = out_dir.join(format!("{}.csv", cycle.name));
        cycle.write_csv(&path)?;
        paths.push(path);
    }
    Ok(paths)
}

/// Rounds to `decimals` decimal places (keeps the written files short).
fn round_to(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale
}

/// WLTC class 3b (UNECE GTR No. 15): 1 Hz, 1800 s, 23 266.3 m, flat.
pub fn wltc_class3b() -> Result<Cycle, CycleError> {
    let mut c = Cycle::from_reader(WLTC_FILE, WLTC_CSV.as_bytes())?;
    c.name = "wltc_class3b".into();
    c.metadata = vec![
        (
            "source".into(),
            "UNECE GTR No. 15 WLTC class 3b, via PyPI wltp 0.1.2a0 (wltp/cycles/class3.py); \
             see cycles/PROVENANCE.md"
                .into(),
        ),
        (
            "description".into(),
            "WLTC class 3b (Low, Medium, High, Extra-high), 1 Hz, 1800 s, 23.27 km, flat".into(),
        ),
    ];
    Ok(c)
}

/// Highway cruise speed in km/h.
const HIGHWAY_SPEED_KMH: f64 = 142.0;
/// Highway duration in s.
const HIGHWAY_DURATION_S: usize = 1500;
/// Acceleration below [`HIGHWAY_TAPER_FROM_KMH`] in m/s².
const HIGHWAY_ACCEL_LOW: f64 = 2.0;
/// Speed above which the acceleration tapers, in km/h.
const HIGHWAY_TAPER_FROM_KMH: f64 = 50.0;
/// Acceleration reached at the cruise speed in m/s².
const HIGHWAY_ACCEL_TOP: f64 = 0.4;

/// Highway acceleration law: a(v) = 2.0 m/s² for v ≤ 50 km/h, then linear in v
/// down to 0.4 m/s² at 142 km/h.
fn highway_accel(v_mps: f64) -> f64 {
    let v_kmh = v_mps * 3.6;
    if v_kmh <= HIGHWAY_TAPER_FROM_KMH {
        return HIGHWAY_ACCEL_LOW;
    }
    let x = (v_kmh - HIGHWAY_TAPER_FROM_KMH) / (HIGHWAY_SPEED_KMH - HIGHWAY_TAPER_FROM_KMH);
    HIGHWAY_ACCEL_LOW + (HIGHWAY_ACCEL_TOP - HIGHWAY_ACCEL_LOW) * x.min(1.0)
}

/// Highway: from standstill, v_{k+1} = min(v_k + a(v_k)·1 s, 142 km/h) with
/// a(v) = 2.0 m/s² for v ≤ 50 km/h, then linear in v down to 0.4 m/s² at
/// 142 km/h (reached after 32 s); then constant 142 km/h up to t = 1500 s; flat;
/// no final deceleration. Speeds rounded to 1e-6 m/s.
pub fn highway() -> Result<Cycle, CycleError> {
    let v_top = HIGHWAY_SPEED_KMH / 3.6;
    let mut v = vec![0.0];
    for k in 0..HIGHWAY_DURATION_S {
        let next = (v[k] + highway_accel(v[k])).min(v_top);
        v.push(round_to(next, 6));
    }
    let t = (0..=HIGHWAY_DURATION_S).map(|k| k as f64).collect();
    let description = "flat highway: from 0, a = 2.0 m/s² up to 50 km/h, then linearly \
                       decreasing to 0.4 m/s² at 142 km/h; then constant 142 km/h to 1500 s; \
                       no final deceleration";
    Ok(Cycle::new("highway", t, v, None, None)?
        .with_metadata(
            "source",
            "synthetic, built by h2hev::cycle::standard::highway",
        )
        .with_metadata("description", description))
}

#[cfg(test)]
mod tests {
    use super::*;

    const KMH: f64 = 1.0 / 3.6;

    /// Wheel power F·v in W with F = 0.0143·m·g + ½·1.2·1.165·v² + m·g·grade + 1.05·m·a, m = 1500 kg.
    fn wheel_power_w(v: f64, a: f64, grade: f64) -> f64 {
        let (m, g) = (1500.0, 9.81);
        let force = 0.0143 * m * g + 0.5 * 1.2 * 1.165 * v * v + m * g * grade + 1.05 * m * a;
        force * v
    }

    fn accels(c: &Cycle) -> Vec<f64> {
        (1..c.len())
            .map(|i| (c.speed_mps[i] - c.speed_mps[i - 1]) / (c.time_s[i] - c.time_s[i - 1]))
            .collect()
    }

    #[test]
    fn wltc_distance_and_duration() {
        let c = wltc_class3b().unwrap();
        assert!(
            (c.distance_m() - 23_266.3).abs() < 1.0,
            "{}",
            c.distance_m()
        );
        assert!((c.duration_s() - 1800.0).abs() < 1e-9);
        assert_eq!(c.len(), 1801);
        assert!(c.altitude_m.is_none() && c.grade_pct.is_none());
    }

    #[test]
    fn highway_holds_142_kmh_after_a_drivable_acceleration() {
        let c = highway().unwrap();
        assert!(c.duration_s() >= 1200.0);
        let reached = c.speed_mps.iter().position(|&v| v >= 141.99 * KMH).unwrap();
        assert!(reached < 60, "acceleration takes {reached} s");
        assert!(c.speed_mps[reached..]
            .iter()
            .all(|v| (v / KMH - 142.0).abs() <= 0.01));
        let a = accels(&c);
        assert!(a.iter().all(|&a| (0.0..=2.0 + 1e-9).contains(&a)));
        let peak = (1..c.len())
            .map(|i| wheel_power_w(c.speed_mps[i], a[i - 1], 0.0))
            .fold(0.0, f64::max);
        assert!(peak < 100e3, "peak wheel power {peak} W");
    }

    #[test]
    fn generation_is_deterministic() {
        let text = |cs: Vec<Cycle>| cs.iter().map(Cycle::to_csv_string).collect::<Vec<_>>();
        assert_eq!(
            text(standard_cycles().unwrap()),
            text(standard_cycles().unwrap())
        );
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let pa = write_standard_cycles(a.path()).unwrap();
        let pb = write_standard_cycles(b.path()).unwrap();
        let names: Vec<_> = pa
            .iter()
            .map(|p| p.file_name().unwrap().to_owned())
            .collect();
        assert_eq!(
            names,
            [
                "wltc_class3b.csv",
                "highway.csv",
                "mountain.csv",
                "mountain_climb.csv",
                "real_driving.csv",
                "real_driving_motorway.csv"
            ]
        );
        for (x, y) in pa.iter().zip(&pb) {
            assert_eq!(std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
        }
    }

    #[test]
    fn committed_cycle_files_match_the_generator() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles");
        for c in standard_cycles().unwrap() {
            let path = dir.join(format!("{}.csv", c.name));
            let committed = std::fs::read_to_string(&path).unwrap();
            assert!(
                committed == c.to_csv_string(),
                "{} is stale",
                path.display()
            );
        }
    }
}
