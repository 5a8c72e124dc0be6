//! The standard cycles against the study's description, the grade step on
//! recorded drives, and the RDE trip check.

use assert_cmd::Command;
use h2hev::cycle::standard::{mountain, real_driving, real_driving_motorway, standard_cycles};
use h2hev::cycle::{Cycle, GradeOptions};
use h2hev::mission::rde::RdeCheck;
use h2hev::mission::Mission;
use h2hev::vehicle::VehicleParams;
use std::path::Path;

/// Recording 34698 (not a standard cycle), marked as recorded altitude.
fn trip_34698() -> Cycle {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles/source/tum_trip34698_2019-10-01.csv");
    Cycle::read_csv(&path)
        .unwrap()
        .with_metadata("altitude_source", "recorded")
}

/// The same cycle without the `altitude_source` mark: its altitude is fitted
/// as it is (no despiking, only the 30 % clip), as before the grade step
/// learned about recordings.
fn unmarked(c: &Cycle) -> Cycle {
    let mut c = c.clone();
    c.metadata.retain(|(k, _)| k != "altitude_source");
    c
}

/// Positive wheel work Σ max(0, F_req·v̄)·Δt of the base vehicle, J, and the
/// largest |grade| and the clipped count of the mission.
fn wheel_work(c: &Cycle) -> (f64, f64, usize) {
    let p = VehicleParams::default();
    let m = Mission::from_cycle(c, &GradeOptions::default()).unwrap();
    let d = m.wheel_demand(&p.road, p.masses.base_kg);
    let work = d
        .force_n
        .iter()
        .zip(&m.stages)
        .map(|(f, s)| (f * s.speed_mps * m.dt_s).max(0.0))
        .sum();
    (
        work,
        m.features.max_grade_pct / 100.0,
        m.features.grade_clipped,
    )
}

#[test]
fn despiking_removes_the_road_load_of_gps_artefacts() {
    // (cycle, positive wheel work the artefacts added in MJ, grade before).
    let cases = [
        (trip_34698(), 0.286, 0.30),
        (real_driving_motorway().unwrap(), 0.018, 0.176),
        (real_driving().unwrap(), 0.150, 0.281),
    ];
    for (c, artefact_mj, max_before) in cases {
        let (before, g_before, _) = wheel_work(&unmarked(&c));
        let (after, g_after, clipped) = wheel_work(&c);
        let removed_mj = (before - after) / 1e6;
        assert!(
            (removed_mj - artefact_mj).abs() < 0.005,
            "{}: {before} J → {after} J",
            c.name
        );
        assert!(
            (g_before - max_before).abs() < 0.001,
            "{}: {g_before}",
            c.name
        );
        assert!(
            g_after <= 0.20 && clipped == 0,
            "{}: {g_after}, {clipped}",
            c.name
        );
    }
}

#[test]
fn cycles_without_recorded_altitude_are_not_despiked() {
    for c in standard_cycles().unwrap() {
        let recorded = c.name.starts_with("real_driving");
        assert_eq!(c.altitude_is_recorded(), recorded, "{}", c.name);
        if !recorded {
            assert_eq!(wheel_work(&c), wheel_work(&unmarked(&c)), "{}", c.name);
            let p = c.grade_profile(&GradeOptions::default());
            assert_eq!((p.despiked, p.altitude_m), (0, c.altitude_m.clone()));
        }
    }
}

#[test]
fn mountain_pass_climbs_and_descends_1295_m() {
    let m = Mission::from_cycle(&mountain().unwrap(), &GradeOptions::default()).unwrap();
    let f = &m.features;
    assert!(
        (f.elevation_gain_m - 1295.5).abs() < 0.5,
        "{}",
        f.elevation_gain_m
    );
    assert!((f.distance_m - 32_900.0).abs() < 1.0 && (f.duration_s - 1914.0).abs() < 1e-9);
    assert!((f.max_grade_pct - 10.0).abs() < 0.01 && f.stops == 1);
}

#[test]
fn cycles_standard_writes_the_six_committed_files() {
    let d = tempfile::tempdir().unwrap();
    Command::cargo_bin("h2hev")
        .unwrap()
        .args(["cycles", "standard", "--out"])
        .arg(d.path())
        .assert()
        .success();
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles");
    for c in standard_cycles().unwrap() {
        let name = format!("{}.csv", c.name);
        let written = std::fs::read(d.path().join(&name)).unwrap();
        assert_eq!(
            written,
            std::fs::read(committed.join(&name)).unwrap(),
            "{name}"
        );
    }
    let names: Vec<String> = standard_cycles()
        .unwrap()
        .into_iter()
        .map(|c| c.name)
        .collect();
    assert_eq!(
        names,
        [
            "wltc_class3b",
            "highway",
            "mountain",
            "mountain_climb",
            "real_driving",
            "real_driving_motorway"
        ]
    );
}

/// Names of the rules a cycle does not meet.
fn unmet(c: &Cycle) -> Vec<&'static str> {
    let r = RdeCheck::of_cycle(c).unwrap();
    r.rules.iter().filter(|r| !r.met).map(|r| r.rule).collect()
}

#[test]
fn rde_rules_of_the_recorded_and_composed_drives() {
    assert_eq!(
        unmet(&real_driving().unwrap()),
        ["shortest part (urban, rural, motorway)", "duration"]
    );
    assert_eq!(
        unmet(&real_driving_motorway().unwrap()),
        [
            "urban share",
            "motorway share",
            "shortest part (urban, rural, motorway)",
            "duration",
            "start-end altitude difference"
        ]
    );
    assert_eq!(
        unmet(&trip_34698()),
        [
            "urban share",
            "rural share",
            "motorway share",
            "shortest part (urban, rural, motorway)",
            "order urban, rural, motorway (fit)"
        ]
    );
}

#[test]
fn mission_rde_flag_prints_the_rules_and_adds_them_to_json() {
    let d = tempfile::tempdir().unwrap();
    let c = real_driving().unwrap();
    let path = d.path().join("real_driving.csv");
    c.write_csv(&path).unwrap();
    let h2hev = || Command::cargo_bin("h2hev").unwrap();
    let out = h2hev()
        .args(["mission", "--rde"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("RDE trip rules, real_driving: 8 of 10 met"),
        "{text}"
    );
    let urban = text.lines().find(|l| l.starts_with("urban share")).unwrap();
    assert!(
        urban.contains("30.5") && urban.contains("29–44 %") && urban.ends_with("yes"),
        "{urban}"
    );
    let duration = text.lines().find(|l| l.starts_with("duration")).unwrap();
    assert!(
        duration.contains("34.4") && duration.ends_with("no"),
        "{duration}"
    );

    let out = h2hev()
        .args(["mission", "--rde", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["rde"]["met"].as_u64(), v["rde"]["total"].as_u64()),
        (Some(8), Some(10))
    );
    let rules = v["rde"]["rules"].as_array().unwrap();
    assert_eq!(rules.len(), 10);
    for key in ["rule", "value", "unit", "bound", "met"] {
        assert!(rules[0].get(key).is_some(), "rule lacks {key}");
    }
    assert!(v["altitude_despiked"].as_u64().unwrap() > 0);
    let plain = h2hev()
        .args(["mission", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert!(v.get("rde").is_none());
}
