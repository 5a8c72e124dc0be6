//! `h2hev front`.

use super::{load_mission, load_params, print_json_list, progress, settings_from, trajectory};
use crate::cli::FrontArgs;
use anyhow::{Context, Result};
use h2hev::evaluate::{evaluate_arch, ArchResult, Settings};
use h2hev::kpi::Kpis;
use h2hev::mission::Mission;
use h2hev::report::figure::write_figure;
use h2hev::report::plots::FrontSeries;
use h2hev::report::tradeoff::Tradeoff;
use h2hev::simulate::{simulate_base, Simulation};
use h2hev::study::front_file_name;
use h2hev::trajectory::Trajectory;
use h2hev::vehicle::Convention;
use h2hev::vehicle::{Arch, VehicleParams};
use indicatif::ProgressBar;
use serde::Serialize;
use std::process::ExitCode;

/// Parses `mixed|series|parallel|all` or a comma-separated list.
pub fn parse_archs(s: &str) -> Result<Vec<Arch>> {
    if s == "all" {
        return Ok(Arch::HYBRIDS.to_vec());
    }
    let archs = s
        .split(',')
        .map(|x| x.trim().parse::<Arch>().map_err(anyhow::Error::msg))
        .collect::<Result<Vec<_>>>()?;
    if let Some(a) = archs.iter().find(|a| **a == Arch::Base) {
        anyhow::bail!(
            "--arch {a}: the base vehicle has no front; choose mixed, series, parallel or all"
        );
    }
    Ok(archs)
}

#[derive(Serialize)]
struct PointJson {
    weight: f64,
    h2_g: f64,
    nox_g: f64,
    h2_norm: f64,
    nox_norm: f64,
    final_soc: f64,
    j0_g: f64,
    forward_cost_g: f64,
}

#[derive(Serialize)]
struct FrontJson<'a> {
    mission: &'a str,
    arch: Arch,
    #[serde(flatten)]
    kpis: &'a Kpis,
    points: Vec<PointJson>,
    candidates: usize,
    transitions: u64,
    wall_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    convergence: Option<Convergence>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trajectories: Option<Vec<Trajectory>>,
}

/// KPI changes (percentage points) when every grid is refined by 2.
#[derive(Serialize, Clone, Copy)]
struct Convergence {
    dh2_add_pp: f64,
    dh2_pp: f64,
    f_x_pp: f64,
    equal_nox_saving_pp: f64,
    max_pp: f64,
}

impl Convergence {
    fn between(a: &Kpis, b: &Kpis) -> Self {
        let d = |x: f64, y: f64| (x - y).abs() * 100.0;
        let c = [
            d(a.dh2_add, b.dh2_add),
            d(a.dh2, b.dh2),
            d(a.f_x, b.f_x),
            d(a.equal_nox_h2_saving, b.equal_nox_h2_saving),
        ];
        Self {
            dh2_add_pp: c[0],
            dh2_pp: c[1],
            f_x_pp: c[2],
            equal_nox_saving_pp: c[3],
            max_pp: c.iter().copied().fold(0.0, f64::max),
        }
    }
}

fn to_json<'a>(m: &'a Mission, r: &'a ArchResult, conv: Option<Convergence>) -> FrontJson<'a> {
    let k = &r.kpis;
    FrontJson {
        mission: &m.name,
        arch: r.arch,
        kpis: k,
        points: r
            .front
            .points
            .iter()
            .map(|p| {
                let (h2_norm, nox_norm) = p.normalised(k.h2_0_g, k.nox_0_g);
                PointJson {
                    weight: p.weight,
                    h2_g: p.h2_g,
                    nox_g: p.nox_g,
                    h2_norm,
                    nox_norm,
                    final_soc: p.final_soc,
                    j0_g: p.j0_g,
                    forward_cost_g: p.forward_cost_g,
                }
            })
            .collect(),
        candidates: r.candidates,
        transitions: r.transitions,
        wall_s: r.wall_s,
        convergence: conv,
        trajectories: None,
    }
}

fn solve(
    params: &VehicleParams,
    m: &Mission,
    base: &Simulation,
    arch: Arch,
    s: &Settings,
    conv: bool,
    bar: &ProgressBar,
) -> Result<(ArchResult, Option<Convergence>)> {
    bar.set_message(arch.name());
    let r = evaluate_arch(params, m, base, arch, s)?;
    bar.inc(1);
    let c = if conv {
        bar.set_message(format!("{arch} on the refined grid"));
        let fine = evaluate_arch(params, m, base, arch, &s.refined())?;
        bar.inc(1);
        Some(Convergence::between(&r.kpis, &fine.kpis))
    } else {
        None
    };
    Ok((r, c))
}

