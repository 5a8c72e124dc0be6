//! Bulk evaluation of many missions (DESIGN.md, "Bulk and scale").
//!
//! A study takes cycle files, evaluates per mission the base vehicle (H2₀,
//! NOx₀) and each requested hybrid (front and KPIs, [`crate::evaluate`]),
//! and writes into its output folder:
//!
//! - `rows/<mission>.csv`: the rows of one mission (one per architecture),
//!   written to a `.tmp` file and renamed, so a row file is either complete
//!   or absent; it is the commit marker of the mission;
//! - `fronts/<mission>_<arch>.csv`: each front ([`Front::to_csv`]), written
//!   the same way before the row file;
//! - `missions.csv`: all rows of the study, assembled from the row files in
//!   mission-id order at the end;
//! - `failures.csv`: `mission_id,input,reason` of the missions that failed;
//! - `manifest.json`: parameters, settings, grid sizes, version, inputs
//!   (path and FNV-1a 64-bit hash of each cycle file), seeds and shard.
//!
//! A resumed study skips every mission that has a row file whose input hash
//! matches the current file, so an interrupt loses no row and duplicates
//! none. Missions are evaluated in parallel but every result is computed
//! independently and written in id order, so the files do not depend on the
//! thread count. A mission fails as a whole when any of its architectures
//! fails, so all architectures are compared on the same missions.

use crate::cycle::Cycle;
use crate::evaluate::{evaluate_mission, Settings};
use crate::mission::Mission;
use crate::pareto::Front;
use crate::vehicle::{Arch, VehicleParams};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

/// Name of the index file of a mission set.
pub const INDEX_FILE: &str = "index.csv";

/// Errors of a study (the per-mission failures are not errors: they are
/// collected in [`StudySummary::failures`]).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A file or folder could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// An input path is neither a cycle file, a folder nor an index.
    #[error(
        "{path}: not found; expected a cycle CSV file, a folder of cycle files or an index.csv"
    )]
    MissingInput {
        /// The path.
        path: String,
    },
    /// An index file is malformed.
    #[error("{path}: {reason}")]
    Index {
        /// The index file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Two inputs have the same mission id.
    #[error("mission id `{id}` is given twice: {first} and {second}; mission ids (file stems) must be unique")]
    DuplicateId {
        /// The id.
        id: String,
        /// First input.
        first: String,
        /// Second input.
        second: String,
    },
    /// No input mission.
    #[error("no cycle files found in the inputs")]
    NoInputs,
    /// The output folder already holds results.
    #[error("{path} already holds results ({what}); use --resume to continue that study or choose another output folder")]
    OutputNotEmpty {
        /// The folder.
        path: String,
        /// What was found.
        what: String,
    },
    /// The study to resume was run with other settings.
    #[error("{path}: the study there was run with a different {what}; resume it with the same options or choose another output folder")]
    ManifestMismatch {
        /// The manifest.
        path: String,
        /// The differing part.
        what: String,
    },
    /// A manifest or a result file is malformed.
    #[error("{path}: {reason}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The thread pool could not be built.
    #[error("cannot build a pool of {threads} threads: {reason}")]
    ThreadPool {
        /// Requested threads.
        threads: usize,
        /// The cause.
        reason: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |cause| StudyError::Io {
        path: path.display().to_string(),
        cause,
    }
}

/// One mission to evaluate: its id (the file stem) and its cycle file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct MissionInput {
    /// Mission id.
    pub id: String,
    /// Cycle file.
    pub path: PathBuf,
}

/// Whether a mission id can name files in the output folder.
fn check_id(id: &str) -> Result<(), String> {
    if id.is_empty() {
        return Err("empty mission id".into());
    }
    if id.starts_with('.') || id.contains(['/', '\\', '\0']) {
        return Err(format!(
            "mission id `{id}` cannot name a file (it starts with `.` or contains a path separator)"
        ));
    }
    Ok(())
}

fn stem(path: &Path) -> Option<String> {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(str::to_string)
}

