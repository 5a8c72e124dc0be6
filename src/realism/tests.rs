//! Hand-made cycles whose statistics are worked out in the comments.
//! Tolerance 1e-9 on every float (the values are short sums of exact numbers).

use super::safd::{
    accel_bounds_mps2, cell, hellinger, speed_bounds_kmh, total_variation, ACCEL_CELLS,
    ACCEL_HALF_CELLS, SPEED_CELLS,
};
use super::*;

const TOL: f64 = 1e-9;

fn cycle(name: &str, speeds: &[f64]) -> Cycle {
    let t: Vec<f64> = (0..speeds.len()).map(|i| i as f64).collect();
    Cycle::new(name, t, speeds.to_vec(), None, None).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < TOL
}

/// v = 0, 2, 4, 4, 2, 0 m/s. Central differences a = 2, 2, 1, −1, −2, −2.
/// D = 12 m, N = 6; a > 0.1 at samples 0–2 with v·a = 0, 4, 4: RPA = 8/12,
/// (v·a⁺)_95 = value of rank ⌈2.85⌉ = 3 = 4; v̄ = 2 m/s = 7.2 km/h; idle
/// samples 0 and 5 (2/6); one stop: 1/0.012 km; no a < −3.
#[test]
fn rpa_percentile_idle_and_stops_of_a_small_trip() {
    let s = SetStats::of_cycles("a", &[cycle("a", &[0.0, 2.0, 4.0, 4.0, 2.0, 0.0])]).unwrap();
    assert_eq!((s.cycles, s.samples), (1, 6));
    assert!(close(s.distance_km, 0.012));
    assert!(close(s.all.rpa_mps2.unwrap(), 8.0 / 12.0));
    assert!(close(s.all.va_pos_p95_m2ps3.unwrap(), 4.0));
    assert_eq!(s.all.positive_samples, 3);
    assert!(close(s.all.mean_speed_kmh.unwrap(), 7.2));
    assert!(close(s.idle_share, 2.0 / 6.0));
    assert!(close(s.stops_per_km, 1.0 / 0.012));
    assert!(close(s.hard_braking_share, 0.0));
    // everything is urban; the other classes are empty
    assert!(close(s.classes[0].time_share, 1.0));
    assert_eq!(s.classes[0], s.all);
    assert!(s.classes[1].mean_speed_kmh.is_none() && s.classes[2].rpa_mps2.is_none());
    assert_eq!(s.classes[2].dynamics, None);
    assert_eq!(s.all.dynamics, Some(Dynamics::FewSamples));
}

/// v = 0, 5, 10, 10, 4, 0: a = 5, 5, 2.5, −3, −5, −4. Strictly below −3:
/// two samples of six (the −3 is not hard braking).
#[test]
fn hard_braking_is_strictly_below_minus_3() {
    let s = SetStats::of_cycles("b", &[cycle("b", &[0.0, 5.0, 10.0, 10.0, 4.0, 0.0])]).unwrap();
    assert!(close(s.hard_braking_share, 2.0 / 6.0));
}

/// 19 samples by speed (km/h): 0, 18, 36, 50×4 urban; 70×3, 85 rural;
/// 100×2 motorway; 79.2 rural; 58, 40, 22, 5, 0 urban: 12 urban, 5 rural,
/// 2 motorway samples.
#[test]
fn time_shares_follow_the_rde_speed_classes() {
    let kmh = [
        0.0, 18.0, 36.0, 50.0, 50.0, 50.0, 50.0, 70.0, 70.0, 70.0, 85.0, 100.0, 100.0, 79.2, 58.0,
        40.0, 22.0, 5.0, 0.0,
    ];
    let v: Vec<f64> = kmh.iter().map(|k| k / 3.6).collect();
    let s = SetStats::of_cycles("c", &[cycle("c", &v)]).unwrap();
    let shares: Vec<f64> = s.classes.iter().map(|c| c.time_share).collect();
    assert!(close(shares[0], 12.0 / 19.0), "{shares:?}");
    assert!(close(shares[1], 5.0 / 19.0) && close(shares[2], 2.0 / 19.0));
    // motorway: both samples at 100 km/h; a = (100 − 85)/2 and (79.2 − 100)/2 km/h/s
    assert!(close(s.classes[2].mean_speed_kmh.unwrap(), 100.0));
    let a = 7.5 / 3.6;
    assert!(close(
        s.classes[2].rpa_mps2.unwrap(),
        100.0 / 3.6 * a / (200.0 / 3.6)
    ));
}

/// A set pools its cycles: two copies of a trip have the trip's intensive
/// statistics and twice its samples and distance.
#[test]
fn a_set_pools_its_cycles() {
    let trip = cycle("a", &[0.0, 2.0, 4.0, 4.0, 2.0, 0.0]);
    let one = SetStats::of_cycles("one", std::slice::from_ref(&trip)).unwrap();
    let two = SetStats::of_cycles("two", &[trip.clone(), trip]).unwrap();
    assert_eq!((two.cycles, two.samples), (2, 12));
    assert!(close(two.distance_km, 2.0 * one.distance_km));
    assert!(close(two.all.rpa_mps2.unwrap(), one.all.rpa_mps2.unwrap()));
    assert!(close(two.stops_per_km, one.stops_per_km));
    assert_eq!(two.safd.total(), 12);
    let (all, urban) = two.safd_distance(&one);
    assert!(all.total_variation.abs() < TOL && urban.hellinger.abs() < TOL);
}

