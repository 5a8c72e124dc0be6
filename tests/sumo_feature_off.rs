//! Without the `sumo` feature, `h2hev cycles generate` and `h2hev network build`
//! exist and say how to get a binary that can run them.

#![cfg(not(feature = "sumo"))]

use assert_cmd::Command;
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;

#[test]
fn generate_without_the_feature_explains_the_rebuild() {
    Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args([
            "cycles",
            "generate",
            "--network",
            "monaco",
            "--missions",
            "2",
        ])
        .args(["--seed", "1", "--out", "unused"])
        .assert()
        .failure()
        .stderr(contains("built without the `sumo` feature").and(contains("--features sumo")));
}

#[test]
fn network_build_without_the_feature_explains_the_rebuild() {
    Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args([
            "network",
            "build",
            "--osm",
            "town.osm",
            "--dem",
            "N43E007.hgt",
        ])
        .args(["--out", "unused"])
        .assert()
        .failure()
        .stderr(contains("built without the `sumo` feature").and(contains("--features sumo")));
}
