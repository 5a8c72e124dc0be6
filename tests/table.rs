//! `h2hev table` on study and shard folders: missing, foreign and
//! unfinished shards are refused by name (or reported with
//! --allow-partial), and the rows a KPI cannot use are counted.

mod common;

use common::{h2hev, mission_set, read, study};
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::path::Path;

fn stdout(a: assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stdout.clone()).unwrap()
}

fn stderr(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stderr.clone()).unwrap()
}

fn table(dirs: &[&Path], extra: &[&str]) -> assert_cmd::assert::Assert {
    h2hev().arg("table").args(dirs).args(extra).assert()
}

/// The line of `text` that starts with `prefix`.
fn line<'a>(text: &'a str, prefix: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line `{prefix}…` in\n{text}"))
}

/// Shards `which` of `count` of a study of `set`, mixed only, in `root/s<i>`.
fn shards(set: &Path, root: &Path, count: usize, which: &[usize]) -> Vec<std::path::PathBuf> {
    which
        .iter()
        .map(|i| {
            let out = root.join(format!("s{i}"));
            let shard = format!("{i}/{count}");
            study(&[set], &out, &["--arch", "mixed", "--shard", &shard]).success();
            out
        })
        .collect()
}

#[test]
fn a_missing_shard_is_refused_by_name_and_allowed_with_allow_partial() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 5);
    let s = shards(&set, tmp.path(), 3, &[1, 2, 3]);
    let (s1, s2) = (s[0].as_path(), s[1].as_path());
    let refused = table(&[s1, s2], &[]).failure();
    let e = stderr(&refused);
    assert!(
        e.contains("the results are incomplete")
            && e.contains(&format!(
                "shard 3/3 of the study in {}, {} is missing (1 of its 5 missions)",
                s1.display(),
                s2.display()
            ))
            && e.contains("--allow-partial"),
        "{e}"
    );

    let partial = table(
        &[s1, s2],
        &["--allow-partial", "--format", "csv", "--table", "stats"],
    );
    let partial = partial.success().stderr(contains(
        "table: warning: the results are partial: shard 3/3 of the study in",
    ));
    let csv = stdout(partial);
    assert!(
        line(&csv, "all,mixed,ΔH2,4,4,").ends_with(",0,0,0,0"),
        "{csv}"
    );
    let md = stdout(table(&[s1, s2], &["--allow-partial"]).success());
    assert!(
        md.contains("- not in the table: shard 3/3 of the study in"),
        "{md}"
    );

    let whole = table(&[s1, s2, &s[2]], &["--format", "csv", "--table", "stats"]);
    assert!(line(&stdout(whole.success()), "all,mixed,ΔH2,5,5,").ends_with(",0,0,0,0"));

    // Shard 3/3 of another mission list does not complete this study.
    let other = tmp.path().join("other");
    mission_set(&other, 4);
    let foreign = shards(&other, &tmp.path().join("o"), 3, &[3]);
    let e = stderr(&table(&[s1, s2, &foreign[0]], &[]).failure());
    assert!(
        e.contains("shard 3/3 of the study in")
            && e.contains("shards 1/3, 2/3 of the study in")
            && e.contains("every shard of a study must be run on the same inputs"),
        "{e}"
    );
}

#[test]
fn shards_of_different_studies_are_not_merged() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 3);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    study(&[&set], &a, &["--arch", "mixed", "--shard", "1/2"]).success();
    study(&[&set], &b, &["--arch", "series", "--shard", "2/2"]).success();
    table(&[&a, &b], &[]).failure().stderr(contains(format!(
        "{} and {} were run with a different architecture list (--arch)",
        a.display(),
        b.display()
    )));
    let empty = tmp.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    table(&[&empty], &[]).failure().stderr(contains(format!(
        "{}: it holds neither manifest.json nor missions.csv",
        empty.display()
    )));
}

