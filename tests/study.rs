//! `h2hev study` and `h2hev table`: resumable, shardable, thread-count
//! independent bulk runs, failures reported, tables from known rows.

mod common;

use common::{
    h2hev, mission_set, print_figure, read, study, svg_text_count, COARSE_GRID, FEW_POINTS,
};
use predicates::str::contains;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[test]
fn interrupted_study_resumed_equals_an_uninterrupted_run_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 12);
    // A finer grid than COARSE_GRID so that the run lasts long enough to be interrupted.
    let grid = [
        "--soc-step",
        "0.002",
        "--torque-steps",
        "16",
        "--speed-steps",
        "8",
        "--split-steps",
        "5",
        "--points",
        "8",
        "--threads",
        "1",
    ];
    let full = tmp.path().join("full");
    h2hev()
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&full)
        .args(grid)
        .assert()
        .success();

    let part = tmp.path().join("part");
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("h2hev"))
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&part)
        .args(grid)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let rows = part.join("rows");
    let t0 = Instant::now();
    let count = |d: &Path| -> usize {
        std::fs::read_dir(d)
            .map(|it| {
                it.flatten()
                    .filter(|e| e.path().extension().is_some_and(|x| x == "csv"))
                    .count()
            })
            .unwrap_or(0)
    };
    while count(&rows) == 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no row file appeared"
        );
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().ok();
    child.wait().unwrap();
    let done = count(&rows);
    assert!(
        (1..12).contains(&done),
        "{done} missions done: the run was not interrupted"
    );
    assert!(
        !part.join("missions.csv").exists() || done == 12,
        "missions.csv is written only at the end"
    );
    // Without --resume the folder is refused.
    h2hev()
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&part)
        .args(grid)
        .assert()
        .failure()
        .stderr(contains("--resume"));
    let resumed = h2hev()
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&part)
        .args(grid)
        .arg("--resume")
        .assert()
        .success();
    let log = String::from_utf8_lossy(&resumed.get_output().stderr).into_owned();
    assert!(log.contains(&format!("{done} done before")), "{log}");
    assert_eq!(
        read(&part.join("missions.csv")),
        read(&full.join("missions.csv"))
    );
    let text = read(&full.join("missions.csv"));
    assert_eq!(text.lines().count(), 1 + 12 * 3);
    for i in 0..12 {
        for arch in ["parallel", "series", "mixed"] {
            let key = format!("m{i:02},{arch},");
            assert_eq!(
                text.lines().filter(|l| l.starts_with(&key)).count(),
                1,
                "{key}"
            );
            assert_eq!(
                read(&part.join(format!("fronts/m{i:02}_{arch}.csv"))),
                read(&full.join(format!("fronts/m{i:02}_{arch}.csv")))
            );
        }
    }
    // Resuming a finished study with other settings is refused.
    h2hev()
        .arg("study")
        .arg(&set)
        .arg("--out")
        .arg(&part)
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .arg("--resume")
        .assert()
        .failure()
        .stderr(contains("different grid or DP settings"));
}

