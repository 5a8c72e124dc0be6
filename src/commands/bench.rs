//! `h2hev bench`: DP throughput and front wall time on WLTC, or the DPM example.

use super::print_json;
use crate::cli::{BenchArgs, BenchProblem};
use anyhow::{Context, Result};
use h2hev::bench::dpm_hev::run_dpm_hev;
use h2hev::bench::memory::peak_rss_mib;
use h2hev::cycle::standard::standard_cycles;
use h2hev::evaluate::{candidates, evaluate_arch, Settings};
use h2hev::mission::Mission;
use h2hev::ocp::solve_weights;
use h2hev::pareto::{first_ladder, reference_weight};
use h2hev::simulate::simulate_base;
use h2hev::study::inputs::collect_inputs;
use h2hev::study::run::evaluate_input;
use h2hev::vehicle::{Arch, VehicleParams};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Serialize)]
struct BenchResult {
    cycle: String,
    arch: Arch,
    repeat: usize,
    threads: usize,
    /// The copy of the DP hot loop this CPU runs (avx512, avx2, baseline).
    kernel: &'static str,
    soc_points: usize,
    candidates: usize,
    transitions_per_solve: u64,
    /// Σ transitions / wall of the weights one core solves together in the
    /// front's λ_N ladder (`family_weights` of them, one backward pass).
    transitions_per_s_per_core: f64,
    family_weights: usize,
    family_wall_s: f64,
    /// Transitions / wall of one weight solved alone.
    single_weight_transitions_per_s_per_core: f64,
    solve_wall_s: f64,
    front_points: usize,
    front_wall_s: f64,
    front_wall_s_all: Vec<f64>,
    /// The study-throughput set (null when not run).
    study: Option<StudyThroughput>,
    /// Peak resident memory of the whole run, MiB (null where unknown).
    peak_rss_mib: Option<f64>,
}

/// Missions per minute of the study path: read the cycle, base vehicle,
/// mixed front and KPI rows, missions in parallel on all threads, once.
#[derive(Serialize)]
struct StudyThroughput {
    set: String,
    missions: usize,
    wall_s: f64,
    missions_per_min: f64,
}

