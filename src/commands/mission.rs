//! `h2hev mission`.

use super::{load_cycle, print_json_list};
use crate::cli::MissionArgs;
use anyhow::{Context, Result};
use h2hev::cycle::GradeOptions;
use h2hev::mission::rde::RdeCheck;
use h2hev::mission::{Features, Mission};
use serde::Serialize;
use std::process::ExitCode;

#[derive(Serialize)]
struct Row<'a> {
    mission: &'a str,
    file: String,
    #[serde(flatten)]
    features: &'a Features,
    #[serde(skip_serializing_if = "Option::is_none")]
    rde: Option<RdeCheck>,
}

pub fn run(a: MissionArgs) -> Result<ExitCode> {
    let opts = GradeOptions {
        window_m: a.grade_window_m,
        ..GradeOptions::default()
    };
    let mut missions = Vec::new();
    let mut checks = Vec::new();
    for f in &a.files {
        let c = load_cycle(f, &a.input)?;
        let context = || format!("building the mission of {}", f.display());
        missions.push(Mission::from_cycle(&c, &opts).with_context(context)?);
        if a.rde {
            checks.push(Some(RdeCheck::of_cycle(&c).with_context(context)?));
        } else {
            checks.push(None);
        }
    }
    let rows: Vec<Row> = missions
        .iter()
        .zip(&a.files)
        .zip(checks)
        .map(|((m, f), rde)| Row {
            mission: &m.name,
            file: f.display().to_string(),
            features: &m.features,
            rde,
        })
        .collect();
    if a.json {
        print_json_list(&rows)?;
        return Ok(ExitCode::SUCCESS);
    }
    print_features(&rows);
    for r in &rows {
        if let Some(check) = &r.rde {
            print_rde(r.mission, check);
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_features(rows: &[Row]) {
    println!(
        "{:<28} {:>8} {:>9} {:>7} {:>7} {:>5} {:>7} {:>8} {:>6} {:>5} {:>6} {:>6} {:>6}",
        "mission",
        "dur_s",
        "dist_km",
        "v_kmh",
        "vmov",
        "stops",
        "stand%",
        "gain_m",
        "maxg%",
        "RPA",
        "urb%",
        "rur%",
        "mwy%"
    );
    for r in rows {
        let f = r.features;
        println!(
            "{:<28} {:>8.0} {:>9.3} {:>7.1} {:>7.1} {:>5} {:>7.1} {:>8.1} {:>6.1} {:>5.3} {:>6.1} {:>6.1} {:>6.1}",
            r.mission,
            f.duration_s,
            f.distance_m / 1e3,
            f.mean_speed_kmh,
            f.mean_moving_speed_kmh,
            f.stops,
            f.standstill_share * 100.0,
            f.elevation_gain_m,
            f.max_grade_pct,
            f.rpa_mps2,
            f.urban_share * 100.0,
            f.rural_share * 100.0,
            f.motorway_share * 100.0
        );
    }
}

fn print_rde(mission: &str, check: &RdeCheck) {
    println!(
        "\nRDE trip rules, {mission}: {} of {} met",
        check.met, check.total
    );
    println!(
        "{:<40} {:>10} {:<9} {:<18} met",
        "rule", "value", "unit", "bound"
    );
    for r in &check.rules {
        let met = if r.met { "yes" } else { "no" };
        println!(
            "{:<40} {:>10.1} {:<9} {:<18} {met}",
            r.rule, r.value, r.unit, r.bound
        );
    }
}
