//! Solve the DPM parallel-HEV benchmark and print the results as JSON lines.
//!
//! `cargo run --release --example dpm_hev -- [nx nu]...` (default: 61 21).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let grids: Vec<(usize, usize)> = if args.is_empty() {
        vec![(61, 21)]
    } else if args.len().is_multiple_of(2) {
        args.chunks(2).map(|c| (c[0], c[1])).collect()
    } else {
        return Err("pass pairs of grid sizes: nx nu [nx nu ...]".into());
    };
    for (nx, nu) in grids {
        for (conventions, r) in [
            ("dpm_compat", h2hev::bench::dpm_hev::run_dpm_hev(nx, nu)?),
            ("strict", h2hev::bench::dpm_hev::run_dpm_hev_strict(nx, nu)?),
        ] {
            let mut v = serde_json::to_value(&r)?;
            v["conventions"] = conventions.into();
            v["transitions_per_s"] = r.transitions_per_s().into();
            println!("{v}");
        }
    }
    Ok(())
}
