//! `h2hev simulate`.

use super::{load_mission, load_params, print_json};
use crate::cli::SimulateArgs;
use anyhow::{bail, Context, Result};
use h2hev::evaluate::Settings;
use h2hev::simulate::{simulate_base, write_trace};
use h2hev::vehicle::Arch;
use h2hev::vehicle::Convention;
use std::process::ExitCode;

pub fn run(a: SimulateArgs) -> Result<ExitCode> {
    if a.arch != Arch::Base {
        bail!("`simulate` runs the base vehicle only; the {} vehicle has controls to optimise: use `h2hev front {} --arch {}`", a.arch, a.file.display(), a.arch);
    }
    let params = load_params(&a.model, Convention::Fair)?;
    let mut settings = Settings::standard();
    settings.grade_window_m = a.model.grade_window_m;
    let mission = load_mission(&a.file, &a.input, &settings)?;
    let sim = simulate_base(&params, &mission)?;
    if let Some(t) = &a.trace {
        write_trace(&sim.trace, t).with_context(|| format!("writing the trace {}", t.display()))?;
    }
    if a.json {
        print_json(&sim)?;
    } else {
        println!(
            "{}: base vehicle, {:.3} km in {:.0} s: H2 {:.2} g ({:.3} kg/100 km), NOx {:.4} g ({:.2} mg/km)",
            sim.mission,
            sim.distance_m / 1e3,
            sim.duration_s,
            sim.h2_g,
            sim.h2_kg_per_100km,
            sim.nox_g,
            sim.nox_mg_per_km
        );
    }
    Ok(ExitCode::SUCCESS)
}
