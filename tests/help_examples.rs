//! The examples of every `--help`: each command and subcommand has some, and
//! those not marked as taking minutes run, in order, in a folder that sees
//! the repository's committed files (the binary's unit tests check that the
//! long ones parse).

#[path = "../src/cli/example_lines.rs"]
mod example_lines;

use assert_cmd::Command;
use example_lines::{commands as examples, words};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn h2hev(dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_h2hev"));
    cmd.current_dir(dir);
    cmd
}

fn help(path: &[String]) -> String {
    let out = h2hev(repo())
        .args(&path[1..])
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success(), "{} --help failed", path.join(" "));
    String::from_utf8(out.stdout).unwrap()
}

/// The subcommands listed under `Commands:` (without `help`).
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != "Commands:")
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(String::from)
        .collect()
}

/// Every command path, from `h2hev` down.
fn all_commands() -> Vec<Vec<String>> {
    let mut todo = vec![vec!["h2hev".to_string()]];
    let mut out = Vec::new();
    while let Some(path) = todo.pop() {
        for sub in subcommands(&help(&path)) {
            let mut p = path.clone();
            p.push(sub);
            todo.push(p);
        }
        out.push(path);
    }
    out.sort();
    out
}

/// A fresh folder with links to the committed inputs the examples name.
fn sandbox(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("help_examples")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for d in ["cycles", "results", "calibration", "tests", "sumo-networks"] {
        std::os::unix::fs::symlink(repo().join(d), dir.join(d)).unwrap();
    }
    dir
}

#[test]
fn every_command_has_examples_and_the_quick_ones_run() {
    let commands = all_commands();
    assert!(commands.len() >= 20, "{commands:?}");
    let (mut ran, mut long) = (0, 0);
    for path in &commands {
        let found = examples(&help(path));
        assert!(
            !found.is_empty(),
            "`{} --help` has no examples",
            path.join(" ")
        );
        let dir = sandbox(&path.join("_"));
        // After a long example the rest may depend on it: they are only parsed
        // (by the binary's unit tests).
        let quick = found.iter().take_while(|(_, is_long)| !is_long);
        for (line, _) in quick {
            let t0 = Instant::now();
            let args = words(line);
            let out = h2hev(&dir).args(&args[1..]).output().unwrap();
            assert!(
                out.status.success(),
                "example `{line}` of `{} --help` failed ({}):\n{}",
                path.join(" "),
                out.status,
                String::from_utf8_lossy(&out.stderr)
            );
            eprintln!("ok ({:.1} s): {line}", t0.elapsed().as_secs_f64());
            ran += 1;
        }
        long += found.iter().filter(|(_, is_long)| *is_long).count();
    }
    eprintln!(
        "{} commands, {ran} examples run, {long} long ones not run",
        commands.len()
    );
    assert!(ran >= 30, "only {ran} examples ran");
}

#[test]
fn subcommands_are_read_from_the_commands_list() {
    assert_eq!(
        subcommands("Commands:\n  one  x\n  help  y\n\nOptions:\n"),
        ["one"]
    );
}
