//! Command-line definitions (clap only; the work is done in `commands`).

use clap::{Args, Parser, Subcommand, ValueEnum};
use h2hev::ocp::DpSettings;
use h2hev::pareto::SweepSettings;
use h2hev::study::Shard;
use h2hev::trajectory::{Strategy, TrajectoryError};
use h2hev::vehicle::candidates::CandidateGrid;
use h2hev::vehicle::{Arch, Convention};
use std::path::PathBuf;

#[cfg(test)]
mod example_lines;
mod examples;
mod sumo_inputs;
#[cfg(feature = "sumo")]
pub use sumo_inputs::TypeMapArg;
pub use sumo_inputs::{NetworkBuildArgs, NetworkCommand, OwnSumoArgs};

/// Optimal H2–NOx trade-off of hydrogen hybrid vehicles on driving missions.
#[derive(Parser, Debug)]
#[command(name = "h2hev", version, about, long_about = None, after_help = examples::TOP)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Top-level commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Write or generate driving cycles.
    #[command(subcommand, after_help = examples::CYCLES)]
    Cycles(CyclesCommand),
    /// SUMO networks with elevation from OSM extracts and DEM tiles.
    #[command(subcommand, after_help = examples::NETWORK)]
    Network(NetworkCommand),
    /// Print the features of missions (cycle files).
    #[command(after_help = examples::MISSION)]
    Mission(MissionArgs),
    /// Vehicle parameter files.
    #[command(subcommand, after_help = examples::VEHICLE)]
    Vehicle(VehicleCommand),
    /// Simulate the base vehicle on a cycle.
    #[command(after_help = examples::SIMULATE)]
    Simulate(SimulateArgs),
    /// Compute Pareto fronts (H2 vs NOx) and KPIs of hybrids on a cycle.
    #[command(after_help = examples::FRONT)]
    Front(FrontArgs),
    /// Benchmarks: DP throughput and front wall time, or the DPM example.
    #[command(after_help = examples::BENCH)]
    Bench(BenchArgs),
    /// Evaluate many missions (resumable, shardable): rows, fronts, manifest.
    #[command(after_help = format!("{STUDY_HELP}\n\n{}", examples::STUDY))]
    Study(StudyArgs),
    /// Merge study results (shards) and print KPI tables and statistics.
    #[command(after_help = examples::TABLE)]
    Table(TableArgs),
    /// Statistics over studies (cities): bootstrap intervals, missions needed, regressions on mission features, figures.
    #[command(after_help = examples::ANALYSE)]
    Analyse(AnalyseArgs),
    /// Plots of fronts, studies, engine operating points and trajectories.
    #[command(subcommand, after_help = examples::PLOT)]
    Plot(PlotCommand),
    /// The paper's study: WLTC fronts, equal-NOx comparisons and Table 5 (report in --out).
    #[command(after_help = examples::PAPER)]
    Paper(PaperArgs),
    /// Calibrate vehicle parameters against published targets (Nelder–Mead; resumable).
    #[command(after_help = examples::CALIBRATE)]
    Calibrate(CalibrateArgs),
}

/// `h2hev cycles ...`
#[derive(Subcommand, Debug)]
pub enum CyclesCommand {
    /// Write the standard cycles (WLTC class 3b, highway, mountain, real driving).
    #[command(after_help = examples::CYCLES_STANDARD)]
    Standard {
        /// Output folder.
        #[arg(long, default_value = "cycles")]
        out: PathBuf,
    },
    /// Generate missions by simulating a SUMO network (needs the `sumo` feature
    /// and the Python environment of scripts/setup.sh).
    #[command(after_help = examples::CYCLES_GENERATE)]
    Generate(Box<GenerateArgs>),
    /// Realism statistics of cycle sets (RPA, v·a+ 95th percentile per RDE
    /// speed class, stops, idling, hard braking, SAFD) and the SAFD distance
    /// of each set to a reference set.
    #[command(after_help = examples::CYCLES_COMPARE)]
    Compare(CompareArgs),
}