fn is_csv(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

/// Missions of an `index.csv`: column `mission_id`; the cycle of mission
/// `m` is the file `m.csv` next to the index.
pub fn read_index(path: &Path) -> Result<Vec<MissionInput>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let bad = |reason: String| StudyError::Index {
        path: path.display().to_string(),
        reason,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = rdr.headers().map_err(|e| bad(e.to_string()))?.clone();
    let col = headers
        .iter()
        .position(|h| h == "mission_id")
        .ok_or_else(|| bad("no `mission_id` column in the header".into()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let id = rec.get(col).unwrap_or("").to_string();
        check_id(&id).map_err(|r| bad(format!("row {}: {r}", i + 2)))?;
        out.push(MissionInput {
            path: dir.join(format!("{id}.csv")),
            id,
        });
    }
    Ok(out)
}

/// The missions of the inputs, sorted by id: cycle files, folders (every
/// `*.csv` in it except `index.csv`) or `index.csv` files. The same file
/// given twice counts once; two files with the same stem are an error.
pub fn collect_inputs(paths: &[PathBuf]) -> Result<Vec<MissionInput>, StudyError> {
    let mut all = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(io_err(p))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && is_csv(f))
                .filter(|f| f.file_name().and_then(|n| n.to_str()) != Some(INDEX_FILE))
                .collect();
            files.sort();
            for f in files {
                let id = stem(&f).ok_or_else(|| StudyError::Index {
                    path: f.display().to_string(),
                    reason: "the file name is not valid UTF-8".into(),
                })?;
                all.push(MissionInput { id, path: f });
            }
        } else if p.file_name().and_then(|n| n.to_str()) == Some(INDEX_FILE) {
            all.extend(read_index(p)?);
        } else if p.exists() {
            let id = stem(p).ok_or_else(|| StudyError::MissingInput {
                path: p.display().to_string(),
            })?;
            check_id(&id).map_err(|reason| StudyError::Index {
                path: p.display().to_string(),
                reason,
            })?;
            all.push(MissionInput {
                id,
                path: p.clone(),
            });
        } else {
            return Err(StudyError::MissingInput {
                path: p.display().to_string(),
            });
        }
    }
    all.sort_by(|a, b| a.id.cmp(&b.id));
    let mut out: Vec<MissionInput> = Vec::with_capacity(all.len());
    for m in all {
        if let Some(last) = out.last() {
            if last.id == m.id {
                if same_file(&last.path, &m.path) {
                    continue;
                }
                return Err(StudyError::DuplicateId {
                    id: m.id,
                    first: last.path.display().to_string(),
                    second: m.path.display().to_string(),
                });
            }
        }
        out.push(m);
    }
    if out.is_empty() {
        return Err(StudyError::NoInputs);
    }
    Ok(out)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// A deterministic share of the missions: shard `index` of `count`
/// (1-based) takes the missions whose position in the id-sorted list is
/// ≡ index − 1 (mod count). All shards must be given the same inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole set.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Validated shard `index`/`count`.
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 || index == 0 || index > count {
            return Err(format!(
                "shard {index}/{count} is invalid; expected i/n with 1 ≤ i ≤ n, e.g. 1/4"
            ));
        }
        Ok(Self { index, count })
    }

    /// Whether the mission at `position` of the sorted list belongs to this shard.
    pub fn contains(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }

    /// The missions of this shard (from the id-sorted list).
    pub fn select<T: Clone>(&self, sorted: &[T]) -> Vec<T> {
        sorted
            .iter()
            .enumerate()
            .filter(|(i, _)| self.contains(*i))
            .map(|(_, m)| m.clone())
            .collect()
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("shard `{s}` is invalid; expected i/n with 1 ≤ i ≤ n, e.g. 1/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse::<usize>().map_err(|_| bad())?;
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// FNV-1a 64-bit hash (offset basis 0xcbf29ce484222325, prime 0x100000001b3)
/// of a file's bytes: identifies the input, not a cryptographic digest.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// [`fnv1a64`] as 16 lower-case hex digits.
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}

/// One result row: one mission and one architecture. KPIs are fractions.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct StudyRow {
    /// Mission id.
    pub mission_id: String,
    /// Architecture.
    pub arch: Arch,
    /// Network (cycle metadata `network`, else `family`, else the parent folder name).
    pub family: String,
    /// Seed from the cycle metadata (empty when absent).
    pub seed: String,
    /// FNV-1a 64-bit hash of the cycle file.
    pub input_fnv1a64: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Mean speed, km/h.
    pub mean_speed_kmh: f64,
    /// Stops per km.
    pub stops_per_km: f64,
    /// Elevation gain per km, m/km.
    pub elevation_gain_per_km: f64,
    /// Largest |grade|, %.
    pub max_grade_pct: f64,
    /// Share of time at standstill.
    pub standstill_share: f64,
    /// Relative positive acceleration, m/s².
    pub rpa_mps2: f64,
    /// Base H2 H2₀, g.
    pub h2_0_g: f64,
    /// Base NOx NOx₀, g.
    pub nox_0_g: f64,
    /// H2 at S★, g.
    pub h2_star_g: f64,
    /// NOx at S★, g.
    pub nox_star_g: f64,
    /// NOx at S■, g.
    pub nox_min_g: f64,
    /// H2 at S■, g.
    pub h2_square_g: f64,
    /// H2 at S▲ (S■ when unreachable), g.
    pub h2_tri_g: f64,
    /// NOx at S▲ (S■ when unreachable), g.
    pub nox_tri_g: f64,
    /// ΔH2_add = 1 − H2(S★)/H2(S▲).
    pub dh2_add: f64,
    /// ΔH2 = 1 − H2(S▲)/H2₀.
    pub dh2: f64,
    /// f_x = 1 − NOx(S■)/NOx₀.
    pub f_x: f64,
    /// Whether S▲ is reachable.
    pub s_tri_reachable: bool,
    /// H2 at S⁻⁻ (NOx = NOx₀), g.
    pub h2_equal_nox_g: f64,
    /// 1 − H2(S⁻⁻)/H2₀.
    pub equal_nox_h2_saving: f64,
    /// Number of solved points on the front.
    pub front_points: usize,
}

