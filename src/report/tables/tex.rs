//! Text as LaTeX that plain pdflatex compiles: ASCII only, with the
//! characters special to TeX escaped and the symbols of the tables (Δ, λ, ₀,
//! ★, ▲, ■, ⁻⁻, ·, –, ...) translated. ★ ▲ ■ need `amssymb`.

/// A piece of output: text, or math to be set between `$`.
enum Piece {
    Text(String),
    Math(String),
}

/// `s` as LaTeX: `&`, `%`, `$`, `#`, `_`, `{`, `}`, `\`, `~`, `^`, `<`, `>`
/// and `|` escaped; Greek letters, arrows, relations and the marks ★ ▲ ■ in
/// math; runs of sub- or superscript digits and signs as one `_{...}` or
/// `^{...}` (so `S⁻⁻` is `S$^{--}$`); dashes, quotes and accented Latin
/// letters as their LaTeX commands; any other character as
/// `\texttt{U+XXXX}`. Adjacent math pieces share one `$...$`.
pub fn tex_escape(s: &str) -> String {
    let mut pieces: Vec<Piece> = Vec::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if let Some((first, sup)) = script(c) {
            let mut run = first.to_string();
            while let Some((next, next_sup)) = chars.peek().and_then(|&n| script(n)) {
                if next_sup != sup {
                    break;
                }
                run.push(next);
                chars.next();
            }
            let mark = if sup { '^' } else { '_' };
            pieces.push(Piece::Math(format!("{mark}{{{run}}}")));
        } else if let Some(m) = math(c) {
            pieces.push(Piece::Math(m.to_string()));
        } else {
            pieces.push(Piece::Text(text(c)));
        }
    }
    let mut out = String::with_capacity(s.len());
    let mut in_math = false;
    for p in pieces {
        match p {
            Piece::Math(m) => {
                if !in_math {
                    out.push('$');
                    in_math = true;
                }
                out.push_str(&m);
            }
            Piece::Text(t) => {
                if in_math {
                    out.push('$');
                    in_math = false;
                }
                out.push_str(&t);
            }
        }
    }
    if in_math {
        out.push('$');
    }
    out
}

/// A subscript (`false`) or superscript (`true`) character and what it stands for.
fn script(c: char) -> Option<(char, bool)> {
    let sub = "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎";
    let sup = "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾";
    let plain = "0123456789+-=()";
    let at = |set: &str| set.chars().position(|x| x == c);
    at(sub)
        .map(|i| (plain.chars().nth(i), false))
        .or_else(|| at(sup).map(|i| (plain.chars().nth(i), true)))
        .and_then(|(p, s)| p.map(|p| (p, s)))
}

/// The math-mode form of a symbol.
fn math(c: char) -> Option<&'static str> {
    Some(match c {
        'Δ' => r"\Delta ",
        'Σ' | '∑' => r"\Sigma ",
        'Ω' => r"\Omega ",
        'α' => r"\alpha ",
        'β' => r"\beta ",
        'γ' => r"\gamma ",
        'δ' => r"\delta ",
        'ε' => r"\varepsilon ",
        'η' => r"\eta ",
        'θ' => r"\theta ",
        'λ' => r"\lambda ",
        'μ' | 'µ' => r"\mu ",
        'π' => r"\pi ",
        'ρ' => r"\rho ",
        'σ' => r"\sigma ",
        'τ' => r"\tau ",
        'φ' => r"\varphi ",
        'ω' => r"\omega ",
        '·' | '⋅' => r"\cdot ",
        '×' => r"\times ",
        '±' => r"\pm ",
        '−' => "-",
        '≤' => r"\le ",
        '≥' => r"\ge ",
        '≈' => r"\approx ",
        '≠' => r"\ne ",
        '→' => r"\to ",
        '←' => r"\leftarrow ",
        '↔' => r"\leftrightarrow ",
        '∞' => r"\infty ",
        '√' => r"\surd ",
        '⌈' => r"\lceil ",
        '⌉' => r"\rceil ",
        '°' => r"^\circ ",
        '★' => r"\star ",
        '▲' => r"\blacktriangle ",
        '■' => r"\blacksquare ",
        _ => return None,
    })
}

