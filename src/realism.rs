//! Realism statistics of cycle sets: the kinematics emissions engineers
//! compare between drives (RDE trip dynamics, stops, idling, speed classes,
//! the speed–acceleration frequency distribution), for comparing generated
//! missions with recorded drives.
//!
//! Every cycle is resampled to 1 Hz (Δt = 1 s). Sample i has the speed v_i
//! and, as in RDE (EU 2017/1151 Annex IIIA, Appendix 7a), the central
//! difference a_i = (v_{i+1} − v_{i−1})/(2Δt), one-sided at the two ends
//! (a_0 = (v_1 − v_0)/Δt, a_n = (v_n − v_{n−1})/Δt). A set's statistics pool
//! the samples of all its cycles: N samples, time T = N·Δt, distance
//! D = Σ v_i·Δt (for a cycle from standstill to standstill this is its
//! trapezoidal distance):
//!
//! - mean speed v̄ = D/T;
//! - idle share = #{i : v_i < 0.1 m/s}/N ([`STANDSTILL_MPS`]);
//! - stops per km = Σ stops/(D/1000 m), stops as [`count_stops`] counts them
//!   in each cycle;
//! - hard-braking share = #{i : a_i < −3 m/s²}/N ([`HARD_BRAKING_MPS2`]);
//! - the time share of RDE class k (urban v ≤ 60, rural 60 < v ≤ 90,
//!   motorway v > 90 km/h, by [`speed_class`] of v_i): N_k/N;
//! - per class k, and over all samples: the mean speed v̄_k = Σ_{i∈k} v_i/N_k,
//!   the relative positive acceleration
//!   RPA_k = Σ_{i∈k, a_i > 0.1} v_i·a_i·Δt / Σ_{i∈k} v_i·Δt (m/s²), and
//!   (v·a⁺)_k,95, the 95th percentile of {v_i·a_i : i ∈ k, a_i > 0.1 m/s²}
//!   (m²/s³; nearest rank: the value of rank ⌈0.95·N⁺_k⌉ in ascending order);
//! - RDE's verdict on the dynamics of class k ([`Dynamics`]), v̄_k in km/h:
//!   too dynamic when (v·a⁺)_k,95 exceeds 0.136·v̄_k + 14.44 (v̄_k ≤ 74.6)
//!   or 0.0742·v̄_k + 18.966 (v̄_k above 74.6); too mild when RPA_k is below
//!   −0.0016·v̄_k + 0.1755 (v̄_k ≤ 94.05) or 0.025 (v̄_k above 94.05); fewer
//!   than 150 samples with a_i above 0.1 m/s² give no verdict;
//! - the SAFD and the distances between two sets' SAFDs ([`safd`]).
//!
//! RDE applies the dynamics rules to one trip; pooled over a set they describe
//! the set's driving as one long trip. [`crate::mission::Features::rpa_mps2`] is the
//! RPA of one mission on its 1 s stages without the 0.1 m/s² threshold.

pub mod report;
pub mod safd;

use crate::cycle::{count_stops, Cycle, CycleError, INDEX_FILE, STANDSTILL_MPS};
use crate::mission::rde::speed_class;
use crate::study::read_index;
use safd::{Safd, SafdDistance};
use std::path::Path;

pub use report::Comparison;

/// Accelerations below this count as hard braking, m/s².
pub const HARD_BRAKING_MPS2: f64 = -3.0;
/// RDE's threshold of a positive acceleration, m/s².
pub const POSITIVE_ACCEL_MPS2: f64 = 0.1;
/// Least number of samples with a > [`POSITIVE_ACCEL_MPS2`] for a verdict on a
/// class's dynamics (RDE).
pub const MIN_POSITIVE_SAMPLES: usize = 150;
/// Names of the RDE speed classes, in [`speed_class`] order.
pub const CLASS_NAMES: [&str; 3] = ["urban", "rural", "motorway"];

/// Errors of reading and comparing cycle sets.
#[derive(Debug, thiserror::Error)]
pub enum RealismError {
    /// A set's path is neither a cycle file nor a folder with an index.
    #[error("{path}: {reason}")]
    Set {
        /// The set as given.
        path: String,
        /// What is wrong, and how to fix it.
        reason: String,
    },
    /// A cycle of a set cannot be read.
    #[error("set {set}: {cause}")]
    Cycle {
        /// The set as given.
        set: String,
        /// The reader's error (names the file and line).
        cause: Box<CycleError>,
    },
}

