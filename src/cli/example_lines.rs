//! The example command lines of a `--help` text, read back: the binary's
//! unit tests parse them with clap, and `tests/help_examples.rs` runs the
//! quick ones (it includes this file by path).

/// The example commands of a help text: the lines after `Examples:` that
/// start with `h2hev `, each with whether the `#` line above it marks it as
/// long (mentions minutes).
pub fn commands(help: &str) -> Vec<(String, bool)> {
    let mut out = Vec::new();
    let mut long = false;
    for line in help.lines().skip_while(|l| l.trim() != "Examples:") {
        let line = line.trim();
        if let Some(comment) = line.strip_prefix('#') {
            long = comment.contains("minute");
        } else if line.starts_with("h2hev ") {
            out.push((line.to_string(), long));
        }
    }
    out
}

/// A command line split at spaces, `"..."` kept together (no other shell
/// syntax is used in the examples).
pub fn words(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ' ' if !quoted => out.push(String::new()),
            _ => out.last_mut().unwrap().push(c),
        }
    }
    out.retain(|w| !w.is_empty());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_marks_and_quoted_words_are_found() {
        let help =
            "Usage: x\n\nExamples:\n  h2hev a\n  # slow (minutes):\n  h2hev b --via \"1,2;3,4\"\n";
        assert_eq!(
            commands(help),
            [
                ("h2hev a".to_string(), false),
                ("h2hev b --via \"1,2;3,4\"".to_string(), true)
            ]
        );
        assert_eq!(
            words(r#"h2hev  a --via "1,2;3,4" --to 5"#),
            ["h2hev", "a", "--via", "1,2;3,4", "--to", "5"]
        );
    }
}
