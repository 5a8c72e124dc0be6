//! The mountain cycles: an Alpine pass road, driven up (`mountain_climb`) or up
//! and down again (`mountain`).
//!
//! The climb is 15 sections of constant grade (16.3 km, +1295.5 m), at 70 km/h
//! with 12 hairpins at 27 km/h. The pass adds a flat summit of 300 m and then
//! the same road downhill: the sections in reverse order with the opposite
//! grade, the hairpins at the mirrored distances. It is driven through without
//! a stop, so the pass ends at the altitude it started at.

use super::round_to;
use crate::cycle::grade::cumulative_distance_m;
use crate::cycle::{Cycle, CycleError};

/// Climb sections: (length in m, grade in %). 16.3 km, +1295.5 m.
const SECTIONS: [(f64, f64); 15] = [
    (1200.0, 6.0),
    (1500.0, 7.5),
    (900.0, 9.0),
    (1300.0, 8.0),
    (800.0, 10.0),
    (1400.0, 7.0),
    (1100.0, 8.5),
    (700.0, 5.5),
    (1500.0, 9.0),
    (1000.0, 8.0),
    (1200.0, 9.5),
    (900.0, 7.0),
    (1300.0, 8.5),
    (700.0, 6.5),
    (800.0, 8.5),
];
/// Length over which the grade changes linearly between sections, in m
/// (centred on the section boundary, so each section keeps its rise).
const TRANSITION_M: f64 = 60.0;
/// Length of the flat summit of the pass, in m.
const SUMMIT_M: f64 = 300.0;
/// Hairpin centres of the climb, in m from its start.
const HAIRPINS_M: [f64; 12] = [
    3900.0, 4600.0, 5350.0, 6500.0, 7600.0, 9300.0, 10000.0, 10700.0, 11900.0, 12900.0, 14100.0,
    15100.0,
];
/// Length driven at hairpin speed around each centre, in m.
const HAIRPIN_LENGTH_M: f64 = 40.0;
/// Hairpin speed in km/h.
const HAIRPIN_KMH: f64 = 27.0;
/// Cruise speed in km/h.
const CRUISE_KMH: f64 = 70.0;
/// Braking deceleration in m/s².
const DECEL: f64 = 1.5;
/// Acceleration at or below hairpin speed in m/s².
const ACCEL_LOW: f64 = 1.5;
/// Acceleration at cruise speed in m/s² (linear in v in between).
const ACCEL_HIGH: f64 = 0.8;
/// Altitude at the start in m.
const START_ALTITUDE_M: f64 = 1000.0;
/// Step of the distance grid the speed profile is built on, in m.
const DS_M: f64 = 0.5;

/// A mountain road: its sections (length m, grade %) and hairpin centres (m).
struct Road {
    sections: Vec<(f64, f64)>,
    hairpins: Vec<f64>,
}

impl Road {
    /// The climb.
    fn climb() -> Road {
        Road {
            sections: SECTIONS.to_vec(),
            hairpins: HAIRPINS_M.to_vec(),
        }
    }

    /// The pass: the climb, the flat summit, then the climb's sections in
    /// reverse with the opposite grade and the hairpins at L − c.
    fn pass() -> Road {
        let climb = Road::climb();
        let mut sections = climb.sections.clone();
        sections.push((SUMMIT_M, 0.0));
        sections.extend(climb.sections.iter().rev().map(|&(l, g)| (l, -g)));
        let length: f64 = sections.iter().map(|s| s.0).sum();
        let mut hairpins = climb.hairpins.clone();
        hairpins.extend(climb.hairpins.iter().rev().map(|c| length - c));
        Road { sections, hairpins }
    }

    /// Knots (s in m, grade as fraction) of the piecewise-linear grade.
    fn grade_knots(&self) -> (Vec<f64>, Vec<f64>) {
        let half = 0.5 * TRANSITION_M;
        let (mut s, mut g) = (vec![0.0], vec![self.sections[0].1 / 100.0]);
        let mut boundary = 0.0;
        for pair in self.sections.windows(2) {
            boundary += pair[0].0;
            s.extend([boundary - half, boundary + half]);
            g.extend([pair[0].1 / 100.0, pair[1].1 / 100.0]);
        }
        let last = self.sections[self.sections.len() - 1];
        s.push(boundary + last.0);
        g.push(last.1 / 100.0);
        (s, g)
    }

