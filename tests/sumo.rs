//! `h2hev cycles generate` and `h2hev::sumo` with the real SUMO (feature `sumo`).
//!
//! Needs the Python environment of `scripts/setup.sh` (`.venv` in the
//! repository). Most runs are short Monaco simulations (3 missions, at most
//! 4500 s simulated); the run with seed 1 is shared by the tests that only read
//! it. One run crosses the Port d'Envalira on Andorra (2 missions of about
//! 35 min, little background traffic).

#![cfg(feature = "sumo")]

mod common;

use common::{fresh_dir, h2hev_in_repo as h2hev, on_a_terminal, repo};
use h2hev::cycle::{Cycle, GradeOptions};
use h2hev::sumo::{self, Request};
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const MISSIONS: usize = 3;
const DURATION: &str = "4500";

/// A fresh output folder under the test target folder.
fn out_dir(name: &str) -> PathBuf {
    fresh_dir("sumo", name)
}

/// Runs `h2hev cycles generate --network NETWORK ARGS --out OUT`.
fn generate_on(network: &str, args: &[&str], out: &Path) -> assert_cmd::assert::Assert {
    h2hev()
        .args(["cycles", "generate", "--network", network])
        .args(args)
        .arg("--out")
        .arg(out)
        .assert()
}

/// Runs `h2hev cycles generate` on Monaco into `out_dir(name)`.
fn generate(name: &str, seed: u64) -> PathBuf {
    let out = out_dir(name);
    h2hev()
        .args([
            "cycles",
            "generate",
            "--network",
            "monaco",
            "--duration",
            DURATION,
        ])
        .args([
            "--missions",
            &MISSIONS.to_string(),
            "--seed",
            &seed.to_string(),
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stdout(contains(format!("{MISSIONS} missions written")));
    out
}

/// The seed-1 run, made once.
fn seed1() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| generate("seed1", 1))
}

/// File name -> content of every file in `dir`.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect()
}

/// The cycle files listed in `dir/index.csv`.
fn cycle_paths(dir: &Path) -> Vec<PathBuf> {
    let index = std::fs::read_to_string(dir.join("index.csv")).unwrap();
    let mut lines = index.lines();
    assert_eq!(
        lines.next(),
        Some("mission_id,network,seed,duration_s,distance_m,elevation_gain_m,stops")
    );
    lines
        .map(|l| dir.join(format!("{}.csv", l.split(',').next().unwrap())))
        .collect()
}

/// The last value of the `distance_m` column (4th) of a generated cycle file.
fn recorded_distance_m(path: &Path) -> f64 {
    let text = std::fs::read_to_string(path).unwrap();
    let last = text.lines().last().unwrap();
    last.split(',').nth(3).unwrap().parse().unwrap()
}

#[test]
fn generated_missions_complete_with_altitude_standstill_ends_and_consistent_distance() {
    let dir = seed1();
    let paths = cycle_paths(dir);
    assert_eq!(paths.len(), MISSIONS);
    for p in &paths {
        let c = Cycle::read_csv(p).unwrap();
        assert!(c.altitude_m.is_some(), "{} has no altitude", p.display());
        assert!(
            c.duration_s() >= 60.0,
            "{} lasts {} s",
            p.display(),
            c.duration_s()
        );
        let (v0, v_end) = (c.speed_mps[0], c.speed_mps[c.len() - 1]);
        assert!(
            v0.abs() < 1e-9 && v_end.abs() < 1e-9,
            "{}: v0 {v0}, v_end {v_end}",
            p.display()
        );
        let recorded = recorded_distance_m(p);
        let integrated = c.distance_m();
        assert!(recorded > 1000.0, "{}: {recorded} m", p.display());
        assert!(
            (integrated - recorded).abs() <= 0.01 * recorded,
            "{}: ∫v dt = {integrated:.1} m vs recorded {recorded:.1} m",
            p.display()
        );
        assert_eq!(c.metadata_value("network"), Some("monaco"));
        assert_eq!(c.metadata_value("seed"), Some("1"));
    }
}

#[test]
fn smoothed_grades_of_monaco_missions_have_p99_at_most_15_percent() {
    let mut grades: Vec<f64> = cycle_paths(seed1())
        .iter()
        .flat_map(|p| {
            let c = Cycle::read_csv(p).unwrap();
            c.grade_profile(&GradeOptions::default()).grade
        })
        .map(f64::abs)
        .collect();
    grades.sort_by(f64::total_cmp);
    let p99 = grades[(0.99 * (grades.len() - 1) as f64).round() as usize];
    assert!(p99 <= 0.15, "p99 |grade| = {:.1} %", 100.0 * p99);
}