/// [`StudyThroughput`] of the first `n` missions (by id) of `dir`.
fn study_throughput(
    dir: &Path,
    n: usize,
    params: &VehicleParams,
    settings: &Settings,
) -> Result<StudyThroughput> {
    let mut missions = collect_inputs(&[dir.to_path_buf()])
        .with_context(|| {
            format!(
                "the study-throughput set {} (give another with --study-set DIR, or --study-missions 0)",
                dir.display()
            )
        })?
        .missions;
    missions.sort_by(|a, b| a.id.cmp(&b.id));
    anyhow::ensure!(
        missions.len() >= n,
        "the study-throughput set {} holds {} missions, fewer than --study-missions {n}",
        dir.display(),
        missions.len()
    );
    missions.truncate(n);
    let t = Instant::now();
    let failed: Vec<String> = missions
        .par_iter()
        .filter_map(|m| {
            evaluate_input(m, params, &[Arch::Mixed], settings, &Default::default())
                .err()
                .map(|e| format!("{}: {e}", m.id))
        })
        .collect();
    let wall_s = t.elapsed().as_secs_f64();
    anyhow::ensure!(
        failed.is_empty(),
        "missions of the study-throughput set failed: {}",
        failed.join("; ")
    );
    Ok(StudyThroughput {
        set: dir.display().to_string(),
        missions: n,
        wall_s,
        missions_per_min: n as f64 * 60.0 / wall_s,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median wall time of `repeat` runs of `f`, and what the last run returned.
fn timed<T>(repeat: usize, mut f: impl FnMut() -> Result<T>) -> Result<(f64, T)> {
    let mut walls = Vec::with_capacity(repeat);
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        last = Some(f()?);
        walls.push(t.elapsed().as_secs_f64());
    }
    let last = last.context("no benchmark run")?;
    Ok((median(walls), last))
}

pub fn run(a: BenchArgs) -> Result<ExitCode> {
    if let Some(BenchProblem::DpmHev { nx, nu, json }) = a.problem {
        let r = run_dpm_hev(nx, nu)?;
        if json || a.json {
            print_json(&r)?;
        } else {
            println!(
                "dpm-hev (JN10-15, Nx = {nx}, Nu = {nu}, DPM conventions): fuel fwd {:.6} kg, J0 {:.6} kg, final SoC {:.5}, wall {:.3} s",
                r.fuel_fwd_kg, r.j0_kg, r.final_soc, r.wall_s
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let repeat = a.repeat.max(1);
    let params = VehicleParams::default();
    let settings = Settings::standard();
    let cycle = standard_cycles()?
        .into_iter()
        .find(|c| c.name == "wltc_class3b")
        .context("the WLTC cycle is missing from the standard cycles")?;
    let mission = Mission::from_cycle(&cycle, &settings.grade())?;
    let base = simulate_base(&params, &mission)?;
    let set = candidates(&params, &mission, Arch::Mixed, &settings.candidates)?;
    let weight = reference_weight(base.h2_g, base.nox_g);
    let dp = |weights: &[f64]| -> Result<u64> {
        let points = solve_weights(&set, &params.battery, mission.dt_s, &settings.dp, weights)?;
        Ok(points.iter().map(|q| q.transitions).sum())
    };
    let (solve_wall_s, transitions) = timed(repeat, || dp(&[weight]))?;
    // The front's first ladder, cut into one contiguous family per thread.
    let ladder = first_ladder(weight);
    let family = &ladder[..ladder.len().div_ceil(rayon::current_num_threads())];
    let (family_wall_s, family_transitions) = timed(repeat, || dp(family))?;
    let mut front_s = Vec::new();
    let mut points = 0;
    for _ in 0..repeat {
        let r = evaluate_arch(&params, &mission, &base, Arch::Mixed, &settings)?;
        front_s.push(r.wall_s);
        points = r.front.points.len();
    }
    let study = match a.study_missions {
        0 => None,
        n => Some(study_throughput(&a.study_set, n, &params, &settings)?),
    };
    let r = BenchResult {
        cycle: mission.name.clone(),
        arch: Arch::Mixed,
        repeat,
        threads: rayon::current_num_threads(),
        kernel: h2hev::dp::vector_width(),
        soc_points: h2hev::ocp::soc_grid(&params.battery, &settings.dp)?.len(),
        candidates: set.len(),
        transitions_per_solve: transitions,
        transitions_per_s_per_core: family_transitions as f64 / family_wall_s,
        family_weights: family.len(),
        family_wall_s,
        single_weight_transitions_per_s_per_core: transitions as f64 / solve_wall_s,
        solve_wall_s,
        front_points: points,
        front_wall_s: median(front_s.clone()),
        front_wall_s_all: front_s,
        study,
        peak_rss_mib: peak_rss_mib(),
    };
    if a.json {
        print_json(&r)?;
    } else {
        println!(
            "DP on {} ({}, {} SoC points, {} candidates, {} loop), medians of {repeat}:",
            r.cycle, r.arch, r.soc_points, r.candidates, r.kernel
        );
        println!(
            "  {:.3e} transitions/s/core: {} weights of the front's ladder in one pass on one core, {:.3} s",
            r.transitions_per_s_per_core, r.family_weights, r.family_wall_s
        );
        println!(
            "  {:.3e} transitions/s/core: one weight alone, {:.3} s per solve of {:.3e} transitions",
            r.single_weight_transitions_per_s_per_core, r.solve_wall_s, r.transitions_per_solve as f64
        );
        println!(
            "full mixed front with KPIs: {:.3} s median on {} threads ({} points)",
            r.front_wall_s, r.threads, r.front_points
        );
        if let Some(s) = &r.study {
            println!(
                "study: {:.1} missions/min ({} missions of {}, mixed, {:.1} s on {} threads)",
                s.missions_per_min, s.missions, s.set, s.wall_s, r.threads
            );
        }
        if let Some(m) = r.peak_rss_mib {
            println!("peak resident memory: {m:.0} MiB");
        }
    }
    Ok(ExitCode::SUCCESS)
}