/// RDE's verdict on the dynamics of one speed class (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dynamics {
    /// Within both bounds.
    Ok,
    /// (v·a⁺)_95 above its bound.
    TooDynamic,
    /// RPA below its bound.
    TooMild,
    /// Fewer than [`MIN_POSITIVE_SAMPLES`] samples with a > 0.1 m/s².
    FewSamples,
}

impl Dynamics {
    /// Short name for tables and CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            Dynamics::Ok => "ok",
            Dynamics::TooDynamic => "too dynamic",
            Dynamics::TooMild => "too mild",
            Dynamics::FewSamples => "few samples",
        }
    }

    /// The verdict for a class with mean speed `mean_kmh`, `positive` samples
    /// with a > 0.1 m/s², the given (v·a⁺)_95 (m²/s³) and RPA (m/s²).
    pub fn judge(mean_kmh: f64, positive: usize, va_pos_p95: f64, rpa: f64) -> Dynamics {
        if positive < MIN_POSITIVE_SAMPLES {
            return Dynamics::FewSamples;
        }
        let va_bound = if mean_kmh <= 74.6 {
            0.136 * mean_kmh + 14.44
        } else {
            0.0742 * mean_kmh + 18.966
        };
        let rpa_bound = if mean_kmh <= 94.05 {
            -0.0016 * mean_kmh + 0.1755
        } else {
            0.025
        };
        if va_pos_p95 > va_bound {
            Dynamics::TooDynamic
        } else if rpa < rpa_bound {
            Dynamics::TooMild
        } else {
            Dynamics::Ok
        }
    }
}

/// Statistics of the samples of one speed class (or of all samples).
#[derive(Debug, Clone, PartialEq)]
pub struct ClassStats {
    /// N_k/N.
    pub time_share: f64,
    /// v̄_k, km/h (`None` without samples).
    pub mean_speed_kmh: Option<f64>,
    /// RPA_k, m/s² (`None` when the class has no distance).
    pub rpa_mps2: Option<f64>,
    /// (v·a⁺)_k,95, m²/s³ (`None` without a sample with a > 0.1 m/s²).
    pub va_pos_p95_m2ps3: Option<f64>,
    /// N⁺_k, samples with a > 0.1 m/s².
    pub positive_samples: usize,
    /// RDE's verdict (`None` without samples).
    pub dynamics: Option<Dynamics>,
}

/// The statistics of one set of cycles (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SetStats {
    /// The set's name (its path as given).
    pub name: String,
    /// Number of cycles.
    pub cycles: usize,
    /// N, 1 Hz samples (time in s).
    pub samples: usize,
    /// D, km.
    pub distance_km: f64,
    /// Share of samples below 0.1 m/s.
    pub idle_share: f64,
    /// Stops per km.
    pub stops_per_km: f64,
    /// Share of samples with a < −3 m/s².
    pub hard_braking_share: f64,
    /// Over all samples.
    pub all: ClassStats,
    /// Urban, rural, motorway.
    pub classes: [ClassStats; 3],
    /// Speed–acceleration frequency distribution.
    pub safd: Safd,
}

/// Speed and acceleration of one 1 Hz sample.
#[derive(Debug, Clone, Copy)]
struct Sample {
    v: f64,
    a: f64,
}

/// The 1 Hz samples of a cycle with their central-difference accelerations.
fn samples(cycle: &Cycle) -> Result<Vec<Sample>, CycleError> {
    let v = cycle.resample_1hz()?.speed_mps;
    let n = v.len();
    Ok((0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let span = (hi - lo).max(1) as f64;
            Sample {
                v: v[i],
                a: (v[hi] - v[lo]) / span,
            }
        })
        .collect())
}

/// Nearest-rank percentile `q` (0–1) of unsorted values; `None` when empty.
fn nearest_rank(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let rank = (q * values.len() as f64).ceil().max(1.0) as usize;
    Some(values[rank.min(values.len()) - 1])
}