#[test]
fn rde_dynamics_bounds() {
    // v̄ = 50 km/h: (v·a⁺)_95 bound 0.136·50 + 14.44 = 21.24, RPA bound 0.0955
    assert_eq!(Dynamics::judge(50.0, 150, 21.2, 0.1), Dynamics::Ok);
    assert_eq!(Dynamics::judge(50.0, 150, 21.3, 0.1), Dynamics::TooDynamic);
    assert_eq!(Dynamics::judge(50.0, 150, 21.2, 0.095), Dynamics::TooMild);
    assert_eq!(Dynamics::judge(50.0, 149, 99.0, 0.0), Dynamics::FewSamples);
    // v̄ = 100 km/h: bounds 0.0742·100 + 18.966 = 26.386 and 0.025
    assert_eq!(Dynamics::judge(100.0, 500, 26.38, 0.026), Dynamics::Ok);
    assert_eq!(
        Dynamics::judge(100.0, 500, 26.39, 0.026),
        Dynamics::TooDynamic
    );
    assert_eq!(Dynamics::judge(100.0, 500, 26.0, 0.024), Dynamics::TooMild);
}

#[test]
fn nearest_rank_percentile() {
    let mut v: Vec<f64> = (1..=20).rev().map(f64::from).collect();
    assert_eq!(nearest_rank(&mut v, 0.95), Some(19.0));
    assert_eq!(nearest_rank(&mut [5.0], 0.95), Some(5.0));
    assert_eq!(nearest_rank(&mut [], 0.95), None);
}

#[test]
fn safd_cells_and_their_bounds() {
    let centre = ACCEL_HALF_CELLS as usize;
    assert_eq!(cell(0.0, 0.0), (0, centre));
    assert_eq!(cell(59.9 / 3.6, -0.25), (5, centre));
    assert_eq!(cell(60.0 / 3.6, 0.25), (6, centre + 1));
    assert_eq!(cell(200.0 / 3.6, 9.0), (SPEED_CELLS - 1, ACCEL_CELLS - 1));
    assert_eq!(cell(10.0, -9.0), (3, 0));
    assert_eq!(speed_bounds_kmh(6), (60.0, Some(70.0)));
    assert_eq!(speed_bounds_kmh(SPEED_CELLS - 1), (140.0, None));
    assert_eq!(accel_bounds_mps2(centre), (Some(-0.25), Some(0.25)));
    assert_eq!(accel_bounds_mps2(0), (None, Some(-2.75)));
    assert_eq!(accel_bounds_mps2(ACCEL_CELLS - 1), (Some(2.75), None));
}

#[test]
fn total_variation_and_hellinger_of_known_distributions() {
    let p = [1.0, 0.0, 0.0];
    let q = [0.5, 0.5, 0.0];
    let r = [0.0, 0.0, 1.0];
    assert!(close(total_variation(&p, &q), 0.5));
    // Σ√(pq) = √0.5, H = √(1 − √0.5) = 0.541196...
    assert!(close(hellinger(&p, &q), (1.0 - 0.5f64.sqrt()).sqrt()));
    assert!(close(total_variation(&p, &r), 1.0) && close(hellinger(&p, &r), 1.0));
    assert!(total_variation(&q, &q).abs() < TOL && hellinger(&q, &q).abs() < TOL);
}

/// Urban distance: a set that drives urban like another but adds motorway
/// samples is far from it over all cells and equal to it on the urban cells.
#[test]
fn urban_safd_ignores_fast_cells() {
    let mut a = safd::Safd::default();
    let mut b = safd::Safd::default();
    for _ in 0..10 {
        a.add(5.0, 0.0);
        b.add(5.0, 0.0);
        b.add(30.0, 0.0);
    }
    assert!(close(a.distance(&b, false).total_variation, 0.5));
    assert!(a.distance(&b, true).total_variation.abs() < TOL);
    assert!(close(b.shares(false).iter().sum::<f64>(), 1.0));
}

#[test]
fn read_set_takes_an_index_folder_or_a_cycle_file() {
    let dir = tempfile::tempdir().unwrap();
    let trip = cycle("x", &[0.0, 2.0, 4.0, 4.0, 2.0, 0.0]);
    trip.write_csv(&dir.path().join("x1.csv")).unwrap();
    trip.write_csv(&dir.path().join("x2.csv")).unwrap();
    std::fs::write(dir.path().join("index.csv"), "mission_id\nx2\nx1\n").unwrap();
    assert_eq!(read_set(dir.path()).unwrap().len(), 2);
    assert_eq!(read_set(&dir.path().join("index.csv")).unwrap().len(), 2);
    assert_eq!(read_set(&dir.path().join("x1.csv")).unwrap().len(), 1);

    let empty = tempfile::tempdir().unwrap();
    let msg = read_set(empty.path()).unwrap_err().to_string();
    assert!(msg.contains("has no index.csv"), "{msg}");
    let msg = read_set(&empty.path().join("nope.csv"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("nope.csv") && msg.contains("no such file"),
        "{msg}"
    );
    std::fs::write(empty.path().join("index.csv"), "mission_id\ngone\n").unwrap();
    let msg = read_set(empty.path()).unwrap_err().to_string();
    assert!(msg.contains("gone.csv"), "{msg}");
}
