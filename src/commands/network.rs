//! `h2hev network`.

use crate::cli::{NetworkBuildArgs, NetworkCommand};
use anyhow::Result;
use std::process::ExitCode;

pub fn run(c: NetworkCommand) -> Result<ExitCode> {
    match c {
        NetworkCommand::Build(a) => build(a),
    }
}

#[cfg(not(feature = "sumo"))]
fn build(_args: NetworkBuildArgs) -> Result<ExitCode> {
    anyhow::bail!(
        "this binary was built without the `sumo` feature; rebuild with \
         `cargo build --release --features sumo`"
    )
}

/// Builds the network, prints the grade table and what was written.
#[cfg(feature = "sumo")]
fn build(a: NetworkBuildArgs) -> Result<ExitCode> {
    use crate::cli::TypeMapArg;
    use h2hev::sumo::{GradeStats, NetworkRequest, SumoEnv, TypeMap};

    let request = NetworkRequest {
        osm: a.osm,
        dems: a.dem,
        out_dir: a.out,
        name: a.name,
        smooth_sigma_m: a.smooth_sigma_m,
        max_grade_pct: a.max_grade_pct,
        type_map: match a.type_map {
            TypeMapArg::Default => TypeMap::Default,
            TypeMapArg::Urban => TypeMap::Urban,
        },
        force: a.force,
    }
    .validated()?;
    let built = SumoEnv::locate()?.build_network(&request)?;
    let row = |when: &str, s: &GradeStats| {
        println!(
            "{:<10} {:<6} {:>8.1} {:>6.1} {:>6.1} {:>6.1} {:>7.1}",
            built.network, when, s.lane_km, s.p50, s.p95, s.p99, s.max
        )
    };
    println!("network    z      lane km  p50 %  p95 %  p99 %   max %");
    row("before", &built.before);
    row("after", &built.after);
    let [w, s, e, n] = built.extent;
    println!(
        "roads: longitude {w:.4} to {e:.4}, latitude {s:.4} to {n:.4}; heights {:.1} to {:.1} m \
         (DEM: {})",
        built.heights_m[0],
        built.heights_m[1],
        built.dems.join(", ")
    );
    for path in [&built.net_file, &built.grades_file, &built.provenance_file] {
        println!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
