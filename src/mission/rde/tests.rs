//! Hand-made trips: one that meets every rule and one per rule that breaks it.

use super::*;

/// A trip built at 1 Hz from phases, with speed changes at ±1 m/s².
struct Trip {
    speed: Vec<f64>,
}

impl Trip {
    fn new() -> Trip {
        Trip { speed: vec![0.0] }
    }

    fn last(&self) -> f64 {
        self.speed[self.speed.len() - 1]
    }

    /// Changes speed to `kmh` at 1 m/s², then holds it for `hold_s` seconds.
    fn go(mut self, kmh: f64, hold_s: usize) -> Trip {
        let target = kmh / 3.6;
        while (self.last() - target).abs() > 1e-9 {
            let step = (target - self.last()).clamp(-1.0, 1.0);
            self.speed.push(self.last() + step);
        }
        self.speed.extend(std::iter::repeat_n(target, hold_s));
        self
    }

    /// `km` of urban blocks: 0 → 45 km/h, hold, → 0, stand `stop_s` seconds.
    fn urban(mut self, km: f64, stop_s: usize) -> Trip {
        for _ in 0..(km / 0.5).round() as usize {
            // 156 m accelerating and braking, 344 m at 12.5 m/s.
            self = self.go(45.0, 27).go(0.0, stop_s);
        }
        self
    }

    /// `km` at a constant `kmh` (reached at 1 m/s²).
    fn cruise(self, km: f64, kmh: f64) -> Trip {
        let hold = (km * 1000.0 / (kmh / 3.6)).round() as usize;
        self.go(kmh, hold)
    }

    /// The cycle with altitude z(s).
    fn cycle(self, altitude: impl Fn(f64) -> f64) -> Cycle {
        let time: Vec<f64> = (0..self.speed.len()).map(|k| k as f64).collect();
        let s = crate::cycle::cumulative_distance_m(&time, &self.speed);
        let z = s.iter().map(|&s| altitude(s)).collect();
        Cycle::new("trip", time, self.speed, Some(z), None).unwrap()
    }
}

/// About 25 km urban (61 min), 25 km rural, 25 km motorway: 96 min.
fn compliant() -> Trip {
    Trip::new()
        .urban(25.0, 20)
        .cruise(25.0, 75.0)
        .cruise(25.0, 120.0)
        .go(0.0, 0)
}

fn check(c: &Cycle) -> RdeCheck {
    RdeCheck::of_cycle(c).unwrap()
}

/// Names of the rules that are not met.
fn broken(c: &Cycle) -> Vec<&'static str> {
    check(c)
        .rules
        .iter()
        .filter(|r| !r.met)
        .map(|r| r.rule)
        .collect()
}

fn value(c: &Cycle, rule: &str) -> f64 {
    check(c)
        .rules
        .iter()
        .find(|r| r.rule == rule)
        .unwrap()
        .value
}

#[test]
fn compliant_trip_meets_every_rule() {
    let c = compliant().cycle(|_| 400.0);
    let r = check(&c);
    assert_eq!((r.met, r.total), (10, 10), "{:?}", broken(&c));
    let share = value(&c, "urban share") + value(&c, "rural share") + value(&c, "motorway share");
    assert!((share - 100.0).abs() < 1e-9);
    // Only the final braking from 120 km/h is out of order.
    let fit = value(&c, "order urban, rural, motorway (fit)");
    assert!((99.0..100.0).contains(&fit), "{fit}");
    // 25 blocks of 72.5 s per 500 m: 24.8 km/h.
    let urban_mean = value(&c, "urban mean speed");
    assert!((urban_mean - 24.8).abs() < 0.3, "{urban_mean}");
}

#[test]
fn too_much_urban_driving() {
    let c = Trip::new()
        .urban(35.0, 20)
        .cruise(22.0, 75.0)
        .cruise(21.0, 120.0)
        .go(0.0, 0)
        .cycle(|_| 400.0);
    assert_eq!(broken(&c), ["urban share"]);
}

#[test]
fn too_short_a_motorway_part() {
    // Long stops keep the duration above 90 min.
    let c = Trip::new()
        .urban(20.0, 57)
        .cruise(18.0, 75.0)
        .cruise(15.0, 120.0)
        .go(0.0, 0)
        .cycle(|_| 400.0);
    assert_eq!(broken(&c), ["shortest part (urban, rural, motorway)"]);
}

#[test]
fn too_short_a_trip() {
    let c = Trip::new()
        .urban(17.0, 20)
        .cruise(17.0, 75.0)
        .cruise(17.0, 120.0)
        .go(0.0, 0)
        .cycle(|_| 400.0);
    assert_eq!(broken(&c), ["duration"]);
}

#[test]
fn too_slow_an_urban_part() {
    let c = Trip::new()
        .urban(16.5, 110)
        .cruise(16.5, 65.0)
        .cruise(16.5, 110.0)
        .go(0.0, 0)
        .cycle(|_| 400.0);
    assert!(value(&c, "urban mean speed") < 15.0);
    assert_eq!(broken(&c), ["urban mean speed"]);
}

#[test]
fn a_motorway_below_100_kmh() {
    let c = Trip::new()
        .urban(25.0, 20)
        .cruise(25.0, 75.0)
        .cruise(25.0, 95.0)
        .go(0.0, 0)
        .cycle(|_| 400.0);
    assert_eq!(broken(&c), ["time above 100 km/h"]);
}

#[test]
fn too_hilly_a_trip() {
    // ±50 m over 2 km waves: about 100 m of climbing per 2 km.
    let wave = |s: f64| 400.0 + 50.0 * (2.0 * std::f64::consts::PI * s / 2000.0).sin();
    let c = compliant().cycle(wave);
    let gain = value(&c, "positive elevation gain");
    assert!((4000.0..5100.0).contains(&gain), "{gain} m/100 km");
    assert_eq!(broken(&c), ["positive elevation gain"]);
    // The smoothing leaves a steady 0.2 % climb alone.
    let c = compliant().cycle(|s| 400.0 + 0.002 * s);
    let gain = value(&c, "positive elevation gain");
    assert!((gain - 200.0).abs() < 1.0, "{gain} m/100 km");
}

#[test]
fn ending_150_m_above_the_start() {
    let c = compliant().cycle(|s| 400.0 + 0.002 * s);
    let diff = value(&c, "start-end altitude difference");
    assert!(
        (diff - 0.002 * c.distance_m()).abs() < 1e-6 && diff > 150.0,
        "{diff}"
    );
    assert_eq!(broken(&c), ["start-end altitude difference"]);
}

#[test]
fn motorway_first() {
    let c = Trip::new()
        .cruise(25.0, 120.0)
        .cruise(25.0, 75.0)
        .urban(25.0, 20)
        .cycle(|_| 400.0);
    let fit = value(&c, "order urban, rural, motorway (fit)");
    assert!(fit < 50.0, "{fit}");
    assert_eq!(broken(&c), ["order urban, rural, motorway (fit)"]);
}

#[test]
fn grade_column_and_flat_cycles_have_an_altitude() {
    let flat = compliant().cycle(|_| 0.0);
    let (t, v) = (flat.time_s.clone(), flat.speed_mps.clone());
    let graded = Cycle::new("g", t.clone(), v.clone(), None, Some(vec![0.2; t.len()])).unwrap();
    let diff = value(&graded, "start-end altitude difference");
    assert!((diff - 0.002 * graded.distance_m()).abs() < 1.0, "{diff}");
    let none = Cycle::new("n", t, v, None, None).unwrap();
    assert_eq!(broken(&none), Vec::<&str>::new());
}