/// `h2hev cycles compare`
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Sets: folders with an index.csv (generated missions), index.csv files,
    /// or single cycle files.
    #[arg(required = true, value_name = "SET")]
    pub sets: Vec<PathBuf>,
    /// The set the SAFD distances are measured to (one of the SETs; default
    /// the first).
    #[arg(long, value_name = "SET")]
    pub reference: Option<PathBuf>,
    /// Write the statistics as CSV to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the SAFDs (long form, one row per non-empty cell) as CSV to this file.
    #[arg(long)]
    pub safd_out: Option<PathBuf>,
}

/// SUMO car-following model of `cycles generate --car-following`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(feature = "sumo"), allow(dead_code))]
pub enum CarFollowingArg {
    /// Krauss (SUMO's default).
    Krauss,
    /// Extended Intelligent Driver Model.
    Eidm,
}

/// `h2hev cycles generate`
#[derive(Args, Debug)]
#[cfg_attr(not(feature = "sumo"), allow(dead_code))]
pub struct GenerateArgs {
    /// Network name (sumo-networks/<name>) or path to a .net.xml(.gz) file.
    #[arg(long, required_unless_present = "sumocfg")]
    pub network: Option<String>,
    /// Completed missions wanted (with --routes/--sumocfg: at most this many;
    /// default every selected vehicle). The built-in demand simulates them in
    /// blocks of 16, 32, 64, ... missions (one SUMO run each), so mission n of
    /// a seed is the same whatever this count.
    #[arg(long, required_unless_present_any = ["routes", "sumocfg"])]
    pub missions: Option<usize>,
    /// Seed of the demand and of SUMO, in [0, 2^31).
    #[arg(long)]
    pub seed: u64,
    /// Output folder: one cycle CSV per mission and index.csv. It must be
    /// absent or empty, unless --force.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the set generated in --out before: its index.csv and the
    /// cycles it lists are removed first (other files stay and are named).
    #[arg(long)]
    pub force: bool,
    /// Background traffic multiplier, in (0, 5].
    #[arg(long, default_value_t = 1.0)]
    pub demand: f64,
    /// Simulated time limit of each SUMO run in s (0 = automatic; else more
    /// than the 600 s of background traffic before the first mission).
    #[arg(long, default_value_t = 0.0)]
    pub duration: f64,
    /// SUMO log file (default: a temporary file).
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// Missions start on the car edge nearest to this place (LON,LAT, WGS 84
    /// degrees); with LON,LAT,RADIUS_M on one drawn within the radius (m).
    /// Default: a random car edge.
    #[arg(long, value_name = "LON,LAT[,RADIUS_M]")]
    pub from: Option<String>,
    /// Missions pass the car edges nearest to these places, in order
    /// (separated by ';'). With --from/--to/--via, routes are the fastest
    /// chain through the places instead of random 10-40 min chains.
    #[arg(long, value_name = "LON,LAT[,R][;LON,LAT[,R]...]")]
    pub via: Option<String>,
    /// Missions end on the car edge nearest to this place (LON,LAT[,RADIUS_M]).
    /// Default: a random car edge.
    #[arg(long, value_name = "LON,LAT[,RADIUS_M]")]
    pub to: Option<String>,
    /// Car-following model of every vehicle (default: SUMO's default vehicle
    /// type, Krauss, unchanged).
    #[arg(long, value_enum)]
    pub car_following: Option<CarFollowingArg>,
    /// Driver imperfection sigma, in [0, 1] (SUMO default 0.5).
    #[arg(long)]
    pub sigma: Option<f64>,
    /// Desired time headway tau in s, in (0, 10] (SUMO default 1).
    #[arg(long)]
    pub tau: Option<f64>,
    /// Maximum acceleration in m/s², in (0, 10] (SUMO default 2.6).
    #[arg(long)]
    pub accel: Option<f64>,
    /// Comfortable deceleration in m/s², in (0, 9] (SUMO default 4.5).
    #[arg(long)]
    pub decel: Option<f64>,
    /// A user's route files or SUMO configuration, and vehicle type.
    #[command(flatten)]
    pub own: OwnSumoArgs,
}