/// Rows as CSV text with a header (the format of `missions.csv` and of the row files).
pub fn rows_to_csv(rows: &[StudyRow]) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(true)
        .from_writer(Vec::new());
    for r in rows {
        w.serialize(r).expect("serialising to memory cannot fail");
    }
    if rows.is_empty() {
        // The header of an empty file.
        return format!("{}\n", ROW_HEADER.join(","));
    }
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Column names of [`StudyRow`] in file order.
pub const ROW_HEADER: [&str; 28] = [
    "mission_id",
    "arch",
    "family",
    "seed",
    "input_fnv1a64",
    "duration_s",
    "distance_m",
    "mean_speed_kmh",
    "stops_per_km",
    "elevation_gain_per_km",
    "max_grade_pct",
    "standstill_share",
    "rpa_mps2",
    "h2_0_g",
    "nox_0_g",
    "h2_star_g",
    "nox_star_g",
    "nox_min_g",
    "h2_square_g",
    "h2_tri_g",
    "nox_tri_g",
    "dh2_add",
    "dh2",
    "f_x",
    "s_tri_reachable",
    "h2_equal_nox_g",
    "equal_nox_h2_saving",
    "front_points",
];

/// Parses rows written by [`rows_to_csv`]; `source` names the text in errors.
pub fn rows_from_csv(source: &str, text: &str) -> Result<Vec<StudyRow>, StudyError> {
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    rdr.deserialize()
        .enumerate()
        .map(|(i, r)| {
            r.map_err(|e| StudyError::Corrupt {
                path: source.to_string(),
                reason: format!("row {}: {e}", i + 2),
            })
        })
        .collect()
}

/// Reads a `missions.csv` or a row file.
pub fn read_rows(path: &Path) -> Result<Vec<StudyRow>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    rows_from_csv(&path.display().to_string(), &text)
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
}

/// The family of a mission: metadata `network`, else `family`, else the
/// name of the folder holding the cycle file.
pub fn family_of(cycle: &Cycle, path: &Path) -> String {
    cycle
        .metadata_value("network")
        .or_else(|| cycle.metadata_value("family"))
        .map(str::to_string)
        .or_else(|| {
            path.canonicalize()
                .ok()
                .and_then(|p| p.parent().and_then(|d| d.file_name()).map(|n| n.to_owned()))
                .and_then(|n| n.to_str().map(str::to_string))
        })
        .unwrap_or_default()
}

