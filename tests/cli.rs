//! End-to-end tests of the command line.

mod common;

use assert_cmd::Command;
use common::{h2hev, COARSE_GRID};
use predicates::prelude::*;
use predicates::str::contains;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json(out: &[u8]) -> serde_json::Value {
    serde_json::from_slice(out).unwrap()
}

/// Writes the standard cycles and the default vehicle file (`v.toml`) into
/// `dir`; returns the vehicle file's path.
fn standard_cycles_and_vehicle(dir: &Path) -> std::path::PathBuf {
    h2hev()
        .args(["cycles", "standard", "--out"])
        .arg(dir)
        .assert()
        .success();
    let v = dir.join("v.toml");
    h2hev()
        .args(["vehicle", "dump", "--out"])
        .arg(&v)
        .assert()
        .success();
    v
}

/// Runs the command, which must succeed (else its stderr is shown), and
/// parses its stdout as JSON.
fn success_json(cmd: &mut Command) -> serde_json::Value {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json(&out.stdout)
}

#[test]
fn usage_errors_and_input_errors_have_distinct_exit_codes() {
    let usage = h2hev()
        .args(["front", "--no-such-option"])
        .assert()
        .code(64);
    let text = String::from_utf8_lossy(&usage.get_output().stderr).to_string();
    assert!(text.contains("--no-such-option"), "{text}");
    h2hev()
        .args(["front", "no/such/cycle.csv"])
        .assert()
        .code(2)
        .stderr(contains("no/such/cycle.csv"));
    h2hev().args(["front", "--help"]).assert().code(0);
}

#[test]
fn standard_cycles_are_written_deterministically() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for d in [&a, &b] {
        h2hev()
            .args(["cycles", "standard", "--out"])
            .arg(d.path())
            .assert()
            .success();
    }
    for f in [
        "wltc_class3b.csv",
        "highway.csv",
        "mountain.csv",
        "real_driving.csv",
    ] {
        let x = std::fs::read(a.path().join(f)).unwrap();
        assert_eq!(
            x,
            std::fs::read(b.path().join(f)).unwrap(),
            "{f} differs between runs"
        );
    }
}

