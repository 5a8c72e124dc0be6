//! `h2hev paper` on a coarse grid: the report has Table 5's four cycles for
//! every hybrid, the equal-NOx comparisons, the CSV files and the plots.

mod common;

use common::{h2hev, print_figure, COARSE_GRID, FEW_POINTS};
use predicates::str::contains;

#[test]
fn paper_writes_the_report_with_table5_rows_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    h2hev()
        .arg("paper")
        .arg("--out")
        .arg(&out)
        .args(["--before", "results/paper-landed"])
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .assert()
        .success();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    for cycle in [
        "urban cycle",
        "real driving cycle",
        "mountain cycle",
        "highway cycle",
    ] {
        for arch in ["mixed", "series", "parallel"] {
            let row = format!("| {cycle}");
            assert!(
                readme
                    .lines()
                    .any(|l| l.starts_with(&row) && l.contains(&format!("| {arch} "))),
                "no Table 5 row for {cycle}, {arch} in README.md"
            );
        }
    }
    // The paper's mixed values stand next to ours (urban: 2.2 / 61.2 / 99.0).
    let urban_mixed = readme
        .lines()
        .find(|l| l.starts_with("| urban cycle") && l.contains("| mixed "))
        .unwrap();
    for v in ["2.2", "61.2", "99.0"] {
        assert!(urban_mixed.contains(v), "{urban_mixed}");
    }
    for c in ["mixed vs base", "series vs parallel", "mixed vs parallel"] {
        assert!(readme.contains(c), "no `{c}` comparison in README.md");
    }
    assert!(readme.contains("-16.8"), "the paper's −16.8 % is missing");
    for key in ["wltc", "urban", "real_driving", "mountain", "highway"] {
        let text = print_figure(&out.join("plots").join(format!("{key}_tradeoff")), 1050);
        assert!(text.contains("S★: least H2"), "{key}: S★ in the legend");
        assert!(readme.contains(&format!("plots/{key}_tradeoff.svg")));
        for arch in ["mixed", "series", "parallel"] {
            assert!(out
                .join("fronts")
                .join(format!("{key}_{arch}.csv"))
                .is_file());
        }
    }
    let t5 = std::fs::read_to_string(out.join("table5.csv")).unwrap();
    assert!(t5.starts_with("cycle,arch,dh2_add_pct,dh2_pct,f_x_pct,paper_dh2_add_pct"));
    assert_eq!(t5.lines().count(), 1 + 4 * 3, "{t5}");
    let eq = std::fs::read_to_string(out.join("equal_nox_wltc.csv")).unwrap();
    assert_eq!(eq.lines().count(), 1 + 3, "{eq}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["settings"]["sweep"]["min_points"], 5);
    assert_eq!(manifest["cycles"].as_array().unwrap().len(), 5);
    assert_eq!(manifest["convention"], "paper");
    // Both conventions side by side, the set distributions, before → after.
    let conv = std::fs::read_to_string(out.join("conventions.csv")).unwrap();
    assert_eq!(conv.lines().count(), 1 + 4 + 3, "{conv}");
    let dist = std::fs::read_to_string(out.join("distributions.csv")).unwrap();
    assert!(dist.contains("urban missions (Monaco),mixed,29,"), "{dist}");
    assert!(
        readme.contains("9.9 → "),
        "the landed urban ΔH2_add 9.9 % is missing from README.md"
    );
    let ba = csv_rows(&out.join("before_after.csv"));
    let urban = ba
        .iter()
        .find(|r| r["cycle_arch"] == "urban cycle, mixed")
        .unwrap();
    assert_eq!(urban["dh2_add_pct_before"], "9.9", "{urban:?}");
    assert_eq!(urban["paper_dh2_pct"], "61.2", "{urban:?}");
    let series = ba
        .iter()
        .find(|r| r["cycle_arch"] == "urban cycle, series")
        .unwrap();
    assert_eq!(series["paper_dh2_pct"], "", "no paper value: an empty cell");
    let t5 = csv_rows(&out.join("table5.csv"));
    let t5_series = t5.iter().find(|r| r["arch"] == "series").unwrap();
    assert_eq!(t5_series["paper_f_x_pct"], "", "{t5_series:?}");
    for name in [
        "table5.csv",
        "equal_nox_wltc.csv",
        "cycles.csv",
        "conventions.csv",
        "distributions.csv",
        "before_after.csv",
    ] {
        numbers_or_empty(&out.join(name));
    }
    assert!(
        readme.contains("values lie within ±30 %"),
        "no acceptance check"
    );
}

/// The rows of a CSV file as column -> cell.
fn csv_rows(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut rdr = csv::Reader::from_path(path).unwrap();
    let head = rdr.headers().unwrap().clone();
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            head.iter()
                .map(String::from)
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// Every cell of a report CSV outside its text columns is a number or empty,
/// so that CSV readers (pandas) see numbers and missing values.
fn numbers_or_empty(path: &std::path::Path) {
    const TEXT: [&str; 8] = [
        "cycle",
        "arch",
        "comparison",
        "note",
        "set",
        "file",
        "cycle_arch",
        "s_tri_reachable",
    ];
    let rows = csv_rows(path);
    assert!(!rows.is_empty(), "{}", path.display());
    for row in &rows {
        for (col, cell) in row.iter().filter(|(c, _)| !TEXT.contains(&c.as_str())) {
            assert!(
                cell.is_empty() || cell.parse::<f64>().is_ok_and(f64::is_finite),
                "{}: column {col} holds `{cell}`, neither a number nor empty",
                path.display()
            );
        }
    }
}

#[test]
fn paper_names_a_missing_mission_set() {
    h2hev()
        .args(["paper", "--urban-set", "no/such/set", "--out"])
        .arg(tempfile::tempdir().unwrap().path())
        .assert()
        .code(2)
        .stderr(contains("no/such/set"));
}

#[test]
fn select_urban_prints_the_committed_mission_for_the_fixture_index() {
    h2hev()
        .args([
            "paper",
            "--select-urban",
            "tests/fixtures/monaco_s1_m50_index.csv",
        ])
        .assert()
        .success()
        .stdout("monaco-s1-m00042\n");
}

#[test]
fn select_urban_names_a_missing_index() {
    h2hev()
        .args(["paper", "--select-urban", "no/such/index.csv"])
        .assert()
        .failure()
        .stderr(contains("no/such/index.csv"));
}
