//! A comparison of cycle sets: one row of statistics per set, the SAFD
//! distances to a reference set, as a text table and as CSV.
//!
//! CSV columns (one row per set, in the order given; empty = undefined, e.g. a
//! class without samples): `set,cycles,hours,km,mean_kmh,idle_share,
//! stops_per_km,hard_braking_share,rpa_mps2,va_pos_p95_m2ps3`, then for each of
//! `urban`, `rural`, `motorway`: `<class>_time_share,<class>_mean_kmh,
//! <class>_rpa_mps2,<class>_va_pos_p95_m2ps3,<class>_dynamics`, then
//! `safd_tv,safd_hellinger,urban_safd_tv,urban_safd_hellinger` (to the
//! reference set). Floats are written with six significant digits.

use super::safd::{accel_bounds_mps2, speed_bounds_kmh, SafdDistance, ACCEL_CELLS, SPEED_CELLS};
use super::{ClassStats, RealismError, SetStats, CLASS_NAMES};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The statistics of several sets and their SAFD distances to one of them.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The sets, in the order given.
    pub sets: Vec<SetStats>,
    /// Index of the reference set in `sets`.
    pub reference: usize,
}

/// Six significant digits, or empty for `None`.
fn num(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) => {
            let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
            format!("{x:.digits$}")
        }
        None => String::new(),
    }
}

fn class_fields(c: &ClassStats) -> [String; 5] {
    [
        num(Some(c.time_share)),
        num(c.mean_speed_kmh),
        num(c.rpa_mps2),
        num(c.va_pos_p95_m2ps3),
        c.dynamics.map(|d| d.as_str()).unwrap_or("").into(),
    ]
}

