//! Trip rules of Real Driving Emissions (RDE) tests (EU 2017/1151, Annex IIIA,
//! as amended by 2018/1832), checked on a cycle.
//!
//! The cycle is resampled to 1 Hz and split into 1 s stages with the mean speed
//! v̄_k = (v_k + v_k+1)/2 (as in [`super::Mission`]). A stage is urban if
//! v̄ ≤ 60 km/h, rural if 60 < v̄ ≤ 90 km/h and motorway if v̄ > 90 km/h; its
//! distance is v̄_k·1 s. The rules, with the thresholds below:
//!
//! - distance shares: urban 29–44 %, rural 23–43 %, motorway 23–43 %;
//! - every part at least 16 km;
//! - duration 90–120 min;
//! - urban mean speed (urban distance / urban time, stops included) 15–40 km/h;
//! - at least 5 min at v̄ > 100 km/h;
//! - cumulative positive elevation gain below 1200 m per 100 km;
//! - start and end altitude at most 100 m apart;
//! - order urban → rural → motorway.
//!
//! Two rules need an operational definition here. The elevation gain follows
//! the regulation's procedure in outline: the altitude (the grade step's
//! despiked altitude, or the integral of a grade column) is interpolated on a
//! 1 m distance grid and smoothed twice by the chord grade over ±200 m,
//! z'(d) = z'(d − 1) + (z(d + 200) − z(d − 200))/400 (chords cut at the trip's
//! ends); the gain is Σ max(0, z''(d) − z''(d − 1)). The order is met when at
//! least 85 % of the distance fits one split of the trip into an urban, a
//! rural and a motorway stretch in that order (the largest such share over all
//! splits, the "order fit"); the regulation names the order but no tolerance.

use crate::cycle::{Cycle, CycleError, GradeOptions};
use serde::Serialize;

/// Highest urban speed, km/h.
pub const URBAN_MAX_KMH: f64 = 60.0;
/// Highest rural speed, km/h (motorway above).
pub const RURAL_MAX_KMH: f64 = 90.0;
/// Admissible urban share of the distance, inclusive, %.
pub const URBAN_SHARE_PCT: (f64, f64) = (29.0, 44.0);
/// Admissible rural share of the distance, inclusive, %.
pub const RURAL_SHARE_PCT: (f64, f64) = (23.0, 43.0);
/// Admissible motorway share of the distance, inclusive, %.
pub const MOTORWAY_SHARE_PCT: (f64, f64) = (23.0, 43.0);
/// Shortest admissible urban, rural and motorway distance, km.
pub const MIN_PART_KM: f64 = 16.0;
/// Admissible trip duration, inclusive, min.
pub const DURATION_MIN: (f64, f64) = (90.0, 120.0);
/// Admissible urban mean speed, inclusive, km/h.
pub const URBAN_MEAN_KMH: (f64, f64) = (15.0, 40.0);
/// Speed the motorway part must exceed for [`FAST_MIN_MIN`], km/h.
pub const FAST_KMH: f64 = 100.0;
/// Shortest time above [`FAST_KMH`], min.
pub const FAST_MIN_MIN: f64 = 5.0;
/// Cumulative positive elevation gain must stay below this, m per 100 km.
pub const MAX_GAIN_M_PER_100KM: f64 = 1200.0;
/// Half-length of the chords of the elevation smoothing, m.
pub const GAIN_SMOOTHING_M: usize = 200;
/// Largest difference of start and end altitude, m.
pub const MAX_ALTITUDE_DIFFERENCE_M: f64 = 100.0;
/// Smallest order fit (share of the distance in urban → rural → motorway
/// order), %.
pub const MIN_ORDER_FIT_PCT: f64 = 85.0;

/// One rule: its value on the cycle, the bound and whether it is met.
#[derive(Debug, Clone, Serialize)]
pub struct RdeRule {
    /// What is checked.
    pub rule: &'static str,
    /// The cycle's value, in `unit`.
    pub value: f64,
    /// Unit of `value` and of the bound.
    pub unit: &'static str,
    /// The admissible values, as text.
    pub bound: String,
    /// Whether the value is admissible.
    pub met: bool,
}

