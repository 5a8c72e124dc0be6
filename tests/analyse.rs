//! `h2hev analyse` end to end: two small studies ("cities") run with a
//! coarse grid, then the analysis, its numbers checked against the rows,
//! its bytes against a run on one thread, and its errors.

mod common;

use common::{h2hev, print_figure, COARSE_GRID, FEW_POINTS};
use h2hev::cycle::Cycle;
use predicates::str::contains;
use std::path::{Path, PathBuf};

/// A mission of `stops` trapezoids of peak speed `peak` (m/s), holding it
/// `hold` s, on a road rising by `slope` while moving; standstills of
/// `idle` s between them.
fn write_cycle(dir: &Path, name: &str, network: &str, shape: (usize, f64, usize, usize, f64)) {
    let (stops, peak, hold, idle, slope) = shape;
    let (mut t, mut v, mut z) = (0.0, 0.0f64, 50.0);
    let (mut ts, mut vs, mut zs) = (vec![0.0], vec![0.0], vec![z]);
    let mut push = |t: f64, v: f64, z: f64| {
        ts.push(t);
        vs.push(v);
        zs.push(z);
    };
    for k in 0..stops {
        let top = peak * (1.0 + 0.15 * (k % 3) as f64);
        while v < top {
            v = (v + 1.1).min(top);
            t += 1.0;
            z += slope * v;
            push(t, v, z);
        }
        for _ in 0..hold {
            t += 1.0;
            z += slope * v;
            push(t, v, z);
        }
        while v > 0.0 {
            v = (v - 1.4).max(0.0);
            t += 1.0;
            push(t, v, z);
        }
        for _ in 0..idle {
            t += 1.0;
            push(t, 0.0, z);
        }
    }
    Cycle::new(name, ts, vs, Some(zs), None)
        .unwrap()
        .with_metadata("network", network)
        .with_metadata("seed", "3")
        .write_csv(&dir.join(format!("{name}.csv")))
        .unwrap();
}

/// `n` missions of one network, their shapes varied by a simple recurrence.
fn city(dir: &Path, network: &str, n: usize, hilly: bool) {
    std::fs::create_dir_all(dir).unwrap();
    for i in 0..n {
        let shape = (
            1 + (i * 5) % 4,
            6.0 + ((i * 7) % 11) as f64,
            5 + (i * 13) % 30,
            2 + (i * 3) % 9,
            if hilly {
                0.01 + 0.01 * (i % 4) as f64
            } else {
                0.0
            },
        );
        write_cycle(dir, &format!("{network}-m{i:02}"), network, shape);
    }
}

fn run_study(cycles: &Path, out: &Path) {
    h2hev()
        .arg("study")
        .arg(cycles)
        .arg("--out")
        .arg(out)
        .args(["--arch", "mixed"])
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .assert()
        .success();
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The column `name` of a CSV text, as strings, per record.
fn column(text: &str, name: &str) -> Vec<String> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let i = r.headers().unwrap().iter().position(|h| h == name).unwrap();
    r.records().map(|x| x.unwrap()[i].to_string()).collect()
}

struct Fixture {
    _tmp: tempfile::TempDir,
    root: PathBuf,
}

/// Two studies: `flat` (12 missions, no climb) and `hill` (11 missions).
fn fixture() -> Fixture {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().to_path_buf();
    city(&root.join("cyc-flat"), "flat", 12, false);
    city(&root.join("cyc-hill"), "hill", 11, true);
    run_study(&root.join("cyc-flat"), &root.join("flat"));
    run_study(&root.join("cyc-hill"), &root.join("hill"));
    Fixture { _tmp: tmp, root }
}

fn analyse(f: &Fixture, out: &str, extra: &[&str]) -> assert_cmd::assert::Assert {
    h2hev()
        .current_dir(&f.root)
        .arg("analyse")
        .args(["flat", "--label", "Hilltown=hill", "--resamples", "400"])
        .args(["--out", out])
        .args(extra)
        .assert()
}