impl Comparison {
    /// Reads every set; `reference` (one of `paths`) defaults to the first.
    pub fn of_paths(
        paths: &[PathBuf],
        reference: Option<&PathBuf>,
    ) -> Result<Comparison, RealismError> {
        let reference = match reference {
            None => 0,
            Some(r) => paths
                .iter()
                .position(|p| p == r)
                .ok_or_else(|| RealismError::Set {
                    path: r.display().to_string(),
                    reason: "the reference is not one of the sets; give it as a SET too".into(),
                })?,
        };
        let sets = paths
            .iter()
            .map(|p| SetStats::of_path(p))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Comparison { sets, reference })
    }

    fn distances(&self, s: &SetStats) -> (SafdDistance, SafdDistance) {
        s.safd_distance(&self.sets[self.reference])
    }

    /// The CSV text (see the module documentation).
    pub fn csv(&self) -> String {
        let mut header: Vec<String> = [
            "set",
            "cycles",
            "hours",
            "km",
            "mean_kmh",
            "idle_share",
            "stops_per_km",
            "hard_braking_share",
            "rpa_mps2",
            "va_pos_p95_m2ps3",
        ]
        .map(String::from)
        .to_vec();
        for c in CLASS_NAMES {
            for f in [
                "time_share",
                "mean_kmh",
                "rpa_mps2",
                "va_pos_p95_m2ps3",
                "dynamics",
            ] {
                header.push(format!("{c}_{f}"));
            }
        }
        header.extend(
            [
                "safd_tv",
                "safd_hellinger",
                "urban_safd_tv",
                "urban_safd_hellinger",
            ]
            .map(String::from),
        );
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut write = |record: Vec<String>| {
            w.write_record(&record)
                .expect("writing CSV to memory cannot fail")
        };
        write(header);
        for s in &self.sets {
            let (all, urban) = self.distances(s);
            let mut row = vec![
                s.name.clone(),
                s.cycles.to_string(),
                num(Some(s.samples as f64 / 3600.0)),
                num(Some(s.distance_km)),
                num(s.all.mean_speed_kmh),
                num(Some(s.idle_share)),
                num(Some(s.stops_per_km)),
                num(Some(s.hard_braking_share)),
                num(s.all.rpa_mps2),
                num(s.all.va_pos_p95_m2ps3),
            ];
            for c in &s.classes {
                row.extend(class_fields(c));
            }
            row.extend(
                [
                    all.total_variation,
                    all.hellinger,
                    urban.total_variation,
                    urban.hellinger,
                ]
                .map(|x| num(Some(x))),
            );
            write(row);
        }
        let bytes = w.into_inner().expect("flushing CSV to memory cannot fail");
        String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
    }

    /// The SAFDs in long form: `set,v_lo_kmh,v_hi_kmh,a_lo_mps2,a_hi_mps2,
    /// count,share`, one row per non-empty cell (open bounds empty).
    pub fn safd_csv(&self) -> String {
        let mut out = String::from("set,v_lo_kmh,v_hi_kmh,a_lo_mps2,a_hi_mps2,count,share\n");
        for s in &self.sets {
            let total = s.safd.total().max(1) as f64;
            for vs in 0..SPEED_CELLS {
                for ac in 0..ACCEL_CELLS {
                    let n = s.safd.count(vs, ac);
                    if n == 0 {
                        continue;
                    }
                    let (vlo, vhi) = speed_bounds_kmh(vs);
                    let (alo, ahi) = accel_bounds_mps2(ac);
                    let _ = writeln!(
                        out,
                        "{},{vlo},{},{},{},{n},{}",
                        csv_field(&s.name),
                        num(vhi),
                        num(alo),
                        num(ahi),
                        num(Some(n as f64 / total))
                    );
                }
            }
        }
        out
    }

    /// A text table: the overall statistics, then the classes, then the
    /// distances to the reference.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let name_w = self
            .sets
            .iter()
            .map(|s| s.name.len())
            .max()
            .unwrap_or(3)
            .max(3);
        let _ = writeln!(
            out,
            "{:<name_w$} {:>6} {:>8} {:>7} {:>6} {:>7} {:>7} {:>6} {:>6}",
            "set", "cycles", "km", "v km/h", "idle%", "stop/km", "brake%", "RPA", "va95"
        );
        for s in &self.sets {
            let _ = writeln!(
                out,
                "{:<name_w$} {:>6} {:>8.1} {:>7.1} {:>6.1} {:>7.2} {:>7.2} {:>6.3} {:>6.2}",
                s.name,
                s.cycles,
                s.distance_km,
                s.all.mean_speed_kmh.unwrap_or(0.0),
                100.0 * s.idle_share,
                s.stops_per_km,
                100.0 * s.hard_braking_share,
                s.all.rpa_mps2.unwrap_or(0.0),
                s.all.va_pos_p95_m2ps3.unwrap_or(0.0),
            );
        }
        for (k, class) in CLASS_NAMES.iter().enumerate() {
            let _ = writeln!(
                out,
                "\n{class:<name_w$} {:>6} {:>7} {:>6} {:>6}  dynamics (RDE)",
                "time%", "v km/h", "RPA", "va95"
            );
            for s in &self.sets {
                let c = &s.classes[k];
                let opt = |v: Option<f64>, d: usize| match v {
                    Some(x) => format!("{x:.d$}"),
                    None => "-".into(),
                };
                let _ = writeln!(
                    out,
                    "{:<name_w$} {:>6.1} {:>7} {:>6} {:>6}  {}",
                    s.name,
                    100.0 * c.time_share,
                    opt(c.mean_speed_kmh, 1),
                    opt(c.rpa_mps2, 3),
                    opt(c.va_pos_p95_m2ps3, 2),
                    c.dynamics.map(|d| d.as_str()).unwrap_or("-"),
                );
            }
        }
        let _ = writeln!(
            out,
            "\nSAFD distance to {}\n{:<name_w$} {:>6} {:>6} {:>8} {:>8}",
            self.sets[self.reference].name, "set", "TV", "H", "urban TV", "urban H",
        );
        for s in &self.sets {
            let (all, urban) = self.distances(s);
            let _ = writeln!(
                out,
                "{:<name_w$} {:>6.3} {:>6.3} {:>8.3} {:>8.3}",
                s.name, all.total_variation, all.hellinger, urban.total_variation, urban.hellinger
            );
        }
        out
    }
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
