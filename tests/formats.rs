//! The cycle formats through the command line (README "Formats"): FASTSim 2
//! and 3 CSVs, SUMO FCD exports and emissionsDrivingCycle timelines, from
//! the real files of `tests/fixtures/` (see their PROVENANCE/README), the
//! warnings on standard error and folder inputs that list what they skip.

mod common;

use common::{h2hev, COARSE_GRID, FEW_POINTS};
use predicates::str::contains;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Relative tolerance of H2 between two files of the same cycle: the
/// conversions (100 · g, tan θ) round in the last bits only.
const SAME_H2_REL: f64 = 1e-9;

fn fixture(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(path)
}

/// `(time, speed)` of a FASTSim 3 fixture.
fn fastsim3_samples() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(fixture("fastsim/us06_city_1.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.trim().split(',').collect();
            (f[0].to_string(), f[1].to_string())
        })
        .collect()
}

/// A rolling grade, rise / run.
fn grade(t: &str) -> f64 {
    0.04 * (t.parse::<f64>().unwrap() / 15.0).sin()
}

fn json_of(args: &[&str], file: &Path) -> Value {
    let out = h2hev().args(args).arg(file).arg("--json").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn base_h2_g(file: &Path) -> f64 {
    json_of(&["simulate"], file)["h2_g"].as_f64().unwrap()
}

fn assert_same_h2(a: &Path, b: &Path) {
    let (ha, hb) = (base_h2_g(a), base_h2_g(b));
    assert!(ha > 1.0, "{ha}");
    assert!(
        (ha - hb).abs() <= SAME_H2_REL * ha,
        "{}: {ha} g, {}: {hb} g",
        a.display(),
        b.display()
    );
}

#[test]
fn a_graded_fastsim3_cycle_gives_the_h2_of_the_same_native_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let samples = fastsim3_samples();
    let mut fastsim = String::from("time_seconds,speed_meters_per_second,grade,road_type\r\n");
    let mut native = String::from("time_s,speed_mps,grade_pct\n");
    for (t, v) in &samples {
        let g = grade(t);
        fastsim.push_str(&format!("{t},{v},{g:?},0\r\n"));
        native.push_str(&format!("{t},{v},{:?}\n", 100.0 * g));
    }
    let (f, n) = (dir.path().join("f3.csv"), dir.path().join("native.csv"));
    std::fs::write(&f, fastsim).unwrap();
    std::fs::write(&n, native).unwrap();
    assert_same_h2(&f, &n);
    let flat = base_h2_g(&fixture("fastsim/us06_city_1.csv"));
    assert!(
        (base_h2_g(&f) - flat).abs() > 0.01 * flat,
        "the grade is read"
    );
    h2hev()
        .args(["mission"])
        .arg(&f)
        .assert()
        .success()
        .stderr(contains(
            "f3.csv: column `road_type` is ignored (FASTSim's road type is not used)",
        ));
}

#[test]
fn the_fastsim2_hwfet_reads_as_the_epa_highway_cycle() {
    let file = fixture("fastsim/hwfet.csv");
    let m = json_of(&["mission"], &file);
    // HWFET: 765 s, 10.26 mi = 16.51 km.
    assert!(
        (m["distance_m"].as_f64().unwrap() - 16_507.0).abs() < 1.0,
        "{m}"
    );
    assert!((m["duration_s"].as_f64().unwrap() - 765.0).abs() < 1e-9);
    h2hev()
        .arg("mission")
        .arg(&file)
        .assert()
        .success()
        .stderr(contains("column `cycRoadType` is ignored"));
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    let graded = text.replacen(",0,0\n", ",0.02,0\n", usize::MAX);
    let native: String = std::iter::once("time_s,speed_mps,grade_pct".to_string())
        .chain(text.lines().skip(1).map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            format!("{},{},2", f[0], f[1])
        }))
        .map(|l| l + "\n")
        .collect();
    let (f, n) = (dir.path().join("f2.csv"), dir.path().join("n.csv"));
    std::fs::write(&f, graded).unwrap();
    std::fs::write(&n, native).unwrap();
    assert_same_h2(&f, &n);
}

