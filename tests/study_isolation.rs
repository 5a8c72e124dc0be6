//! Isolation of study folders: one writer at a time (the `.lock`), a lock
//! of a killed study does not block, `--resume` is refused over changed
//! vehicle or map files and over results without a manifest; index ids
//! are unique and links out of a cycles folder are refused.

mod common;

use common::{h2hev, COARSE_GRID, FEW_POINTS};
use h2hev::cycle::Cycle;
use h2hev::fsutil::sha256_hex;
use predicates::str::contains;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The settings of study A: two hybrids on one thread, so that six
/// standard cycles take seconds (B is refused within milliseconds).
const A_ARGS: [&str; 4] = ["--arch", "mixed,series", "--threads", "1"];

/// Study B: another grid and architecture list on the same folder.
const B_ARGS: [&str; 10] = [
    "--arch",
    "mixed",
    "--soc-step",
    "0.01",
    "--torque-steps",
    "6",
    "--speed-steps",
    "4",
    "--split-steps",
    "3",
];

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The six standard cycles in `dir/std`.
fn standard_cycles(dir: &Path) -> PathBuf {
    let set = dir.join("std");
    h2hev()
        .args(["cycles", "standard", "--out"])
        .arg(&set)
        .assert()
        .success();
    set
}

/// `h2hev study SET --out OUT` with study A's grid and `extra`, started in
/// the background.
fn spawn_a(set: &Path, out: &Path, extra: &[&str]) -> Child {
    Command::new(assert_cmd::cargo::cargo_bin("h2hev"))
        .arg("study")
        .arg(set)
        .arg("--out")
        .arg(out)
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .args(A_ARGS)
        .args(extra)
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// `h2hev study SET --out OUT ARGS` run to its end.
fn study(set: &Path, out: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    h2hev()
        .arg("study")
        .arg(set)
        .arg("--out")
        .arg(out)
        .args(args)
        .assert()
}

/// Study A's full argument list after `--out`.
fn a_args() -> Vec<&'static str> {
    COARSE_GRID
        .iter()
        .chain(&FEW_POINTS)
        .chain(&A_ARGS)
        .copied()
        .collect()
}

/// Polls every 5 ms until `done` or 120 s; fails at once if `child` ended.
fn wait_until(child: &mut Child, what: &str, done: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !done() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "study A ended before {what}"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no {what} in 120 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Waits until `child` holds the lock of `out`: the lock file names its pid.
fn wait_for_lock(child: &mut Child, out: &Path) {
    let lock = out.join(".lock");
    let pid = child.id();
    wait_until(child, "lock file", || {
        std::fs::read_to_string(&lock)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .is_some_and(|v| v["pid"] == pid)
    });
}

fn row_files(out: &Path) -> usize {
    std::fs::read_dir(out.join("rows"))
        .map(|it| {
            it.flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "csv"))
                .count()
        })
        .unwrap_or(0)
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_second_study_on_a_running_folder_is_refused_and_the_first_is_untouched() {
    let tmp = tempfile::tempdir().unwrap();
    let set = standard_cycles(tmp.path());
    let out = tmp.path().join("out");
    let mut a = spawn_a(&set, &out, &[]);
    wait_for_lock(&mut a, &out);
    let lock = out.join(".lock").display().to_string();
    let refused = format!("another h2hev study (pid {}, started ", a.id());
    for resume in [&[][..], &["--resume"][..]] {
        let args: Vec<&str> = B_ARGS.iter().chain(resume).copied().collect();
        let b = study(&set, &out, &args).code(2);
        let err = String::from_utf8_lossy(&b.get_output().stderr).into_owned();
        assert!(err.contains(&refused), "{err}");
        assert!(
            err.contains(&format!(
                "holds {lock}; wait for it or choose another --out"
            )),
            "{err}"
        );
    }
    assert!(
        a.try_wait().unwrap().is_none(),
        "study A ended before B was refused: make A bigger"
    );
    assert!(a.wait().unwrap().success());

    // A's results: its settings, all its rows, nothing of B's.
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&out.join("manifest.json"))).unwrap();
    assert_eq!(manifest["archs"], serde_json::json!(["mixed", "series"]));
    assert_eq!(
        manifest["settings"]["dp"]["soc_step"],
        serde_json::json!(0.005)
    );
    assert_eq!(
        entries(&out),
        [
            ".lock",
            "failures.csv",
            "fronts",
            "manifest.json",
            "missions.csv",
            "rows"
        ]
    );
    let rows = read(&out.join("missions.csv"));
    assert_eq!(rows.lines().count(), 1 + 6 * 2, "{rows}");
    assert_eq!(entries(&out.join("fronts")).len(), 6 * 2);

    // A's settings resume (nothing left to do); B's are refused.
    let resumed: Vec<&str> = a_args().into_iter().chain(["--resume"]).collect();
    let r = study(&set, &out, &resumed).success();
    let log = String::from_utf8_lossy(&r.get_output().stderr).into_owned();
    assert!(
        log.contains("0 missions to evaluate, 6 done before"),
        "{log}"
    );
    assert_eq!(read(&out.join("missions.csv")), rows);
    let b_resume: Vec<&str> = B_ARGS.iter().copied().chain(["--resume"]).collect();
    study(&set, &out, &b_resume)
        .code(2)
        .stderr(contains("different architecture list (--arch)"));
}

