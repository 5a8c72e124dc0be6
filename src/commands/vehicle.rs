//! `h2hev vehicle`.

use crate::cli::VehicleCommand;
use anyhow::{Context, Result};
use h2hev::vehicle::{VehicleParams, VehicleSpec};
use std::process::ExitCode;

pub fn run(c: VehicleCommand) -> Result<ExitCode> {
    match c {
        VehicleCommand::Dump { out } => {
            let text = VehicleSpec::default().to_documented_toml();
            match out {
                Some(p) => {
                    std::fs::write(&p, text).with_context(|| format!("writing {}", p.display()))?
                }
                None => print!("{text}"),
            }
        }
        VehicleCommand::Check { file } => {
            let p = VehicleParams::load(&file)?;
            println!(
                "{}: valid (masses base/parallel/series/mixed {}/{}/{}/{} kg, engine {:.0} kW, battery {} Ah)",
                file.display(),
                p.masses.base_kg,
                p.masses.parallel_kg,
                p.masses.series_kg,
                p.masses.mixed_kg,
                p.engine.spec().rated_power_w / 1e3,
                p.battery.capacity_ah
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