/// Options shared by commands that evaluate vehicles.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Vehicle parameter file (TOML; `h2hev vehicle dump` writes the defaults).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Modelling convention: `fair` (the parameter set as given; the default of
    /// every command but `paper`) or `paper` (base vehicle without auxiliary
    /// load, inertia m·a; the default of `paper`).
    #[arg(long, value_enum)]
    pub convention: Option<Convention>,
    /// Altitude smoothing window for the grade, m.
    #[arg(long, default_value_t = 30.0)]
    pub grade_window_m: f64,
}

/// Options of reading cycle files.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// Vehicle to read from a SUMO FCD export (needed when it holds several;
    /// other formats hold one vehicle and ignore it, with a warning).
    #[arg(long, value_name = "ID")]
    pub vehicle_id: Option<String>,
}

/// Options of the DP and the control grid.
#[derive(Args, Debug, Clone)]
pub struct GridArgs {
    /// SoC grid step.
    #[arg(long, default_value_t = DpSettings::default().soc_step)]
    pub soc_step: f64,
    /// Engine torque levels per engine speed.
    #[arg(long, default_value_t = CandidateGrid::default().engine_torque_steps)]
    pub torque_steps: usize,
    /// Engine speed levels of the series generator set.
    #[arg(long, default_value_t = CandidateGrid::default().engine_speed_steps)]
    pub speed_steps: usize,
    /// Split levels of the mixed vehicle's electric torque.
    #[arg(long, default_value_t = CandidateGrid::default().split_steps)]
    pub split_steps: usize,
    /// Least number of points per front.
    #[arg(long, default_value_t = SweepSettings::default().min_points)]
    pub points: usize,
    /// Keep candidates dominated in (P_b, H2, NOx).
    #[arg(long)]
    pub no_prune: bool,
    /// Width of the final-SoC window [target, target + width].
    #[arg(long, default_value_t = DpSettings::default().final_soc_window)]
    pub final_soc_window: f64,
}

/// `h2hev mission FILE...`
#[derive(Args, Debug)]
pub struct MissionArgs {
    /// Cycle files: h2hev CSV, FASTSim 2/3 CSV, SUMO FCD XML or
    /// emissionsDrivingCycle timeline (README "Formats").
    ///
    /// Limits (README "Formats"): at most 64 MiB and 1e6 samples, steps of at
    /// most 60 s (shorter gaps are interpolated linearly), at most 24 h, speed
    /// in [0, 250] km/h, altitude in [-1000, 9000] m or |grade| <= 100 %, at
    /// least 1 m driven.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Input options.
    #[command(flatten)]
    pub input: InputArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Altitude smoothing window for the grade, m.
    #[arg(long, default_value_t = 30.0)]
    pub grade_window_m: f64,
    /// Also check the trip rules of RDE tests (distance shares, part lengths,
    /// duration, urban mean speed, time above 100 km/h, elevation gain, start
    /// and end altitude, order) and print which rules each cycle meets.
    #[arg(long)]
    pub rde: bool,
}

/// `h2hev vehicle ...`
#[derive(Subcommand, Debug)]
pub enum VehicleCommand {
    /// Write the default parameter set as TOML.
    #[command(after_help = examples::VEHICLE_DUMP)]
    Dump {
        /// Output file (standard output when absent).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Check a parameter file and print a summary.
    #[command(after_help = examples::VEHICLE_CHECK)]
    Check {
        /// The TOML file.
        file: PathBuf,
    },
}

/// `h2hev simulate`
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Cycle file: h2hev CSV, FASTSim 2/3 CSV, SUMO FCD XML or
    /// emissionsDrivingCycle timeline (README "Formats").
    pub file: PathBuf,
    /// Input options.
    #[command(flatten)]
    pub input: InputArgs,
    /// Architecture (only `base` has no control to optimise).
    #[arg(long, default_value = "base")]
    pub arch: Arch,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the per-step trace to this CSV file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Model options.
    #[command(flatten)]
    pub model: ModelArgs,
}