impl ClassStats {
    /// Statistics of `class` (the samples of that class) among `total` samples.
    fn of(class: &[Sample], total: usize) -> ClassStats {
        let n = class.len();
        let distance: f64 = class.iter().map(|s| s.v).sum();
        let mut va: Vec<f64> = class
            .iter()
            .filter(|s| s.a > POSITIVE_ACCEL_MPS2)
            .map(|s| s.v * s.a)
            .collect();
        let positive = va.len();
        let rpa = (distance > 0.0).then(|| va.iter().sum::<f64>() / distance);
        let p95 = nearest_rank(&mut va, 0.95);
        let mean_kmh = (n > 0).then(|| distance / n as f64 * 3.6);
        let dynamics =
            mean_kmh.map(|m| Dynamics::judge(m, positive, p95.unwrap_or(0.0), rpa.unwrap_or(0.0)));
        ClassStats {
            time_share: n as f64 / total.max(1) as f64,
            mean_speed_kmh: mean_kmh,
            rpa_mps2: rpa,
            va_pos_p95_m2ps3: p95,
            positive_samples: positive,
            dynamics,
        }
    }
}

impl SetStats {
    /// The statistics of the cycles of a set named `name`.
    pub fn of_cycles(name: &str, cycles: &[Cycle]) -> Result<SetStats, RealismError> {
        let mut all = Vec::new();
        let mut stops = 0;
        for c in cycles {
            all.extend(samples(c).map_err(|cause| RealismError::Cycle {
                set: name.to_string(),
                cause: Box::new(cause),
            })?);
            stops += count_stops(&c.speed_mps);
        }
        if all.is_empty() {
            return Err(RealismError::Set {
                path: name.to_string(),
                reason: "the set holds no cycle".into(),
            });
        }
        let n = all.len();
        let share = |pred: &dyn Fn(&Sample) -> bool| {
            all.iter().filter(|s| pred(s)).count() as f64 / n as f64
        };
        let distance_km = all.iter().map(|s| s.v).sum::<f64>() / 1000.0;
        let by_class = |k: usize| -> Vec<Sample> {
            all.iter()
                .copied()
                .filter(|s| speed_class(s.v) == k)
                .collect()
        };
        let mut safd = Safd::default();
        for s in &all {
            safd.add(s.v, s.a);
        }
        Ok(SetStats {
            name: name.to_string(),
            cycles: cycles.len(),
            samples: n,
            distance_km,
            idle_share: share(&|s| s.v < STANDSTILL_MPS),
            stops_per_km: stops as f64 / distance_km.max(1e-9),
            hard_braking_share: share(&|s| s.a < HARD_BRAKING_MPS2),
            all: ClassStats::of(&all, n),
            classes: [0, 1, 2].map(|k| ClassStats::of(&by_class(k), n)),
            safd,
        })
    }

    /// Reads a set ([`read_set`]) and computes its statistics.
    pub fn of_path(path: &Path) -> Result<SetStats, RealismError> {
        SetStats::of_cycles(&path.display().to_string(), &read_set(path)?)
    }

    /// Distances of this set's SAFD to `reference`'s: over all cells and over
    /// the urban cells (below 60 km/h) only, each renormalised.
    pub fn safd_distance(&self, reference: &SetStats) -> (SafdDistance, SafdDistance) {
        (
            self.safd.distance(&reference.safd, false),
            self.safd.distance(&reference.safd, true),
        )
    }
}

/// The cycles of a set: a folder with an `index.csv` (its missions, in index
/// order), an `index.csv` itself, or a single cycle file.
pub fn read_set(path: &Path) -> Result<Vec<Cycle>, RealismError> {
    let set = path.display().to_string();
    let bad = |reason: String| RealismError::Set {
        path: set.clone(),
        reason,
    };
    let index = if path.is_dir() {
        let index = path.join(INDEX_FILE);
        if !index.is_file() {
            return Err(bad(format!(
                "the folder has no {INDEX_FILE}; give a folder of generated missions \
                 (h2hev cycles generate) or a cycle file"
            )));
        }
        Some(index)
    } else if path.file_name().and_then(|n| n.to_str()) == Some(INDEX_FILE) {
        Some(path.to_path_buf())
    } else if path.is_file() {
        None
    } else {
        return Err(bad("no such file or folder".into()));
    };
    let files = match index {
        Some(index) => read_index(&index)
            .map_err(|e| bad(e.to_string()))?
            .into_iter()
            .map(|m| m.path)
            .collect(),
        None => vec![path.to_path_buf()],
    };
    if files.is_empty() {
        return Err(bad(format!("{INDEX_FILE} lists no mission")));
    }
    files
        .iter()
        .map(|f| {
            Cycle::read_csv(f).map_err(|cause| RealismError::Cycle {
                set: set.clone(),
                cause: Box::new(cause),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests;
