//! Implementations of the commands: load inputs, call the library, print.

mod analyse;
mod bench;
mod calibrate;
mod cycles;
mod front;
mod mission;
mod network;
mod paper;
mod plot;
mod progress;
mod simulate;
mod study;
mod table;
mod trajectory;
mod vehicle;

use crate::cli::{Cli, Command, GridArgs, InputArgs, ModelArgs};
use anyhow::{Context, Result};
use h2hev::cycle::{read_cycle, Cycle, ReadOptions};
use h2hev::evaluate::Settings;
use h2hev::mission::Mission;
use h2hev::vehicle::{Convention, VehicleParams};
use std::path::Path;
use std::process::ExitCode;

/// Runs a parsed command line; the exit code says whether everything succeeded.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Cycles(c) => cycles::run(c),
        Command::Network(c) => network::run(c),
        Command::Mission(a) => mission::run(a),
        Command::Vehicle(c) => vehicle::run(c),
        Command::Simulate(a) => simulate::run(a),
        Command::Front(a) => front::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Study(a) => study::run(a),
        Command::Table(a) => table::run(a),
        Command::Analyse(a) => analyse::run(a),
        Command::Plot(c) => plot::run(c),
        Command::Paper(a) => paper::run(a),
        Command::Calibrate(a) => calibrate::run(a),
    }
}

/// The parameter set of `--vehicle` (or the defaults) under `--convention`
/// (or `default` when the option is absent).
pub fn load_params(model: &ModelArgs, default: Convention) -> Result<VehicleParams> {
    Ok(model
        .convention
        .unwrap_or(default)
        .apply(&raw_params(model)?))
}

/// The parameter set of `--vehicle` (or the defaults) as given.
pub fn raw_params(model: &ModelArgs) -> Result<VehicleParams> {
    Ok(match &model.vehicle {
        Some(p) => VehicleParams::load(p)?,
        None => VehicleParams::default(),
    })
}

/// The read options of the command line.
pub fn read_options(input: &InputArgs) -> ReadOptions {
    ReadOptions {
        vehicle_id: input.vehicle_id.clone(),
    }
}

/// Reads a cycle file of any format; its warnings go to standard error.
pub fn load_cycle(path: &Path, input: &InputArgs) -> Result<Cycle> {
    let read = read_cycle(path, &read_options(input))?;
    for w in &read.warnings {
        eprintln!("warning: {w}");
    }
    Ok(read.cycle)
}

/// Reads a cycle file and builds its mission.
pub fn load_mission(path: &Path, input: &InputArgs, settings: &Settings) -> Result<Mission> {
    let cycle = load_cycle(path, input)?;
    Mission::from_cycle(&cycle, &settings.grade())
        .with_context(|| format!("building the mission of {}", path.display()))
}

/// Settings from the command-line grid options.
pub fn settings_from(model: &ModelArgs, grid: &GridArgs) -> Result<Settings> {
    let mut s = Settings::standard();
    s.grade_window_m = model.grade_window_m;
    s.dp.soc_step = grid.soc_step;
    s.candidates.engine_torque_steps = grid.torque_steps;
    s.candidates.engine_speed_steps = grid.speed_steps;
    s.candidates.split_steps = grid.split_steps;
    s.candidates.prune = !grid.no_prune;
    s.dp.final_soc_window = grid.final_soc_window;
    s.sweep.min_points = grid.points;
    s.validate()?;
    Ok(s)
}

/// Version of the JSON the commands print; it rises when a field changes
/// meaning or goes away (new fields alone do not raise it).
pub const JSON_SCHEMA_VERSION: u32 = 1;

/// A JSON object with `schema_version` as its first key.
#[derive(serde::Serialize)]
pub struct Versioned<'a, T: serde::Serialize> {
    schema_version: u32,
    #[serde(flatten)]
    value: &'a T,
}

impl<'a, T: serde::Serialize> Versioned<'a, T> {
    /// `value` (a struct or map) tagged with [`JSON_SCHEMA_VERSION`].
    pub fn new(value: &'a T) -> Self {
        Self {
            schema_version: JSON_SCHEMA_VERSION,
            value,
        }
    }
}

/// Prints an object as pretty JSON, with `schema_version` first.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(&Versioned::new(value))?);
    Ok(())
}

/// Prints one object as [`print_json`] does, several as an array of such
/// objects.
pub fn print_json_list<T: serde::Serialize>(values: &[T]) -> Result<()> {
    match values {
        [one] => print_json(one),
        many => {
            let tagged: Vec<_> = many.iter().map(Versioned::new).collect();
            println!("{}", serde_json::to_string_pretty(&tagged)?);
            Ok(())
        }
    }
}
