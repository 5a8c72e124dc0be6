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

/// A folder set of two copies of v = 0, 2, 4, 4, 2, 0 m/s (RPA 8/12 m/s²,
/// (v·a⁺)_95 = 4 m²/s³, idle 1/3, 83.3333 stops/km; see
/// `realism` tests) and the recorded real drive as the reference.
#[test]
fn cycles_compare_prints_and_writes_the_statistics_of_each_set() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("set");
    std::fs::create_dir(&set).unwrap();
    let trip = Cycle::new(
        "t",
        (0..6).map(f64::from).collect(),
        vec![0.0, 2.0, 4.0, 4.0, 2.0, 0.0],
        None,
        None,
    )
    .unwrap();
    for id in ["a", "b"] {
        trip.write_csv(&set.join(format!("{id}.csv"))).unwrap();
    }
    std::fs::write(set.join("index.csv"), "mission_id\na\nb\n").unwrap();
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles/real_driving.csv");
    let (csv_path, safd_path) = (dir.path().join("s.csv"), dir.path().join("safd.csv"));
    let out = Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args(["cycles", "compare"])
        .arg(&real)
        .arg(&set)
        .arg("--out")
        .arg(&csv_path)
        .arg("--safd-out")
        .arg(&safd_path)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let stdout = String::from_utf8(out).unwrap();
    assert!(
        stdout.contains("SAFD distance to") && stdout.contains("few samples"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().unwrap().clone();
    let records: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 2);
    let field = |r: &csv::StringRecord, name: &str| -> String {
        let i = header.iter().position(|h| h == name).unwrap();
        r[i].to_string()
    };
    let num = |r: &csv::StringRecord, name: &str| field(r, name).parse::<f64>().unwrap();
    let mine = &records[1];
    assert_eq!(field(mine, "cycles"), "2");
    // six significant digits: tolerance 1e-5 relative
    for (name, want) in [
        ("rpa_mps2", 8.0 / 12.0),
        ("va_pos_p95_m2ps3", 4.0),
        ("idle_share", 1.0 / 3.0),
        ("stops_per_km", 1.0 / 0.012),
        ("urban_time_share", 1.0),
    ] {
        let got = num(mine, name);
        assert!((got - want).abs() <= 1e-5 * want, "{name}: {got} vs {want}");
    }
    assert_eq!(field(mine, "rural_mean_kmh"), "");
    // the reference has distance 0 to itself and a positive one to the set
    assert_eq!(num(&records[0], "safd_tv"), 0.0);
    assert!(num(mine, "safd_hellinger") > 0.1);
    let safd = std::fs::read_to_string(&safd_path).unwrap();
    assert!(safd.starts_with("set,v_lo_kmh,v_hi_kmh,a_lo_mps2,a_hi_mps2,count,share\n"));
    let set_cells: u64 = safd
        .lines()
        .filter(|l| l.contains("/set,"))
        .map(|l| l.split(',').nth(5).unwrap().parse::<u64>().unwrap())
        .sum();
    assert_eq!(set_cells, 12);
}

#[test]
fn cycles_compare_names_a_missing_set_and_a_foreign_reference() {
    let dir = tempfile::tempdir().unwrap();
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("cycles/real_driving.csv");
    Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args(["cycles", "compare"])
        .arg(&real)
        .arg(dir.path())
        .assert()
        .failure()
        .stderr(predicates::str::contains("has no index.csv"));
    Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args(["cycles", "compare"])
        .arg(&real)
        .args(["--reference", "cycles/wltc_class3b.csv"])
        .assert()
        .failure()
        .stderr(predicates::str::contains("not one of the sets"));
}
