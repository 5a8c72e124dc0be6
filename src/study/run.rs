//! The run loop of a study: evaluate every mission of a shard in parallel,
//! write each mission's fronts and rows atomically, then assemble
//! `missions.csv` and `failures.csv` in mission-id order.

use super::dir::StudyDir;
use super::inputs::{family_from, MissionInput};
use super::lock::StudyLock;
use super::manifest::Manifest;
use super::rows::{
    failures_to_csv, read_rows, rows_to_csv, Failure, RowFeatures, RowKey, StudyRow,
};
use super::shard::Shard;
use super::sources::VehicleSource;
use super::{write_atomic, StudyError};
use crate::cycle::{read_cycle_from, Cycle, CycleError, ReadOptions, MAX_FILE_BYTES};
use crate::evaluate::{evaluate_mission, Settings};
use crate::fsutil::fnv1a64_hex;
use crate::mission::Mission;
use crate::pareto::Front;
use crate::vehicle::{Arch, VehicleParams};
use rayon::prelude::*;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Everything that defines a study.
#[derive(Clone, Debug)]
pub struct StudyConfig {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Hybrids to evaluate (base is always evaluated).
    pub archs: Vec<Arch>,
    /// Vehicle parameters.
    pub params: VehicleParams,
    /// The file `params` was loaded from (`None`: the built-in defaults);
    /// it and the maps it names are hashed into the manifest.
    pub vehicle_file: Option<PathBuf>,
    /// Numerical settings.
    pub settings: Settings,
    /// Continue a study in `out_dir`.
    pub resume: bool,
    /// The share of the missions to evaluate.
    pub shard: Shard,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// How cycle files are read (the vehicle of FCD exports).
    pub read: ReadOptions,
}

/// Progress events (for a progress bar or log lines).
#[derive(Clone, Debug)]
pub enum Progress<'a> {
    /// The work is known: `to_run` missions to evaluate, `skipped` already done.
    Planned {
        /// Missions to evaluate now.
        to_run: usize,
        /// Missions with results from an earlier run.
        skipped: usize,
    },
    /// A mission is finished.
    Finished {
        /// Mission id.
        id: &'a str,
        /// The failure reason, if it failed.
        error: Option<&'a str>,
        /// Wall time, s.
        wall_s: f64,
        /// What of its cycle file was not read.
        warnings: &'a [String],
    },
}

/// Outcome of a study run.
#[derive(Clone, Debug)]
pub struct StudySummary {
    /// Missions of this shard.
    pub selected: usize,
    /// Missions skipped because they had results.
    pub skipped: usize,
    /// Missions evaluated successfully in this run.
    pub evaluated: usize,
    /// Rows in `missions.csv`.
    pub rows: usize,
    /// Failed missions (also in `failures.csv`).
    pub failures: Vec<Failure>,
}

/// What one mission produced.
#[derive(Clone, Debug)]
pub struct MissionOutput {
    /// One row per architecture, in the requested order.
    pub rows: Vec<StudyRow>,
    /// The front CSV text per architecture.
    pub fronts: Vec<(Arch, String)>,
    /// Fronts (for plots).
    pub front_data: Vec<(Arch, Front)>,
    /// What of the cycle file was not read.
    pub warnings: Vec<String>,
}

/// The family of a mission: metadata `network`, else `family`, else the
/// name of the folder holding the cycle file ([`family_from`]).
pub fn family_of(cycle: &Cycle, path: &Path) -> String {
    family_from(|k| cycle.metadata_value(k).map(str::to_string), path)
}