/// Evaluates one mission: reads the cycle, builds the mission, runs the
/// base vehicle and every hybrid. The error is a message for `failures.csv`.
pub fn evaluate_input(
    input: &MissionInput,
    params: &VehicleParams,
    archs: &[Arch],
    settings: &Settings,
) -> Result<MissionOutput, String> {
    let bytes = std::fs::read(&input.path)
        .map_err(|e| format!("cannot read {}: {e}", input.path.display()))?;
    let hash = fnv1a64_hex(&bytes);
    let mut cycle = Cycle::from_reader(&input.path.display().to_string(), bytes.as_slice())
        .map_err(|e| e.to_string())?;
    cycle.name = input.id.clone();
    let mission = Mission::from_cycle(&cycle, &settings.grade()).map_err(|e| e.to_string())?;
    let result = evaluate_mission(params, &mission, archs, settings).map_err(|e| e.to_string())?;
    let family = family_of(&cycle, &input.path);
    let seed = cycle.metadata_value("seed").unwrap_or("").to_string();
    let f = &mission.features;
    let base = &result.base;
    let mut out = MissionOutput {
        rows: Vec::new(),
        fronts: Vec::new(),
        front_data: Vec::new(),
    };
    for r in result.archs {
        let k = &r.kpis;
        out.rows.push(StudyRow {
            mission_id: input.id.clone(),
            arch: r.arch,
            family: family.clone(),
            seed: seed.clone(),
            input_fnv1a64: hash.clone(),
            duration_s: f.duration_s,
            distance_m: f.distance_m,
            mean_speed_kmh: f.mean_speed_kmh,
            stops_per_km: f.stops_per_km,
            elevation_gain_per_km: f.elevation_gain_per_km,
            max_grade_pct: f.max_grade_pct,
            standstill_share: f.standstill_share,
            rpa_mps2: f.rpa_mps2,
            h2_0_g: base.h2_g,
            nox_0_g: base.nox_g,
            h2_star_g: k.h2_star_g,
            nox_star_g: k.nox_star_g,
            nox_min_g: k.nox_min_g,
            h2_square_g: k.h2_square_g,
            h2_tri_g: k.h2_tri_g,
            nox_tri_g: k.nox_tri_g,
            dh2_add: k.dh2_add,
            dh2: k.dh2,
            f_x: k.f_x,
            s_tri_reachable: k.s_tri_reachable,
            h2_equal_nox_g: k.h2_equal_nox_g,
            equal_nox_h2_saving: k.equal_nox_h2_saving,
            front_points: r.front.points.len(),
        });
        out.fronts
            .push((r.arch, r.front.to_csv(base.h2_g, base.nox_g)));
        out.front_data.push((r.arch, r.front));
    }
    Ok(out)
}

/// A mission that failed.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct Failure {
    /// Mission id.
    pub mission_id: String,
    /// The cycle file.
    pub input: String,
    /// Why it failed.
    pub reason: String,
}

/// Everything that defines a study.
#[derive(Clone, Debug)]
pub struct StudyConfig {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Hybrids to evaluate (base is always evaluated).
    pub archs: Vec<Arch>,
    /// Vehicle parameters.
    pub params: VehicleParams,
    /// Numerical settings.
    pub settings: Settings,
    /// Continue a study in `out_dir`.
    pub resume: bool,
    /// The share of the missions to evaluate.
    pub shard: Shard,
    /// Worker threads (0: one per core).
    pub threads: usize,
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

/// One input in the manifest.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ManifestInput {
    /// Mission id.
    pub mission_id: String,
    /// The cycle file as given.
    pub path: String,
    /// FNV-1a 64-bit hash of its bytes (None when unreadable).
    pub fnv1a64: Option<String>,
    /// Seed from its metadata.
    pub seed: Option<String>,
}

/// Grid sizes (derived from the settings, for readers of the manifest).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct GridSizes {
    /// SoC grid points.
    pub soc_points: usize,
    /// Engine torque levels.
    pub engine_torque_steps: usize,
    /// Engine speed levels (series).
    pub engine_speed_steps: usize,
    /// Split levels (mixed).
    pub split_steps: usize,
    /// Least points per front.
    pub min_front_points: usize,
}

/// `manifest.json`: what is needed to reproduce a study.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    /// Crate name and version.
    pub h2hev_version: String,
    /// Architectures.
    pub archs: Vec<Arch>,
    /// Shard.
    pub shard: Shard,
    /// Numerical settings.
    pub settings: Settings,
    /// Grid sizes.
    pub grid: GridSizes,
    /// Vehicle parameters.
    pub params: serde_json::Value,
    /// Inputs of this shard.
    pub inputs: Vec<ManifestInput>,
    /// Distinct seeds of the inputs.
    pub seeds: Vec<String>,
    /// Missions in the inputs before sharding.
    pub missions_total: usize,
}

