//! An earlier report's numbers (`table5.csv`, `equal_nox_wltc.csv` of a
//! previous `h2hev paper --out`), for the before → after table.

use super::*;
use crate::report::tables::{Cell, Column, Table};
use crate::vehicle::Arch;
use std::collections::HashMap;
use std::path::Path;

/// The numbers of an earlier report, in %.
#[derive(Clone, Debug, Default)]
pub struct Before {
    /// Where they were read from.
    pub dir: String,
    /// (cycle label, arch name) → (ΔH2_add, ΔH2, f_x), %.
    pub table5: HashMap<(String, String), [f64; 3]>,
    /// Comparison ("mixed vs base") → H2_a/H2_b − 1, %.
    pub comparisons: HashMap<String, f64>,
}

fn rows(path: &Path) -> Result<Vec<HashMap<String, String>>, PaperError> {
    let bad = |reason: String| PaperError::Index {
        path: path.display().to_string(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|cause| PaperError::Io {
        path: path.display().to_string(),
        cause,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| bad(e.to_string()))?.clone();
    rdr.records()
        .map(|r| {
            let r = r.map_err(|e| bad(e.to_string()))?;
            Ok(h.iter()
                .zip(r.iter())
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect())
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row.get(key)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

impl Before {
    /// Reads `table5.csv` and `equal_nox_wltc.csv` of an earlier report folder.
    pub fn read(dir: &Path) -> Result<Self, PaperError> {
        let mut b = Before {
            dir: dir.display().to_string(),
            ..Default::default()
        };
        for r in rows(&dir.join("table5.csv"))? {
            let key = (
                r.get("cycle").cloned().unwrap_or_default(),
                r.get("arch").cloned().unwrap_or_default(),
            );
            let v = [
                num(&r, "dh2_add_pct"),
                num(&r, "dh2_pct"),
                num(&r, "f_x_pct"),
            ];
            b.table5.insert(key, v);
        }
        for r in rows(&dir.join("equal_nox_wltc.csv"))? {
            let name = r.get("comparison").cloned().unwrap_or_default();
            b.comparisons.insert(name, num(&r, "ours_pct"));
        }
        Ok(b)
    }
}

/// "before → after" (Markdown and LaTeX), then before and after as CSV numbers.
fn arrow(before: f64, after: f64) -> [Cell; 3] {
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.1}")
        } else {
            "–".into()
        }
    };
    [
        Cell::Text(format!("{} → {}", f(before), f(after))),
        Cell::Num(before, 1),
        Cell::Num(after, 1),
    ]
}

/// The paper's three values as "a / b / c" (Markdown and LaTeX), then as CSV
/// numbers; missing where the paper has none.
fn paper_cells(values: Option<[f64; 3]>) -> [Cell; 4] {
    match values {
        Some(v) => [
            Cell::Text(format!("{:.1} / {:.1} / {:.1}", v[0], v[1], v[2])),
            Cell::Num(v[0], 1),
            Cell::Num(v[1], 1),
            Cell::Num(v[2], 1),
        ],
        None => [Cell::Missing, Cell::Missing, Cell::Missing, Cell::Missing],
    }
}

/// A column shown as "before → after", and its two CSV columns `<key>_before`
/// and `<key>_after`.
fn arrow_columns(title: &str, key: &str) -> [Column; 3] {
    [
        Column::new(title, key, false).text_only(),
        Column::new(title, &format!("{key}_before"), true).csv_only(),
        Column::new(title, &format!("{key}_after"), true).csv_only(),
    ]
}

/// Every Table-5 value and WLTC comparison, before → after, with the paper's.
pub fn before_after_table(res: &PaperResults, before: &Before) -> Table {
    let mut rows = Vec::new();
    for run in res.runs.iter().filter(|r| r.which != PaperCycle::Wltc) {
        for arch in [Arch::Mixed, Arch::Series, Arch::Parallel] {
            let Some(r) = run.arch(arch) else { continue };
            let b = before
                .table5
                .get(&(run.which.label().to_string(), arch.name().to_string()))
                .copied()
                .unwrap_or([f64::NAN; 3]);
            let k = &r.kpis;
            let paper = (arch == Arch::Mixed)
                .then(|| run.which.paper_table5())
                .flatten()
                .map(|t| [t.dh2_add, t.dh2, t.f_x].map(|x| x * 100.0));
            let mut row = vec![Cell::Text(format!(
                "{}, {}",
                run.which.label(),
                arch.name()
            ))];
            row.extend(arrow(b[0], k.dh2_add * 100.0));
            row.extend(arrow(b[1], k.dh2 * 100.0));
            row.extend(arrow(b[2], k.f_x * 100.0));
            row.extend(paper_cells(paper));
            rows.push(row);
        }
    }
    if let Some(w) = res.run(PaperCycle::Wltc) {
        for (c, paper) in PAPER_COMPARISONS {
            let name = format!("{} vs {}", c.a, c.b);
            let ours = compare(w, c).map_or(f64::NAN, |v| v * 100.0);
            let b = before.comparisons.get(&name).copied().unwrap_or(f64::NAN);
            let mut row = vec![Cell::Text(format!("WLTC, {name} at equal NOx"))];
            row.extend(arrow(b, ours));
            row.extend([Cell::text(""), Cell::Missing, Cell::Missing]);
            row.extend([Cell::text(""), Cell::Missing, Cell::Missing]);
            row.extend([
                Cell::Text(format!("{:.1}", paper * 100.0)),
                Cell::Num(paper * 100.0, 1),
                Cell::Missing,
                Cell::Missing,
            ]);
            rows.push(row);
        }
    }
    Table {
        caption: format!(
            "Before ({}) → after (this report), in %; the WLTC rows give H2_a/H2_b − 1 in the first column",
            before.dir
        ),
        columns: std::iter::once(Column::new("cycle, arch", "cycle_arch", false))
            .chain(arrow_columns("ΔH2_add %", "dh2_add_pct"))
            .chain(arrow_columns("ΔH2 %", "dh2_pct"))
            .chain(arrow_columns("f_x %", "f_x_pct"))
            .chain([
                Column::new("paper ΔH2_add / ΔH2 / f_x %", "paper_pct", false).text_only(),
                Column::new("paper ΔH2_add %", "paper_dh2_add_pct", true).csv_only(),
                Column::new("paper ΔH2 %", "paper_dh2_pct", true).csv_only(),
                Column::new("paper f_x %", "paper_f_x_pct", true).csv_only(),
            ])
            .collect(),
        rows,
    }
}