#[test]
fn corrupt_cycle_goes_to_failures_and_the_others_complete() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 3);
    std::fs::write(
        set.join("broken.csv"),
        "time_s,speed_mps\n0,0\n1,fast\n2,0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    study(&[&set], &out, &[]).code(1).stderr(contains("broken"));
    let failures = read(&out.join("failures.csv"));
    let lines: Vec<&str> = failures.lines().collect();
    assert_eq!(lines[0], "mission_id,input,reason");
    assert_eq!(lines.len(), 2, "{failures}");
    assert!(
        lines[1].starts_with("broken,") && lines[1].contains("line 3"),
        "{failures}"
    );
    let rows = h2hev::study::read_rows(&out.join("missions.csv")).unwrap();
    assert_eq!(rows.len(), 9);
    assert!(rows.iter().all(|r| r.key.mission_id != "broken"));
    // Network and seed come from the metadata; KPIs are fractions.
    let r = &rows[0];
    assert_eq!((r.key.family.as_str(), r.key.seed.as_str()), ("flat", "7"));
    assert!(
        rows.iter()
            .all(|r| r.kpis.f_x.is_finite() && r.kpis.f_x < 1.0 && r.kpis.dh2.abs() < 1.0),
        "KPIs are fractions"
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&out.join("manifest.json"))).unwrap();
    assert_eq!(manifest["inputs"].as_array().unwrap().len(), 4);
    assert_eq!(manifest["seeds"], serde_json::json!(["7"]));
    assert_eq!(
        manifest["settings"]["dp"]["soc_step"],
        serde_json::json!(0.005)
    );
    let h = manifest["inputs"][1]["fnv1a64"].as_str().unwrap();
    let bytes = std::fs::read(set.join("m00.csv")).unwrap();
    assert_eq!(h, h2hev::study::fnv1a64_hex(&bytes));
    assert_eq!(manifest["inputs"][1]["mission_id"], "m00");
}

#[test]
fn shards_merged_by_table_equal_the_unsharded_study() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 5);
    let (all, s1, s2) = (
        tmp.path().join("all"),
        tmp.path().join("s1"),
        tmp.path().join("s2"),
    );
    study(&[&set], &all, &["--arch", "mixed,series"]).success();
    study(&[&set], &s1, &["--arch", "mixed,series", "--shard", "1/2"]).success();
    study(&[&set], &s2, &["--arch", "mixed,series", "--shard", "2/2"]).success();
    let n1 = read(&s1.join("missions.csv")).lines().count() - 1;
    let n2 = read(&s2.join("missions.csv")).lines().count() - 1;
    assert_eq!((n1, n2), (3 * 2, 2 * 2));
    let table = |dirs: &[&Path], merged: Option<&Path>| {
        let mut c = h2hev();
        c.arg("table").args(dirs).args(["--format", "csv"]);
        if let Some(m) = merged {
            c.arg("--merged").arg(m);
        }
        String::from_utf8(c.assert().success().get_output().stdout.clone()).unwrap()
    };
    let merged_file = tmp.path().join("merged.csv");
    let sharded = table(&[&s2, &s1], Some(&merged_file));
    assert_eq!(sharded, table(&[&all], None));
    assert_eq!(read(&merged_file), read(&all.join("missions.csv")));
    assert!(sharded.starts_with("mission_id,arch,dh2_add_pct,dh2_pct,f_x_pct,s_tri_reachable\n"));
    // A shard given twice is fine; a conflicting row is an error.
    assert_eq!(table(&[&s1, &s2, &s1], None), sharded);
    let bad = tmp.path().join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    let text = read(&s1.join("missions.csv"));
    let mut rows = h2hev::study::rows_from_csv("s1", &text).unwrap();
    rows[0].kpis.dh2 += 0.01;
    std::fs::write(bad.join("missions.csv"), h2hev::study::rows_to_csv(&rows)).unwrap();
    h2hev()
        .arg("table")
        .arg(&s1)
        .arg(&s2)
        .arg(&bad)
        .assert()
        .failure()
        .stderr(contains("different results"));
}

#[test]
fn one_and_two_threads_give_identical_missions_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 6);
    let (a, b) = (tmp.path().join("t1"), tmp.path().join("t2"));
    study(&[&set], &a, &["--threads", "1"]).success();
    study(&[&set], &b, &["--threads", "2"]).success();
    assert_eq!(read(&a.join("missions.csv")), read(&b.join("missions.csv")));
}