/// The RDE trip check of a cycle.
#[derive(Debug, Clone, Serialize)]
pub struct RdeCheck {
    /// The rules, in the order of the module documentation.
    pub rules: Vec<RdeRule>,
    /// Number of rules met.
    pub met: usize,
    /// Number of rules.
    pub total: usize,
}

/// Distance (m) and time (s) of the urban, rural and motorway stages.
struct Parts {
    distance_m: [f64; 3],
    time_s: [f64; 3],
}

impl RdeCheck {
    /// Checks the trip rules on a cycle (resampled to 1 Hz first).
    pub fn of_cycle(cycle: &Cycle) -> Result<RdeCheck, CycleError> {
        let c = cycle.resample_1hz()?;
        let v = &c.speed_mps;
        let stages: Vec<f64> = v.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let parts = Parts::of(&stages);
        let total_m = parts.distance_m.iter().sum::<f64>();
        let profile = c.grade_profile(&GradeOptions::default());
        let altitude = match (&profile.altitude_m, &c.grade_pct) {
            (Some(z), _) => z.clone(),
            (None, Some(_)) => integrate_grade(&profile.distance_m, &profile.grade),
            (None, None) => vec![0.0; c.len()],
        };
        let share = |k: usize| 100.0 * parts.distance_m[k] / total_m.max(1e-9);
        let [urban_m, rural_m, motorway_m] = parts.distance_m;
        let fast_s = stages.iter().filter(|&&s| s * 3.6 > FAST_KMH).count() as f64;
        let gain = smoothed_gain_m(&profile.distance_m, &altitude);
        let rules = vec![
            within("urban share", share(0), "%", URBAN_SHARE_PCT),
            within("rural share", share(1), "%", RURAL_SHARE_PCT),
            within("motorway share", share(2), "%", MOTORWAY_SHARE_PCT),
            at_least(
                "shortest part (urban, rural, motorway)",
                urban_m.min(rural_m).min(motorway_m) / 1000.0,
                "km",
                MIN_PART_KM,
            ),
            within("duration", c.duration_s() / 60.0, "min", DURATION_MIN),
            within(
                "urban mean speed",
                urban_m / parts.time_s[0].max(1e-9) * 3.6,
                "km/h",
                URBAN_MEAN_KMH,
            ),
            at_least("time above 100 km/h", fast_s / 60.0, "min", FAST_MIN_MIN),
            below(
                "positive elevation gain",
                gain / (total_m / 1e5).max(1e-9),
                "m/100 km",
                MAX_GAIN_M_PER_100KM,
            ),
            at_most(
                "start-end altitude difference",
                (altitude[altitude.len() - 1] - altitude[0]).abs(),
                "m",
                MAX_ALTITUDE_DIFFERENCE_M,
            ),
            at_least(
                "order urban, rural, motorway (fit)",
                100.0 * order_fit(&stages, total_m),
                "%",
                MIN_ORDER_FIT_PCT,
            ),
        ];
        let met = rules.iter().filter(|r| r.met).count();
        Ok(RdeCheck {
            total: rules.len(),
            met,
            rules,
        })
    }
}

impl Parts {
    fn of(stages: &[f64]) -> Parts {
        let mut parts = Parts {
            distance_m: [0.0; 3],
            time_s: [0.0; 3],
        };
        for &s in stages {
            let k = speed_class(s);
            parts.distance_m[k] += s;
            parts.time_s[k] += 1.0;
        }
        parts
    }
}

/// RDE speed class of a speed in m/s: 0 urban (≤ [`URBAN_MAX_KMH`]), 1 rural
/// (≤ [`RURAL_MAX_KMH`]), 2 motorway (above).
pub fn speed_class(speed_mps: f64) -> usize {
    let kmh = speed_mps * 3.6;
    match kmh {
        k if k <= URBAN_MAX_KMH => 0,
        k if k <= RURAL_MAX_KMH => 1,
        _ => 2,
    }
}

fn within(rule: &'static str, value: f64, unit: &'static str, (lo, hi): (f64, f64)) -> RdeRule {
    let bound = format!("{lo}–{hi} {unit}");
    let met = (lo..=hi).contains(&value);
    RdeRule {
        rule,
        value,
        unit,
        bound,
        met,
    }
}

