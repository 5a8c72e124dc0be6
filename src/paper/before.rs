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

fn arrow(before: f64, after: f64) -> Cell {
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.1}")
        } else {
            "–".into()
        }
    };
    Cell::Text(format!("{} → {}", f(before), f(after)))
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
                .map_or("–".to_string(), |t| {
                    format!(
                        "{:.1} / {:.1} / {:.1}",
                        t.dh2_add * 100.0,
                        t.dh2 * 100.0,
                        t.f_x * 100.0
                    )
                });
            rows.push(vec![
                Cell::Text(format!("{}, {}", run.which.label(), arch.name())),
                arrow(b[0], k.dh2_add * 100.0),
                arrow(b[1], k.dh2 * 100.0),
                arrow(b[2], k.f_x * 100.0),
                Cell::Text(paper),
            ]);
        }
    }
    if let Some(w) = res.run(PaperCycle::Wltc) {
        for (c, paper) in PAPER_COMPARISONS {
            let name = format!("{} vs {}", c.a, c.b);
            let ours = compare(w, c).map_or(f64::NAN, |v| v * 100.0);
            let b = before.comparisons.get(&name).copied().unwrap_or(f64::NAN);
            rows.push(vec![
                Cell::Text(format!("WLTC, {name} at equal NOx")),
                arrow(b, ours),
                Cell::Text(String::new()),
                Cell::Text(String::new()),
                Cell::Text(format!("{:.1}", paper * 100.0)),
            ]);
        }
    }
    Table {
        caption: format!(
            "Before ({}) → after (this report), in %; the WLTC rows give H2_a/H2_b − 1 in the first column",
            before.dir
        ),
        columns: vec![
            Column::new("cycle, arch", "cycle_arch", false),
            Column::new("ΔH2_add %", "dh2_add_pct", false),
            Column::new("ΔH2 %", "dh2_pct", false),
            Column::new("f_x %", "f_x_pct", false),
            Column::new("paper ΔH2_add / ΔH2 / f_x %", "paper_pct", false),
        ],
        rows,
    }
}