    /// Speed limit at distance s, m/s (the hairpin speed within half a hairpin
    /// length of a centre, else the cruise speed).
    fn speed_limit(&self, s: f64) -> f64 {
        let in_hairpin = self
            .hairpins
            .iter()
            .any(|c| (s - c).abs() <= 0.5 * HAIRPIN_LENGTH_M);
        let kmh = if in_hairpin { HAIRPIN_KMH } else { CRUISE_KMH };
        kmh / 3.6
    }

    /// Drivable speed on the distance grid: limit (0 at both ends), forward
    /// (acceleration) and backward (braking) passes.
    fn speed_on_distance(&self, length: f64) -> Vec<f64> {
        let n = (length / DS_M).round() as usize + 1;
        let mut v: Vec<f64> = (0..n).map(|i| self.speed_limit(i as f64 * DS_M)).collect();
        v[0] = 0.0;
        v[n - 1] = 0.0;
        for i in 0..n - 1 {
            let reachable = (v[i] * v[i] + 2.0 * accel(v[i]) * DS_M).sqrt();
            v[i + 1] = v[i + 1].min(reachable);
        }
        for i in (0..n - 1).rev() {
            let stoppable = (v[i + 1] * v[i + 1] + 2.0 * DECEL * DS_M).sqrt();
            v[i] = v[i].min(stoppable);
        }
        v
    }

    /// The cycle driven on this road: 1 Hz speed rounded to 1e-6 m/s, altitude
    /// z(s_k) = 1000 m + ∫_0^{s_k} g ds at the trapezoid distance s_k, rounded
    /// to 1e-4 m.
    fn cycle(&self, name: &str) -> Result<Cycle, CycleError> {
        let (knot_s, knot_g) = self.grade_knots();
        let length = knot_s[knot_s.len() - 1];
        let v_grid = self.speed_on_distance(length);
        let t_grid = time_on_distance(&v_grid, DS_M);
        let speed: Vec<f64> = sample_1hz(&t_grid, &v_grid)
            .into_iter()
            .map(|v| round_to(v, 6))
            .collect();
        let time: Vec<f64> = (0..speed.len()).map(|k| k as f64).collect();
        let altitude = cumulative_distance_m(&time, &speed)
            .into_iter()
            .map(|s| START_ALTITUDE_M + integral(&knot_s, &knot_g, s.min(length)))
            .map(|z| round_to(z, 4))
            .collect();
        Cycle::new(name, time, speed, Some(altitude), None)
    }
}

/// Mountain pass: the climb of [`mountain_climb`] (16.3 km, +1295.5 m at
/// 70 km/h, 12 hairpins at 27 km/h), a flat summit of 300 m driven at 70 km/h,
/// and the descent of the same road (same sections in reverse order with the
/// opposite grade, hairpins at the mirrored distances L − c), from standstill
/// to standstill: 32.9 km, +1295.5 m and −1295.5 m, back at 1000 m.
///
/// Built like the climb (distance grid, forward and backward passes, 1 Hz);
/// the grade changes linearly over 60 m at every section boundary, the summit's
/// included.
pub fn mountain() -> Result<Cycle, CycleError> {
    let description = "Alpine pass, up and down the same road: climb of 16.3 km and +1295.5 m \
                       (mean grade 7.95 % in sections of 5.5-10 %), flat summit of 300 m, \
                       descent of 16.3 km and -1295.5 m; 70 km/h, 24 hairpins at 27 km/h \
                       (braking 1.5 m/s², accelerating 1.5 m/s² falling to 0.8 m/s² at \
                       70 km/h); from standstill to standstill, no stop at the summit";
    Ok(Road::pass()
        .cycle("mountain")?
        .with_metadata(
            "source",
            "synthetic, built by h2hev::cycle::standard::mountain",
        )
        .with_metadata("description", description))
}

