//! The files of a calibration: `best.toml`, `residuals.csv`,
//! `sensitivity.csv`, `conflicts.csv` and `README.md`.

use super::run::CalibrationResult;
use super::spec::CalibrationSpec;
use super::{num, CalibrateError};
use crate::report::tables::{Cell, Column, Format, Table};
use crate::study::write_atomic;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A number with 4 significant digits; missing (an empty CSV cell) when not finite.
fn num_cell(v: f64) -> Cell {
    if v.is_finite() {
        Cell::Text(num(v))
    } else {
        Cell::Missing
    }
}

/// Target, published value, tolerance, ours at the start and at the best
/// point (fine grid), and whether each is met.
pub fn residual_table(spec: &CalibrationSpec, res: &CalibrationResult) -> Table {
    let columns = [
        "target",
        "paper",
        "tol",
        "start",
        "best",
        "best − paper",
        "met",
    ]
    .iter()
    .enumerate()
    .map(|(i, n)| Column::new(n, n, (1..=5).contains(&i)))
    .collect();
    let rows = spec
        .targets
        .iter()
        .enumerate()
        .map(|(i, tg)| {
            vec![
                Cell::text(tg.kpi.to_string()),
                num_cell(tg.value),
                num_cell(tg.tol),
                num_cell(res.start.y[i]),
                num_cell(res.best.y[i]),
                num_cell(res.best.y[i] - tg.value),
                Cell::text(if res.best.met(spec, i) { "yes" } else { "no" }),
            ]
        })
        .collect();
    Table {
        caption: "Residuals on the re-check grid".into(),
        columns,
        rows,
    }
}

/// Change of every target KPI over 10 % of each parameter's range.
pub fn sensitivity_table(spec: &CalibrationSpec, res: &CalibrationResult) -> Table {
    let mut columns = vec![
        Column::new("parameter", "parameter", false),
        Column::new("best", "best", true),
    ];
    columns.extend(spec.targets.iter().map(|tg| {
        let k = tg.kpi.to_string();
        Column::new(&k, &k, true)
    }));
    let rows = spec
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut r = vec![Cell::text(p.key.clone()), num_cell(res.best.x[i])];
            r.extend(res.sensitivity.per_tenth[i].iter().map(|v| num_cell(*v)));
            r
        })
        .collect();
    Table {
        caption: "Change of every target KPI over 10 % of each parameter's range".into(),
        columns,
        rows,
    }
}

/// The conflicting pairs.
pub fn conflict_table(spec: &CalibrationSpec, res: &CalibrationResult) -> Table {
    let names = [
        "target a",
        "target b",
        "evals meeting a",
        "evals meeting b",
        "evals meeting both",
        "best joint max r/tol",
        "at eval",
        "cos(descent a, descent b)",
    ];
    let columns = names
        .iter()
        .enumerate()
        .map(|(i, n)| Column::new(n, n, i >= 2))
        .collect();
    let rows = res
        .conflicts
        .iter()
        .map(|c| {
            vec![
                Cell::text(spec.targets[c.pair.0].kpi.to_string()),
                Cell::text(spec.targets[c.pair.1].kpi.to_string()),
                Cell::Int(c.met.0),
                Cell::Int(c.met.1),
                Cell::Int(c.met.2),
                num_cell(c.best_joint.0),
                Cell::Int(c.best_joint.1),
                num_cell(c.cosine),
            ]
        })
        .collect();
    Table {
        caption: "Conflicting targets".into(),
        columns,
        rows,
    }
}

/// The targets out of reach.
pub fn unreachable_table(spec: &CalibrationSpec, res: &CalibrationResult) -> Table {
    let columns = [
        "target",
        "paper",
        "tol",
        "closest |ours − paper|/tol",
        "at eval",
    ]
    .iter()
    .enumerate()
    .map(|(i, n)| Column::new(n, n, i >= 1))
    .collect();
    let rows = res
        .unreachable
        .iter()
        .map(|u| {
            let t = &spec.targets[u.target];
            vec![
                Cell::Text(t.kpi.to_string()),
                num_cell(t.value),
                num_cell(t.tol),
                num_cell(u.closest.0),
                Cell::Int(u.closest.1),
            ]
        })
        .collect();
    Table {
        caption: "Targets that no feasible evaluation of the search met".into(),
        columns,
        rows,
    }
}

fn readme(
    spec: &CalibrationSpec,
    res: &CalibrationResult,
    command: &str,
    tables: &[(&str, &Table)],
) -> String {
    let met = (0..spec.targets.len())
        .filter(|&i| res.best.met(spec, i))
        .count();
    let mut s = String::new();
    let _ = writeln!(s, "# Calibration\n");
    let _ = writeln!(
        s,
        "Written by `{command}` ({} {}). Search: {}; {} search, {} re-check and {} sensitivity \
         evaluations in the log; this invocation took {:.0} s (evaluations found in the log are read back, not repeated). Convention: {}.\n",
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION"),
        res.stop,
        res.evaluations.0,
        res.evaluations.1,
        res.evaluations.2,
        res.wall_s,
        spec.search.convention.describe()
    );
    let _ = writeln!(
        s,
        "Best set on the re-check grid: cost {} (start: {}), {met} of {} targets met. \
         The vehicle file is [best.toml](best.toml).\n",
        num(res.best.cost),
        num(res.start.cost),
        spec.targets.len()
    );
    let _ = writeln!(
        s,
        "Constraints the best point sits on: {}.\n",
        if res.active.is_empty() {
            "none".to_string()
        } else {
            res.active.join(", ")
        }
    );
    for (title, table) in tables {
        let _ = writeln!(s, "## {title}\n\n{}", table.render(Format::Markdown));
    }
    let _ = writeln!(
        s,
        "Residuals: cost = Σ w·((ours − paper)/tol)²; met when |ours − paper| ≤ tol. \
         Sensitivities: central differences on the search grid, change of each KPI over 10 % \
         of the parameter's range. Conflicts: pairs no feasible search evaluation met together, \
         or whose descent directions at the best point oppose each other (cosine < 0) while \
         neither is met."
    );
    s
}

/// Writes the files into `out`; returns them.
pub fn write_files(
    spec: &CalibrationSpec,
    res: &CalibrationResult,
    out: &Path,
    command: &str,
) -> Result<Vec<PathBuf>, CalibrateError> {
    let residuals = residual_table(spec, res);
    let sens = sensitivity_table(spec, res);
    let conf = conflict_table(spec, res);
    let unreach = unreachable_table(spec, res);
    let mut files = Vec::new();
    let mut put = |name: &str, text: String| -> Result<(), CalibrateError> {
        let p = out.join(name);
        write_atomic(&p, text.as_bytes()).map_err(|e| CalibrateError::Io {
            path: p.display().to_string(),
            cause: std::io::Error::other(e.to_string()),
        })?;
        files.push(p);
        Ok(())
    };
    put(
        "best.toml",
        format!(
            "# Calibrated by `{command}` (cost {}).\n{}",
            num(res.best.cost),
            res.best_params.to_toml_string()
        ),
    )?;
    put("residuals.csv", residuals.render(Format::Csv))?;
    put("sensitivity.csv", sens.render(Format::Csv))?;
    put("conflicts.csv", conf.render(Format::Csv))?;
    put("unreachable.csv", unreach.render(Format::Csv))?;
    let tables = [
        ("Residuals", &residuals),
        ("Sensitivities (change per 10 % of the range)", &sens),
        ("Targets out of reach", &unreach),
        ("Conflicting targets", &conf),
    ];
    put("README.md", readme(spec, res, command, &tables))?;
    Ok(files)
}