fn metadata_seed(text: &str) -> Option<String> {
    text.lines()
        .take_while(|l| l.trim_start().starts_with('#') || l.trim().is_empty())
        .filter_map(|l| l.trim_start().strip_prefix('#'))
        .filter_map(|l| l.split_once(':'))
        .find(|(k, _)| k.trim() == "seed")
        .map(|(_, v)| v.trim().to_string())
}

fn manifest_of(cfg: &StudyConfig, selected: &[MissionInput], total: usize) -> Manifest {
    let inputs: Vec<ManifestInput> = selected
        .iter()
        .map(|m| {
            let bytes = std::fs::read(&m.path).ok();
            ManifestInput {
                mission_id: m.id.clone(),
                path: m.path.display().to_string(),
                fnv1a64: bytes.as_deref().map(fnv1a64_hex),
                seed: bytes
                    .as_deref()
                    .and_then(|b| metadata_seed(&String::from_utf8_lossy(b))),
            }
        })
        .collect();
    let mut seeds: Vec<String> = inputs.iter().filter_map(|i| i.seed.clone()).collect();
    seeds.sort();
    seeds.dedup();
    let b = &cfg.params.battery;
    let s = &cfg.settings;
    let soc_points = crate::ocp::soc_grid(b, &s.dp).map(|g| g.len()).unwrap_or(0);
    Manifest {
        h2hev_version: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        archs: cfg.archs.clone(),
        shard: cfg.shard,
        settings: s.clone(),
        grid: GridSizes {
            soc_points,
            engine_torque_steps: s.candidates.engine_torque_steps,
            engine_speed_steps: s.candidates.engine_speed_steps,
            split_steps: s.candidates.split_steps,
            min_front_points: s.sweep.min_points,
        },
        params: serde_json::to_value(&cfg.params).unwrap_or(serde_json::Value::Null),
        inputs,
        seeds,
        missions_total: total,
    }
}

/// Writes `bytes` to `path` atomically (a `.tmp` sibling, then a rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StudyError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, bytes).map_err(io_err(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// Paths inside a study folder.
#[derive(Clone, Debug)]
pub struct StudyDir(pub PathBuf);

impl StudyDir {
    /// `rows/`.
    pub fn rows(&self) -> PathBuf {
        self.0.join("rows")
    }
    /// `rows/<id>.csv`.
    pub fn row_file(&self, id: &str) -> PathBuf {
        self.rows().join(format!("{id}.csv"))
    }
    /// `fronts/`.
    pub fn fronts(&self) -> PathBuf {
        self.0.join("fronts")
    }
    /// `fronts/<id>_<arch>.csv`.
    pub fn front_file(&self, id: &str, arch: Arch) -> PathBuf {
        self.fronts().join(format!("{id}_{arch}.csv"))
    }
    /// `missions.csv`.
    pub fn missions(&self) -> PathBuf {
        self.0.join("missions.csv")
    }
    /// `failures.csv`.
    pub fn failures(&self) -> PathBuf {
        self.0.join("failures.csv")
    }
    /// `manifest.json`.
    pub fn manifest(&self) -> PathBuf {
        self.0.join("manifest.json")
    }
}

fn prepare_dir(cfg: &StudyConfig, dir: &StudyDir) -> Result<(), StudyError> {
    let out = &cfg.out_dir;
    if out.exists() && !cfg.resume {
        let entries: Vec<String> = std::fs::read_dir(out)
            .map_err(io_err(out))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        if !entries.is_empty() {
            let mut shown: Vec<String> = entries.into_iter().take(4).collect();
            shown.sort();
            return Err(StudyError::OutputNotEmpty {
                path: out.display().to_string(),
                what: shown.join(", "),
            });
        }
    }
    for d in [dir.rows(), dir.fronts()] {
        std::fs::create_dir_all(&d).map_err(io_err(&d))?;
    }
    // Leftovers of an interrupted write are never results.
    for d in [dir.rows(), dir.fronts()] {
        for e in std::fs::read_dir(&d).map_err(io_err(&d))?.flatten() {
            let p = e.path();
            if p.extension().and_then(|x| x.to_str()) == Some("tmp") {
                std::fs::remove_file(&p).map_err(io_err(&p))?;
            }
        }
    }
    Ok(())
}

