//! Distributions of Table 5's KPIs over sets of generated missions: every
//! admissible urban mission of the Monaco set the urban cycle is picked
//! from, and the Andorra pass missions.
//!
//! Per set and hybrid: n, the share of missions where S▲ is reachable, and
//! the median with the 5th–95th percentile range of ΔH2_add, ΔH2 and f_x
//! (linear between order statistics, `report::tables::percentile`).

use super::*;
use crate::cycle::Cycle;
use crate::evaluate::{evaluate_arch, Settings};
use crate::kpi::Kpis;
use crate::mission::Mission;
use crate::report::tables::{summarize, Cell, Column, Summary, Table};
use crate::simulate::simulate_base;
use crate::study::collect_inputs;
use crate::vehicle::{Arch, VehicleParams};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A set of missions in a folder (every `*.csv` but `index.csv`).
#[derive(Clone, Debug, Serialize)]
pub struct MissionSet {
    /// Short key (file names).
    pub key: String,
    /// Name in tables.
    pub label: String,
    /// The folder.
    pub dir: PathBuf,
}

/// The KPIs of one mission of a set.
#[derive(Clone, Debug, Serialize)]
pub struct SetMission {
    /// Mission id (file stem).
    pub id: String,
    /// KPIs per hybrid, in [`Arch::HYBRIDS`] order.
    pub kpis: Vec<(Arch, Kpis)>,
}

/// A set's results.
#[derive(Clone, Debug, Serialize)]
pub struct SetRun {
    /// The set.
    pub set: MissionSet,
    /// Missions evaluated, sorted by id (with the hybrids that could drive them).
    pub missions: Vec<SetMission>,
    /// Missions, or "mission (arch)", that failed, with the reason.
    pub failures: Vec<(String, String)>,
}

/// One mission's KPIs per hybrid that could drive it, and why the others
/// could not.
type Evaluated = (Vec<(Arch, Kpis)>, Vec<(Arch, String)>);

/// The KPIs of one mission per hybrid that could drive it, and why the
/// others could not (or why the mission itself failed).
fn one(params: &VehicleParams, settings: &Settings, path: &Path) -> Result<Evaluated, String> {
    let cycle = Cycle::read_csv(path).map_err(|e| e.to_string())?;
    let mission = Mission::from_cycle(&cycle, &settings.grade()).map_err(|e| e.to_string())?;
    let base = simulate_base(params, &mission).map_err(|e| e.to_string())?;
    let mut ok = Vec::new();
    let mut failed = Vec::new();
    for arch in Arch::HYBRIDS {
        match evaluate_arch(params, &mission, &base, arch, settings) {
            Ok(r) => ok.push((arch, r.kpis)),
            Err(e) => failed.push((arch, e.to_string())),
        }
    }
    Ok((ok, failed))
}

/// The number of missions in a set's folder (what [`run_set`] evaluates).
pub fn set_size(set: &MissionSet) -> Result<usize, PaperError> {
    Ok(collect_inputs(std::slice::from_ref(&set.dir))?
        .missions
        .len())
}

/// Evaluates every mission of a set (in parallel); a mission or a hybrid
/// that fails is recorded and the others go on. `progress` is called with
/// each mission's id once it is done.
pub fn run_set(
    params: &VehicleParams,
    settings: &Settings,
    set: &MissionSet,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<SetRun, PaperError> {
    let inputs = collect_inputs(std::slice::from_ref(&set.dir))?.missions;
    let results: Vec<_> = inputs
        .par_iter()
        .map(|m| {
            let r = one(params, settings, &m.path);
            progress(&m.id);
            (m.id.clone(), r)
        })
        .collect();
    let mut run = SetRun {
        set: set.clone(),
        missions: Vec::new(),
        failures: Vec::new(),
    };
    for (id, r) in results {
        match r {
            Ok((kpis, failed)) => {
                run.failures
                    .extend(failed.into_iter().map(|(a, e)| (format!("{id} ({a})"), e)));
                run.missions.push(SetMission { id, kpis });
            }
            Err(e) => run.failures.push((id, e)),
        }
    }
    Ok(run)
}

impl SetRun {
    /// The KPI values of one hybrid over the set.
    fn values(&self, arch: Arch, f: fn(&Kpis) -> f64) -> Vec<f64> {
        self.missions
            .iter()
            .filter_map(|m| m.kpis.iter().find(|(a, _)| *a == arch).map(|(_, k)| f(k)))
            .collect()
    }

    /// Summary of ΔH2_add, ΔH2 and f_x of one hybrid.
    pub fn summaries(&self, arch: Arch) -> [Summary; 3] {
        [
            summarize(&self.values(arch, |k| k.dh2_add)),
            summarize(&self.values(arch, |k| k.dh2)),
            summarize(&self.values(arch, |k| k.f_x)),
        ]
    }

    /// Share of missions with S▲ reachable.
    pub fn s_tri_share(&self, arch: Arch) -> f64 {
        let v = self.values(arch, |k| f64::from(u8::from(k.s_tri_reachable)));
        v.iter().sum::<f64>() / v.len().max(1) as f64
    }
}

/// "median [p5, p95]" in % (Markdown and LaTeX), or missing without values.
fn spread(s: &Summary) -> Cell {
    if s.n == 0 {
        return Cell::Missing;
    }
    Cell::Text(format!(
        "{:.1} [{:.1}, {:.1}]",
        s.p50 * 100.0,
        s.p5 * 100.0,
        s.p95 * 100.0
    ))
}

/// The median, p5 and p95 of a KPI as three CSV columns.
fn spread_csv(s: &Summary) -> [Cell; 3] {
    [s.p50, s.p5, s.p95].map(|x| Cell::Pct(x, false))
}

/// The column of "median [p5, p95]" (Markdown and LaTeX) and its three CSV
/// columns `<key>_median`, `<key>_p5`, `<key>_p95`.
fn spread_columns(title: &str, key: &str) -> [Column; 4] {
    let part = |p: &str| Column::new(title, &format!("{key}_{p}"), true).csv_only();
    [
        Column::new(title, key, false).text_only(),
        part("median"),
        part("p5"),
        part("p95"),
    ]
}

/// The distribution table: one row per set and hybrid.
pub fn distribution_table(sets: &[SetRun]) -> Table {
    let mut rows = Vec::new();
    for s in sets {
        for arch in [Arch::Mixed, Arch::Series, Arch::Parallel] {
            let [a, d, f] = s.summaries(arch);
            let mut row = vec![
                Cell::Text(s.set.label.clone()),
                Cell::Text(arch.name().into()),
                Cell::Int(a.n),
                Cell::Pct(s.s_tri_share(arch), false),
            ];
            for k in [&a, &d, &f] {
                row.push(spread(k));
                row.extend(spread_csv(k));
            }
            rows.push(row);
        }
    }
    Table {
        caption: "KPI distributions over sets of generated missions: median [5th, 95th \
                  percentile] in %"
            .into(),
        columns: [
            Column::new("set", "set", false),
            Column::new("arch", "arch", false),
            Column::new("missions", "missions", true),
            Column::new("S▲ reachable %", "s_tri_reachable_pct", true),
        ]
        .into_iter()
        .chain(spread_columns("ΔH2_add %", "dh2_add_pct"))
        .chain(spread_columns("ΔH2 %", "dh2_pct"))
        .chain(spread_columns("f_x %", "f_x_pct"))
        .collect(),
        rows,
    }
}
