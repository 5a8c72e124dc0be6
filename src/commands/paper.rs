//! `h2hev paper`.

use super::{progress, raw_params, settings_from};
use crate::cli::{InputArgs, PaperArgs};
use anyhow::{Context, Result};
use h2hev::paper::{
    paper_cycles, read_index, run_paper, run_set, run_summary, select_urban, set_size, urban_cycle,
    write_report, Before, MissionSet, PaperError, PaperStudy, URBAN_RULE,
};
use h2hev::vehicle::Convention;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

fn print_pick(index: &Path) -> Result<ExitCode> {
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
    Ok(ExitCode::SUCCESS)
}

/// The mission sets to report, skipping those given as "none".
fn mission_sets(a: &PaperArgs) -> Result<Vec<MissionSet>> {
    let mut sets = Vec::new();
    for (key, label, dir) in [
        ("urban_set", "urban missions (Monaco)", &a.urban_set),
        ("pass_set", "Andorra pass missions", &a.pass_set),
    ] {
        if dir.as_os_str() == "none" {
            continue;
        }
        anyhow::ensure!(
            dir.is_dir(),
            "--{} {}: no such folder; run from the repository root, give the folder, or pass `none`",
            key.replace('_', "-"),
            dir.display()
        );
        sets.push(MissionSet {
            key: key.into(),
            label: label.into(),
            dir: dir.clone(),
        });
    }
    Ok(sets)
}

pub fn run(a: PaperArgs) -> Result<ExitCode> {
    if let Some(index) = &a.select_urban {
        return print_pick(index);
    }
    let t0 = Instant::now();
    let convention = a.model.convention.unwrap_or(Convention::Paper);
    let raw = raw_params(&a.model)?;
    let params = convention.apply(&raw);
    let settings = settings_from(&a.model, &a.grid)?;
    let before = a.before.as_deref().map(Before::read).transpose()?;
    let sets = mission_sets(&a)?;
    let urban = match &a.urban {
        Some(p) => super::load_cycle(p, &InputArgs { vehicle_id: None })?,
        None => urban_cycle().context("reading the built-in urban cycle")?,
    };
    let cycles = paper_cycles(urban)?;
    let runs = cycles.len() * (1 + usize::from(!a.no_other_convention));
    let missions = sets.iter().map(set_size).sum::<Result<usize, _>>()?;
    let bar = progress::bar((runs + missions) as u64, "cycles and missions");
    let on_cycle = |run: &_| {
        bar.inc(1);
        progress::line(&bar, format!("paper: {}", run_summary(run)));
    };
    let on_mission = |id: &str| {
        bar.inc(1);
        bar.set_message(id.to_string());
    };
    let main = run_paper(&params, convention, &settings, &cycles, &on_cycle)?;
    let fair = if a.no_other_convention {
        None
    } else {
        let other = match convention {
            Convention::Paper => Convention::Fair,
            Convention::Fair => Convention::Paper,
        };
        progress::line(
            &bar,
            format!("paper: the same cycles under the {other} convention"),
        );
        Some(run_paper(
            &other.apply(&raw),
            other,
            &settings,
            &cycles,
            &on_cycle,
        )?)
    };
    let sets = sets
        .iter()
        .map(|s| {
            progress::line(
                &bar,
                format!("paper: mission set {} ({})", s.label, s.dir.display()),
            );
            run_set(&params, &settings, s, &on_mission)
        })
        .collect::<Result<Vec<_>, _>>()?;
    bar.finish_and_clear();
    let study = PaperStudy {
        main,
        fair,
        sets,
        before,
        wall_s: t0.elapsed().as_secs_f64(),
    };
    let command = std::iter::once("h2hev".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let files = write_report(&study, &a.out, &command)?;
    eprintln!(
        "paper: wrote {} files into {} ({:.1} s)",
        files.len(),
        a.out.display(),
        study.wall_s
    );
    println!("{}", a.out.join("README.md").display());
    Ok(ExitCode::SUCCESS)
}