#[cfg(unix)]
#[test]
fn the_lock_of_a_killed_study_does_not_block_its_resumption() {
    let tmp = tempfile::tempdir().unwrap();
    let set = standard_cycles(tmp.path());
    let out = tmp.path().join("out");
    let mut a = spawn_a(&set, &out, &[]);
    wait_for_lock(&mut a, &out);
    let rows = out.join("rows");
    wait_until(&mut a, "row file", || row_files(&out) > 0);
    a.kill().unwrap(); // SIGKILL: no clean-up runs
    a.wait().unwrap();
    let done = row_files(&out);
    assert!(
        (1..6).contains(&done),
        "{done} missions done: not interrupted"
    );
    let lock = read(&out.join(".lock"));
    assert!(lock.contains(&format!("\"pid\":{}", a.id())), "{lock}");
    assert!(rows.is_dir());
    let resumed: Vec<&str> = a_args().into_iter().chain(["--resume"]).collect();
    let r = study(&set, &out, &resumed).success();
    let log = String::from_utf8_lossy(&r.get_output().stderr).into_owned();
    assert!(log.contains(&format!("{done} done before")), "{log}");
    assert_eq!(read(&out.join("missions.csv")).lines().count(), 1 + 6 * 2);
}

/// A short mission `m.csv` in `dir`.
fn one_mission(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let t: Vec<f64> = (0..40).map(f64::from).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|&t| (t * 0.8).min(12.0) * (40.0 - t).min(10.0) / 10.0)
        .collect();
    let path = dir.join("m.csv");
    Cycle::new("m", t, v, None, None)
        .unwrap()
        .write_csv(&path)
        .unwrap();
    path
}

/// A measured machine loss map (W over rad/s × |T|), `extra` W added at
/// the last point.
fn loss_map(extra: f64) -> String {
    let torques = [0.0, 110.0, 220.0, 340.0];
    let mut csv = String::from("speed_radps\\torque_nm");
    for t in torques {
        csv.push_str(&format!(",{t}"));
    }
    csv.push('\n');
    for w in [0.0, 400.0, 800.0, 1200.0, 1600.0] {
        csv.push_str(&format!("{w}"));
        for t in torques {
            let last = w == 1600.0 && t == 340.0;
            let loss = 250.0 + 12.0 * t + 0.11 * t * t + 0.4 * w + if last { extra } else { 0.0 };
            csv.push_str(&format!(",{loss}"));
        }
        csv.push('\n');
    }
    csv
}

