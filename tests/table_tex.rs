//! `h2hev table --format tex` gives LaTeX that plain pdflatex reads: ASCII
//! only, TeX's special characters escaped, the symbols translated.

mod common;

use common::{h2hev, study, write_cycle};

/// The parts of a LaTeX line outside `$...$`.
fn outside_math(line: &str) -> String {
    line.split('$').step_by(2).collect::<Vec<_>>().join(" ")
}

#[test]
fn tex_tables_are_ascii_with_specials_escaped_and_symbols_translated() {
    let tmp = tempfile::tempdir().unwrap();
    let set = tmp.path().join("set");
    std::fs::create_dir_all(&set).unwrap();
    write_cycle(&set, "Julià_#1", &[12.0, 9.0], 20, 0.01, "Sant_Julià");
    write_cycle(&set, "a&b%~^", &[14.0], 30, 0.0, "Sant_Julià");
    let out = tmp.path().join("study");
    study(&[&set], &out, &["--arch", "parallel"]).success();
    let run = h2hev()
        .args(["table", "--format", "tex"])
        .arg(&out)
        .assert()
        .success();
    let tex = String::from_utf8(run.get_output().stdout.clone()).unwrap();
    if let Some(b) = tex.bytes().find(|b| *b > 0x7f) {
        panic!("byte {b:#x} in the LaTeX output:\n{tex}");
    }
    for want in [
        r"Juli\`{a}\_\#1 & parallel",
        r"a\&b\%\textasciitilde{}\textasciicircum{} & parallel",
        r"Sant\_Juli\`{a} & parallel & $\Delta $H2\_add",
        r"$\Delta H_{2,\mathrm{add}}$ (\%)",
        r"S$_\blacktriangle$ reachable (\%)",
        r"NOx$_{0}$",
        r"\usepackage{booktabs,amssymb}",
    ] {
        assert!(tex.contains(want), "no `{want}` in\n{tex}");
    }
    for line in tex.lines().filter(|l| !l.starts_with('%')) {
        let text = outside_math(line).replace(" & ", " ").replace(r"\\", "");
        for special in ['&', '%', '#', '_', '~', '^'] {
            for (i, _) in text.match_indices(special) {
                assert!(
                    text[..i].ends_with('\\'),
                    "unescaped `{special}` in `{line}`"
                );
            }
        }
    }
}