/// Evaluates one mission: reads the cycle (any format, see
/// [`crate::cycle::read_cycle`]), builds the mission, runs the base vehicle
/// and every hybrid. The error is a message for `failures.csv`.
pub fn evaluate_input(
    input: &MissionInput,
    params: &VehicleParams,
    archs: &[Arch],
    settings: &Settings,
    read: &ReadOptions,
) -> Result<MissionOutput, String> {
    let bytes = read_bounded(&input.path)?;
    let hash = fnv1a64_hex(&bytes);
    let read = read_cycle_from(&input.path.display().to_string(), bytes.as_slice(), read)
        .map_err(|e| e.to_string())?;
    let mut cycle = read.cycle;
    cycle.name = input.id.clone();
    let mission = Mission::from_cycle(&cycle, &settings.grade()).map_err(|e| e.to_string())?;
    let result = evaluate_mission(params, &mission, archs, settings).map_err(|e| e.to_string())?;
    let family = family_of(&cycle, &input.path);
    let seed = cycle.metadata_value("seed").unwrap_or("").to_string();
    let base = &result.base;
    let mut out = MissionOutput {
        rows: Vec::new(),
        fronts: Vec::new(),
        front_data: Vec::new(),
        warnings: read.warnings.iter().map(ToString::to_string).collect(),
    };
    for r in result.archs {
        out.rows.push(StudyRow {
            key: RowKey {
                mission_id: input.id.clone(),
                arch: r.arch,
                family: family.clone(),
                seed: seed.clone(),
                input_fnv1a64: hash.clone(),
            },
            features: RowFeatures::from(&mission.features),
            kpis: r.kpis,
            front_points: r.front.points.len(),
        });
        out.fronts
            .push((r.arch, r.front.to_csv(base.h2_g, base.nox_g)));
        out.front_data.push((r.arch, r.front));
    }
    Ok(out)
}

/// The bytes of a cycle file, at most [`MAX_FILE_BYTES`] of them, so that a
/// worker never holds more than a bounded amount of memory per mission.
fn read_bounded(path: &Path) -> Result<Vec<u8>, String> {
    let cannot = |e: std::io::Error| format!("cannot read {}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(cannot)?;
    crate::textfile::read_limited(file, MAX_FILE_BYTES)
        .map_err(cannot)?
        .ok_or_else(|| {
            let source_name = path.display().to_string();
            CycleError::TooLarge { source_name }.to_string()
        })
}

/// [`evaluate_input`] with a panic in any code path turned into the
/// mission's failure, so that one mission never takes the study down.
fn evaluate_isolated(
    input: &MissionInput,
    params: &VehicleParams,
    archs: &[Arch],
    settings: &Settings,
    read: &ReadOptions,
) -> Result<MissionOutput, String> {
    isolated(|| evaluate_input(input, params, archs, settings, read))
}

/// Runs `job`; a panic in it becomes an error message instead of unwinding
/// into the study's worker pool.
fn isolated<T>(job: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    std::panic::catch_unwind(AssertUnwindSafe(job)).unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".into());
        Err(format!(
            "internal error (a panic: {what}) while evaluating this mission; the other \
             missions are not affected"
        ))
    })
}

/// Refuses to resume a study that was run with other settings.
fn check_resumable(dir: &StudyDir, new: &Manifest) -> Result<(), StudyError> {
    let path = dir.manifest();
    if !path.exists() {
        return Ok(());
    }
    let old = Manifest::read(&path)?;
    match new.resume_mismatch(&old) {
        Some(what) => Err(StudyError::ManifestMismatch {
            path: path.display().to_string(),
            what,
        }),
        None => Ok(()),
    }
}

/// Writes the fronts of a mission, then its row file (the commit marker).
fn write_mission(dir: &StudyDir, id: &str, out: &MissionOutput) -> Result<(), StudyError> {
    for (arch, text) in &out.fronts {
        write_atomic(&dir.front_file(id, *arch), text.as_bytes())?;
    }
    write_atomic(&dir.row_file(id), rows_to_csv(&out.rows).as_bytes())
}