#[test]
fn analyse_two_cities_numbers_files_determinism_and_errors() {
    let f = fixture();
    let out = f.root.join("an");
    analyse(&f, "an", &[])
        .success()
        .stdout(contains("| flat"))
        .stdout(contains("Hilltown"))
        .stdout(contains("pooled, mixed, ΔH2: R² = "));

    // The statistics against the rows of missions.csv, computed here.
    let stats = read(&out.join("kpi_stats.csv"));
    let rows = read(&f.root.join("flat").join("missions.csv"));
    let dh2: Vec<f64> = column(&rows, "dh2")
        .iter()
        .map(|v| v.parse().unwrap())
        .collect();
    let n = dh2.len() as f64;
    let mean = dh2.iter().sum::<f64>() / n;
    let sd = (dh2.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let scope = column(&stats, "scope");
    let kpi = column(&stats, "kpi");
    let at = (0..scope.len())
        .find(|&i| scope[i] == "flat" && kpi[i] == "dh2")
        .expect("a flat/dh2 row");
    let num = |c: &str| column(&stats, c)[at].parse::<f64>().unwrap();
    assert_eq!(column(&stats, "n")[at], "12");
    assert!(
        (num("mean") - mean).abs() < 1e-12,
        "{} vs {mean}",
        num("mean")
    );
    assert!((num("std") - sd).abs() < 1e-12);
    assert!(num("mean_ci_lo") < mean && mean < num("mean_ci_hi"));
    // The bootstrap interval is about ±1.96·s/√n wide (within 40 % at n = 12).
    let half = 0.5 * (num("mean_ci_hi") - num("mean_ci_lo"));
    let normal = 1.96 * sd / n.sqrt();
    assert!((half / normal - 1.0).abs() < 0.4, "{half} vs {normal}");
    let needed = (1.959963984540054 * sd / 0.01).powi(2).ceil();
    assert_eq!(num("needed_missions"), needed.max(1.0));
    assert!(scope.iter().any(|s| s == "Hilltown") && scope.iter().any(|s| s == "pooled"));

    // Regressions: the flat city has no climb (left out), the pooled one has.
    let reg = read(&out.join("regression.csv"));
    let (rs, rf, note) = (
        column(&reg, "scope"),
        column(&reg, "feature"),
        column(&reg, "note"),
    );
    assert!((0..rs.len())
        .any(|i| rs[i] == "flat" && rf[i] == "climb_m_per_km" && note[i].contains("constant")));
    assert!(
        (0..rs.len()).any(|i| rs[i] == "pooled" && rf[i] == "climb_m_per_km" && note[i].is_empty())
    );

    // Files: JSON with its schema, features of every row, SVG and PNG figures.
    let json: serde_json::Value = serde_json::from_str(&read(&out.join("analysis.json"))).unwrap();
    assert_eq!(json["schema_version"], 1);
    assert_eq!(json["studies"][1]["label"], "Hilltown");
    let features = read(&out.join("features.csv"));
    assert_eq!(features.lines().count(), 1 + 12 + 11);
    let md = read(&out.join("analysis.md"));
    assert!(md.contains("## Which features matter") && md.contains("figures/fronts_mixed.png"));
    for fig in json["figures"].as_array().unwrap() {
        let p = out.join(fig.as_str().unwrap());
        let bytes = std::fs::read(&p).unwrap();
        if p.extension().unwrap() == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display());
        } else {
            assert!(bytes.starts_with(b"<svg"), "{}", p.display());
        }
    }
    let boxes = print_figure(&out.join("figures/kpi_dh2"), 1050);
    assert_eq!(
        boxes.matches(">\nn = 12\n</text>").count(),
        1,
        "the count above the box"
    );
    let cloud = print_figure(&out.join("figures/fronts_mixed"), 1050);
    assert!(cloud.contains("median front"));

    // Same bytes on one thread.
    let one = f.root.join("an1");
    h2hev()
        .current_dir(&f.root)
        .env("RAYON_NUM_THREADS", "1")
        .arg("analyse")
        .args(["flat", "--label", "Hilltown=hill", "--resamples", "400"])
        .args(["--out", "an1"])
        .assert()
        .success();
    for name in [
        "analysis.json",
        "kpi_stats.csv",
        "regression.csv",
        "analysis.md",
    ] {
        assert_eq!(read(&out.join(name)), read(&one.join(name)), "{name}");
    }
    for name in ["fronts_mixed.png", "kpi_f_x.png", "kpi_f_x.svg"] {
        let (a, b) = (
            out.join("figures").join(name),
            one.join("figures").join(name),
        );
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{name}"
        );
    }

    // Another seed moves the intervals, not the means.
    analyse(&f, "an2", &["--seed", "9"]).success();
    let other = read(&f.root.join("an2").join("kpi_stats.csv"));
    assert_ne!(column(&other, "mean_ci_lo"), column(&stats, "mean_ci_lo"));
    assert_eq!(column(&other, "mean"), column(&stats, "mean"));

    // Errors name the problem and the fix.
    std::fs::rename(f.root.join("cyc-hill"), f.root.join("moved")).unwrap();
    analyse(&f, "an3", &[])
        .failure()
        .stderr(contains("hill-m00"))
        .stderr(contains("--cycles DIR"));
    analyse(&f, "an3", &["--cycles", "moved"]).success();
    std::fs::remove_dir_all(f.root.join("hill").join("fronts")).unwrap();
    analyse(&f, "an4", &["--cycles", "moved"])
        .failure()
        .stderr(contains("fronts: not found"))
        .stderr(contains("--no-fronts"));
    analyse(&f, "an4", &["--cycles", "moved", "--no-fronts"]).success();
    assert!(!f.root.join("an4/figures/fronts_mixed.png").exists());
    analyse(&f, "an5", &["--label", "x"])
        .code(64)
        .stderr(contains("expected NAME=DIR"));
    analyse(
        &f,
        "an5",
        &["--label", "again=flat", "--label", "more=flat"],
    )
    .code(2)
    .stderr(contains("labelled twice"));
    analyse(&f, "an5", &["--half-width", "0"])
        .code(2)
        .stderr(contains("--half-width 0"));
    h2hev()
        .current_dir(&f.root)
        .args(["analyse", "flat", "cyc-flat", "--out", "an6"])
        .assert()
        .failure()
        .stderr(contains("cyc-flat: no manifest.json"));
    std::fs::remove_file(f.root.join("flat").join("missions.csv")).unwrap();
    analyse(&f, "an7", &["--cycles", "moved", "--no-fronts"])
        .code(2)
        .stderr(contains("flat is unfinished"))
        .stderr(contains("--resume"));
}
