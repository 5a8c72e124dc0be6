//! `h2hev front --trajectories/--weight` and `h2hev plot trajectories` end to end.

mod common;

use common::{h2hev, print_figure, COARSE_GRID, FEW_POINTS};
use predicates::str::contains;
use std::path::Path;

const HEADER: &str = "time_s,speed_mps,accel_mps2,grade_pct,wheel_torque_nm,mode,gear,\
engine_speed_radps,engine_torque_nm,lambda,engine_wheel_torque_nm,motor_speed_radps,\
motor_torque_nm,generator_speed_radps,generator_torque_nm,brake_torque_nm,motor_power_w,\
generator_power_w,aux_power_w,battery_power_w,battery_current_a,soc_start,soc_end,h2_gps,nox_mgps";

const STRATEGIES: [&str; 5] = ["star", "tri", "equal_nox", "min_nox", "weight_2e1"];

/// A 120-s cycle: launch to 50 km/h, cruise, a 60 km/h stretch, stop.
fn cycle(dir: &Path) -> std::path::PathBuf {
    let mut csv = String::from("time_s,speed_kmh\n");
    for i in 0..=120 {
        let v = match i {
            0..20 => i as f64 * 2.5,
            20..60 => 50.0,
            60..70 => 50.0 + (i - 60) as f64,
            70..100 => 60.0,
            _ => (120 - i) as f64 * 3.0,
        };
        csv.push_str(&format!("{i},{v}\n"));
    }
    let p = dir.join("short.csv");
    std::fs::write(&p, csv).unwrap();
    p
}