fn check_resumable(dir: &StudyDir, new: &Manifest) -> Result<(), StudyError> {
    let path = dir.manifest();
    if !path.exists() {
        return Ok(());
    }
    let text = std::fs::read_to_string(&path).map_err(io_err(&path))?;
    let old: Manifest = serde_json::from_str(&text).map_err(|e| StudyError::Corrupt {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let mismatch = |what: &str| StudyError::ManifestMismatch {
        path: path.display().to_string(),
        what: what.into(),
    };
    if old.archs != new.archs {
        return Err(mismatch("architecture list (--arch)"));
    }
    if old.shard != new.shard {
        return Err(mismatch("shard (--shard)"));
    }
    if old.settings != new.settings {
        return Err(mismatch("grid or DP settings"));
    }
    if old.params != new.params {
        return Err(mismatch("vehicle parameter set (--vehicle)"));
    }
    Ok(())
}

/// Whether the mission has a complete row file for the current input.
fn has_result(dir: &StudyDir, m: &MissionInput, archs: &[Arch]) -> bool {
    let Ok(rows) = read_rows(&dir.row_file(&m.id)) else {
        return false;
    };
    let Ok(bytes) = std::fs::read(&m.path) else {
        return false;
    };
    let hash = fnv1a64_hex(&bytes);
    rows.len() == archs.len()
        && rows
            .iter()
            .zip(archs)
            .all(|(r, a)| r.mission_id == m.id && r.arch == *a && r.input_fnv1a64 == hash)
}

fn write_mission(dir: &StudyDir, id: &str, out: &MissionOutput) -> Result<(), StudyError> {
    for (arch, text) in &out.fronts {
        write_atomic(&dir.front_file(id, *arch), text.as_bytes())?;
    }
    write_atomic(&dir.row_file(id), rows_to_csv(&out.rows).as_bytes())
}

/// Failures as CSV (`mission_id,input,reason`).
pub fn failures_to_csv(failures: &[Failure]) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(["mission_id", "input", "reason"])
        .expect("writing to memory cannot fail");
    for f in failures {
        w.serialize(f).expect("writing to memory cannot fail");
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8")
}

/// Runs (or resumes) a study over `inputs` (sorted by id, see
/// [`collect_inputs`]) and writes its folder; `progress` sees every event.
pub fn run_study(
    cfg: &StudyConfig,
    inputs: &[MissionInput],
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<StudySummary, StudyError> {
    let dir = StudyDir(cfg.out_dir.clone());
    prepare_dir(cfg, &dir)?;
    let selected = cfg.shard.select(inputs);
    let manifest = manifest_of(cfg, &selected, inputs.len());
    if cfg.resume {
        check_resumable(&dir, &manifest)?;
    }
    let json = serde_json::to_string_pretty(&manifest).expect("manifest serialises");
    write_atomic(&dir.manifest(), format!("{json}\n").as_bytes())?;

    let todo: Vec<&MissionInput> = selected
        .iter()
        .filter(|m| !(cfg.resume && has_result(&dir, m, &cfg.archs)))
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
                let r = evaluate_input(m, &cfg.params, &cfg.archs, &cfg.settings)
                    .and_then(|out| write_mission(&dir, &m.id, &out).map_err(|e| e.to_string()));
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
    fn fnv1a64_matches_reference_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn shard_parses_validates_and_partitions() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for bad in ["0/3", "4/3", "1/0", "x/2", "3", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let ids: Vec<usize> = (0..10).collect();
        let mut all: Vec<usize> = (1..=3)
            .flat_map(|i| Shard::new(i, 3).unwrap().select(&ids))
            .collect();
        all.sort();
        assert_eq!(all, ids);
        assert_eq!(Shard::new(2, 3).unwrap().select(&ids), vec![1, 4, 7]);
    }

    #[test]
    fn metadata_seed_reads_header_comments_only() {
        assert_eq!(
            metadata_seed("# network: x\n# seed: 7\ntime_s,speed_mps\n"),
            Some("7".into())
        );
        assert_eq!(metadata_seed("time_s,speed_mps\n# seed: 7\n"), None);
    }

    #[test]
    fn empty_rows_csv_has_the_full_header() {
        let text = rows_to_csv(&[]);
        assert_eq!(text.trim_end().split(',').count(), ROW_HEADER.len());
        assert!(rows_from_csv("x", &text).unwrap().is_empty());
    }

    #[test]
    fn ids_that_cannot_name_files_are_rejected() {
        assert!(check_id("a-s1-veh_3").is_ok());
        for bad in ["", ".hidden", "a/b", "a\\b"] {
            assert!(check_id(bad).is_err(), "{bad}");
        }
    }
}