#[test]
fn inputs_from_an_index_and_shard_validation() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 3);
    std::fs::write(
        set.join("index.csv"),
        "mission_id,network\nm02,hilly\nm00,flat\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    study(&[&set.join("index.csv")], &out, &["--arch", "mixed"]).success();
    let ids: Vec<String> = h2hev::study::read_rows(&out.join("missions.csv"))
        .unwrap()
        .into_iter()
        .map(|r| r.key.mission_id)
        .collect();
    assert_eq!(ids, ["m00", "m02"]);
    study(&[&set], &tmp.path().join("x"), &["--shard", "3/2"])
        .failure()
        .stderr(contains("1 ≤ i ≤ n"));
    let inputs = h2hev::study::collect_inputs(&[set.clone(), set.join("m01.csv")]).unwrap();
    let ids: Vec<&str> = inputs.missions.iter().map(|m| m.id.as_str()).collect();
    assert_eq!(
        ids,
        ["m00", "m01", "m02"],
        "the index is not a mission and m01 counts once"
    );
}

/// Known rows written by hand; the expected numbers are computed here.
#[test]
fn table_on_known_rows_gives_independently_computed_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let header = h2hev::study::row_header();
    // (mission, family, dh2_add, dh2, f_x, reachable)
    let data = [
        ("u1", "urban", 0.022, 0.617, 0.99, true),
        ("u2", "urban", 0.058, 0.161, 0.966, true),
        ("u3", "urban", 0.059, 0.389, 0.986, true),
        ("h1", "highway", 0.185, -0.17, 0.716, false),
    ];
    let mut text = format!("{header}\n");
    for (id, fam, a, d, f, r) in data {
        text.push_str(&format!(
            "{id},mixed,{fam},,0,100.0,1000.0,36.0,1.0,0.0,0.0,0.1,0.1,20.0,0.1,10.0,0.1,0.01,12.0,11.0,0.01,{a},{d},{f},{r},9.0,0.2,20\n"
        ));
    }
    let dir = tmp.path().join("known");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("missions.csv"), &text).unwrap();

    let out = h2hev()
        .arg("table")
        .arg(&dir)
        .args(["--format", "csv", "--table", "missions"])
        .assert()
        .success();
    let csv = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert_eq!(
        csv,
        "mission_id,arch,dh2_add_pct,dh2_pct,f_x_pct,s_tri_reachable\n\
         h1,mixed,18.5,-17.0,71.6,false\n\
         u1,mixed,2.2,61.7,99.0,true\n\
         u2,mixed,5.8,16.1,96.6,true\n\
         u3,mixed,5.9,38.9,98.6,true\n"
    );
    let md = h2hev().arg("table").arg(&dir).assert().success();
    let md = String::from_utf8(md.get_output().stdout.clone()).unwrap();
    assert!(md.contains("18.5■") && md.contains("-17.0■"), "{md}");

    // Statistics of ΔH2 over the urban family, computed independently.
    let v = [0.161, 0.389, 0.617];
    let mean = v.iter().sum::<f64>() / 3.0;
    let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let q = |p: f64| {
        let h = 2.0 * p;
        let i = (h.floor() as usize).min(1);
        v[i] + (h - i as f64) * (v[i + 1] - v[i])
    };
    let f1 = |x: f64| format!("{:.1}", x * 100.0);
    let expected = format!(
        "urban,mixed,ΔH2,3,3,{},{},{},{},{},{},{},100.0,0,0,0,0",
        f1(mean),
        f1(std),
        f1(q(0.05)),
        f1(q(0.25)),
        f1(q(0.5)),
        f1(q(0.75)),
        f1(q(0.95))
    );
    assert_eq!(
        expected,
        "urban,mixed,ΔH2,3,3,38.9,22.8,18.4,27.5,38.9,50.3,59.4,100.0,0,0,0,0"
    );
    let st = h2hev()
        .arg("table")
        .arg(&dir)
        .args(["--format", "csv", "--table", "stats"])
        .assert()
        .success();
    let st = String::from_utf8(st.get_output().stdout.clone()).unwrap();
    assert!(st.lines().any(|l| l == expected), "{st}");
    // Over all four missions, S▲ is reachable in 3 of 4.
    assert!(
        st.lines()
            .any(|l| l.starts_with("all,mixed,f_x,4,4,") && l.ends_with(",75.0,0,0,0,0")),
        "{st}"
    );
    let tex = h2hev()
        .arg("table")
        .arg(&dir)
        .args(["--format", "tex", "--table", "missions"])
        .assert()
        .success();
    let tex = String::from_utf8(tex.get_output().stdout.clone()).unwrap();
    assert!(tex.contains("h1 & mixed & 18.5$^\\blacksquare$"), "{tex}");
}