/// `h2hev front`
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("output").args(["out", "json"]).multiple(true)))]
pub struct FrontArgs {
    /// Cycle file: h2hev CSV, FASTSim 2/3 CSV, SUMO FCD XML or
    /// emissionsDrivingCycle timeline (README "Formats").
    ///
    /// Limits (README "Formats"): at most 64 MiB and 1e6 samples, steps of at
    /// most 60 s (shorter gaps are interpolated linearly), at most 24 h, speed
    /// in [0, 250] km/h, altitude in [-1000, 9000] m or |grade| <= 100 %, at
    /// least 1 m driven.
    pub file: PathBuf,
    /// Input options.
    #[command(flatten)]
    pub input: InputArgs,
    /// Architecture: mixed, series, parallel or all.
    #[arg(long, default_value = "all")]
    pub arch: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write each front as CSV (and the summary as JSON) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also solve on a grid refined by 2 in every direction and report the KPI changes.
    #[arg(long)]
    pub check_convergence: bool,
    /// Also trace these calibrations stage by stage (comma-separated: star,
    /// tri, equal_nox, min_nox): one CSV per architecture and strategy in
    /// <out>/trajectories/ and the rows under `trajectories` in --json.
    #[arg(long, value_name = "NAMES", value_delimiter = ',', value_parser = parse_strategy, requires = "output")]
    pub trajectories: Vec<Strategy>,
    /// Also trace the optimum of this NOx weight λ_N (g H2 per g NOx, >= 0;
    /// repeatable), like --trajectories.
    #[arg(long, value_name = "W", value_parser = parse_weight, requires = "output")]
    pub weight: Vec<Strategy>,
    /// Model options.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Grid options.
    #[command(flatten)]
    pub grid: GridArgs,
}

/// The rules of a study folder, after the options of `h2hev study --help`.
const STUDY_HELP: &str = "\
Lock: the run holds an exclusive lock on OUT/.lock (the operating system's, released when the \
process ends, also when it is killed); a second study on the same --out, --resume too, exits \
with code 2: \"another h2hev study (pid N, started ...) holds OUT/.lock\".
Hashes: manifest.json records the SHA-256 of every cycle file, of the --vehicle file and of \
every map it names (or \"built_in_defaults\" without --vehicle), as sha256sum prints them.
Resume: --resume needs the same --arch, --shard, grid, vehicle parameters and file hashes as \
the manifest (a changed file is named with both hashes); a mission whose cycle file changed is \
evaluated again; an absent or empty folder starts afresh; a folder with results but no \
manifest.json is refused.";

fn parse_strategy(s: &str) -> Result<Strategy, String> {
    s.trim().parse().map_err(|e: TrajectoryError| e.to_string())
}

fn parse_weight(s: &str) -> Result<Strategy, String> {
    let w: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: expected a number (g H2 per g NOx)"))?;
    Strategy::weight(w).map_err(|e| e.to_string())
}

/// `h2hev study`
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Cycle files, folders of cycle files (every *.csv and SUMO FCD *.xml
    /// but index.csv; what is skipped is listed) or index.csv files.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Input options.
    #[command(flatten)]
    pub input: InputArgs,
    /// Output folder (must be empty or absent unless --resume).
    #[arg(long)]
    pub out: PathBuf,
    /// Architectures: a comma-separated list of mixed, series, parallel, or all.
    #[arg(long, default_value = "all")]
    pub arch: String,
    /// Continue an interrupted study in --out: missions with results are skipped
    /// (same options and vehicle/map files required; see below).
    #[arg(long)]
    pub resume: bool,
    /// Evaluate only share i of n (1-based), e.g. 2/4; merge the shards with `h2hev table`.
    #[arg(long, default_value = "1/1")]
    pub shard: Shard,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Model options.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Grid options.
    #[command(flatten)]
    pub grid: GridArgs,
}

/// Output format of `h2hev table`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// Markdown.
    Md,
    /// CSV.
    Csv,
    /// LaTeX (booktabs).
    Tex,
    /// One JSON document: KPIs (fractions), statistics and the counts of unused rows.
    Json,
}

/// Which tables `h2hev table` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableKind {
    /// The KPIs of every (mission, arch); then the statistics when there are several missions.
    Both,
    /// Only the per-mission KPIs.
    Missions,
    /// Only the statistics per network/family and architecture.
    Stats,
}