#[test]
fn a_quantity_without_unit_is_refused_naming_the_accepted_names() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "time_s,speed_mps,grade\n0,0,0.05\n1,1,0.05\n",
            "`grade` looks like a road profile but is not read; expected `altitude_m` (m) or `grade_pct` (%)",
        ),
        (
            "time_s,speed_mps,altitude\n0,0,100\n1,1,101\n",
            "`altitude` looks like a road profile",
        ),
        (
            "time,speed_mps\n0,0\n1,1\n",
            "column `time` holds the time without a unit; name it with its unit, one of: time_s, time_seconds, cycSecs",
        ),
        (
            "time_s,speed\n0,0\n1,1\n",
            "column `speed` holds the speed without a unit; name it with its unit, one of: speed_mps, speed_kmh",
        ),
    ];
    for (i, (text, message)) in cases.into_iter().enumerate() {
        let p = dir.path().join(format!("c{i}.csv"));
        std::fs::write(&p, text).unwrap();
        h2hev()
            .arg("mission")
            .arg(&p)
            .assert()
            .code(2)
            .stderr(contains(format!("c{i}.csv line 1")))
            .stderr(contains(message));
    }
}

#[test]
fn an_unread_column_of_a_native_cycle_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.csv");
    std::fs::write(
        &p,
        "time_s,speed_kmh,altitude_m,note,distance_m\n0,0,5,a,0\n1,18,5,b,2.5\n",
    )
    .unwrap();
    let out = h2hev().arg("mission").arg(&p).output().unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        err.trim(),
        format!(
            "warning: {}: column `note` is ignored (h2hev reads time, speed and one road profile column)",
            p.display()
        )
    );
}

#[test]
fn an_fcd_of_several_vehicles_lists_them_and_reads_the_one_chosen() {
    let fcd = fixture("fcd/hill.fcd.xml");
    h2hev()
        .arg("mission")
        .arg(&fcd)
        .assert()
        .code(2)
        .stderr(contains(
        "the FCD export holds 3 vehicles (`car0`, `car1`, `car2`); choose one with --vehicle-id ID",
    ));
    h2hev()
        .args(["simulate", "--vehicle-id", "car9"])
        .arg(&fcd)
        .assert()
        .code(2)
        .stderr(contains("no vehicle `car9`"))
        .stderr(contains("3 vehicle(s): `car0`, `car1`, `car2`"));
    let out = h2hev()
        .args(["mission", "--json", "--vehicle-id", "car1"])
        .arg(&fcd)
        .output()
        .unwrap();
    assert!(out.status.success());
    let m: Value = serde_json::from_slice(&out.stdout).unwrap();
    // The road climbs from z = 100 to 115 m; the car starts 5 m in.
    let gain = m["elevation_gain_m"].as_f64().unwrap();
    assert!((gain - 14.85).abs() < 0.2, "{m}");
    let dist = m["distance_m"].as_f64().unwrap();
    assert!((850.0..900.0).contains(&dist), "{m}");
    let err = String::from_utf8_lossy(&out.stderr);
    for attribute in ["x", "y", "angle", "type", "pos", "lane"] {
        assert!(
            err.contains(&format!("vehicle attribute `{attribute}` is ignored")),
            "{err}"
        );
    }
    assert!(err.contains("`slope` is ignored (the road profile comes from z)"));
}

#[test]
fn an_fcd_without_z_takes_the_grade_from_the_slope() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("fcd/hill.fcd.xml")).unwrap();
    let mut no_z = String::new();
    for line in text.lines() {
        let kept: Vec<&str> = line.split(' ').filter(|w| !w.starts_with("z=")).collect();
        no_z.push_str(&kept.join(" "));
        no_z.push('\n');
    }
    let p = dir.path().join("slope.xml");
    std::fs::write(&p, no_z).unwrap();
    let m = json_of(&["mission", "--vehicle-id", "car0"], &p);
    // SUMO's slope: 1.72° (+3 %) up, -1.15° (-2 %) down.
    let max = m["max_grade_pct"].as_f64().unwrap();
    assert!((max - 3.0).abs() < 0.01, "{m}");
    let p5 = m["grade_p5_pct"].as_f64().unwrap();
    assert!((p5 + 2.0).abs() < 0.02, "{m}");
}

