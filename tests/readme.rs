//! The printed outputs shown in README.md are what the binary prints.
//!
//! A block of printed output in the README is preceded by a marker
//! `<!-- output of: h2hev ARGS [; mask: REGEX] -->`. This test runs
//! `h2hev ARGS` from the repository root and compares its standard output
//! with the block line by line; matches of the optional `REGEX` (wall times,
//! say) are replaced by `…` on both sides first. With
//! `H2HEV_README_UPDATE=1` the blocks are rewritten from the outputs instead.

mod common;

use common::h2hev;
use regex::Regex;
use std::path::Path;

const MARKER: &str = "<!-- output of: h2hev ";

/// One marked block: its command line, mask, and the block's line range.
struct Block {
    args: Vec<String>,
    mask: Option<Regex>,
    /// Index of the first line inside the fence.
    start: usize,
    /// Index of the closing fence.
    end: usize,
}

fn blocks(lines: &[&str]) -> Vec<Block> {
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(rest) = line.trim().strip_prefix(MARKER) else {
            continue;
        };
        let rest = rest
            .strip_suffix("-->")
            .unwrap_or_else(|| panic!("README.md line {}: marker not closed", i + 1));
        let (cmd, mask) = match rest.split_once("; mask: ") {
            Some((c, m)) => (c, Some(Regex::new(m.trim()).expect("a valid mask regex"))),
            None => (rest, None),
        };
        assert!(
            lines.get(i + 1).is_some_and(|l| l.starts_with("```")),
            "README.md line {}: the marker must be followed by a ``` block",
            i + 1
        );
        let end = (i + 2..lines.len())
            .find(|&j| lines[j].starts_with("```"))
            .unwrap_or_else(|| panic!("README.md line {}: block not closed", i + 2));
        out.push(Block {
            args: cmd.split_whitespace().map(String::from).collect(),
            mask,
            start: i + 2,
            end,
        });
    }
    out
}

fn masked(text: &str, mask: &Option<Regex>) -> Vec<String> {
    text.lines()
        .map(|l| match mask {
            Some(re) => re.replace_all(l.trim_end(), "…").into_owned(),
            None => l.trim_end().to_string(),
        })
        .collect()
}

#[test]
fn every_printed_output_in_the_readme_is_what_the_binary_prints() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("README.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let found = blocks(&lines);
    assert!(found.len() >= 4, "only {} marked blocks", found.len());
    let update = std::env::var_os("H2HEV_README_UPDATE").is_some();
    let mut rewritten: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let mut stale = Vec::new();
    for b in found.iter().rev() {
        let out = h2hev().current_dir(root).args(&b.args).output().unwrap();
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(
            out.status.success(),
            "h2hev {}: {}",
            b.args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
        let shown: Vec<String> = lines[b.start..b.end]
            .iter()
            .map(|l| l.to_string())
            .collect();
        if masked(&shown.join("\n"), &b.mask) != masked(&stdout, &b.mask) {
            stale.push(format!(
                "h2hev {} (README.md lines {}-{}) prints:\n{stdout}",
                b.args.join(" "),
                b.start + 1,
                b.end
            ));
            let new: Vec<String> = stdout.lines().map(|l| l.trim_end().to_string()).collect();
            rewritten.splice(b.start..b.end, new);
        }
    }
    if update && !stale.is_empty() {
        std::fs::write(&path, rewritten.join("\n") + "\n").unwrap();
        return;
    }
    assert!(
        stale.is_empty(),
        "README.md is stale (rerun with H2HEV_README_UPDATE=1 to rewrite it):\n{}",
        stale.join("\n")
    );
}
