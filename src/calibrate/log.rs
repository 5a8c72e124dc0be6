//! `evaluations.csv`: every evaluation of a calibration, appended as it
//! finishes, so an interrupted run resumes where it stopped (the search
//! replays its deterministic path from the log without re-evaluating).
//!
//! Columns: `eval,phase,grid,cost,feasible,<parameter keys>,<target KPIs>,
//! <constraint quantities>,note`. Numbers are written in Rust's shortest
//! round-trip form, so a point read back has the same bits.

use super::point::PointResult;
use super::spec::{CalibrationSpec, GridSpec};
use super::CalibrateError;
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Which part of the run an evaluation belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// The Nelder–Mead search on the coarse grid.
    Search,
    /// The best sets re-checked on the fine grid.
    Recheck,
    /// The one-at-a-time sensitivities.
    Sensitivity,
}

impl Phase {
    /// The phase as the log writes it.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Search => "search",
            Phase::Recheck => "recheck",
            Phase::Sensitivity => "sensitivity",
        }
    }

    fn parse(s: &str) -> Option<Phase> {
        [Phase::Search, Phase::Recheck, Phase::Sensitivity]
            .into_iter()
            .find(|p| p.name() == s)
    }
}

/// One logged evaluation.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The phase.
    pub phase: Phase,
    /// The result.
    pub point: PointResult,
}

fn grid_tag(g: &GridSpec) -> String {
    format!(
        "{}/{}/{}/{}/{}",
        g.soc_step, g.torque_steps, g.speed_steps, g.split_steps, g.points
    )
}

fn key(phase: Phase, grid: &GridSpec, x: &[f64]) -> (Phase, String, Vec<u64>) {
    (
        phase,
        grid_tag(grid),
        x.iter().map(|v| v.to_bits()).collect(),
    )
}

/// The log: the entries so far and the open file.
pub struct EvalLog {
    path: PathBuf,
    state: Mutex<LogState>,
}

struct LogState {
    file: File,
    entries: Vec<Entry>,
    index: HashMap<(Phase, String, Vec<u64>), usize>,
    grids: Vec<GridSpec>,
}

fn header(spec: &CalibrationSpec) -> Vec<String> {
    let mut h: Vec<String> = ["eval", "phase", "grid", "cost", "feasible"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    h.extend(spec.parameters.iter().map(|p| p.key.clone()));
    h.extend(spec.targets.iter().map(|t| t.kpi.to_string()));
    h.extend(spec.constraints.iter().map(|c| c.quantity.name()));
    h.push("note".into());
    h
}

impl EvalLog {
    /// Opens `path`: a new log, or (with `resume`) the existing one, whose
    /// header must match the spec.
    pub fn open(path: &Path, spec: &CalibrationSpec, resume: bool) -> Result<Self, CalibrateError> {
        let io = |cause| CalibrateError::Io {
            path: path.display().to_string(),
            cause,
        };
        let header = header(spec);
        let mut entries = Vec::new();
        let mut grids = Vec::new();
        if resume && path.exists() {
            (entries, grids) = read(path, spec, &header)?;
        }
        let fresh = !path.exists();
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io)?;
        if fresh {
            writeln!(file, "{}", header.join(",")).map_err(io)?;
        }
        let mut state = LogState {
            file,
            entries: Vec::new(),
            index: HashMap::new(),
            grids,
        };
        for e in entries {
            state.insert(e, None);
        }
        Ok(Self {
            path: path.to_path_buf(),
            state: Mutex::new(state),
        })
    }

    /// The logged result of a point, if any.
    pub fn lookup(&self, phase: Phase, grid: &GridSpec, x: &[f64]) -> Option<PointResult> {
        let st = self.state.lock().ok()?;
        let i = *st.index.get(&key(phase, grid, x))?;
        Some(st.entries[i].point.clone())
    }

    /// Appends a result (and flushes it to disk).
    pub fn record(
        &self,
        phase: Phase,
        grid: &GridSpec,
        p: &PointResult,
    ) -> Result<(), CalibrateError> {
        let mut st = self.state.lock().map_err(|_| CalibrateError::Poisoned)?;
        if st.index.contains_key(&key(phase, grid, &p.x)) {
            return Ok(());
        }
        let line = row(st.entries.len(), phase, grid, p);
        st.file
            .write_all(line.as_bytes())
            .and_then(|_| st.file.flush())
            .map_err(|cause| CalibrateError::Io {
                path: self.path.display().to_string(),
                cause,
            })?;
        st.insert(
            Entry {
                phase,
                point: p.clone(),
            },
            Some(*grid),
        );
        Ok(())
    }

    /// Every entry so far, in order.
    pub fn entries(&self) -> Vec<Entry> {
        self.state
            .lock()
            .map(|s| s.entries.clone())
            .unwrap_or_default()
    }

    /// Number of evaluations of a phase.
    pub fn count(&self, phase: Phase) -> usize {
        self.entries().iter().filter(|e| e.phase == phase).count()
    }
}

