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

/// Evaluates every mission of a set (in parallel); a mission or a hybrid
/// that fails is recorded and the others go on.
pub fn run_set(
    params: &VehicleParams,
    settings: &Settings,
    set: &MissionSet,
) -> Result<SetRun, PaperError> {
    let inputs = collect_inputs(std::slice::from_ref(&set.dir))?.missions;
    let results: Vec<_> = inputs
        .par_iter()
        .map(|m| (m.id.clone(), one(params, settings, &m.path)))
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

fn spread(s: &Summary) -> String {
    if s.n == 0 {
        return "–".into();
    }
    format!(
        "{:.1} [{:.1}, {:.1}]",
        s.p50 * 100.0,
        s.p5 * 100.0,
        s.p95 * 100.0
    )
}

/// The distribution table: one row per set and hybrid.
pub fn distribution_table(sets: &[SetRun]) -> Table {
    let mut rows = Vec::new();
    for s in sets {
        for arch in [Arch::Mixed, Arch::Series, Arch::Parallel] {
            let [a, d, f] = s.summaries(arch);
            rows.push(vec![
                Cell::Text(s.set.label.clone()),
                Cell::Text(arch.name().into()),
                Cell::Int(a.n),
                Cell::Pct(s.s_tri_share(arch), false),
                Cell::Text(spread(&a)),
                Cell::Text(spread(&d)),
                Cell::Text(spread(&f)),
            ]);
        }
    }
    Table {
        caption: "KPI distributions over sets of generated missions: median [5th, 95th \
                  percentile] in %"
            .into(),
        columns: vec![
            Column::new("set", "set", false),
            Column::new("arch", "arch", false),
            Column::new("missions", "missions", true),
            Column::new("S▲ reachable %", "s_tri_reachable_pct", true),
            Column::new("ΔH2_add %", "dh2_add_pct_median_p5_p95", false),
            Column::new("ΔH2 %", "dh2_pct_median_p5_p95", false),
            Column::new("f_x %", "f_x_pct_median_p5_p95", false),
        ],
        rows,
    }
}