/// The text-mode form of a character.
fn text(c: char) -> String {
    let fixed = match c {
        '\\' => r"\textbackslash{}",
        '&' | '%' | '$' | '#' | '_' | '{' | '}' => return format!("\\{c}"),
        '~' => r"\textasciitilde{}",
        '^' => r"\textasciicircum{}",
        '<' => r"\textless{}",
        '>' => r"\textgreater{}",
        '|' => r"\textbar{}",
        '\t' | '\n' | '\r' => " ",
        '–' => "--",
        '—' => "---",
        '‘' => "`",
        '’' => "'",
        '“' => "``",
        '”' => "''",
        '…' => r"\ldots{}",
        '\u{a0}' => "~",
        '\u{2009}' | '\u{202f}' => r"\,",
        'ß' => r"\ss{}",
        'ø' => r"\o{}",
        'Ø' => r"\O{}",
        'æ' => r"\ae{}",
        'Æ' => r"\AE{}",
        'œ' => r"\oe{}",
        'Œ' => r"\OE{}",
        'å' => r"\aa{}",
        'Å' => r"\AA{}",
        _ if c.is_ascii_graphic() || c == ' ' => return c.to_string(),
        _ => return accented(c).unwrap_or_else(|| format!("\\texttt{{U+{:04X}}}", c as u32)),
    };
    fixed.to_string()
}

/// An accented Latin letter as `\'{e}` and the like.
fn accented(c: char) -> Option<String> {
    const TABLE: [(&str, char, &str); 7] = [
        ("àèìòùÀÈÌÒÙ", '`', "aeiouAEIOU"),
        ("áéíóúýÁÉÍÓÚÝ", '\'', "aeiouyAEIOUY"),
        ("âêîôûÂÊÎÔÛ", '^', "aeiouAEIOU"),
        ("äëïöüÿÄËÏÖÜ", '"', "aeiouyAEIOU"),
        ("ãñõÃÑÕ", '~', "anoANO"),
        ("çÇ", 'c', "cC"),
        ("šžčřŠŽČŘ", 'v', "szcrSZCR"),
    ];
    TABLE.iter().find_map(|(from, accent, base)| {
        let i = from.chars().position(|x| x == c)?;
        let b = base.chars().nth(i)?;
        Some(format!("\\{accent}{{{b}}}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specials_are_escaped() {
        assert_eq!(tex_escape("a_b&c%"), "a\\_b\\&c\\%");
        assert_eq!(
            tex_escape(r"#{}\~^<>|$"),
            r"\#\{\}\textbackslash{}\textasciitilde{}\textasciicircum{}\textless{}\textgreater{}\textbar{}\$"
        );
    }

    #[test]
    fn symbols_of_the_tables_become_ascii_latex() {
        assert_eq!(tex_escape("ΔH2_add"), r"$\Delta $H2\_add");
        assert_eq!(tex_escape("NOx₀"), "NOx$_{0}$");
        assert_eq!(tex_escape("S⁻⁻ saving"), "S$^{--}$ saving");
        assert_eq!(
            tex_escape("S★, S▲, S■"),
            r"S$\star $, S$\blacktriangle $, S$\blacksquare $"
        );
        assert_eq!(tex_escape("0.1·NOx₀"), r"0.1$\cdot $NOx$_{0}$");
        assert_eq!(
            tex_escape("Δ₀"),
            r"$\Delta _{0}$",
            "adjacent math shares one $...$"
        );
        assert_eq!(tex_escape("10–40 min"), "10--40 min");
        assert_eq!(tex_escape("H2_a/H2_b − 1"), r"H2\_a/H2\_b $-$ 1");
        assert_eq!(tex_escape("x₀⁻"), "x$_{0}^{-}$");
    }

    #[test]
    fn letters_and_unknown_characters_stay_ascii() {
        assert_eq!(tex_escape("Julià, Lòria"), r"Juli\`{a}, L\`{o}ria");
        assert_eq!(tex_escape("é ç"), r"\'{e} \c{c}");
        assert_eq!(tex_escape("☃"), r"\texttt{U+2603}");
        for s in ["ΔH2 ★▲■ ⁻⁻ ₀ · – — “q” … ß ☃ \t\n", "plain"] {
            assert!(tex_escape(s).is_ascii(), "{s}");
        }
    }
}