impl LogState {
    fn insert(&mut self, e: Entry, grid: Option<GridSpec>) {
        let g = grid.unwrap_or_else(|| self.grids[self.entries.len()]);
        if grid.is_some() {
            self.grids.push(g);
        }
        self.index
            .insert(key(e.phase, &g, &e.point.x), self.entries.len());
        self.entries.push(e);
    }
}

fn row(eval: usize, phase: Phase, grid: &GridSpec, p: &PointResult) -> String {
    let mut f: Vec<String> = vec![
        eval.to_string(),
        phase.name().into(),
        grid_tag(grid),
        p.cost.to_string(),
        p.feasible.to_string(),
    ];
    f.extend(p.x.iter().chain(&p.y).chain(&p.c).map(|v| v.to_string()));
    f.push(format!("\"{}\"", p.note.replace('"', "'")));
    f.join(",") + "\n"
}

fn parse_grid(tag: &str) -> Option<GridSpec> {
    let v: Vec<&str> = tag.split('/').collect();
    if v.len() != 5 {
        return None;
    }
    Some(GridSpec {
        soc_step: v[0].parse().ok()?,
        torque_steps: v[1].parse().ok()?,
        speed_steps: v[2].parse().ok()?,
        split_steps: v[3].parse().ok()?,
        points: v[4].parse().ok()?,
    })
}

fn read(
    path: &Path,
    spec: &CalibrationSpec,
    header: &[String],
) -> Result<(Vec<Entry>, Vec<GridSpec>), CalibrateError> {
    let bad = |line: usize, reason: String| CalibrateError::Log {
        path: path.display().to_string(),
        line,
        reason,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .from_path(path)
        .map_err(|e| bad(1, e.to_string()))?;
    let h: Vec<String> = rdr
        .headers()
        .map_err(|e| bad(1, e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if h != header {
        return Err(bad(
            1,
            "the columns differ from this spec's parameters, targets and constraints; \
             use a new --out folder for a changed spec"
                .into(),
        ));
    }
    let (np, nt, nc) = (
        spec.parameters.len(),
        spec.targets.len(),
        spec.constraints.len(),
    );
    let mut out = (Vec::new(), Vec::new());
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| bad(line, e.to_string()))?;
        let num = |j: usize| -> Result<f64, CalibrateError> {
            rec.get(j)
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| bad(line, format!("column {} is not a number", header[j])))
        };
        let phase = rec
            .get(1)
            .and_then(Phase::parse)
            .ok_or_else(|| bad(line, "unknown phase".into()))?;
        let grid = rec
            .get(2)
            .and_then(parse_grid)
            .ok_or_else(|| bad(line, "unreadable grid".into()))?;
        let vals = |from: usize, n: usize| (from..from + n).map(num).collect::<Result<Vec<_>, _>>();
        let point = PointResult {
            cost: num(3)?,
            feasible: rec.get(4) == Some("true"),
            x: vals(5, np)?,
            y: vals(5 + np, nt)?,
            c: vals(5 + np + nt, nc)?,
            note: rec.get(5 + np + nt + nc).unwrap_or("").to_string(),
        };
        out.0.push(Entry { phase, point });
        out.1.push(grid);
    }
    Ok(out)
}
