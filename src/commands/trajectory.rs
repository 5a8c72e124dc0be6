//! `h2hev front --trajectories/--weight` and `h2hev plot trajectories`.

use crate::cli::{FrontArgs, ModelArgs};
use anyhow::{Context, Result};
use h2hev::evaluate::{candidates, ArchResult, Settings};
use h2hev::mission::Mission;
use h2hev::report::trajectory_plots::plot_folder;
use h2hev::simulate::Simulation;
use h2hev::trajectory::{
    compute, files, unique, Strategy, TraceInput, Trajectory, TrajectoryManifest,
};
use h2hev::vehicle::{Convention, VehicleParams};
use std::path::{Path, PathBuf};

/// The strategies of `--trajectories` and `--weight`, without repetitions.
pub fn requested(a: &FrontArgs) -> Vec<Strategy> {
    unique(a.trajectories.iter().chain(&a.weight).copied())
}

/// The trajectories of `strategies` on the front of `r` (the candidates
/// rebuilt with the same settings).
pub fn trace(
    params: &VehicleParams,
    mission: &Mission,
    base: &Simulation,
    settings: &Settings,
    r: &ArchResult,
    strategies: &[Strategy],
) -> Result<Vec<Trajectory>> {
    let set = candidates(params, mission, r.arch, &settings.candidates)?;
    anyhow::ensure!(
        set.len() == r.candidates,
        "{}, {}: rebuilt {} candidates, the front had {}",
        mission.name,
        r.arch,
        set.len(),
        r.candidates
    );
    let input = TraceInput {
        params,
        mission,
        arch: r.arch,
        set: &set,
        dp: &settings.dp,
        nox_0_g: base.nox_g,
    };
    Ok(compute(&input, &r.front, strategies)?)
}

/// Writes the trajectories of one mission into `<out>/trajectories/`.
pub fn write(
    out: &Path,
    model: &ModelArgs,
    mission: &Mission,
    base: &Simulation,
    trajectories: &[Trajectory],
) -> Result<()> {
    let vehicle = match &model.vehicle {
        Some(v) => {
            Some(std::fs::canonicalize(v).with_context(|| format!("resolving {}", v.display()))?)
        }
        None => None,
    };
    let manifest = TrajectoryManifest {
        mission: mission.name.clone(),
        dt_s: mission.dt_s,
        stages: mission.len(),
        vehicle,
        convention: model.convention.unwrap_or(Convention::Fair),
        h2_0_g: base.h2_g,
        nox_0_g: base.nox_g,
        trajectories: Vec::new(),
    };
    let dir = out.join("trajectories");
    let written = files::write(&dir, manifest, trajectories)?;
    eprintln!(
        "wrote {} trajectory files into {}",
        written.len(),
        dir.display()
    );
    Ok(())
}

/// `h2hev plot trajectories DIR --out OUT`: the figures of every mission in DIR.
pub fn plot(
    dir: &Path,
    out: &Path,
    vehicle: Option<PathBuf>,
    convention: Option<Convention>,
) -> Result<()> {
    let folders = files::read(dir)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut n = 0;
    for f in &folders {
        let m = &f.manifest;
        let raw = match vehicle.as_ref().or(m.vehicle.as_ref()) {
            Some(p) => VehicleParams::load(p)
                .with_context(|| format!("the vehicle of the trajectories of {}", m.mission))?,
            None => VehicleParams::default(),
        };
        let params = convention.unwrap_or(m.convention).apply(&raw);
        n += plot_folder(f, &params.engine, out)?.len();
    }
    eprintln!(
        "wrote {n} figure files (SVG and PNG) into {}",
        out.display()
    );
    Ok(())
}