/// Mountain climb: an Alpine pass climb of 16.3 km and +1295.5 m (mean 7.95 %,
/// sections 5.5–10 %) at 70 km/h, with 12 hairpins at 27 km/h.
///
/// Built on a distance grid (0.5 m): the speed limit (70 km/h, 27 km/h over
/// 40 m at each hairpin, 0 at both ends) is cut by a forward pass
/// v_{i+1}² ≤ v_i² + 2·a(v_i)·Δs, a(v) = 1.5 m/s² at ≤ 27 km/h falling linearly
/// to 0.8 m/s² at 70 km/h, and a backward pass v_i² ≤ v_{i+1}² + 2·1.5 m/s²·Δs.
/// Time follows from t_{i+1} = t_i + 2Δs/(v_i + v_{i+1}) (exact for constant
/// acceleration); the speed is sampled at 1 Hz and rounded to 1e-6 m/s. The
/// altitude is z(s_k) = 1000 m + ∫_0^{s_k} g(s) ds, with s_k the trapezoid
/// distance of the 1 Hz speeds and g piecewise linear (constant per section,
/// linear over 60 m at each boundary), rounded to 1e-4 m.
pub fn mountain_climb() -> Result<Cycle, CycleError> {
    let description = "Alpine pass climb, 16.3 km, +1295.5 m, mean grade 7.95 % in sections \
                       of 5.5-10 %; 70 km/h, 12 hairpins at 27 km/h (braking 1.5 m/s², \
                       accelerating 1.5 m/s² falling to 0.8 m/s² at 70 km/h); \
                       from standstill to standstill";
    Ok(Road::climb()
        .cycle("mountain_climb")?
        .with_metadata(
            "source",
            "synthetic, built by h2hev::cycle::standard::mountain_climb",
        )
        .with_metadata("description", description))
}

/// ∫_0^x of the piecewise-linear function through the knots (xs, ys).
fn integral(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let mut total = 0.0;
    for k in 0..xs.len() - 1 {
        if x <= xs[k] {
            break;
        }
        let end = x.min(xs[k + 1]);
        let y_end = ys[k] + (ys[k + 1] - ys[k]) * (end - xs[k]) / (xs[k + 1] - xs[k]);
        total += 0.5 * (ys[k] + y_end) * (end - xs[k]);
    }
    total
}

/// Acceleration law a(v), linear in v between hairpin and cruise speed.
fn accel(v_mps: f64) -> f64 {
    let (lo, hi) = (HAIRPIN_KMH / 3.6, CRUISE_KMH / 3.6);
    let x = ((v_mps - lo) / (hi - lo)).clamp(0.0, 1.0);
    ACCEL_LOW + (ACCEL_HIGH - ACCEL_LOW) * x
}

/// Time at each distance grid point: t_{i+1} = t_i + 2Δs/(v_i + v_{i+1}).
fn time_on_distance(v: &[f64], ds: f64) -> Vec<f64> {
    let mut t = vec![0.0];
    for pair in v.windows(2) {
        t.push(t[t.len() - 1] + 2.0 * ds / (pair[0] + pair[1]));
    }
    t
}