#[test]
fn simulate_base_json_has_the_documented_fields() {
    let d = tempfile::tempdir().unwrap();
    h2hev()
        .args(["cycles", "standard", "--out"])
        .arg(d.path())
        .assert()
        .success();
    let trace = d.path().join("trace.csv");
    let out = h2hev()
        .args(["simulate", "--arch", "base", "--json", "--trace"])
        .arg(&trace)
        .arg(d.path().join("wltc_class3b.csv"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let v = json(&out.stdout);
    for k in [
        "arch",
        "h2_g",
        "nox_g",
        "h2_kg_per_100km",
        "nox_mg_per_km",
        "distance_m",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["arch"], "base");
    assert_eq!(v["schema_version"], 1);
    let t = std::fs::read_to_string(&trace).unwrap();
    let header = t.lines().next().unwrap();
    for col in [
        "gear",
        "engine_speed_radps",
        "engine_torque_nm",
        "h2_gps",
        "nox_mgps",
    ] {
        assert!(header.contains(col), "trace header lacks {col}: {header}");
    }
    assert_eq!(t.lines().count(), 1801);
}

#[test]
fn mission_json_has_the_documented_fields() {
    let d = tempfile::tempdir().unwrap();
    let f = write(d.path(), "hill.csv", "# source: test\ntime_s,speed_kmh,altitude_m\n0,0,100\n1,10,100.2\n2,20,100.8\n3,20,101.9\n4,10,102.5\n5,0,102.6\n");
    let v = success_json(h2hev().args(["mission", "--json"]).arg(&f));
    for k in [
        "duration_s",
        "distance_m",
        "mean_speed_kmh",
        "stops",
        "elevation_gain_m",
        "max_grade_pct",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["stops"], 1);
    assert_eq!(v["schema_version"], 1);
    assert!((v["elevation_gain_m"].as_f64().unwrap() - 2.6).abs() < 1e-9);
    let two = h2hev()
        .args(["mission", "--json"])
        .arg(&f)
        .arg(&f)
        .output()
        .unwrap();
    let list = json(&two.stdout);
    let list = list.as_array().expect("two missions print an array");
    assert_eq!(list.len(), 2);
    assert!(list.iter().all(|m| m["schema_version"] == 1));
}

#[test]
fn bad_cycle_input_names_file_line_and_value() {
    let d = tempfile::tempdir().unwrap();
    let f = write(d.path(), "bad.csv", "time_s,speed_kmh\n0,0\n1,-3\n");
    h2hev().arg("mission").arg(&f).assert().failure().stderr(
        contains("bad.csv")
            .and(contains("line 3"))
            .and(contains("-3")),
    );
    let f = write(d.path(), "nan.csv", "time_s,speed_mps\n0,0\n1,NaN\n");
    h2hev()
        .arg("simulate")
        .arg(&f)
        .assert()
        .failure()
        .stderr(contains("nan.csv").and(contains("line 3")));
}

#[test]
fn vehicle_dump_round_trips_and_bad_toml_is_explained() {
    let d = tempfile::tempdir().unwrap();
    let v = d.path().join("v.toml");
    h2hev()
        .args(["vehicle", "dump", "--out"])
        .arg(&v)
        .assert()
        .success();
    h2hev()
        .args(["vehicle", "check"])
        .arg(&v)
        .assert()
        .success()
        .stdout(contains("valid"));
    let text = std::fs::read_to_string(&v)
        .unwrap()
        .replace("drag_area_m2", "drag_aera_m2");
    let bad = write(d.path(), "bad.toml", &text);
    h2hev()
        .args(["vehicle", "check"])
        .arg(&bad)
        .assert()
        .failure()
        .stderr(contains("bad.toml").and(contains("drag_aera_m2")));
}

#[test]
fn edited_vehicle_file_changes_the_result() {
    let d = tempfile::tempdir().unwrap();
    let v = standard_cycles_and_vehicle(d.path());
    let heavy = std::fs::read_to_string(&v)
        .unwrap()
        .replace("base_kg = 1300.0", "base_kg = 1600.0");
    let hv = write(d.path(), "heavy.toml", &heavy);
    let run = |args: &[&std::ffi::OsStr]| {
        json(&h2hev().args(args).output().unwrap().stdout)["h2_g"]
            .as_f64()
            .unwrap()
    };
    let cycle = d.path().join("wltc_class3b.csv");
    let light = run(&["simulate".as_ref(), "--json".as_ref(), cycle.as_os_str()]);
    let heavy = run(&[
        "simulate".as_ref(),
        "--json".as_ref(),
        "--vehicle".as_ref(),
        hv.as_os_str(),
        cycle.as_os_str(),
    ]);
    assert!(heavy > light * 1.05, "{heavy} vs {light}");
}

#[test]
fn measured_fuel_map_is_loaded_and_bad_map_is_explained() {
    let d = tempfile::tempdir().unwrap();
    let v = standard_cycles_and_vehicle(d.path());
    let toml = std::fs::read_to_string(&v)
        .unwrap()
        .replace("[engine]", "[engine]\nfuel_map_csv = \"fuel.csv\"");
    let mv = write(d.path(), "measured.toml", &toml);
    // A coarse measured map: 0.05 g/s per 10 kW of brake power plus 0.1 g/s.
    let mut csv = String::from("# unit: g/s\nspeed_radps\\torque_nm");
    let torques: Vec<f64> = (0..=8).map(|j| j as f64 * 40.0).collect();
    for t in &torques {
        csv.push_str(&format!(",{t}"));
    }
    csv.push('\n');
    for i in 0..=7 {
        let w = 100.0 + 75.0 * i as f64;
        csv.push_str(&format!("{w}"));
        for t in &torques {
            csv.push_str(&format!(",{}", 0.1 + 0.05 * w * t / 1e4));
        }
        csv.push('\n');
    }
    write(d.path(), "fuel.csv", &csv);
    let v = success_json(
        h2hev()
            .args(["simulate", "--json", "--vehicle"])
            .arg(&mv)
            .arg(d.path().join("wltc_class3b.csv")),
    );
    assert!(v["h2_g"].as_f64().unwrap() > 0.0);
    write(
        d.path(),
        "fuel.csv",
        "speed_radps\\torque_nm,0,40\n100,0.1,0.2\n200,0.2,x\n",
    );
    h2hev()
        .args(["simulate", "--vehicle"])
        .arg(&mv)
        .arg(d.path().join("wltc_class3b.csv"))
        .assert()
        .failure()
        .stderr(contains("fuel.csv line 3").and(contains("`x`")));
}

#[test]
fn front_json_has_the_documented_fields_and_csv_is_written() {
    let d = tempfile::tempdir().unwrap();
    let mut csv = String::from("time_s,speed_kmh\n");
    for i in 0..=120 {
        let v = if i < 20 {
            i as f64 * 2.5
        } else if i < 100 {
            50.0
        } else {
            (120 - i) as f64 * 2.5
        };
        csv.push_str(&format!("{i},{v}\n"));
    }
    let f = write(d.path(), "short.csv", &csv);
    let out_dir = d.path().join("fronts");
    let v = success_json(
        h2hev()
            .args(["front", "--arch", "mixed", "--json"])
            .args(COARSE_GRID)
            .arg("--out")
            .arg(&out_dir)
            .arg(&f),
    );
    for k in [
        "schema_version",
        "arch",
        "h2_0_g",
        "nox_0_g",
        "points",
        "dh2_add",
        "dh2",
        "f_x",
        "s_tri_reachable",
        "equal_nox_h2_saving",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let p0 = &v["points"][0];
    for k in ["weight", "h2_g", "nox_g", "final_soc"] {
        assert!(p0.get(k).is_some(), "point lacks {k}");
    }
    assert!(v["points"].as_array().unwrap().len() >= 20);
    let front = std::fs::read_to_string(out_dir.join("short_mixed.csv")).unwrap();
    assert!(front.starts_with("weight,h2_g,nox_g,h2_norm,nox_norm,final_soc"));
}

#[test]
fn front_rejects_the_base_architecture() {
    let d = tempfile::tempdir().unwrap();
    let f = write(d.path(), "c.csv", "time_s,speed_mps\n0,0\n1,1\n2,0\n");
    h2hev()
        .args(["front", "--arch", "base"])
        .arg(&f)
        .assert()
        .failure()
        .stderr(contains("no front"));
}

#[test]
fn dpm_benchmark_prints_the_documented_fields() {
    let out = h2hev()
        .args(["bench", "dpm-hev", "--nx", "61", "--nu", "21", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v = json(&out.stdout);
    for k in ["fuel_fwd_kg", "j0_kg", "final_soc", "wall_s"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
}

#[test]
fn dp_benchmark_prints_throughput_front_time_and_loop() {
    let v =
        success_json(h2hev().args(["bench", "--repeat", "1", "--study-missions", "2", "--json"]));
    let number = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} missing"));
    assert!(number("transitions_per_s_per_core") > 0.0);
    assert!(number("single_weight_transitions_per_s_per_core") > 0.0);
    assert!(number("family_wall_s") > 0.0);
    // One family per thread out of the front's 8-weight ladder.
    let family = number("family_weights");
    assert!((1.0..=8.0).contains(&family), "{family} weights");
    assert!(number("front_wall_s") > 0.0);
    assert!(number("front_points") >= 20.0);
    // Transitions of one solve: at most SoC points × candidates (the staircase keeps fewer).
    assert!(number("transitions_per_solve") <= number("soc_points") * number("candidates"));
    let kernel = v["kernel"].as_str().unwrap();
    assert!(["avx512", "avx2", "baseline"].contains(&kernel), "{kernel}");
    // The study throughput on the first two missions of the committed set.
    let study = &v["study"];
    assert_eq!(study["set"], "cycles/monaco_urban");
    assert_eq!(study["missions"], 2);
    let (wall, rate) = (
        study["wall_s"].as_f64().unwrap(),
        study["missions_per_min"].as_f64().unwrap(),
    );
    assert!(
        wall > 0.0 && (rate * wall / 60.0 - 2.0).abs() < 1e-9,
        "{study}"
    );
    // The peak of a process that held a front's tables: well above 10 MiB.
    let peak = number("peak_rss_mib");
    assert!((10.0..65536.0).contains(&peak), "{peak} MiB");
}

#[test]
fn dp_benchmark_names_a_missing_or_too_small_study_set() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("nowhere");
    h2hev()
        .args(["bench", "--repeat", "1", "--study-set"])
        .arg(&missing)
        .assert()
        .code(2)
        .stderr(contains("nowhere").and(contains("--study-missions 0")));
    h2hev()
        .args([
            "bench",
            "--repeat",
            "1",
            "--study-set",
            "cycles/andorra_pass",
        ])
        .assert()
        .code(2)
        .stderr(contains(
            "holds 10 missions, fewer than --study-missions 20",
        ));
    let v =
        success_json(h2hev().args(["bench", "--repeat", "1", "--study-missions", "0", "--json"]));
    assert!(v["study"].is_null(), "{}", v["study"]);
}
