//! Progress bars: drawn on standard error when it is a terminal (here a
//! pseudo-terminal made by util-linux `script`), absent when it is piped, so
//! captured output stays the same.

mod common;

use assert_cmd::Command;
use common::on_a_terminal;
use std::path::Path;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

const FRONT: [&str; 4] = ["front", "cycles/wltc_class3b.csv", "--arch", "parallel"];

#[test]
fn front_shows_a_bar_on_a_terminal_and_nothing_extra_when_piped() {
    let shown = on_a_terminal(repo(), &FRONT);
    assert!(
        shown.contains("/1 solves"),
        "no progress bar on the terminal:\n{shown}"
    );
    assert!(shown.contains("ETA"), "{shown}");

    let piped = Command::new(env!("CARGO_BIN_EXE_h2hev"))
        .args(FRONT)
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(piped.status.success());
    let stderr = String::from_utf8(piped.stderr).unwrap();
    assert_eq!(stderr, "", "piped standard error carries no bar");
    let stdout = String::from_utf8(piped.stdout).unwrap();
    assert!(
        !stdout.contains('\r') && !stdout.contains('\u{1b}'),
        "{stdout}"
    );
    // The table is the same on both; only the wall time differs.
    let table = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| {
                l.rsplit("\u{1b}[2K")
                    .next()
                    .unwrap_or(l)
                    .trim_end_matches('\r')
            })
            .filter(|l| l.starts_with("wltc_class3b:") || l.starts_with("arch "))
            .map(String::from)
            .collect()
    };
    assert_eq!(table(&shown), table(&stdout));
    assert_eq!(table(&stdout).len(), 2, "{stdout}");
}