/// Speed at t = 0, 1, …, ⌈t_end⌉ s, linear in t between grid points, 0 from t_end on.
fn sample_1hz(t: &[f64], v: &[f64]) -> Vec<f64> {
    let t_end = t[t.len() - 1];
    let mut j = 0;
    (0..=t_end.ceil() as usize)
        .map(|k| {
            let x = k as f64;
            if x >= t_end {
                return 0.0;
            }
            while t[j + 1] < x {
                j += 1;
            }
            v[j] + (v[j + 1] - v[j]) * (x - t[j]) / (t[j + 1] - t[j])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::GradeOptions;

    const KMH: f64 = 1.0 / 3.6;

    /// Wheel power F·v in W with F = 0.0143·m·g + ½·1.2·1.165·v² + m·g·grade + 1.05·m·a, m = 1500 kg.
    fn wheel_power_w(v: f64, a: f64, grade: f64) -> f64 {
        let (m, g) = (1500.0, 9.81);
        let force = 0.0143 * m * g + 0.5 * 1.2 * 1.165 * v * v + m * g * grade + 1.05 * m * a;
        force * v
    }

    fn accels(c: &Cycle) -> Vec<f64> {
        (1..c.len())
            .map(|i| c.speed_mps[i] - c.speed_mps[i - 1])
            .collect()
    }

    /// Sums of the positive and of the negative altitude steps, m.
    fn gain_and_loss(c: &Cycle) -> (f64, f64) {
        let z = c.altitude_m.as_ref().unwrap();
        let steps = z.windows(2).map(|w| w[1] - w[0]);
        (
            steps.clone().filter(|d| *d > 0.0).sum(),
            -steps.filter(|d| *d < 0.0).sum::<f64>(),
        )
    }

    /// Lowest speed (km/h) within `radius` m of each hairpin centre.
    fn hairpin_minima(c: &Cycle, hairpins: &[f64], radius: f64) -> Vec<f64> {
        let s = cumulative_distance_m(&c.time_s, &c.speed_mps);
        hairpins
            .iter()
            .map(|centre| {
                (0..c.len())
                    .filter(|&i| (s[i] - centre).abs() < radius)
                    .map(|i| c.speed_mps[i] / KMH)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }

    #[test]
    fn climb_grade_hairpins_and_acceleration() {
        let c = mountain_climb().unwrap();
        let (gain, loss) = gain_and_loss(&c);
        assert!(gain >= 1270.0 && loss < 1e-9, "gain {gain}, loss {loss}");
        let z = c.altitude_m.as_ref().unwrap();
        let mean_grade = (z[z.len() - 1] - z[0]) / c.distance_m();
        assert!(
            (0.07..=0.09).contains(&mean_grade),
            "mean grade {mean_grade}"
        );
        assert!(c.speed_mps[0].abs() < 1e-12 && c.speed_mps[c.len() - 1].abs() < 1e-12);
        assert!(accels(&c).iter().all(|a| a.abs() <= 2.0));
        for (centre, min) in HAIRPINS_M.iter().zip(hairpin_minima(&c, &HAIRPINS_M, 60.0)) {
            assert!(
                (25.0..=30.0).contains(&min),
                "hairpin at {centre} m: {min} km/h"
            );
        }
    }

    #[test]
    fn pass_descends_the_climb_back_to_the_start_altitude() {
        let (pass, climb) = (mountain().unwrap(), mountain_climb().unwrap());
        let (gain, loss) = gain_and_loss(&pass);
        assert!(gain >= 1270.0, "climb {gain} m");
        assert!(
            (gain - loss).abs() <= 1.0,
            "climb {gain} m, descent {loss} m"
        );
        assert!((gain - gain_and_loss(&climb).0).abs() <= 1.0);
        let z = pass.altitude_m.as_ref().unwrap();
        assert!(
            (z[0] - z[z.len() - 1]).abs() < 1e-3,
            "{} → {}",
            z[0],
            z[z.len() - 1]
        );
        let road = Road::pass();
        let length: f64 = road.sections.iter().map(|s| s.0).sum();
        assert!(
            (pass.distance_m() - length).abs() < 1.0,
            "{}",
            pass.distance_m()
        );
        for (centre, min) in road
            .hairpins
            .iter()
            .zip(hairpin_minima(&pass, &road.hairpins, 60.0))
        {
            assert!(
                (25.0..=30.0).contains(&min),
                "hairpin at {centre} m: {min} km/h"
            );
        }
    }

    #[test]
    fn pass_runs_at_70_kmh_except_near_hairpins_and_ends() {
        // Braking 70 → 27 km/h takes 107 m before the hairpin (half a hairpin
        // is 20 m), accelerating back about 190 m after it.
        let c = mountain().unwrap();
        let road = Road::pass();
        let s = cumulative_distance_m(&c.time_s, &c.speed_mps);
        let length = s[s.len() - 1];
        let mut cruising = 0;
        for (i, &si) in s.iter().enumerate() {
            let v = c.speed_mps[i] / KMH;
            let near_hairpin = road
                .hairpins
                .iter()
                .any(|h| (-130.0..230.0).contains(&(si - h)));
            let near_end = si < 400.0 || si > length - 200.0;
            if !near_hairpin && !near_end {
                assert!((v - CRUISE_KMH).abs() < 1e-4, "{v} km/h at {si} m");
                cruising += 1;
            }
            assert!(v <= CRUISE_KMH + 1e-4 && (near_end || v >= HAIRPIN_KMH - 1e-4));
        }
        assert!(
            cruising * 3 > c.len(),
            "{cruising} of {} samples at 70 km/h",
            c.len()
        );
    }

    #[test]
    fn climb_wheel_power_is_moderate_and_grade_is_recovered() {
        let c = mountain_climb().unwrap();
        let p = c.grade_profile(&GradeOptions::default());
        assert_eq!((p.clipped, p.despiked), (0, 0));
        assert!(p.grade.iter().all(|g| (0.05..=0.105).contains(g)));
        let max_grade = SECTIONS.iter().fold(0.0f64, |m, s| m.max(s.1 / 100.0));
        let cruise = wheel_power_w(CRUISE_KMH * KMH, 0.0, max_grade);
        assert!(
            cruise < 60e3,
            "cruise power on {max_grade} grade: {cruise} W"
        );
        let a = accels(&c);
        let peak = (1..c.len())
            .map(|i| wheel_power_w(c.speed_mps[i], a[i - 1], p.grade[i]))
            .fold(0.0, f64::max);
        assert!(peak < 75e3, "peak wheel power {peak} W");
        let (knot_s, knot_g) = Road::climb().grade_knots();
        let rise = integral(&knot_s, &knot_g, knot_s[knot_s.len() - 1]);
        assert!((rise - 1295.5).abs() < 1e-6, "design rise {rise}");
    }
}
