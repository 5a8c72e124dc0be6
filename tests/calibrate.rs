//! `h2hev calibrate` end to end: a tiny spec (2 parameters, 2 targets, coarse
//! grid, WLTC) whose optimum is known, because its targets are the KPIs of a
//! chosen parameter point; the run must find that point again, and an
//! interrupted run must resume to the same result.

mod common;
use common::h2hev;
use std::path::Path;

/// The point whose KPIs become the targets.
const OPTIMUM: [f64; 2] = [0.15, 7.5];

fn spec(max_evals: usize, start: Option<[f64; 2]>, targets: [(f64, f64); 2]) -> String {
    let start = |i: usize| start.map_or(String::new(), |s| format!("start = {}\n", s[i]));
    let grid = "soc_step = 0.01\ntorque_steps = 8\nspeed_steps = 5\nsplit_steps = 3\npoints = 5\n";
    format!(
        "[search]\nmax_evals = {max_evals}\nsd_tolerance = 1e-4\ninitial_step = 0.3\nrecheck = 1\n\
         [search.grid]\n{grid}[search.recheck_grid]\n{grid}\
         [[parameter]]\nkey = \"engine.rich_efficiency_penalty\"\nmin = 0.02\nmax = 0.3\n{}\
         [[parameter]]\nkey = \"engine.nox_exp_coeff\"\nmin = 5.0\nmax = 8.0\n{}\
         [[target]]\nkpi = \"wltc.mixed.dh2_add_pct\"\nvalue = {}\ntol = {}\n\
         [[target]]\nkpi = \"wltc.mixed.f_x_pct\"\nvalue = {}\ntol = {}\n\
         [[constraint]]\nquantity = \"peak_engine_efficiency\"\nmin = 0.30\nmax = 0.50\n",
        start(0),
        start(1),
        targets[0].0,
        targets[0].1,
        targets[1].0,
        targets[1].1
    )
}

fn run(dir: &Path, spec_text: &str, out: &str, extra: &[&str]) -> String {
    let spec_path = dir.join(format!("{out}.toml"));
    std::fs::write(&spec_path, spec_text).unwrap();
    h2hev()
        .arg("calibrate")
        .arg(&spec_path)
        .arg("--out")
        .arg(dir.join(out))
        .args(extra)
        .assert()
        .success();
    std::fs::read_to_string(dir.join(out).join("best.toml")).unwrap()
}

/// A column of residuals.csv for every target (the CSV's first line is the caption).
fn residual_column(dir: &Path, out: &str, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join(out).join("residuals.csv")).unwrap();
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let j = rdr
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == name)
        .unwrap();
    rdr.records()
        .map(|r| r.unwrap()[j].parse::<f64>().unwrap())
        .collect()
}

fn key(toml_text: &str, table: &str, key: &str) -> f64 {
    let v: toml::Value = toml::from_str(toml_text).unwrap();
    v[table][key].as_float().unwrap()
}

fn without_comments(s: &str) -> String {
    s.lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn calibrate_finds_a_known_optimum_and_resumes_to_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    // The KPIs at the optimum (the start point of a run of one simplex).
    run(
        dir.path(),
        &spec(3, Some(OPTIMUM), [(0.0, 1.0), (0.0, 1.0)]),
        "probe",
        &[],
    );
    let y = residual_column(dir.path(), "probe", "start");
    let targets = [(y[0], 0.1), (y[1], 0.02)];

    let best = run(dir.path(), &spec(80, None, targets), "full", &[]);
    let penalty = key(&best, "engine", "rich_efficiency_penalty");
    let coeff = key(&best, "engine", "nox_exp_coeff");
    // Within 2 % of each parameter's range of the optimum.
    assert!(
        (penalty - OPTIMUM[0]).abs() < 0.02 * 0.28,
        "penalty {penalty}"
    );
    assert!(
        (coeff - OPTIMUM[1]).abs() < 0.02 * 3.0,
        "nox_exp_coeff {coeff}"
    );
    let ours = residual_column(dir.path(), "full", "best");
    for (o, (t, tol)) in ours.iter().zip(targets) {
        assert!((o - t).abs() <= tol, "{o} vs target {t} ± {tol}");
    }

    // Interrupted after 25 evaluations, then resumed: the same best set.
    let s = spec(80, None, targets);
    run(dir.path(), &s, "split", &["--max-evals", "25"]);
    let resumed = run(dir.path(), &s, "split", &["--resume"]);
    assert_eq!(without_comments(&resumed), without_comments(&best));
    let log = std::fs::read_to_string(dir.path().join("split/evaluations.csv")).unwrap();
    let full = std::fs::read_to_string(dir.path().join("full/evaluations.csv")).unwrap();
    let search_rows = |t: &str| t.lines().filter(|l| l.contains(",search,")).count();
    assert_eq!(
        search_rows(&log),
        search_rows(&full),
        "the resumed run repeated or lost evaluations"
    );
}

#[test]
fn calibrate_refuses_a_used_folder_and_bad_specs() {
    let dir = tempfile::tempdir().unwrap();
    let s = spec(3, None, [(5.0, 1.0), (99.0, 1.0)]);
    run(dir.path(), &s, "once", &[]);
    let spec_path = dir.path().join("once.toml");
    h2hev()
        .args(["calibrate"])
        .arg(&spec_path)
        .arg("--out")
        .arg(dir.path().join("once"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--resume"));
    for (bad, want) in [
        (
            s.replace("engine.nox_exp_coeff", "engine.no_such"),
            "no_such",
        ),
        (
            s.replace("wltc.mixed.f_x_pct", "wltc.mixed.fx"),
            "wltc.mixed.fx",
        ),
        (s.replace("min = 5.0", "min = 9.0"), "engine.nox_exp_coeff"),
        (
            s.replace("peak_engine_efficiency", "peak_nonsense"),
            "peak_nonsense",
        ),
    ] {
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, bad).unwrap();
        h2hev()
            .arg("calibrate")
            .arg(&p)
            .arg("--out")
            .arg(dir.path().join("bad"))
            .assert()
            .code(2)
            .stderr(predicates::str::contains(want));
        let _ = std::fs::remove_dir_all(dir.path().join("bad"));
    }
}
