//! `h2hev calibrate`.

use crate::cli::{CalibrateArgs, InputArgs};
use anyhow::{Context, Result};
use h2hev::calibrate::{calibrate, write_files, CalibrationSpec, Phase, PointResult, RunOptions};
use h2hev::paper::urban_cycle;
use h2hev::vehicle::VehicleParams;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Mutex;

pub fn run(a: CalibrateArgs) -> Result<ExitCode> {
    let mut spec = CalibrationSpec::load(&a.spec)?;
    if let Some(n) = a.max_evals {
        spec.search.max_evals = n;
    }
    let (base, base_dir) = match &a.vehicle {
        Some(p) => (
            VehicleParams::load(p)?,
            p.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => (VehicleParams::default(), Path::new(".").to_path_buf()),
    };
    let urban = match &a.urban {
        Some(p) => super::load_cycle(p, &InputArgs { vehicle_id: None })?,
        None => urban_cycle().context("reading the built-in urban cycle")?,
    };
    let bar = super::progress::bar(spec.search.max_evals as u64, "evaluations");
    let best = Mutex::new(f64::INFINITY);
    let progress = |phase: Phase, p: &PointResult| {
        if phase == Phase::Search {
            bar.inc(1);
            if let Ok(mut b) = best.lock() {
                *b = b.min(p.cost);
                bar.set_message(format!("best cost {:.3}", *b));
            }
        } else {
            bar.set_message(format!("{}: cost {:.3}", phase.name(), p.cost));
        }
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build()
        .context("starting the worker threads")?;
    let res = pool
        .install(|| {
            calibrate(
                &spec,
                &base,
                &base_dir,
                RunOptions {
                    out: a.out.clone(),
                    resume: a.resume,
                    urban,
                    progress: &progress,
                },
            )
        })
        .with_context(|| format!("calibrating with {}", a.spec.display()))?;
    bar.finish_and_clear();
    let command = std::iter::once("h2hev".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let files = write_files(&spec, &res, &a.out, &command)?;
    let met = (0..spec.targets.len())
        .filter(|&i| res.best.met(&spec, i))
        .count();
    eprintln!(
        "calibrate: {}; {} search evaluations; best cost {:.3} (start {:.3}); {met} of {} targets met; {} conflicting pairs; {:.0} s",
        res.stop,
        res.evaluations.0,
        res.best.cost,
        res.start.cost,
        spec.targets.len(),
        res.conflicts.len(),
        res.wall_s
    );
    eprintln!(
        "calibrate: wrote {} files into {}",
        files.len(),
        a.out.display()
    );
    println!("{}", a.out.join("best.toml").display());
    Ok(ExitCode::SUCCESS)
}