/// `h2hev table`
#[derive(Args, Debug)]
pub struct TableArgs {
    /// Study folders (or their missions.csv files); several are merged (e.g. shards).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    pub format: TableFormat,
    /// Which tables to print.
    #[arg(long, value_enum, default_value = "both")]
    pub table: TableKind,
    /// Also write the merged rows to this file (the format of missions.csv).
    #[arg(long)]
    pub merged: Option<PathBuf>,
    /// Make the table even when shards are missing or unfinished (warns and
    /// says what is missing); without it such results are refused.
    #[arg(long)]
    pub allow_partial: bool,
}

/// A `--label NAME=DIR` of `h2hev analyse`.
fn parse_label(s: &str) -> Result<(String, PathBuf), String> {
    match s.split_once('=') {
        Some((name, dir)) if !name.trim().is_empty() && !dir.trim().is_empty() => {
            Ok((name.trim().to_string(), PathBuf::from(dir.trim())))
        }
        _ => Err(format!(
            "`{s}`: expected NAME=DIR with a non-empty name and folder, e.g. \
             monaco=results/monaco-200/study"
        )),
    }
}

/// `h2hev analyse`
#[derive(Args, Debug)]
pub struct AnalyseArgs {
    /// Study folders written by `h2hev study`, one per city or name (labelled by the
    /// network of their rows unless --label names them).
    pub studies: Vec<PathBuf>,
    /// Label of a study, NAME=DIR (repeatable); a DIR not among the studies is added.
    #[arg(long, value_name = "NAME=DIR", value_parser = parse_label)]
    pub label: Vec<(String, PathBuf)>,
    /// Output folder: analysis.md, kpi_stats.csv, regression.csv, features.csv,
    /// analysis.json and figures/ (SVG and PNG).
    #[arg(long)]
    pub out: PathBuf,
    /// Half-width of the 95 % interval of a mean, in percentage points, for which the
    /// needed mission count n = ceil((1.96·s/h)²) is given.
    #[arg(long, default_value_t = 1.0)]
    pub half_width: f64,
    /// Bootstrap resamples (at least 100).
    #[arg(long, default_value_t = 2000)]
    pub resamples: usize,
    /// Seed of the bootstrap.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder of the studies' cycles (<mission>.csv), searched before the paths in each
    /// manifest (repeatable); the braking-share feature is computed from them.
    #[arg(long, value_name = "DIR")]
    pub cycles: Vec<PathBuf>,
    /// Do not draw the front cloud (for studies whose fronts/ folder is absent).
    #[arg(long)]
    pub no_fronts: bool,
}

/// `h2hev plot ...`
#[derive(Subcommand, Debug)]
pub enum PlotCommand {
    /// Normalised H2–NOx fronts of one mission of a study (all its architectures).
    #[command(after_help = examples::PLOT_FRONT)]
    Front {
        /// Study folder (or a folder of <mission>_<arch>.csv front files).
        dir: PathBuf,
        /// Mission id.
        #[arg(long)]
        mission: String,
        /// Output SVG (required: nothing is written into the study folder).
        #[arg(long)]
        out: PathBuf,
    },
    /// KPI histograms and ΔH2 against mission features for study folders.
    #[command(after_help = examples::PLOT_STUDY)]
    Study {
        /// Study folders (merged like `h2hev table`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder for the SVG files.
        #[arg(long)]
        out: PathBuf,
        /// Also plot the fronts of every mission into <out>/fronts/.
        #[arg(long)]
        fronts: bool,
    },
    /// Engine operating points of S★ and S▲ on the NOx map, for one cycle.
    #[command(after_help = examples::PLOT_ENGINE)]
    Engine {
        /// Cycle file (any format of README "Formats").
        file: PathBuf,
        /// Input options.
        #[command(flatten)]
        input: InputArgs,
        /// Architecture (mixed, series or parallel).
        #[arg(long, default_value = "mixed")]
        arch: Arch,
        /// Output SVG.
        #[arg(long)]
        out: PathBuf,
        /// Model options.
        #[command(flatten)]
        model: ModelArgs,
        /// Grid options.
        #[command(flatten)]
        grid: GridArgs,
    },
    /// Figures (SVG and PNG) of the trajectories of `front --trajectories`:
    /// engine points on the efficiency and NOx maps, parallel-mode torque
    /// split, SoC over time, EV-mode energy.
    #[command(after_help = examples::PLOT_TRAJECTORIES)]
    Trajectories {
        /// Folder of `front --out` (or its trajectories/ subfolder).
        dir: PathBuf,
        /// Output folder for the figures.
        #[arg(long)]
        out: PathBuf,
        /// Vehicle file of the maps (default: the one the trajectories were computed with).
        #[arg(long)]
        vehicle: Option<PathBuf>,
        /// Modelling convention (default: the one the trajectories were computed with).
        #[arg(long, value_enum)]
        convention: Option<Convention>,
    },
}

