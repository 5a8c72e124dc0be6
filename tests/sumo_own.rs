//! `h2hev cycles generate` with a user's own SUMO inputs (`--routes`,
//! `--sumocfg`, `--vehicle-ids`, `--vtype`), with the real SUMO (feature `sumo`).
//!
//! The demand is `tests/fixtures/sumo/monaco_demo.rou.xml` on the committed
//! Monaco network: six vehicles (a routed one of type `myCar`, a flow of three,
//! a trip, one with a nested route), about 460 s simulated, 1-2 s per run.

#![cfg(feature = "sumo")]

mod common;

use common::{fresh_dir, h2hev_in_repo as h2hev, repo};
use h2hev::cycle::Cycle;
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const ROUTES: &str = "tests/fixtures/sumo/monaco_demo.rou.xml";
const SUMOCFG: &str = "tests/fixtures/sumo/monaco_demo.sumocfg";
const VTYPE: &str = "tests/fixtures/sumo/h2_car.add.xml";
/// The vehicles of the demand, by mission id.
const ALL: [&str; 6] = ["car0", "car2", "f.0", "f.1", "f.2", "trip1"];
/// `accel` of the vType in `VTYPE`, m/s².
const VTYPE_ACCEL_MPS2: f64 = 1.2;

/// A fresh output folder under the test target folder.
fn out_dir(name: &str) -> PathBuf {
    fresh_dir("sumo_own", name)
}

/// `h2hev cycles generate --seed 1 ARGS --out OUT`.
fn generate(args: &[&str], out: &Path) -> assert_cmd::assert::Assert {
    h2hev()
        .args(["cycles", "generate", "--seed", "1"])
        .args(args)
        .arg("--out")
        .arg(out)
        .assert()
}

/// Runs a generation that must succeed; returns its folder.
fn generated(name: &str, args: &[&str]) -> PathBuf {
    let out = out_dir(name);
    generate(args, &out).success();
    out
}

/// Vehicle ids of the missions in `dir/index.csv` (`monaco-s1-<id>`).
fn vehicles(dir: &Path) -> Vec<String> {
    let index = std::fs::read_to_string(dir.join("index.csv")).unwrap();
    index
        .lines()
        .skip(1)
        .map(|l| {
            let id = l.split(',').next().unwrap();
            id.strip_prefix("monaco-s1-").unwrap().to_string()
        })
        .collect()
}

/// File name -> lines of every file in `dir`, without the `# demand:` line.
fn contents(dir: &Path) -> BTreeMap<String, Vec<String>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let text = std::fs::read_to_string(e.path()).unwrap();
            let lines = text
                .lines()
                .filter(|l| !l.starts_with("# demand:"))
                .map(String::from)
                .collect();
            (e.file_name().to_string_lossy().into_owned(), lines)
        })
        .collect()
}

/// The `# key: value` of a cycle file.
fn comment(path: &Path, key: &str) -> Option<String> {
    let prefix = format!("# {key}: ");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .find_map(|l| l.strip_prefix(&prefix).map(String::from))
}

