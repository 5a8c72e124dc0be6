//! A table as text: Markdown, CSV or LaTeX.

use std::fmt::Write as _;
use std::str::FromStr;

/// Output format of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// GitHub-flavoured Markdown.
    Markdown,
    /// CSV with machine-readable column names.
    Csv,
    /// LaTeX `tabular` with booktabs rules.
    Tex,
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "md" | "markdown" => Ok(Format::Markdown),
            "csv" => Ok(Format::Csv),
            "tex" | "latex" => Ok(Format::Tex),
            _ => Err(format!(
                "unknown table format `{s}`; expected md, csv or tex"
            )),
        }
    }
}

/// One cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A count.
    Int(usize),
    /// A fraction shown in percent with one decimal; `true` marks "■".
    Pct(f64, bool),
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Self::Text(s.into())
    }
}

/// One column: its headers per format, and whether only CSV shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Markdown header.
    pub md: String,
    /// LaTeX header.
    pub tex: String,
    /// CSV header.
    pub csv: String,
    /// Shown in CSV only (e.g. a flag that the other formats show as a mark).
    pub csv_only: bool,
    /// Right-aligned (numbers).
    pub numeric: bool,
}

impl Column {
    /// A column headed `md` in Markdown and LaTeX and `csv` in CSV.
    pub fn new(md: &str, csv: &str, numeric: bool) -> Self {
        Self::with_tex(md, md, csv, numeric)
    }

    /// A column with its own LaTeX heading.
    pub fn with_tex(md: &str, tex: &str, csv: &str, numeric: bool) -> Self {
        Self {
            md: md.into(),
            tex: tex.into(),
            csv: csv.into(),
            csv_only: false,
            numeric,
        }
    }
}

/// A table with a caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Caption (a comment line in CSV).
    pub caption: String,
    /// Columns.
    pub columns: Vec<Column>,
    /// Rows of cells, one per column.
    pub rows: Vec<Vec<Cell>>,
}

/// `x` (a fraction) in percent with one decimal; "-" when not finite; no "-0.0".
pub fn pct(x: f64) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let s = format!("{:.1}", x * 100.0);
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

fn tex_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            _ => out.push(c),
        }
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Cell {
    fn render(&self, f: Format) -> String {
        match self {
            Cell::Text(s) => match f {
                Format::Tex => tex_escape(s),
                Format::Csv => csv_field(s),
                Format::Markdown => s.replace('|', "\\|"),
            },
            Cell::Int(n) => n.to_string(),
            Cell::Pct(x, _) if !x.is_finite() && f == Format::Csv => String::new(),
            Cell::Pct(x, _) if !x.is_finite() => pct(*x),
            Cell::Pct(x, mark) => {
                let v = pct(*x);
                match (f, mark) {
                    (Format::Markdown, true) => format!("{v}■"),
                    (Format::Tex, true) => format!("{v}\\(^\\blacksquare\\)"),
                    _ => v,
                }
            }
        }
    }
}

impl Table {
    /// The table as text in format `f` (ends with a newline).
    pub fn render(&self, f: Format) -> String {
        let shown: Vec<usize> = (0..self.columns.len())
            .filter(|&i| f == Format::Csv || !self.columns[i].csv_only)
            .collect();
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| shown.iter().map(|&i| r[i].render(f)).collect())
            .collect();
        let mut out = String::new();
        match f {
            Format::Csv => {
                let head: Vec<String> = shown
                    .iter()
                    .map(|&i| csv_field(&self.columns[i].csv))
                    .collect();
                let _ = writeln!(out, "{}", head.join(","));
                for r in &cells {
                    let _ = writeln!(out, "{}", r.join(","));
                }
            }
            Format::Markdown => {
                let head: Vec<String> = shown.iter().map(|&i| self.columns[i].md.clone()).collect();
                let width = |j: usize| {
                    cells
                        .iter()
                        .map(|r| r[j].chars().count())
                        .chain([head[j].chars().count(), 3])
                        .max()
                        .unwrap_or(3)
                };
                let widths: Vec<usize> = (0..shown.len()).map(width).collect();
                let pad = |s: &str, j: usize| {
                    let n = widths[j].saturating_sub(s.chars().count());
                    if self.columns[shown[j]].numeric {
                        format!("{}{s}", " ".repeat(n))
                    } else {
                        format!("{s}{}", " ".repeat(n))
                    }
                };
                let _ = writeln!(out, "{}\n", self.caption);
                let line = |r: &[String]| {
                    let c: Vec<String> = r.iter().enumerate().map(|(j, s)| pad(s, j)).collect();
                    format!("| {} |", c.join(" | "))
                };
                let _ = writeln!(out, "{}", line(&head));
                let rule: Vec<String> = (0..shown.len())
                    .map(|j| {
                        let d = "-".repeat(widths[j]);
                        if self.columns[shown[j]].numeric {
                            format!("{}:", &d[1..])
                        } else {
                            d
                        }
                    })
                    .collect();
                let _ = writeln!(out, "| {} |", rule.join(" | "));
                for r in &cells {
                    let _ = writeln!(out, "{}", line(r));
                }
            }
            Format::Tex => {
                let spec: String = shown
                    .iter()
                    .map(|&i| if self.columns[i].numeric { 'r' } else { 'l' })
                    .collect();
                let head: Vec<String> =
                    shown.iter().map(|&i| self.columns[i].tex.clone()).collect();
                let _ = writeln!(out, "% {}", self.caption);
                let _ = writeln!(out, "\\begin{{tabular}}{{{spec}}}\n\\toprule");
                let _ = writeln!(out, "{} \\\\\n\\midrule", head.join(" & "));
                for r in &cells {
                    let _ = writeln!(out, "{} \\\\", r.join(" & "));
                }
                let _ = writeln!(out, "\\bottomrule\n\\end{{tabular}}");
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_that_is_not_finite_is_an_empty_cell_in_csv_only() {
        let t = Table {
            caption: "c".into(),
            columns: vec![Column::new("a", "a", true), Column::new("b", "b", true)],
            rows: vec![vec![Cell::Pct(f64::NAN, true), Cell::Pct(0.5, false)]],
        };
        assert_eq!(t.render(Format::Csv), "a,b\n,50.0\n");
        assert!(
            t.render(Format::Markdown).contains("|   - | 50.0 |"),
            "no mark on a missing value"
        );
        assert!(t.render(Format::Tex).contains("- & 50.0"));
    }

    #[test]
    fn tex_escapes_specials_and_pct_avoids_negative_zero() {
        assert_eq!(tex_escape("a_b&c%"), "a\\_b\\&c\\%");
        assert_eq!(pct(-0.0001), "0.0");
        assert_eq!(pct(f64::NAN), "-");
    }
}