/// `h2hev paper`
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output folder: README.md, tables (CSV), fronts, plots (SVG), manifest.json.
    #[arg(long, default_value = "results/paper")]
    pub out: PathBuf,
    /// Urban cycle file (default: the committed cycles/urban_monaco.csv, built in).
    #[arg(long)]
    pub urban: Option<PathBuf>,
    /// Only print the mission that the urban selection rule picks from this
    /// generated index.csv (see cycles/PROVENANCE.md), then exit.
    #[arg(long, value_name = "INDEX")]
    pub select_urban: Option<PathBuf>,
    /// Folder of urban missions whose KPI distribution is reported next to
    /// the picked urban cycle ("none" to skip).
    #[arg(long, default_value = "cycles/monaco_urban")]
    pub urban_set: PathBuf,
    /// Folder of Andorra pass missions whose KPI distribution is reported
    /// ("none" to skip).
    #[arg(long, default_value = "cycles/andorra_pass")]
    pub pass_set: PathBuf,
    /// An earlier report folder (its table5.csv and equal_nox_wltc.csv) for a
    /// before → after table.
    #[arg(long)]
    pub before: Option<PathBuf>,
    /// Skip the second run under the other convention.
    #[arg(long)]
    pub no_other_convention: bool,
    /// Model options.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Grid options.
    #[command(flatten)]
    pub grid: GridArgs,
}

/// `h2hev calibrate`
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Calibration spec (TOML): [search], [[parameter]], [[target]], [[constraint]];
    /// see calibration/paper.toml.
    pub spec: PathBuf,
    /// Output folder: evaluations.csv (the log), best.toml, residuals.csv,
    /// sensitivity.csv, conflicts.csv, README.md.
    #[arg(long)]
    pub out: PathBuf,
    /// Continue the run in --out (evaluations in its log are not repeated).
    #[arg(long)]
    pub resume: bool,
    /// Start vehicle (TOML; default: the built-in parameter set).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Urban cycle of the `urban.*` targets (default: the built-in one).
    #[arg(long)]
    pub urban: Option<PathBuf>,
    /// Override search.max_evals of the spec.
    #[arg(long)]
    pub max_evals: Option<usize>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// `h2hev bench`
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// A specific benchmark problem.
    #[command(subcommand)]
    pub problem: Option<BenchProblem>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Repetitions (the median is reported).
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Folder of the study-throughput set: its first --study-missions
    /// missions by id are evaluated (mixed front, all threads) once.
    #[arg(long, value_name = "DIR", default_value = "cycles/monaco_urban")]
    pub study_set: PathBuf,
    /// Missions of the study-throughput set (0: no study throughput).
    #[arg(long, value_name = "N", default_value_t = 20)]
    pub study_missions: usize,
}

/// Benchmark problems.
#[derive(Subcommand, Debug)]
pub enum BenchProblem {
    /// The DPM parallel-HEV example on JN10-15 with DPM's conventions.
    #[command(after_help = examples::BENCH_DPM_HEV)]
    DpmHev {
        /// SoC grid points.
        #[arg(long, default_value_t = 61)]
        nx: usize,
        /// Torque-split grid points.
        #[arg(long, default_value_t = 21)]
        nu: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    #[test]
    fn clap_definitions_are_consistent() {
        Cli::command().debug_assert();
    }
}