/// Runs (or resumes) a study over `inputs` (sorted by id, see
/// [`collect_inputs`]) and writes its folder; `progress` sees every event.
/// The folder is locked ([`StudyLock`]) before anything in it is read and
/// until the run returns.
pub fn run_study(
    cfg: &StudyConfig,
    inputs: &[MissionInput],
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<StudySummary, StudyError> {
    let _lock = StudyLock::acquire(&cfg.out_dir)?;
    let dir = StudyDir(cfg.out_dir.clone());
    dir.prepare(cfg.resume)?;
    let selected = cfg.shard.select(inputs);
    let vehicle = VehicleSource::of(cfg.vehicle_file.as_deref(), &cfg.params)?;
    let mut manifest = Manifest::new(
        &cfg.archs,
        cfg.shard,
        &cfg.settings,
        &cfg.params,
        vehicle,
        inputs,
    );
    manifest.vehicle_id = cfg.read.vehicle_id.clone();
    if cfg.resume {
        check_resumable(&dir, &manifest)?;
    }
    write_atomic(&dir.manifest(), manifest.to_json().as_bytes())?;

    let todo: Vec<&MissionInput> = selected
        .iter()
        .filter(|m| !(cfg.resume && dir.has_result(m, &cfg.archs)))
        .collect();
    let skipped = selected.len() - todo.len();
    progress(Progress::Planned {
        to_run: todo.len(),
        skipped,
    });

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads)
        .build()
        .map_err(|e| StudyError::ThreadPool {
            threads: cfg.threads,
            reason: e.to_string(),
        })?;
    let outcomes: Vec<Result<(), Failure>> = pool.install(|| {
        todo.par_iter()
            .map(|m| {
                let t0 = Instant::now();
                let mut warnings = Vec::new();
                let r = evaluate_isolated(m, &cfg.params, &cfg.archs, &cfg.settings, &cfg.read)
                    .and_then(|out| {
                        warnings = out.warnings.clone();
                        write_mission(&dir, &m.id, &out).map_err(|e| e.to_string())
                    });
                if r.is_err() {
                    // A stale result of an earlier input must not survive a failure.
                    let _ = std::fs::remove_file(dir.row_file(&m.id));
                }
                let fail = r.err().map(|reason| Failure {
                    mission_id: m.id.clone(),
                    input: m.path.display().to_string(),
                    reason,
                });
                progress(Progress::Finished {
                    id: &m.id,
                    error: fail.as_ref().map(|f| f.reason.as_str()),
                    wall_s: t0.elapsed().as_secs_f64(),
                    warnings: &warnings,
                });
                fail.map_or(Ok(()), Err)
            })
            .collect()
    });
    let evaluated = outcomes.iter().filter(|o| o.is_ok()).count();
    let failures: Vec<Failure> = outcomes.into_iter().filter_map(|o| o.err()).collect();

    let mut rows = Vec::new();
    for m in &selected {
        let p = dir.row_file(&m.id);
        if p.exists() {
            rows.extend(read_rows(&p)?);
        }
    }
    write_atomic(&dir.missions(), rows_to_csv(&rows).as_bytes())?;
    write_atomic(&dir.failures(), failures_to_csv(&failures).as_bytes())?;
    Ok(StudySummary {
        selected: selected.len(),
        skipped,
        evaluated,
        rows: rows.len(),
        failures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_in_library_code_becomes_the_missions_failure() {
        let e = isolated::<()>(|| panic!("index out of bounds")).unwrap_err();
        assert!(
            e.starts_with("internal error (a panic: index out of bounds)"),
            "{e}"
        );
        let owned = isolated::<()>(|| panic!("{} of {}", 3, 2)).unwrap_err();
        assert!(owned.contains("(a panic: 3 of 2)"), "{owned}");
        assert_eq!(isolated(|| Ok::<_, String>(7)), Ok(7));
    }

    #[test]
    fn a_cycle_file_is_read_up_to_the_limit_only() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.csv");
        let file = std::fs::File::create(&path).unwrap();
        file.set_len(MAX_FILE_BYTES + 1).unwrap();
        let e = read_bounded(&path).unwrap_err();
        assert!(e.contains("big.csv") && e.contains("64 MiB"), "{e}");
    }
}