#[test]
fn an_emissions_driving_cycle_timeline_reads_as_sumo_does() {
    let m = json_of(&["mission"], &fixture("timeline/nefz_kmh.csv"));
    // emissionsDrivingCycle: length 11041.3 m (Σ v·1 s; the trapezoid is the same here).
    assert!(
        (m["distance_m"].as_f64().unwrap() - 11_041.3).abs() < 0.5,
        "{m}"
    );
    h2hev()
        .arg("mission")
        .arg(fixture("timeline/nefz_kmh.csv"))
        .assert()
        .success()
        .stderr(contains("column `acceleration_mps2` is ignored"));
    h2hev()
        .arg("mission")
        .arg(fixture("timeline/nefz.csv"))
        .assert()
        .code(2)
        .stderr(contains("nefz.csv line 186, column speed"))
        .stderr(contains(
            "make the first line `time_s;speed_kmh;acceleration`",
        ));
}

#[test]
fn a_timeline_slope_in_degrees_gives_the_h2_of_the_same_grade_in_percent() {
    let dir = tempfile::tempdir().unwrap();
    let mut timeline = String::from("time_s;speed_mps;acceleration;slope_deg\n");
    let mut native = String::from("time_s,speed_mps,grade_pct\n");
    for (t, v) in fastsim3_samples() {
        let g = grade(&t);
        timeline.push_str(&format!("{t};{v};0;{:?}\n", g.atan().to_degrees()));
        native.push_str(&format!("{t},{v},{:?}\n", 100.0 * g));
    }
    let (a, b) = (dir.path().join("t.csv"), dir.path().join("n.csv"));
    std::fs::write(&a, timeline).unwrap();
    std::fs::write(&b, native).unwrap();
    assert_same_h2(&a, &b);
}

#[test]
fn a_study_on_a_folder_lists_what_it_skips_and_reads_every_format() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    std::fs::create_dir(&set).unwrap();
    let copy = |from: &str, to: &str| std::fs::copy(fixture(from), set.join(to)).unwrap();
    copy("fastsim/us06_city_1.csv", "a_fastsim3.csv");
    copy("fcd/hill.fcd.xml", "b_hill.xml");
    copy("fcd/hill.net.xml", "hill.net.xml");
    copy("fcd/README.md", "README.md");
    let out_dir = tmp.path().join("out");
    let run = |extra: &[&str], out: &Path| {
        h2hev()
            .arg("study")
            .arg(&set)
            .arg("--out")
            .arg(out)
            .args(["--arch", "mixed", "--threads", "1"])
            .args(COARSE_GRID)
            .args(FEW_POINTS)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[], &out_dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("README.md: extension `.md` is not a cycle format"),
        "{err}"
    );
    assert!(
        err.contains("hill.net.xml: an XML file whose root element is <net>"),
        "{err}"
    );
    let failures = std::fs::read_to_string(out_dir.join("failures.csv")).unwrap();
    assert!(
        failures.contains("b_hill") && failures.contains("--vehicle-id"),
        "{failures}"
    );
    let out_dir = tmp.path().join("out2");
    let out = run(&["--vehicle-id", "car2"], &out_dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("warning: b_hill: "), "{err}");
    assert!(
        err.contains("warning: a_fastsim3: ") && err.contains("`car2` is not used"),
        "{err}"
    );
    let rows = std::fs::read_to_string(out_dir.join("missions.csv")).unwrap();
    assert!(
        rows.contains("\na_fastsim3,mixed") && rows.contains("\nb_hill,mixed"),
        "{rows}"
    );
    let manifest = std::fs::read_to_string(out_dir.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"vehicle_id\": \"car2\""), "{manifest}");
    h2hev()
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&out_dir)
        .args(["--arch", "mixed", "--resume", "--vehicle-id", "car1"])
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .assert()
        .code(2)
        .stderr(contains("different FCD vehicle (--vehicle-id)"));
}