#[test]
fn an_unfinished_shard_is_named_with_what_it_lacks() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 4);
    let s = shards(&set, tmp.path(), 2, &[1, 2]);
    let (s1, s2) = (s[0].as_path(), s[1].as_path());
    // Shard 2/2 (m01, m03) as it is while running: no missions.csv yet, one
    // mission committed.
    let full = read(&s2.join("missions.csv"));
    for f in ["missions.csv", "failures.csv", "rows/m03.csv"] {
        std::fs::remove_file(s2.join(f)).unwrap();
    }
    let e = stderr(&table(&[s1, s2], &[]).failure());
    assert!(
        e.contains(&format!(
            "{} is unfinished: manifest.json is there but missions.csv is not",
            s2.display()
        )) && e.contains("1 of its 2 missions have results in rows/")
            && e.contains("--resume")
            && !e.contains("is it a study folder"),
        "{e}"
    );
    let partial = table(
        &[s1, s2],
        &["--allow-partial", "--format", "csv", "--table", "stats"],
    );
    let partial = partial.success().stderr(contains("is unfinished"));
    let csv = stdout(partial);
    // m03 (hilly) has not run: 3 of 4 rows, one not run.
    assert!(
        line(&csv, "all,mixed,ΔH2,3,4,").ends_with(",0,1,0,0"),
        "{csv}"
    );
    assert!(
        line(&csv, "hilly,mixed,ΔH2,1,2,").ends_with(",0,1,0,0"),
        "{csv}"
    );
    let md = stdout(table(&[s1, s2], &["--allow-partial"]).success());
    assert!(
        md.contains(&format!(
            "- mixed, ΔH2: n = 3 of 4; 1 mission not run yet (unfinished: {})",
            s2.display()
        )),
        "{md}"
    );

    // Resumed to the end, the shard is whole again; a row dropped from its
    // missions.csv makes it unfinished again.
    study(
        &[&set],
        s2,
        &["--arch", "mixed", "--shard", "2/2", "--resume"],
    )
    .success();
    assert_eq!(read(&s2.join("missions.csv")), full);
    table(&[s1, s2], &[]).success();
    let cut: String = full
        .lines()
        .filter(|l| !l.starts_with("m03,"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(s2.join("missions.csv"), cut).unwrap();
    table(&[s1, s2], &[]).failure().stderr(contains(
        "1 of the 2 missions of shard 2/2 have neither their rows in missions.csv nor an entry in failures.csv",
    ));
}

/// Drops the column `name` of a CSV text without quoted fields.
fn drop_column(text: &str, name: &str) -> String {
    let at = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap();
    text.lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(at);
            format!("{}\n", f.join(","))
        })
        .collect()
}

#[test]
fn rows_that_cannot_be_used_are_counted_per_kpi() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    mission_set(&set, 3);
    // m03 fails: a speed that is not a number.
    std::fs::write(
        set.join("m03.csv"),
        "# network: flat\ntime_s,speed_mps\n0,0\n1,x\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    study(&[&set], &out, &["--arch", "mixed"]).code(1);
    // f_x of m00 is not finite; no row holds the equal-NOx saving.
    let missions = out.join("missions.csv");
    let mut rows = h2hev::study::rows_from_csv("m", &read(&missions)).unwrap();
    rows[0].kpis.f_x = f64::NAN;
    let text = drop_column(&h2hev::study::rows_to_csv(&rows), "equal_nox_h2_saving");
    std::fs::write(&missions, text).unwrap();

    let stats = table(&[&out], &["--format", "csv", "--table", "stats"]).success();
    let notes = stderr(&stats);
    let csv = stdout(stats);
    // flat: m00 (f_x NaN), m02, m03 (failed); hilly: m01.
    assert!(
        line(&csv, "flat,mixed,f_x,1,3,").ends_with(",1,0,1,0"),
        "{csv}"
    );
    assert!(
        line(&csv, "flat,mixed,H2 saving at NOx₀,0,3,,").ends_with(",1,0,0,2"),
        "{csv}"
    );
    assert!(
        line(&csv, "all,mixed,ΔH2,3,4,").ends_with(",1,0,0,0"),
        "{csv}"
    );
    assert!(
        csv.starts_with("family,arch,kpi,n,n_expected,mean_pct,"),
        "{csv}"
    );
    let failures = out.join("failures.csv");
    assert!(
        notes.contains(&format!(
            "table: note: mixed, f_x: n = 2 of 4; 1 mission failed (see {}); 1 value not finite (m00)",
            failures.display()
        )),
        "{notes}"
    );

    let md = stdout(table(&[&out], &[]).success());
    for note in [
        format!(
            "- mixed, ΔH2: n = 3 of 4; 1 mission failed (see {})",
            failures.display()
        ),
        "3 values absent: no `equal_nox_h2_saving` value (m00, m01, m02)".to_string(),
    ] {
        assert!(md.contains(&note), "{note}\n{md}");
    }
    assert!(md.contains("|   n |  of |"), "{md}");

    let kpis = stdout(table(&[&out], &["--format", "csv", "--table", "missions"]).success());
    let m00: Vec<&str> = line(&kpis, "m00,").split(',').collect();
    assert_eq!((m00.len(), m00[4]), (6, ""), "{kpis}");

    let json = stdout(table(&[&out], &["--format", "json"]).success());
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(
        json.trim_start().starts_with("{\n  \"schema_version\": 1,"),
        "{json}"
    );
    let fx = v["coverage"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["kpi"] == "f_x")
        .unwrap();
    assert_eq!(
        fx["counts"],
        serde_json::json!({"used": 2, "non_finite": 1, "absent": 0, "failed": 1, "not_run": 0})
    );
    assert_eq!(v["missions"][0]["f_x"], serde_json::Value::Null);

    // The merged rows keep the absent values as empty cells.
    let merged = tmp.path().join("merged.csv");
    table(&[&out], &["--merged", merged.to_str().unwrap()])
        .success()
        .stderr(contains("warning").not());
    let back = h2hev::study::table_rows_from_csv("merged", &read(&merged)).unwrap();
    assert_eq!(back.len(), 3);
    assert!(back
        .iter()
        .all(|r| r.absent.columns() == [h2hev::study::KpiColumn::EqualNoxSaving]));
}
