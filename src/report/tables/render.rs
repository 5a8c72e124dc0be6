//! A table as text: Markdown, CSV or LaTeX.

use super::tex::tex_escape;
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
    /// A number with this many decimals; missing when not finite.
    Num(f64, usize),
    /// No value: an empty cell in CSV (so that CSV readers see a missing
    /// number), "–" in Markdown, "--" in LaTeX.
    Missing,
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Self::Text(s.into())
    }
}

/// In which formats a column is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    /// Markdown, LaTeX and CSV.
    Everywhere,
    /// CSV only (e.g. a flag that the other formats show as a mark).
    CsvOnly,
    /// Markdown and LaTeX only (e.g. values combined into one cell that CSV
    /// gives in columns of their own).
    TextOnly,
}

/// One column: its headers per format, and where it is shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Markdown header.
    pub md: String,
    /// LaTeX header.
    pub tex: String,
    /// CSV header.
    pub csv: String,
    /// The formats that show the column.
    pub shown: Shown,
    /// Right-aligned (numbers).
    pub numeric: bool,
}

impl Column {
    /// A column headed `md` in Markdown (and, escaped, in LaTeX) and `csv` in CSV.
    pub fn new(md: &str, csv: &str, numeric: bool) -> Self {
        Self::with_tex(md, &tex_escape(md), csv, numeric)
    }

    /// A column with its own LaTeX heading (LaTeX source, ASCII).
    pub fn with_tex(md: &str, tex: &str, csv: &str, numeric: bool) -> Self {
        Self {
            md: md.into(),
            tex: tex.into(),
            csv: csv.into(),
            shown: Shown::Everywhere,
            numeric,
        }
    }

    /// The column, shown in CSV only.
    pub fn csv_only(self) -> Self {
        Self {
            shown: Shown::CsvOnly,
            ..self
        }
    }

    /// The column, shown in Markdown and LaTeX only.
    pub fn text_only(self) -> Self {
        Self {
            shown: Shown::TextOnly,
            ..self
        }
    }

    fn is_shown(&self, f: Format) -> bool {
        match self.shown {
            Shown::Everywhere => true,
            Shown::CsvOnly => f == Format::Csv,
            Shown::TextOnly => f != Format::Csv,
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
            Cell::Num(x, decimals) if x.is_finite() => format!("{x:.decimals$}"),
            Cell::Num(..) | Cell::Missing => match f {
                Format::Csv => String::new(),
                Format::Markdown => "–".into(),
                Format::Tex => "--".into(),
            },
            Cell::Pct(x, _) if !x.is_finite() && f == Format::Csv => String::new(),
            Cell::Pct(x, _) if !x.is_finite() => pct(*x),
            Cell::Pct(x, mark) => {
                let v = pct(*x);
                match (f, mark) {
                    (Format::Markdown, true) => format!("{v}■"),
                    (Format::Tex, true) => format!("{v}$^\\blacksquare$"),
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
            .filter(|&i| self.columns[i].is_shown(f))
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
                let _ = writeln!(out, "% {}", tex_escape(&self.caption));
                let _ = writeln!(out, "% needs \\usepackage{{booktabs,amssymb}}");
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
    fn missing_values_are_empty_in_csv_and_combined_cells_are_split() {
        let t = Table {
            caption: "c".into(),
            columns: vec![
                Column::new("x", "x", true),
                Column::new("spread", "spread", false).text_only(),
                Column::new("lo", "lo", true).csv_only(),
                Column::new("hi", "hi", true).csv_only(),
            ],
            rows: vec![
                vec![
                    Cell::Num(1.26, 1),
                    Cell::text("1 [0, 2]"),
                    Cell::Num(0.0, 0),
                    Cell::Num(2.0, 0),
                ],
                vec![
                    Cell::Missing,
                    Cell::Missing,
                    Cell::Num(f64::NAN, 1),
                    Cell::Missing,
                ],
            ],
        };
        assert_eq!(t.render(Format::Csv), "x,lo,hi\n1.3,0,2\n,,\n");
        let md = t.render(Format::Markdown);
        assert!(md.contains("| 1.3 | 1 [0, 2] |"), "{md}");
        assert!(md.contains("|   – | –        |"), "{md}");
        assert!(t.render(Format::Tex).contains("-- & --"));
    }

    #[test]
    fn pct_avoids_negative_zero() {
        assert_eq!(pct(-0.0001), "0.0");
        assert_eq!(pct(f64::NAN), "-");
    }
}