fn at_least(rule: &'static str, value: f64, unit: &'static str, min: f64) -> RdeRule {
    let bound = format!("≥ {min} {unit}");
    RdeRule {
        rule,
        value,
        unit,
        bound,
        met: value >= min,
    }
}

fn at_most(rule: &'static str, value: f64, unit: &'static str, max: f64) -> RdeRule {
    let bound = format!("≤ {max} {unit}");
    RdeRule {
        rule,
        value,
        unit,
        bound,
        met: value <= max,
    }
}

fn below(rule: &'static str, value: f64, unit: &'static str, max: f64) -> RdeRule {
    let bound = format!("< {max} {unit}");
    RdeRule {
        rule,
        value,
        unit,
        bound,
        met: value < max,
    }
}

/// Altitude from a grade: z_0 = 0, z_i = z_{i−1} + ½(g_{i−1} + g_i)(s_i − s_{i−1}).
fn integrate_grade(s: &[f64], grade: &[f64]) -> Vec<f64> {
    let mut z = vec![0.0];
    for i in 1..s.len() {
        z.push(z[i - 1] + 0.5 * (grade[i - 1] + grade[i]) * (s[i] - s[i - 1]));
    }
    z
}

/// Cumulative positive gain of the altitude after two ±200 m chord smoothings
/// on a 1 m grid (see the module documentation), m.
fn smoothed_gain_m(s: &[f64], z: &[f64]) -> f64 {
    let length = s[s.len() - 1];
    if length < 1.0 {
        return 0.0;
    }
    let grid: Vec<f64> = (0..=length.floor() as usize).map(|d| d as f64).collect();
    let twice = chord_smoothed(&chord_smoothed(&interpolate(s, z, &grid)));
    twice.windows(2).map(|w| (w[1] - w[0]).max(0.0)).sum()
}

/// z'(0) = z(0), z'(d) = z'(d − 1) + (z(b) − z(a))/(b − a) with
/// a = max(0, d − 200), b = min(n − 1, d + 200).
fn chord_smoothed(z: &[f64]) -> Vec<f64> {
    let n = z.len();
    let mut out = vec![z[0]];
    for d in 1..n {
        let (a, b) = (
            d.saturating_sub(GAIN_SMOOTHING_M),
            (d + GAIN_SMOOTHING_M).min(n - 1),
        );
        out.push(out[d - 1] + (z[b] - z[a]) / (b - a) as f64);
    }
    out
}

/// z at the grid distances, linear between samples; where the cycle stands
/// (equal s) the first sample counts.
fn interpolate(s: &[f64], z: &[f64], grid: &[f64]) -> Vec<f64> {
    let mut j = 0;
    grid.iter()
        .map(|&d| {
            while j + 2 < s.len() && s[j + 1] < d {
                j += 1;
            }
            let span = s[j + 1] - s[j];
            if span <= 0.0 {
                return z[j + 1];
            }
            let f = ((d - s[j]) / span).clamp(0.0, 1.0);
            z[j] + f * (z[j + 1] - z[j])
        })
        .collect()
}

/// Largest share of the distance that fits urban stages before a split i,
/// rural ones between i and j and motorway ones from j on (i ≤ j), over all
/// splits: max_{i≤j} U(0, i) + R(i, j) + M(j, n), in O(n) with prefix sums.
fn order_fit(stages: &[f64], total_m: f64) -> f64 {
    let n = stages.len();
    let mut prefix = vec![[0.0f64; 3]; n + 1];
    for (k, &s) in stages.iter().enumerate() {
        prefix[k + 1] = prefix[k];
        prefix[k + 1][speed_class(s)] += s;
    }
    let motorway_total = prefix[n][2];
    let mut best_urban_minus_rural = f64::NEG_INFINITY;
    let mut best = 0.0f64;
    for p in &prefix {
        best_urban_minus_rural = best_urban_minus_rural.max(p[0] - p[1]);
        best = best.max(best_urban_minus_rural + p[1] + motorway_total - p[2]);
    }
    best / total_m.max(1e-9)
}

#[cfg(test)]
mod tests;