#[test]
fn the_manifest_holds_the_sha256_of_vehicle_and_map_files_and_resume_checks_them() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    one_mission(&set);
    let toml = h2hev().args(["vehicle", "dump"]).assert().success();
    let toml = String::from_utf8(toml.get_output().stdout.clone())
        .unwrap()
        .replace("[machine]", "[machine]\nloss_map_csv = \"maps/loss.csv\"");
    let vehicle = tmp.path().join("v.toml");
    std::fs::write(&vehicle, &toml).unwrap();
    let map = tmp.path().join("maps").join("loss.csv");
    std::fs::create_dir_all(map.parent().unwrap()).unwrap();
    std::fs::write(&map, loss_map(0.0)).unwrap();
    let vehicle_arg = vehicle.display().to_string();
    let args: Vec<&str> = COARSE_GRID
        .iter()
        .chain(&FEW_POINTS)
        .copied()
        .chain(["--arch", "mixed", "--vehicle", &vehicle_arg])
        .collect();
    let out = tmp.path().join("out");
    study(&set, &out, &args).success();
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&out.join("manifest.json"))).unwrap();
    let files = &manifest["vehicle"]["files"];
    assert_eq!(manifest["vehicle"]["source"], "file");
    assert_eq!(files[0]["key"], "vehicle");
    assert_eq!(files[0]["sha256"], sha256_hex(toml.as_bytes()));
    assert_eq!(files[1]["key"], "machine.loss_map_csv");
    assert_eq!(files[1]["path"], map.display().to_string());
    assert_eq!(files[1]["sha256"], sha256_hex(loss_map(0.0).as_bytes()));
    let cycle = std::fs::read(set.join("m.csv")).unwrap();
    assert_eq!(manifest["inputs"][0]["sha256"], sha256_hex(&cycle));

    let resumed: Vec<&str> = args.iter().copied().chain(["--resume"]).collect();
    study(&set, &out, &resumed)
        .success()
        .stderr(contains("1 done before"));
    // Same name, other content: refused, naming the file and both hashes.
    std::fs::write(&map, loss_map(1.0)).unwrap();
    let refused = study(&set, &out, &resumed).code(2);
    let err = String::from_utf8_lossy(&refused.get_output().stderr).into_owned();
    let expected = format!(
        "machine.loss_map_csv: {} has SHA-256 {} now, {} when the study was run",
        map.display(),
        sha256_hex(loss_map(1.0).as_bytes()),
        sha256_hex(loss_map(0.0).as_bytes())
    );
    assert!(err.contains(&expected), "{err}");
    // Without --vehicle: the built-in defaults, recorded as such, refused too.
    let defaults: Vec<&str> = COARSE_GRID
        .iter()
        .chain(&FEW_POINTS)
        .copied()
        .chain(["--arch", "mixed", "--resume"])
        .collect();
    study(&set, &out, &defaults)
        .code(2)
        .stderr(contains("vehicle parameter source (--vehicle): "));
    let fresh = tmp.path().join("fresh");
    study(&set, &fresh, &defaults).success();
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&fresh.join("manifest.json"))).unwrap();
    assert_eq!(
        manifest["vehicle"],
        serde_json::json!({"source": "built_in_defaults"})
    );
}

#[test]
fn resume_on_rows_without_a_manifest_is_refused_and_on_a_new_folder_starts_afresh() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    one_mission(&set);
    let args: Vec<&str> = COARSE_GRID
        .iter()
        .chain(&FEW_POINTS)
        .copied()
        .chain(["--arch", "mixed", "--resume"])
        .collect();
    let out = tmp.path().join("out");
    study(&set, &out, &args)
        .success()
        .stderr(contains("1 missions to evaluate, 0 done before"));
    std::fs::remove_file(out.join("manifest.json")).unwrap();
    study(&set, &out, &args)
        .code(2)
        .stderr(contains(format!(
            "{} holds results (failures.csv, fronts/m_mixed.csv, missions.csv, rows/m.csv) but no \
         manifest.json",
            out.display()
        )))
        .stderr(contains("start a new --out, or remove them"));
}

#[test]
fn a_mission_listed_twice_and_a_link_out_of_the_folder_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    one_mission(&set);
    let index = set.join("index.csv");
    std::fs::write(&index, "mission_id\nm\nm\n").unwrap();
    let out = tmp.path().join("out");
    study(&index, &out, &COARSE_GRID)
        .code(2)
        .stderr(contains("mission id `m` is on line 2 and on line 3"));
    #[cfg(unix)]
    {
        std::fs::remove_file(&index).unwrap();
        let elsewhere = one_mission(&tmp.path().join("elsewhere"));
        std::os::unix::fs::symlink(&elsewhere, set.join("n.csv")).unwrap();
        study(&set, &out, &COARSE_GRID)
            .code(2)
            .stderr(contains(format!(
                "{} is a symbolic link to {}, outside {}",
                set.join("n.csv").display(),
                elsewhere.canonicalize().unwrap().display(),
                set.display()
            )));
        assert!(
            !out.exists(),
            "nothing is written when the inputs are refused"
        );
    }
}
