//! `h2hev cycles`.

use crate::cli::{CompareArgs, CyclesCommand, GenerateArgs};
use anyhow::{Context, Result};
use h2hev::cycle::standard::write_standard_cycles;
use h2hev::realism::Comparison;
use std::process::ExitCode;

pub fn run(c: CyclesCommand) -> Result<ExitCode> {
    match c {
        CyclesCommand::Standard { out } => {
            for p in write_standard_cycles(&out)? {
                println!("{}", p.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        CyclesCommand::Generate(a) => generate(*a),
        CyclesCommand::Compare(a) => compare(a),
    }
}

/// Prints the realism statistics of the sets; writes the CSV files asked for.
fn compare(a: CompareArgs) -> Result<ExitCode> {
    let comparison = Comparison::of_paths(&a.sets, a.reference.as_ref())?;
    print!("{}", comparison.table());
    for (path, text) in [
        (&a.out, comparison.csv()),
        (&a.safd_out, comparison.safd_csv()),
    ] {
        if let Some(path) = path {
            std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(not(feature = "sumo"))]
fn generate(_args: GenerateArgs) -> Result<ExitCode> {
    anyhow::bail!(
        "this binary was built without the `sumo` feature; rebuild with \
         `cargo build --release --features sumo`"
    )
}

/// Simulates the network (one run per block of missions), writes the cycles
/// and the index, prints a summary.
#[cfg(feature = "sumo")]
fn generate(a: GenerateArgs) -> Result<ExitCode> {
    use crate::cli::CarFollowingArg;
    use h2hev::sumo::{
        parse_places, CarFollowing, Driver, GenerateProgress, Place, Request, SumoEnv, VehicleType,
    };
    use std::sync::Arc;
    use std::time::Instant;

    let started = Instant::now();
    let out_plan = h2hev::cycle::out_dir::plan_generation_out(&a.out, a.force)?;
    for kept in &out_plan.kept {
        eprintln!(
            "warning: {} stays in {} (the set generated there before did not list it)",
            kept.display(),
            a.out.display()
        );
    }
    let place = |flag: &str, text: Option<&String>| -> Result<Option<Place>> {
        text.map(|t| t.parse::<Place>().with_context(|| format!("--{flag}")))
            .transpose()
    };
    let request = Request {
        origin: place("from", a.from.as_ref())?,
        via: match &a.via {
            Some(text) => parse_places(text).context("--via")?,
            None => Vec::new(),
        },
        destination: place("to", a.to.as_ref())?,
        own: own_demand(&a.own)?,
        vtype: a.own.vtype.as_deref().map(VehicleType::from_arg),
        network: a.network.unwrap_or_default(),
        seed: a.seed,
        missions: a.missions.unwrap_or(0),
        demand: a.demand,
        duration_s: a.duration,
        log_path: a.log,
        driver: Driver {
            model: a.car_following.map(|m| match m {
                CarFollowingArg::Krauss => CarFollowing::Krauss,
                CarFollowingArg::Eidm => CarFollowing::Eidm,
            }),
            sigma: a.sigma,
            tau: a.tau,
            accel: a.accel,
            decel: a.decel,
        }
        .validated()?,
    };
    request.check_own()?;
    let env = SumoEnv::locate()?;
    let bar = super::progress::bar(request.missions as u64, "missions");
    let shown = bar.clone();
    let report = move |p: GenerateProgress| {
        shown.set_position(p.kept as u64);
        shown.set_message(format!("simulated {:.0} s", p.simulated_s));
    };
    let generated = env.generate_with_progress(&request, Arc::new(report));
    bar.finish_and_clear();
    let generated = generated?;
    out_plan.apply()?;
    generated
        .write_outputs(&a.out)
        .with_context(|| format!("writing the missions to {}", a.out.display()))?;
    let wall_s = started.elapsed().as_secs_f64();
    let written = generated.missions.len();
    for (key, value) in &generated.metadata {
        println!("{key}: {value}");
    }
    println!(
        "{written} missions written to {} (dropped: {} teleported, {} unfinished, \
         {} hard braking; simulated {:.0} s in {} SUMO run{}; wall {:.1} s, {:.1} missions/min)",
        a.out.display(),
        generated.dropped_teleported,
        generated.dropped_unfinished,
        generated.dropped_hard_braking,
        generated.simulated_s,
        generated.runs,
        if generated.runs == 1 { "" } else { "s" },
        wall_s,
        written as f64 / (wall_s / 60.0).max(1e-9),
    );
    if request.missions > 0 && written < request.missions {
        eprintln!(
            "warning: only {written} of the {} requested missions completed; \
             lower --demand or raise --duration",
            request.missions
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The own demand of `--routes` / `--sumocfg` with `--vehicle-ids`.
#[cfg(feature = "sumo")]
fn own_demand(o: &crate::cli::OwnSumoArgs) -> Result<Option<h2hev::sumo::OwnDemand>> {
    use h2hev::sumo::{parse_vehicle_ids, OwnDemand, OwnSource};
    let source = match (&o.sumocfg, o.routes.is_empty()) {
        (Some(cfg), _) => OwnSource::Config(cfg.clone()),
        (None, false) => OwnSource::Routes(o.routes.clone()),
        (None, true) => return Ok(None),
    };
    let vehicle_ids = match &o.vehicle_ids {
        Some(text) => parse_vehicle_ids(text)?,
        None => Vec::new(),
    };
    Ok(Some(OwnDemand {
        source,
        vehicle_ids,
    }))
}