#[test]
fn plots_of_a_study_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 3);
    let out = tmp.path().join("out");
    study(&[&set], &out, &[]).success();
    let plots: PathBuf = tmp.path().join("plots");
    h2hev()
        .arg("plot")
        .arg("study")
        .arg(&out)
        .arg("--out")
        .arg(&plots)
        .arg("--fronts")
        .assert()
        .success()
        .stderr(contains("figure files (SVG and PNG)"));
    let hist = print_figure(&plots.join("hist_dh2"), 1050);
    assert!(svg_text_count(&hist, "median") == 1 && svg_text_count(&hist, "mean") == 1);
    let scatter = print_figure(&plots.join("dh2_vs_mean_speed"), 1050);
    assert!(
        scatter.contains("mixed: r = "),
        "trend line with Pearson's r"
    );
    let front = print_figure(&plots.join("fronts/m01_tradeoff"), 1050);
    for label in ["S★: least H2", "S■: least NOx", "base vehicle (1, 1)"] {
        assert_eq!(svg_text_count(&front, label), 1, "{label}");
    }
    assert!(
        svg_text_count(&front, "1") <= 1,
        "the tick 1 is labelled once"
    );
    // S▲ is marked (and in the legend) on the fronts where it is reachable.
    let rows = read(&out.join("missions.csv"));
    let mut csv = csv::Reader::from_reader(rows.as_bytes());
    let head = csv.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (id, tri) = (col("mission_id"), col("s_tri_reachable"));
    let mut reachable = 0;
    for r in csv.records().map(Result::unwrap) {
        let svg = read(&plots.join(format!("fronts/{}_tradeoff.svg", &r[id])));
        let marked = svg_text_count(&svg, "S▲: NOx = 0.1·NOx₀");
        reachable += usize::from(&r[tri] == "true");
        assert_eq!(marked, usize::from(&r[tri] == "true"), "{}", &r[id]);
    }
    assert!(reachable > 0, "the fixture has a front that reaches S▲");
    let one = plots.join("m02.svg");
    h2hev()
        .args(["plot", "front"])
        .arg(&out)
        .args(["--mission", "m02", "--out"])
        .arg(&one)
        .assert()
        .success();
    print_figure(&one, 1050);
    assert!(
        !out.join("plots").exists(),
        "plot front writes only to --out, never into the study folder"
    );
    h2hev()
        .args(["plot", "front"])
        .arg(&out)
        .args(["--mission", "m02"])
        .assert()
        .failure()
        .stderr(contains("--out"));
    let eng = plots.join("engine.svg");
    h2hev()
        .args(["plot", "engine"])
        .arg(set.join("m01.csv"))
        .arg("--out")
        .arg(&eng)
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .assert()
        .success();
    let map = print_figure(&eng, 1050);
    assert!(map.contains("full load") && map.contains("ṁ_NOx = 2 mg/s"));
    // The heat map and its colour bar are two bitmaps, not thousands of cells.
    assert_eq!(map.matches("<image").count(), 2);
    assert!(map.contains("href=\"data:image/png;base64,"));
    assert!(
        map.matches("<rect").count() < 10,
        "{} rectangles",
        map.matches("<rect").count()
    );
    // The 2 mg/s contour (PINK_A400) is drawn.
    assert!(map.contains("stroke=\"#F50057\""), "no 2 mg/s contour");
}