/// Largest speed gain between consecutive samples of the missions in `dir`, m/s².
fn peak_acceleration(dir: &Path) -> f64 {
    vehicles(dir)
        .iter()
        .map(|v| Cycle::read_csv(&dir.join(format!("monaco-s1-{v}.csv"))).unwrap())
        .flat_map(|c| {
            c.speed_mps
                .windows(2)
                .map(|w| w[1] - w[0])
                .collect::<Vec<_>>()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn every_vehicle_of_a_route_file_becomes_a_mission_along_its_route() {
    let dir = generated("routes", &["--network", "monaco", "--routes", ROUTES]);
    assert_eq!(vehicles(&dir), ALL);
    let car0 = dir.join("monaco-s1-car0.csv");
    let fixture = std::fs::read_to_string(repo().join(ROUTES)).unwrap();
    let harbour = fixture
        .lines()
        .find_map(|l| l.trim().strip_prefix(r#"<route id="harbour" edges=""#))
        .and_then(|rest| rest.strip_suffix(r#""/>"#))
        .unwrap();
    assert_eq!(comment(&car0, "route").as_deref(), Some(harbour));
    assert_eq!(
        comment(&car0, "demand").as_deref(),
        Some("routes monaco_demo.rou.xml")
    );
    for v in ALL {
        let c = Cycle::read_csv(&dir.join(format!("monaco-s1-{v}.csv"))).unwrap();
        assert!(c.altitude_m.is_some(), "{v}: no altitude");
        assert!(c.distance_m() > 2000.0, "{v}: {} m", c.distance_m());
        assert!(c.speed_mps[0].abs() < 1e-9, "{v} departs at speed 0");
    }
}

#[test]
fn vehicle_ids_a_vtype_id_and_missions_pick_the_missions() {
    let dir = generated(
        "ids",
        &[
            "--network",
            "monaco",
            "--routes",
            ROUTES,
            "--vehicle-ids",
            "car0,f",
        ],
    );
    assert_eq!(vehicles(&dir), ["car0", "f.0", "f.1", "f.2"]);
    let dir = generated(
        "vtype-id",
        &[
            "--network",
            "monaco",
            "--routes",
            ROUTES,
            "--vtype",
            "myCar",
        ],
    );
    assert_eq!(vehicles(&dir), ["car0"]);
    let dir = generated(
        "first-two",
        &["--network", "monaco", "--routes", ROUTES, "--missions", "2"],
    );
    assert_eq!(vehicles(&dir), ["car0", "car2"]);
}

#[test]
fn a_sumocfg_run_is_the_route_file_run() {
    let cfg = generated("sumocfg", &["--sumocfg", SUMOCFG]);
    let routes = generated(
        "sumocfg-routes",
        &["--network", "monaco", "--routes", ROUTES],
    );
    assert_eq!(contents(&cfg), contents(&routes));
    assert_eq!(
        comment(&cfg.join("monaco-s1-trip1.csv"), "demand").as_deref(),
        Some("sumocfg monaco_demo.sumocfg")
    );
}

#[test]
fn rust_and_python_command_lines_write_the_same_sumocfg_set() {
    let rust = generated("sumocfg-rust", &["--sumocfg", SUMOCFG]);
    let python_out = out_dir("sumocfg-python");
    let python = repo().join(".venv/bin/python");
    let run = std::process::Command::new(&python)
        .current_dir(repo())
        .args([
            "scripts/sumo_bridge.py",
            "--seed",
            "1",
            "--sumocfg",
            SUMOCFG,
        ])
        .arg("--out")
        .arg(&python_out)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(contents(&rust), contents(&python_out));
}

#[test]
fn a_vtype_file_drives_the_missions_of_routes_and_of_the_built_in_demand() {
    let plain = generated("plain", &["--network", "monaco", "--routes", ROUTES]);
    let typed = generated(
        "typed",
        &["--network", "monaco", "--routes", ROUTES, "--vtype", VTYPE],
    );
    assert!(peak_acceleration(&plain) > VTYPE_ACCEL_MPS2 + 0.5);
    let peak = peak_acceleration(&typed);
    assert!(peak <= VTYPE_ACCEL_MPS2 + 1e-3, "peak {peak} m/s²");
    assert_eq!(vehicles(&typed), ALL);
    assert_eq!(
        comment(&typed.join("monaco-s1-car0.csv"), "vtype").as_deref(),
        Some("h2car (h2_car.add.xml)")
    );
    let built_in = generated(
        "built-in",
        &[
            "--network",
            "monaco",
            "--missions",
            "2",
            "--demand",
            "0.2",
            "--duration",
            "3000",
            "--vtype",
            VTYPE,
        ],
    );
    let peak = peak_acceleration_of_set(&built_in);
    assert!(peak <= VTYPE_ACCEL_MPS2 + 1e-3, "peak {peak} m/s²");
}

/// Like `peak_acceleration`, for a set with any mission ids.
fn peak_acceleration_of_set(dir: &Path) -> f64 {
    let index = std::fs::read_to_string(dir.join("index.csv")).unwrap();
    let ids: Vec<&str> = index
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 2, "{index}");
    ids.iter()
        .map(|id| Cycle::read_csv(&dir.join(format!("{id}.csv"))).unwrap())
        .flat_map(|c| {
            c.speed_mps
                .windows(2)
                .map(|w| w[1] - w[0])
                .collect::<Vec<_>>()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A variant of the fixture route file in the test folder.
fn route_variant(name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let dir = out_dir(&format!("{name}-input"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.rou.xml"));
    let text = std::fs::read_to_string(repo().join(ROUTES)).unwrap();
    std::fs::write(&path, edit(&text)).unwrap();
    path
}

/// Runs with `--network monaco --routes FILE EXTRA` and expects exit code 2
/// with every needle in stderr; nothing is written.
fn refused(name: &str, routes: &Path, extra: &[&str], needles: &[&str]) {
    let out = out_dir(name);
    let routes = routes.to_string_lossy().into_owned();
    let mut args = vec!["--network", "monaco", "--routes", routes.as_str()];
    args.extend_from_slice(extra);
    let assert = generate(&args, &out).code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
    for n in needles {
        assert!(stderr.contains(n), "{n:?} is not in: {stderr}");
    }
    assert!(!out.join("index.csv").exists());
}

#[test]
fn route_files_naming_unknown_edges_or_unparsable_are_refused_with_file_and_line() {
    let unknown = route_variant("unknown-edge", |t| t.replacen("157719645#4", "9999#9", 1));
    refused(
        "unknown-edge",
        &unknown,
        &[],
        &[
            "unknown-edge.rou.xml line 8",
            "'9999#9'",
            "not in the network monaco.net.xml.gz",
        ],
    );
    let truncated = route_variant("truncated", |t| {
        t[..t.find("<vehicle id=\"car2\"").unwrap() + 20].to_string()
    });
    refused(
        "truncated",
        &truncated,
        &[],
        &[
            "route file",
            "truncated.rou.xml line 12",
            "not well-formed XML",
        ],
    );
    let unsorted = route_variant("unsorted", |t| t.replace(r#"depart="10""#, r#"depart="1""#));
    refused(
        "unsorted",
        &unsorted,
        &[],
        &[
            "<vehicle id='car2'> departs at 1 s",
            "before <trip id='trip1'>",
            "sort the file",
        ],
    );
    refused(
        "missing",
        Path::new("tests/fixtures/sumo/nosuch.rou.xml"),
        &[],
        &["route file tests/fixtures/sumo/nosuch.rou.xml not found"],
    );
}

#[test]
fn selections_and_vtypes_that_do_not_exist_are_named() {
    let routes = repo().join(ROUTES);
    refused(
        "unknown-id",
        &routes,
        &["--vehicle-ids", "car0,carX"],
        &[
            "vehicle id(s) carX not in the route files",
            "car0, car2, f, trip1",
        ],
    );
    refused(
        "unknown-vtype",
        &routes,
        &["--vtype", "truck"],
        &["vType 'truck' is not defined", "myCar"],
    );
    let two = out_dir("two-vtypes-input");
    std::fs::create_dir_all(&two).unwrap();
    let two = two.join("two.add.xml");
    std::fs::write(
        &two,
        r#"<additional><vType id="a"/><vType id="b"/></additional>"#,
    )
    .unwrap();
    refused(
        "two-vtypes",
        &routes,
        &["--vtype", two.to_str().unwrap()],
        &[
            "two.add.xml has 2 <vType> elements ('a', 'b')",
            "exactly one",
        ],
    );
    let out = out_dir("vtype-id-built-in");
    generate(
        &["--network", "monaco", "--missions", "2", "--vtype", "myCar"],
        &out,
    )
    .code(2)
    .stderr(contains("--vtype myCar").and(contains("no --routes or --sumocfg")));
}

#[test]
fn options_that_conflict_with_an_own_demand_are_refused_by_name() {
    for (args, needle) in [
        (
            vec!["--sumocfg", SUMOCFG, "--network", "monaco"],
            "'--sumocfg <FILE.sumocfg>' cannot be used with '--network <NETWORK>'",
        ),
        (
            vec!["--network", "monaco", "--routes", ROUTES, "--demand", "2"],
            "'--routes <FILE.rou.xml>' cannot be used with '--demand <DEMAND>'",
        ),
        (
            vec!["--sumocfg", SUMOCFG, "--from", "7.42,43.74"],
            "cannot be used with '--from",
        ),
        (
            vec![
                "--network",
                "monaco",
                "--missions",
                "2",
                "--vehicle-ids",
                "a",
            ],
            "<--routes <FILE.rou.xml>|--sumocfg <FILE.sumocfg>>",
        ),
        (
            vec!["--network", "monaco"],
            "required arguments were not provided:\n  --missions",
        ),
    ] {
        let out = out_dir("conflict");
        generate(&args, &out).code(64).stderr(contains(needle));
    }
}