pub fn run(a: FrontArgs) -> Result<ExitCode> {
    let archs = parse_archs(&a.arch)?;
    let strategies = trajectory::requested(&a);
    let params = load_params(&a.model, Convention::Fair)?;
    let settings = settings_from(&a.model, &a.grid)?;
    let mission = load_mission(&a.file, &a.input, &settings)?;
    let base = simulate_base(&params, &mission)?;
    let steps = 1 + usize::from(a.check_convergence) + usize::from(!strategies.is_empty());
    let bar = progress::bar((archs.len() * steps) as u64, "solves");
    let results = archs
        .iter()
        .map(|&arch| {
            solve(
                &params,
                &mission,
                &base,
                arch,
                &settings,
                a.check_convergence,
                &bar,
            )
        })
        .collect::<Result<Vec<_>>>();
    if strategies.is_empty() {
        bar.finish_and_clear();
    }
    let results = results?;
    let mut json: Vec<FrontJson> = results
        .iter()
        .map(|(r, c)| to_json(&mission, r, *c))
        .collect();
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (r, _) in &results {
            let p = dir.join(front_file_name(&mission.name, r.arch));
            std::fs::write(&p, r.front.to_csv(base.h2_g, base.nox_g))
                .with_context(|| format!("writing {}", p.display()))?;
        }
        let series: Vec<FrontSeries> = results
            .iter()
            .map(|(r, _)| FrontSeries::from_front(r.arch, &r.front, base.h2_g, base.nox_g))
            .collect();
        let fig = Tradeoff::new(format!("H2–NOx trade-off on {}", mission.name), series)?;
        write_figure(&dir.join(format!("{}_tradeoff", mission.name)), &fig)?;
        let p = dir.join(format!("{}_fronts.json", mission.name));
        let tagged: Vec<_> = json.iter().map(super::Versioned::new).collect();
        std::fs::write(&p, serde_json::to_string_pretty(&tagged)?)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if !strategies.is_empty() {
        let mut all = Vec::new();
        for ((r, _), j) in results.iter().zip(&mut json) {
            bar.set_message(format!("{} trajectories", r.arch));
            let t = trajectory::trace(&params, &mission, &base, &settings, r, &strategies);
            bar.inc(1);
            let t = t?;
            all.extend(t.iter().cloned());
            j.trajectories = a.json.then_some(t);
        }
        bar.finish_and_clear();
        if let Some(dir) = &a.out {
            trajectory::write(dir, &a.model, &mission, &base, &all)?;
        }
    }
    if a.json {
        print_json_list(&json)?;
    } else {
        print_summary(&mission, &base, &json);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(m: &Mission, base: &Simulation, fronts: &[FrontJson]) {
    println!(
        "{}: base H2₀ = {:.2} g, NOx₀ = {:.4} g over {:.2} km",
        m.name,
        base.h2_g,
        base.nox_g,
        base.distance_m / 1e3
    );
    println!(
        "{:<9} {:>7} {:>9} {:>9} {:>8} {:>8} {:>7} {:>11} {:>7}",
        "arch", "points", "H2★ g", "NOx■ g", "ΔH2_add", "ΔH2", "f_x", "S⁻⁻ saving", "wall s"
    );
    for f in fronts {
        let k = f.kpis;
        let mark = if k.s_tri_reachable { " " } else { "■" };
        println!(
            "{:<9} {:>7} {:>9.2} {:>9.5} {:>7.1}%{} {:>6.1}%{} {:>6.1}% {:>10.1}% {:>7.2}",
            f.arch.name(),
            f.points.len(),
            k.h2_star_g,
            k.nox_min_g,
            k.dh2_add * 100.0,
            mark,
            k.dh2 * 100.0,
            mark,
            k.f_x * 100.0,
            k.equal_nox_h2_saving * 100.0,
            f.wall_s
        );
        if let Some(c) = f.convergence {
            println!(
                "          refined grid moves ΔH2_add {:.2} pp, ΔH2 {:.2} pp, f_x {:.2} pp, S⁻⁻ saving {:.2} pp (max {:.2} pp)",
                c.dh2_add_pp, c.dh2_pp, c.f_x_pp, c.equal_nox_saving_pp, c.max_pp
            );
        }
    }
}
