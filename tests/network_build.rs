//! `h2hev network build` with the real netconvert (feature `sumo`).
//!
//! Inputs: the OSM snippets of `tests/fixtures/osm` (500 and 568 nodes) and
//! the DEM files committed with the networks (Monaco's GeoTIFF, Andorra's
//! SRTM3 tile). A build takes 2-4 s.

#![cfg(feature = "sumo")]

mod common;

use common::{fresh_dir, h2hev_in_repo as h2hev, repo};
use h2hev::cycle::Cycle;
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

const MONACO_OSM: &str = "tests/fixtures/osm/monaco_casino.osm";
const ANDORRA_OSM: &str = "tests/fixtures/osm/andorra_la_vella.osm.gz";
const MONACO_TIF: &str = "sumo-networks/monaco/source/N43E007_srtm3v21_voidfilled.tif";
const ANDORRA_HGT: &str = "sumo-networks/andorra/source/N42E001.hgt.zip";

/// A fresh output folder under the test target folder.
fn out_dir(name: &str) -> PathBuf {
    fresh_dir("network_build", name)
}

/// `h2hev network build --osm OSM --dem DEMS... --out OUT ARGS`.
fn build(osm: &str, dems: &[&str], out: &Path, args: &[&str]) -> assert_cmd::assert::Assert {
    h2hev()
        .args(["network", "build", "--osm", osm, "--dem"])
        .args(dems)
        .arg("--out")
        .arg(out)
        .args(args)
        .assert()
}

fn sha256_hex(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The `| NAME | z | km | p50 | p95 | p99 | max |` row of grades.md for `when`.
fn grade_row(dir: &Path, when: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("grades.md")).unwrap();
    let row = text
        .lines()
        .find(|l| l.contains(&format!("| {when} |")))
        .unwrap_or_else(|| panic!("no {when} row in {text}"));
    row.split('|')
        .skip(3)
        .filter_map(|c| c.trim().parse().ok())
        .collect()
}

#[test]
fn an_srtm_tile_gives_a_repaired_network_that_generates_missions() {
    let dir = out_dir("alv");
    build(ANDORRA_OSM, &[ANDORRA_HGT], &dir, &[])
        .success()
        .stdout(contains("wrote").and(contains("alv.net.xml.gz")));
    let net = dir.join("alv.net.xml.gz");
    let before = grade_row(&dir, "before");
    let after = grade_row(&dir, "after");
    assert_eq!(before.len(), 5, "{before:?}");
    assert!(
        (before[0] - after[0]).abs() < 0.05,
        "lane km {before:?} {after:?}"
    );
    assert!(
        before[3] > 30.0,
        "the DEM grades need repair: p99 {}",
        before[3]
    );
    assert!(after[3] <= 15.0, "repaired p99 {} %", after[3]);
    let provenance = std::fs::read_to_string(dir.join("PROVENANCE.md")).unwrap();
    for (file, role) in [
        (ANDORRA_OSM, "OSM extract"),
        (ANDORRA_HGT, "SRTM3 tile N42E001"),
    ] {
        let sha = sha256_hex(&repo().join(file));
        assert!(
            provenance.contains(&sha) && provenance.contains(role),
            "{file}: {provenance}"
        );
    }
    assert!(provenance.contains(&format!("alv.net.xml.gz, sha256 {}", sha256_hex(&net))));
    let missions = out_dir("alv-missions");
    h2hev()
        .args(["cycles", "generate", "--network"])
        .arg(&net)
        .args(["--missions", "1", "--demand", "0.1", "--seed", "1", "--out"])
        .arg(&missions)
        .assert()
        .success();
    let cycle = Cycle::read_csv(&missions.join("alv-s1-m00000.csv")).unwrap();
    let alt = cycle.altitude_m.unwrap();
    let (lo, hi) = alt
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &z| (a.min(z), b.max(z)));
    // Andorra la Vella's roads lie at about 1 000-1 350 m (SRTM3).
    assert!(
        lo > 950.0 && hi < 1400.0 && hi - lo > 20.0,
        "altitude {lo} to {hi} m"
    );
}

#[test]
fn a_geotiff_build_is_byte_reproducible() {
    let first = out_dir("casino-1");
    let second = out_dir("casino-2");
    for dir in [&first, &second] {
        build(
            MONACO_OSM,
            &[MONACO_TIF],
            dir,
            &["--name", "casino", "--type-map", "urban"],
        )
        .success();
    }
    for file in ["casino.net.xml.gz", "grades.md", "PROVENANCE.md"] {
        let a = std::fs::read(first.join(file)).unwrap();
        assert!(
            a == std::fs::read(second.join(file)).unwrap(),
            "{file} differs"
        );
    }
    let after = grade_row(&first, "after");
    assert!(after[3] <= 15.0, "repaired p99 {} %", after[3]);
    let provenance = std::fs::read_to_string(first.join("PROVENANCE.md")).unwrap();
    assert!(provenance.contains("GeoTIFF (WGS 84)") && provenance.contains("type map: urban"));
}

#[test]
fn a_tile_that_does_not_cover_the_extract_is_named() {
    let dir = out_dir("wrong-tile");
    build(MONACO_OSM, &[ANDORRA_HGT], &dir, &[]).code(2).stderr(
        contains("do not cover the roads of OSM file tests/fixtures/osm/monaco_casino.osm")
            .and(contains("needs N43E007.hgt")),
    );
    assert!(!dir.exists(), "nothing is written");
}

#[test]
fn unsupported_dem_unreadable_osm_existing_outputs_and_bad_settings_are_refused() {
    let dir = out_dir("errors");
    build(MONACO_OSM, &["README.md"], &dir, &[])
        .code(2)
        .stderr(contains("DEM file README.md: unsupported format").and(contains("SRTM3 tiles")));
    build(MONACO_OSM, &["nosuch/N43E007.hgt"], &dir, &[])
        .code(2)
        .stderr(contains("DEM file nosuch/N43E007.hgt not found"));
    build("nosuch.osm", &[MONACO_TIF], &dir, &[])
        .code(2)
        .stderr(contains("OSM file nosuch.osm not found"));
    let input = out_dir("errors-input");
    std::fs::create_dir_all(&input).unwrap();
    let truncated = input.join("truncated.osm");
    let text = std::fs::read_to_string(repo().join(MONACO_OSM)).unwrap();
    std::fs::write(&truncated, &text[..text.find("<way").unwrap() + 30]).unwrap();
    build(truncated.to_str().unwrap(), &[MONACO_TIF], &dir, &[])
        .code(2)
        .stderr(
            contains("truncated.osm")
                .and(contains("not well-formed XML"))
                .and(contains("line 707, column 1")),
        );
    build(MONACO_OSM, &[MONACO_TIF], &dir, &["--max-grade-pct", "60"])
        .code(2)
        .stderr(contains("--max-grade-pct 60: must be in (0, 50] %"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("grades.md"), "older").unwrap();
    build(MONACO_OSM, &[MONACO_TIF], &dir, &[])
        .code(2)
        .stderr(contains("grades.md already exist").and(contains("--force")));
}
