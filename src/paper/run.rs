//! Running the study: the base vehicle and the three hybrids per cycle,
//! with the front refined at the base vehicle's NOx.

use super::*;
use crate::cycle::{standard, Cycle, CycleError};
use crate::evaluate::{evaluate_arch, ArchResult, Settings};
use crate::mission::{Features, Mission};

use crate::pareto::pareto_points;
use crate::simulate::simulate_base;

use crate::parallel::try_map;
use crate::study::fnv1a64_hex;
use crate::vehicle::{Arch, Convention, VehicleParams};
use serde::Serialize;
use std::time::Instant;

/// The base vehicle on one cycle.
#[derive(Clone, Debug, Serialize)]
pub struct BaseSummary {
    /// H2₀, g.
    pub h2_g: f64,
    /// NOx₀, g.
    pub nox_g: f64,
    /// H2₀ per distance, kg/100 km.
    pub h2_kg_per_100km: f64,
    /// NOx₀ per distance, mg/km.
    pub nox_mg_per_km: f64,
}

/// Everything computed on one cycle.
#[derive(Clone, Debug, Serialize)]
pub struct CycleRun {
    /// Which cycle.
    pub which: PaperCycle,
    /// The cycle's name (file stem).
    pub name: String,
    /// FNV-1a 64-bit hash of the cycle as written by [`Cycle::to_csv_string`].
    pub cycle_fnv1a64: String,
    /// `source` metadata of the cycle.
    pub source: String,
    /// Mission features.
    pub features: Features,
    /// The base vehicle.
    pub base: BaseSummary,
    /// One result per hybrid, in [`Arch::HYBRIDS`] order.
    #[serde(skip)]
    pub archs: Vec<ArchResult>,
    /// Wall time of the cycle (base and all hybrids), s.
    pub wall_s: f64,
}

impl CycleRun {
    /// The result of one hybrid.
    pub fn arch(&self, arch: Arch) -> Option<&ArchResult> {
        self.archs.iter().find(|r| r.arch == arch)
    }

    /// H2 at NOx = NOx₀ (S⁻⁻), g; the base vehicle's H2₀ for [`Arch::Base`].
    pub fn h2_equal_nox_g(&self, arch: Arch) -> Option<f64> {
        if arch == Arch::Base {
            return Some(self.base.h2_g);
        }
        self.arch(arch).map(|r| r.kpis.h2_equal_nox_g)
    }

    /// NOx/NOx₀ of the two front points that S⁻⁻ is interpolated between
    /// (None for the base vehicle or when NOx₀ is outside the front).
    pub fn equal_nox_bracket(&self, arch: Arch) -> Option<(f64, f64)> {
        let r = self.arch(arch)?;
        let f = pareto_points(&r.front.points);
        let nox = self.base.nox_g;
        let i = f.iter().position(|p| p.nox_g >= nox)?;
        let lo = if i == 0 { f[0] } else { f[i - 1] };
        Some((lo.nox_g / nox, f[i].nox_g / nox))
    }

    /// Whether NOx₀ lies outside the front's NOx range, so S⁻⁻ is an end of
    /// the front rather than an interpolation (false for the base vehicle).
    pub fn equal_nox_clamped(&self, arch: Arch) -> bool {
        self.arch(arch).is_some_and(|r| {
            let f = pareto_points(&r.front.points);
            let (lo, hi) = (f[0].nox_g, f[f.len() - 1].nox_g);
            !(lo..=hi).contains(&self.base.nox_g)
        })
    }
}

/// The value of a comparison on a cycle: H2_a(S⁻⁻)/H2_b(S⁻⁻) − 1.
pub fn compare(run: &CycleRun, c: Comparison) -> Option<f64> {
    Some(run.h2_equal_nox_g(c.a)? / run.h2_equal_nox_g(c.b)? - 1.0)
}

/// The results of the whole study.
#[derive(Clone, Debug)]
pub struct PaperResults {
    /// One run per cycle, in [`PaperCycle::ALL`] order.
    pub runs: Vec<CycleRun>,
    /// The numerical settings.
    pub settings: Settings,
    /// The vehicle parameters (with the convention applied).
    pub params: VehicleParams,
    /// The modelling convention.
    pub convention: Convention,
    /// Total wall time, s.
    pub wall_s: f64,
}

/// Everything a report shows: the study under the paper's convention, the
/// same under the fair one, the mission-set distributions and an earlier
/// report's numbers.
#[derive(Clone, Debug)]
pub struct PaperStudy {
    /// The main results.
    pub main: PaperResults,
    /// The same cycles under the other convention.
    pub fair: Option<PaperResults>,
    /// Distributions over mission sets.
    pub sets: Vec<SetRun>,
    /// An earlier report's numbers.
    pub before: Option<Before>,
    /// Wall time of everything, s.
    pub wall_s: f64,
}

impl PaperResults {
    /// The run of one cycle.
    pub fn run(&self, which: PaperCycle) -> Option<&CycleRun> {
        self.runs.iter().find(|r| r.which == which)
    }
}

/// The cycles of the study: WLTC, the given urban cycle, and the standard
/// real-driving, mountain and highway cycles.
pub fn paper_cycles(urban: Cycle) -> Result<Vec<(PaperCycle, Cycle)>, CycleError> {
    Ok(vec![
        (PaperCycle::Wltc, standard::wltc_class3b()?),
        (PaperCycle::Urban, urban),
        (PaperCycle::RealDriving, standard::real_driving()?),
        (PaperCycle::Mountain, standard::mountain()?),
        (PaperCycle::Highway, standard::highway()?),
    ])
}

/// Evaluates the base vehicle and the three hybrids on one cycle.
pub fn run_cycle(
    params: &VehicleParams,
    settings: &Settings,
    which: PaperCycle,
    cycle: &Cycle,
) -> Result<CycleRun, PaperError> {
    let t0 = Instant::now();
    let mission = Mission::from_cycle(cycle, &settings.grade())?;
    let base = simulate_base(params, &mission)?;
    // The hybrids are independent: in parallel (the root finding for S▲ inside
    // one front is sequential, so this is what keeps both cores busy).
    let archs = try_map(&Arch::HYBRIDS, |&a| {
        evaluate_arch(params, &mission, &base, a, settings)
    })?;
    Ok(CycleRun {
        which,
        name: cycle.name.clone(),
        cycle_fnv1a64: fnv1a64_hex(cycle.to_csv_string().as_bytes()),
        source: cycle.metadata_value("source").unwrap_or("").to_string(),
        features: mission.features.clone(),
        base: BaseSummary {
            h2_g: base.h2_g,
            nox_g: base.nox_g,
            h2_kg_per_100km: base.h2_kg_per_100km,
            nox_mg_per_km: base.nox_mg_per_km,
        },
        archs,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// Runs the study on the given cycles; `params` follow `convention`;
/// `progress` is called after each cycle.
pub fn run_paper(
    params: &VehicleParams,
    convention: Convention,
    settings: &Settings,
    cycles: &[(PaperCycle, Cycle)],
    progress: &dyn Fn(&CycleRun),
) -> Result<PaperResults, PaperError> {
    let t0 = Instant::now();
    let mut runs = Vec::with_capacity(cycles.len());
    for (which, cycle) in cycles {
        let run = run_cycle(params, settings, *which, cycle)?;
        progress(&run);
        runs.push(run);
    }
    Ok(PaperResults {
        runs,
        settings: settings.clone(),
        params: params.clone(),
        convention,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

// ---------------------------------------------------------------------------
// Tables
// ---------------------------------------------------------------------------
