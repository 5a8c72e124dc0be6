//! What the integration tests share: the binary and a coarse grid.

use assert_cmd::Command;

/// The `h2hev` binary of this build.
pub fn h2hev() -> Command {
    Command::cargo_bin("h2hev").expect("the binary is built")
}

/// A coarse DP and control grid: fast; the numbers are not the point.
#[allow(dead_code)] // not every test crate uses it
pub const COARSE_GRID: [&str; 8] = [
    "--soc-step",
    "0.005",
    "--torque-steps",
    "8",
    "--speed-steps",
    "5",
    "--split-steps",
    "3",
];

/// Few fill points per front, for studies over many missions.
#[allow(dead_code)] // not every test crate uses it
pub const FEW_POINTS: [&str; 2] = ["--points", "5"];