#[test]
fn mission_n_of_a_seed_is_the_same_whatever_the_mission_count() {
    let (two, four) = (out_dir("count-2"), out_dir("count-4"));
    let args = |n: &str, out: &Path| -> Vec<String> {
        ["cycles", "generate", "--network", "monaco", "--seed", "1"]
            .into_iter()
            .chain(["--duration", DURATION, "--missions", n, "--out"])
            .map(String::from)
            .chain([out.display().to_string()])
            .collect()
    };
    // The run of two on a terminal shows the progress of the simulation.
    let two_args = args("2", &two);
    let shown = on_a_terminal(
        repo(),
        &two_args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert!(
        shown.contains("/2 missions, ETA") && shown.contains("simulated"),
        "{shown}"
    );
    let piped = h2hev().args(args("4", &four)).assert().success();
    let stderr = String::from_utf8_lossy(&piped.get_output().stderr).into_owned();
    assert!(!stderr.contains("ETA"), "no bar when piped: {stderr}");
    let (a, b) = (files(&two), files(&four));
    assert_eq!(a.len(), 3, "two cycles and the index: {:?}", a.keys());
    assert_eq!(b.len(), 5, "four cycles and the index: {:?}", b.keys());
    for (name, bytes) in a.iter().filter(|(n, _)| *n != "index.csv") {
        assert!(
            b.get(name) == Some(bytes),
            "{name} differs between --missions 2 and 4"
        );
    }
    let rows = |m: &BTreeMap<String, Vec<u8>>| {
        String::from_utf8(m["index.csv"].clone())
            .unwrap()
            .lines()
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        rows(&a)[..],
        rows(&b)[..3],
        "the index of two is the head of four's"
    );
}

#[test]
fn same_seed_gives_identical_files_and_another_seed_differs() {
    let again = files(&generate("seed1-again", 1));
    let first = files(seed1());
    assert_eq!(first.len(), MISSIONS + 1);
    assert!(first == again, "two runs with seed 1 differ");
    let other = files(&generate("seed2", 2));
    assert_ne!(
        first.get("index.csv"),
        other.get("index.csv"),
        "seeds 1 and 2 gave the same index"
    );
}

#[test]
fn rust_output_is_byte_identical_to_the_python_cli() {
    let out = out_dir("python-seed1");
    let python = repo().join(".venv/bin/python");
    let run = std::process::Command::new(&python)
        .current_dir(repo())
        .args([
            "scripts/sumo_bridge.py",
            "--network",
            "monaco",
            "--duration",
            DURATION,
        ])
        .args(["--missions", &MISSIONS.to_string(), "--seed", "1"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let py = files(&out);
    let rs = files(seed1());
    assert_eq!(
        py.keys().collect::<Vec<_>>(),
        rs.keys().collect::<Vec<_>>(),
        "different file names"
    );
    for (name, content) in &py {
        assert!(
            content == &rs[name],
            "{name} differs between Python and Rust"
        );
    }
}

#[test]
fn library_result_matches_the_cli_files() {
    let mut request = Request::new("monaco", 1, MISSIONS);
    request.duration_s = DURATION.parse().unwrap();
    let g = sumo::generate(&request).unwrap();
    assert_eq!(g.network, "monaco");
    assert_eq!(g.missions.len(), MISSIONS);
    for m in &g.missions {
        let n = m.time_s.len();
        assert!(n > 60);
        assert!([&m.x_m, &m.y_m, &m.slope_deg, &m.altitude_m]
            .iter()
            .all(|c| c.len() == n));
        assert!(m.depart_s >= 0.0 && m.route.split(' ').count() >= 2);
    }
    let index = std::fs::read_to_string(seed1().join("index.csv")).unwrap();
    assert_eq!(g.index_csv(), index);
}

#[test]
fn unknown_network_is_named_in_the_error() {
    h2hev()
        .args([
            "cycles",
            "generate",
            "--network",
            "atlantis",
            "--missions",
            "2",
        ])
        .args(["--seed", "1", "--out"])
        .arg(out_dir("atlantis"))
        .assert()
        .failure()
        .stderr(
            contains("network file")
                .and(contains("atlantis"))
                .and(contains("not found")),
        );
}

#[test]
fn missing_python_environment_points_to_setup_script() {
    let empty = tempfile::tempdir().unwrap();
    h2hev()
        .env(sumo::VENV_ENV, empty.path())
        .args([
            "cycles",
            "generate",
            "--network",
            "monaco",
            "--missions",
            "2",
        ])
        .args(["--seed", "1", "--out"])
        .arg(out_dir("no-venv"))
        .assert()
        .failure()
        .stderr(
            contains("no Python environment with SUMO found at")
                .and(contains(empty.path().to_str().unwrap()))
                .and(contains("scripts/setup.sh")),
        );
}

#[test]
fn impossible_demand_is_refused_with_the_limit() {
    h2hev()
        .args([
            "cycles",
            "generate",
            "--network",
            "monaco",
            "--missions",
            "2",
        ])
        .args(["--seed", "1", "--demand", "50", "--out"])
        .arg(out_dir("demand-50"))
        .assert()
        .failure()
        .stderr(contains("demand 50").and(contains("gridlock")));
}

/// Andorra: Andorra la Vella -> Port d'Envalira (2408 m) -> Pas de la Casa.
const ANDORRA_VALLEY: &str = "1.5212,42.5069";
const ENVALIRA: &str = "1.7194,42.5402";
const PAS_DE_LA_CASA: &str = "1.7318,42.5445";

#[test]
fn andorra_missions_via_the_port_d_envalira_climb_over_1000_m() {
    let out = out_dir("andorra-via");
    h2hev()
        .args(["cycles", "generate", "--network", "andorra"])
        .args(["--missions", "2", "--seed", "1", "--demand", "0.02"])
        .args([
            "--from",
            ANDORRA_VALLEY,
            "--via",
            ENVALIRA,
            "--to",
            PAS_DE_LA_CASA,
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stdout(contains("2 missions written"));
    let paths = cycle_paths(&out);
    assert_eq!(paths.len(), 2);
    let mut best_climb_m = 0.0_f64;
    for p in &paths {
        let c = Cycle::read_csv(p).unwrap();
        let z = c
            .altitude_m
            .as_ref()
            .unwrap_or_else(|| panic!("{} has no altitude", p.display()));
        let top = z.iter().copied().fold(f64::MIN, f64::max);
        assert!(
            (2350.0..=2450.0).contains(&top),
            "{}: highest point {top:.0} m, the pass is at 2408 m",
            p.display()
        );
        best_climb_m = best_climb_m.max(top - z[0]);
        assert_eq!(c.metadata_value("network"), Some("andorra"));
    }
    assert!(best_climb_m >= 1000.0, "largest climb {best_climb_m:.0} m");
}

#[test]
fn malformed_via_place_is_named_before_simulating() {
    h2hev()
        .args(["cycles", "generate", "--network", "andorra"])
        .args([
            "--missions",
            "1",
            "--seed",
            "1",
            "--via",
            "1.7194,42.5402;1.73",
        ])
        .arg("--out")
        .arg(out_dir("via-malformed"))
        .assert()
        .failure()
        .stderr(
            contains("--via")
                .and(contains("\"1.7194,42.5402;1.73\"").not())
                .and(contains("place `1.73`"))
                .and(contains("expected LON,LAT")),
        );
}

#[test]
fn place_outside_the_network_is_refused_with_its_value() {
    h2hev()
        .args(["cycles", "generate", "--network", "monaco"])
        .args(["--missions", "1", "--seed", "1", "--from", "2.35,48.85"])
        .arg("--out")
        .arg(out_dir("from-paris"))
        .assert()
        .failure()
        .stderr(contains("from '2.35,48.85' is outside the network").and(contains("longitude")));
}

#[test]
fn a_new_set_never_mixes_with_an_older_one() {
    let out = out_dir("forced");
    std::fs::create_dir_all(&out).unwrap();
    for entry in std::fs::read_dir(seed1()).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, out.join(p.file_name().unwrap())).unwrap();
    }
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let missions = MISSIONS.to_string();
    let run = |force: bool| {
        let args = [
            "--duration",
            DURATION,
            "--missions",
            &missions,
            "--seed",
            "2",
        ];
        let force: &[&str] = if force { &["--force"] } else { &[] };
        generate_on("monaco", &[&args[..], force].concat(), &out)
    };
    run(false)
        .code(2)
        .stderr(contains("is not empty").and(contains("--force")));
    run(true).success().stderr(contains("notes.txt stays"));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(names.contains(&"notes.txt".to_string()));
    assert!(
        names.iter().all(|n| !n.starts_with("monaco-s1-")),
        "the seed-1 set is gone: {names:?}"
    );
    let listed = std::fs::read_to_string(out.join("index.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!(listed > 0);
    assert_eq!(
        names.iter().filter(|n| n.starts_with("monaco-s2-")).count(),
        listed
    );
}

#[test]
fn bayreuth_missions_carry_the_dem_heights_of_both_tiles() {
    let out = out_dir("bayreuth");
    let args = ["--missions", "2", "--seed", "3", "--demand", "0.05"];
    generate_on("bayreuth", &args, &out)
        .success()
        .stdout(contains("2 missions written").and(contains("terrain:").not()));
    let paths = cycle_paths(&out);
    assert_eq!(paths.len(), 2);
    for p in &paths {
        let c = Cycle::read_csv(p).unwrap();
        let z = c.altitude_m.as_ref().unwrap();
        let (lo, hi) = z
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        // the network's lane heights span 308-489 m
        assert!(
            lo >= 300.0 && hi <= 495.0 && hi - lo >= 20.0,
            "{}: altitude {lo:.0}-{hi:.0} m",
            p.display()
        );
        assert_eq!(c.metadata_value("network"), Some("bayreuth"));
        assert_eq!(c.metadata_value("terrain"), None);
    }
}

#[test]
fn berlin_missions_are_flat_and_labelled_as_the_flat_reference() {
    let out = out_dir("berlin-flat");
    let args = ["--missions", "1", "--seed", "1", "--duration", "3000"];
    generate_on("berlin", &args, &out)
        .success()
        .stdout(contains("terrain: flat reference"));
    for p in cycle_paths(&out) {
        let c = Cycle::read_csv(&p).unwrap();
        assert!(c.altitude_m.as_ref().unwrap().iter().all(|z| *z == 0.0));
        let note = c.metadata_value("terrain").unwrap_or_default();
        assert!(note.starts_with("flat reference"), "{note}");
    }
}

/// The seed-1 run again with Krauss at σ = 0.2 and 1.5 m/s²: the same routes
/// (the demand's draws do not depend on the driver), other speeds, a
/// `# driver:` line, and no acceleration above the vType's 1.5 m/s² (Krauss
/// caps v_{k+1} ≤ v_k + a·Δt; speeds written to 4 decimals). EIDM's `accel`
/// is no such cap (it overshoots by up to 0.3 m/s² at 1 s steps).
#[test]
fn car_following_option_changes_only_the_driving() {
    let out = out_dir("krauss-a1.5");
    let missions = MISSIONS.to_string();
    let args = [
        "--duration",
        DURATION,
        "--missions",
        &missions,
        "--seed",
        "1",
        "--car-following",
        "krauss",
        "--sigma",
        "0.2",
        "--accel",
        "1.5",
    ];
    generate_on("monaco", &args, &out)
        .success()
        .stdout(contains(
            "driver: carFollowModel=Krauss sigma=0.2 accel=1.5",
        ));
    let default = files(seed1());
    let mut shared = 0;
    for p in cycle_paths(&out) {
        let c = Cycle::read_csv(&p).unwrap();
        assert_eq!(
            c.metadata_value("driver"),
            Some("carFollowModel=Krauss sigma=0.2 accel=1.5")
        );
        let peak = c
            .speed_mps
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::MIN, f64::max);
        assert!(peak <= 1.5 + 1e-3, "{}: a = {peak} m/s²", p.display());
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if let Some(bytes) = default.get(&name) {
            let base = Cycle::from_reader(&name, bytes.as_slice()).unwrap();
            assert_eq!(c.metadata_value("route"), base.metadata_value("route"));
            assert_ne!(c.speed_mps, base.speed_mps, "{name}");
            shared += 1;
        }
    }
    assert!(
        shared >= 2,
        "only {shared} missions in common with the default run"
    );
}

#[test]
fn out_of_range_driver_value_is_refused_before_simulating() {
    let args = ["--missions", "1", "--seed", "1", "--decel", "12"];
    generate_on("monaco", &args, &out_dir("decel-12"))
        .failure()
        .stderr(contains("--decel 12").and(contains("(0, 9] m/s²")));
}