/// Column `name` of a CSV as numbers.
fn column(text: &str, name: &str) -> Vec<f64> {
    let mut lines = text.lines();
    let i = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn front_trajectories_have_one_row_per_stage_and_the_totals_of_the_front_and_plot() {
    let d = tempfile::tempdir().unwrap();
    let f = cycle(d.path());
    let out = d.path().join("out");
    let run = h2hev()
        .args(["front", "--arch", "all", "--json"])
        .args([
            "--trajectories",
            "star,tri,equal_nox,min_nox",
            "--weight",
            "20",
        ])
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .arg("--out")
        .arg(&out)
        .arg(&f)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let dir = out.join("trajectories");
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("short_trajectories.json")).unwrap(),
    )
    .unwrap();
    let stages = manifest["stages"].as_u64().unwrap() as usize;
    assert_eq!(stages, 120, "120 one-second stages");
    let dt = manifest["dt_s"].as_f64().unwrap();
    let entries = manifest["trajectories"].as_array().unwrap();
    assert_eq!(entries.len(), 3 * STRATEGIES.len());
    for (a, arch) in ["parallel", "series", "mixed"].iter().enumerate() {
        let front = std::fs::read_to_string(out.join(format!("short_{arch}.csv"))).unwrap();
        let (weights, h2s, noxs, socs) = (
            column(&front, "weight"),
            column(&front, "h2_g"),
            column(&front, "nox_g"),
            column(&front, "final_soc"),
        );
        let traj_json = json[a]["trajectories"].as_array().unwrap();
        assert_eq!(traj_json.len(), STRATEGIES.len());
        for (s, strategy) in STRATEGIES.iter().enumerate() {
            let name = format!("short_{arch}_{strategy}.csv");
            let text = std::fs::read_to_string(dir.join(&name)).unwrap();
            assert_eq!(text.lines().next(), Some(HEADER), "{name}");
            assert_eq!(text.lines().count(), stages + 1, "{name}");
            let h2: f64 = column(&text, "h2_gps").iter().map(|x| x * dt).sum();
            let nox: f64 = column(&text, "nox_mgps")
                .iter()
                .map(|x| x * 1e-3 * dt)
                .sum();
            let soc_end = *column(&text, "soc_end").last().unwrap();
            let info = entries
                .iter()
                .find(|e| e["file"] == name.as_str())
                .unwrap_or_else(|| panic!("{name} not in the manifest"));
            // The manifest's totals are the point's: 1e-9 relative.
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-300);
            assert!(
                rel(h2, info["h2_g"].as_f64().unwrap()) < 1e-9,
                "{name}: H2 {h2}"
            );
            assert!(
                rel(nox, info["nox_g"].as_f64().unwrap()) < 1e-9,
                "{name}: NOx {nox}"
            );
            // The front CSV holds the named points (rounded to 6 and 8 decimals).
            let w = info["weight"].as_f64().unwrap();
            if *strategy != "weight_2e1" {
                let i = weights
                    .iter()
                    .position(|x| (x - w).abs() <= 1e-6 * w.abs())
                    .unwrap_or_else(|| panic!("{name}: weight {w} not on the front"));
                assert!(
                    (h2 - h2s[i]).abs() < 1e-6,
                    "{name}: H2 {h2} vs front {}",
                    h2s[i]
                );
                assert!(
                    (nox - noxs[i]).abs() < 1e-8,
                    "{name}: NOx {nox} vs front {}",
                    noxs[i]
                );
                assert!((soc_end - socs[i]).abs() < 1e-6, "{name}: SoC {soc_end}");
            } else {
                assert_eq!(w, 20.0);
            }
            let rows = traj_json[s]["rows"].as_array().unwrap();
            assert_eq!(rows.len(), stages, "{name} in --json");
            assert_eq!(traj_json[s]["strategy"], *strategy);
            let last = rows[stages - 1]["soc_end"].as_f64().unwrap();
            assert!((last - soc_end).abs() < 1e-15, "JSON and CSV agree");
        }
    }
    let plots = d.path().join("plots");
    h2hev()
        .args(["plot", "trajectories"])
        .arg(&out)
        .arg("--out")
        .arg(&plots)
        .assert()
        .success()
        .stderr(contains("wrote 38 figure files"));
    let mut names = vec!["short_soc".to_string(), "short_ev_energy".to_string()];
    names.extend(["parallel", "mixed"].map(|a| format!("short_{a}_torque_split")));
    for arch in ["parallel", "series", "mixed"] {
        names.extend(STRATEGIES.map(|s| format!("short_{arch}_{s}_engine")));
    }
    assert_eq!(names.len(), 19);
    for n in names {
        // Engine maps, torque splits and SoC span the page (7.16 in), EV
        // energy of 15 bars too.
        let svg = print_figure(&plots.join(&n), 2148);
        if n.ends_with("_engine") {
            // Two heat maps and two colour bars, each one bitmap.
            assert_eq!(svg.matches("<image").count(), 4, "{n}");
        }
    }
    assert!(
        !plots.join("short_series_torque_split.svg").exists(),
        "series has no parallel mode"
    );
}

#[test]
fn front_without_trajectory_options_prints_no_trajectories() {
    let d = tempfile::tempdir().unwrap();
    let f = cycle(d.path());
    let run = h2hev()
        .args(["front", "--arch", "series", "--json"])
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .arg(&f)
        .output()
        .unwrap();
    assert!(run.status.success());
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(json.get("trajectories").is_none());
}

#[test]
fn bad_trajectory_options_are_usage_errors_with_the_fix() {
    let d = tempfile::tempdir().unwrap();
    let f = cycle(d.path());
    h2hev()
        .args(["front", "--json", "--trajectories", "star,square"])
        .arg(&f)
        .assert()
        .code(64)
        .stderr(contains("unknown strategy `square`"))
        .stderr(contains("star, tri, equal_nox or min_nox"));
    h2hev()
        .args(["front", "--trajectories", "star"])
        .arg(&f)
        .assert()
        .code(64)
        .stderr(contains("--out"));
    h2hev()
        .args(["front", "--json", "--weight=-3"])
        .arg(&f)
        .assert()
        .code(64)
        .stderr(contains("expected a NOx weight"));
    h2hev()
        .args(["plot", "trajectories"])
        .arg(d.path())
        .arg("--out")
        .arg(d.path().join("p"))
        .assert()
        .code(2)
        .stderr(contains("no *_trajectories.json"));
}
