//! `h2hev paper`.

use super::{load_params, settings_from};
use crate::cli::PaperArgs;
use anyhow::{Context, Result};
use h2hev::cycle::Cycle;
use h2hev::paper::{
    paper_cycles, read_index, run_paper, run_summary, select_urban, urban_cycle, write_report,
    PaperError, URBAN_RULE,
};
use h2hev::vehicle::Convention;
use std::process::ExitCode;

pub fn run(a: PaperArgs) -> Result<ExitCode> {
    if let Some(index) = &a.select_urban {
        let entries = read_index(index)?;
        let pick = select_urban(&entries).ok_or_else(|| PaperError::NoUrbanMission {
            path: index.display().to_string(),
        })?;
        eprintln!("rule: {URBAN_RULE}");
        eprintln!(
            "picked {} of {} missions: {:.0} s, {:.1} km, {:.1} m ascent, {:.2} m/km",
            pick.mission_id,
            entries.len(),
            pick.duration_s,
            pick.distance_m / 1e3,
            pick.elevation_gain_m,
            pick.gain_per_km()
        );
        println!("{}", pick.mission_id);
        return Ok(ExitCode::SUCCESS);
    }
    let params = load_params(&a.model, Convention::Paper)?;
    let settings = settings_from(&a.model, &a.grid)?;
    let urban = match &a.urban {
        Some(p) => Cycle::read_csv(p)?,
        None => urban_cycle().context("reading the built-in urban cycle")?,
    };
    let cycles = paper_cycles(urban)?;
    let res = run_paper(&params, &settings, &cycles, &|run| {
        eprintln!("paper: {}", run_summary(run));
    })?;
    let command = std::iter::once("h2hev".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let files = write_report(&res, &a.out, &command)?;
    eprintln!(
        "paper: wrote {} files into {} ({:.1} s)",
        files.len(),
        a.out.display(),
        res.wall_s
    );
    println!("{}", a.out.join("README.md").display());
    Ok(ExitCode::SUCCESS)
}
