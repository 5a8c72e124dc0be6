//! The "Examples:" sections of `--help`: commands that run from the
//! repository root on its committed files. A `#` line says what the commands
//! under it do; one that mentions minutes marks them as long.

/// `h2hev --help`.
pub const TOP: &str = "\
Examples:
  # The standard cycles, then the features of two of them:
  h2hev cycles standard --out cycles-new
  h2hev mission cycles/wltc_class3b.csv cycles/highway.csv
  # The base vehicle, then the H2-NOx fronts of the parallel hybrid, on WLTC:
  h2hev simulate cycles/wltc_class3b.csv
  h2hev front cycles/wltc_class3b.csv --arch parallel
  # A study of three cycles, its KPI table and its analysis:
  h2hev study cycles/wltc_class3b.csv cycles/highway.csv cycles/mountain.csv --arch parallel --out study
  h2hev table study
  h2hev analyse study --out analysis
Every command has its own --help with examples.";

/// `h2hev cycles --help`.
pub const CYCLES: &str = "\
Examples:
  h2hev cycles standard --out cycles-new
  h2hev cycles compare cycles/real_driving.csv cycles/real_driving_motorway.csv
  # 20 Monaco missions (a minute or two; needs the sumo build):
  h2hev cycles generate --network monaco --missions 20 --seed 1 --out missions";

/// `h2hev cycles standard --help`.
pub const CYCLES_STANDARD: &str = "\
Examples:
  # The six standard cycles, the same bytes as in cycles/:
  h2hev cycles standard --out cycles-new";

/// `h2hev cycles generate --help`.
pub const CYCLES_GENERATE: &str = "\
Examples:
  # 20 Monaco missions of seed 1 (a minute or two); mission n of a seed is the same whatever --missions:
  h2hev cycles generate --network monaco --missions 20 --seed 1 --out missions
  # Replace the set by 40 missions; the first 20 files stay byte for byte the same:
  h2hev cycles generate --network monaco --missions 40 --seed 1 --out missions --force
  # Ten missions over the Port d'Envalira and back, with the options of cycles/andorra_pass/ (minutes):
  h2hev cycles generate --network andorra --missions 10 --seed 1 --demand 0.05 --from 1.5212,42.5069,1000 --via \"1.7194,42.5402;1.7318,42.5445;1.7194,42.5402\" --to 1.4921,42.4667,500 --out andorra_pass
  # Every driver with the EIDM car-following model and a 1.2 s headway (minutes):
  h2hev cycles generate --network monaco --missions 5 --seed 2 --car-following eidm --tau 1.2 --out eidm
  # Your own demand: the vehicles of a SUMO configuration, with a vType file for the recorded ones (a minute):
  h2hev cycles generate --sumocfg tests/fixtures/sumo/monaco_demo.sumocfg --seed 1 --out own
  h2hev cycles generate --network monaco --routes tests/fixtures/sumo/monaco_demo.rou.xml --vtype tests/fixtures/sumo/h2_car.add.xml --seed 1 --out own_vtype";

/// `h2hev network --help`.
pub const NETWORK: &str = "\
Examples:
  # A network with elevation from the Monaco test snippet and its DEM (a minute; needs the sumo build):
  h2hev network build --osm tests/fixtures/osm/monaco_casino.osm --dem sumo-networks/monaco/source/N43E007_srtm3v21_voidfilled.tif --type-map urban --out sumo-networks/casino";

/// `h2hev network build --help`.
pub const NETWORK_BUILD: &str = "\
Examples:
  # Andorra la Vella from the test snippet and an SRTM3 tile (a minute; needs the sumo build):
  h2hev network build --osm tests/fixtures/osm/andorra_la_vella.osm.gz --dem sumo-networks/andorra/source/N42E001.hgt.zip --out sumo-networks/vella
  # Bayreuth straddles 50 N: both tiles are needed (a minute or two):
  h2hev network build --osm sumo-networks/bayreuth/source/north-bayreuth.osm.gz --dem sumo-networks/bayreuth/source/N49E011.hgt.zip --dem sumo-networks/bayreuth/source/N50E011.hgt.zip --out bayreuth --force";

/// `h2hev cycles compare --help`.
pub const CYCLES_COMPARE: &str = "\
Examples:
  # The composed real drive against the recorded one:
  h2hev cycles compare cycles/real_driving.csv cycles/real_driving_motorway.csv
  # Two generated sets against the recorded drive, with the statistics and SAFDs as CSV:
  h2hev cycles compare cycles/real_driving_motorway.csv cycles/monaco_urban cycles/andorra_pass --out realism.csv --safd-out safd.csv";

/// `h2hev mission --help`.
pub const MISSION: &str = "\
Examples:
  h2hev mission cycles/wltc_class3b.csv cycles/highway.csv cycles/mountain.csv
  # The RDE trip rules of the composed real drive, as JSON:
  h2hev mission cycles/real_driving.csv --rde --json";

/// `h2hev vehicle --help`.
pub const VEHICLE: &str = "\
Examples:
  # Write the default parameter set, edit it, check it:
  h2hev vehicle dump --out my_car.toml
  h2hev vehicle check my_car.toml";

/// `h2hev vehicle dump --help`.
pub const VEHICLE_DUMP: &str = "\
Examples:
  h2hev vehicle dump --out my_car.toml
  h2hev vehicle dump";

/// `h2hev vehicle check --help`.
pub const VEHICLE_CHECK: &str = "\
Examples:
  # The calibrated parameter set:
  h2hev vehicle check calibration/paper-run/best.toml";

/// `h2hev simulate --help`.
pub const SIMULATE: &str = "\
Examples:
  h2hev simulate cycles/wltc_class3b.csv
  # JSON with the energy terms, and the per-step trace, on the mountain cycle:
  h2hev simulate cycles/mountain.csv --json --trace mountain_trace.csv
  # The calibrated parameter set under the paper's convention:
  h2hev simulate cycles/wltc_class3b.csv --vehicle calibration/paper-run/best.toml --convention paper";

/// `h2hev front --help`.
pub const FRONT: &str = "\
Examples:
  # The parallel hybrid on WLTC (a few seconds):
  h2hev front cycles/wltc_class3b.csv --arch parallel
  # S★ and S▲ stage by stage, and the optimum of the NOx weight 50 g H2 per g NOx:
  h2hev front cycles/wltc_class3b.csv --arch parallel --trajectories star,tri --weight 50 --out wltc-traj
  # All hybrids, files in wltc/, and the KPI change on a grid refined by 2 (minutes):
  h2hev front cycles/wltc_class3b.csv --arch all --check-convergence --out wltc";

/// `h2hev bench --help`.
pub const BENCH: &str = "\
Examples:
  # DP throughput, the wall time of a full mixed front and the study throughput on 4 missions, once:
  h2hev bench --repeat 1 --study-missions 4
  h2hev bench dpm-hev --json
  # The committed benchmark: medians of 3, study throughput on 20 missions of cycles/monaco_urban (a minute):
  h2hev bench --json";

/// `h2hev bench dpm-hev --help`.
pub const BENCH_DPM_HEV: &str = "\
Examples:
  h2hev bench dpm-hev
  h2hev bench dpm-hev --nx 121 --nu 41 --json";

/// `h2hev study --help`.
pub const STUDY: &str = "\
Examples:
  # Three cycles, the parallel hybrid; run again with --resume, nothing is left to do:
  h2hev study cycles/wltc_class3b.csv cycles/highway.csv cycles/mountain.csv --arch parallel --out study
  h2hev study cycles/wltc_class3b.csv cycles/highway.csv cycles/mountain.csv --arch parallel --out study --resume
  # The Monaco urban set in two shards on 2 threads each, then the merged table (minutes):
  h2hev study cycles/monaco_urban --out shard1 --shard 1/2 --threads 2
  h2hev study cycles/monaco_urban --out shard2 --shard 2/2 --threads 2
  h2hev table shard1 shard2";

/// `h2hev table --help`.
pub const TABLE: &str = "\
Examples:
  # The KPIs and statistics of the 200-mission Monaco study:
  h2hev table results/monaco-200/study
  # The statistics as LaTeX (booktabs, amssymb):
  h2hev table results/monaco-200/study --table stats --format tex
  # Two city studies together, statistics as CSV, and their rows in one file:
  h2hev table results/cities/monaco/study results/cities/berlin/study --table stats --format csv --merged merged.csv";

/// `h2hev analyse --help`.
pub const ANALYSE: &str = "\
Examples:
  # A study of three cycles, then its analysis:
  h2hev study cycles/wltc_class3b.csv cycles/highway.csv cycles/mountain.csv --arch parallel --out study
  h2hev analyse study --out analysis
  # The same study labelled, a coarser bootstrap, intervals of +-2 pp, no front cloud:
  h2hev analyse --label cycles=study --resamples 500 --half-width 2 --no-fronts --out analysis-labelled";

/// `h2hev plot --help`.
pub const PLOT: &str = "\
Examples:
  h2hev plot front results/paper/fronts --mission wltc --out wltc_fronts.svg
  h2hev plot study results/monaco-200/study --out plots";

/// `h2hev plot front --help`.
pub const PLOT_FRONT: &str = "\
Examples:
  # The WLTC fronts of the paper's report (a folder of <mission>_<arch>.csv files):
  h2hev plot front results/paper/fronts --mission wltc --out wltc_fronts.svg";

/// `h2hev plot study --help`.
pub const PLOT_STUDY: &str = "\
Examples:
  h2hev plot study results/monaco-200/study --out plots";

/// `h2hev plot engine --help`.
pub const PLOT_ENGINE: &str = "\
Examples:
  # The engine points of the parallel hybrid's S★ and S▲ on WLTC:
  h2hev plot engine cycles/wltc_class3b.csv --arch parallel --out wltc_engine.svg";

/// `h2hev plot trajectories --help`.
pub const PLOT_TRAJECTORIES: &str = "\
Examples:
  h2hev front cycles/wltc_class3b.csv --arch parallel --trajectories star,tri --out wltc
  h2hev plot trajectories wltc --out figures";

/// `h2hev paper --help`.
pub const PAPER: &str = "\
Examples:
  # The mission of a generated index that the urban rule picks:
  h2hev paper --select-urban tests/fixtures/monaco_s1_m50_index.csv
  # The whole study into paper/ (minutes):
  h2hev paper --out paper
  # Against the committed report, without the run under the other convention (minutes):
  h2hev paper --out paper --before results/paper --no-other-convention";

/// `h2hev calibrate --help`.
pub const CALIBRATE: &str = "\
Examples:
  # 20 search evaluations of the paper's calibration, then 20 more (minutes):
  h2hev calibrate calibration/paper.toml --out calib --max-evals 20
  h2hev calibrate calibration/paper.toml --out calib --max-evals 40 --resume";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::example_lines::{commands, words};
    use crate::cli::Cli;
    use clap::{CommandFactory, Parser};

    /// Every command and subcommand, as the words before its options.
    fn all_commands() -> Vec<(Vec<String>, clap::Command)> {
        fn walk(
            path: Vec<String>,
            cmd: clap::Command,
            out: &mut Vec<(Vec<String>, clap::Command)>,
        ) {
            for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
                let mut p = path.clone();
                p.push(sub.get_name().to_string());
                walk(p, sub.clone(), out);
            }
            out.push((path, cmd));
        }
        let mut out = Vec::new();
        walk(vec!["h2hev".into()], Cli::command(), &mut out);
        out
    }

    #[test]
    fn every_command_has_examples_that_parse() {
        for (path, mut cmd) in all_commands() {
            let help = cmd.render_long_help().to_string();
            let examples = commands(&help);
            assert!(!examples.is_empty(), "`{}` has no examples", path.join(" "));
            for (line, _) in examples {
                let args = words(&line);
                if let Err(e) = Cli::try_parse_from(&args) {
                    panic!(
                        "example `{line}` of `{}` does not parse: {e}",
                        path.join(" ")
                    );
                }
            }
        }
    }

    #[test]
    fn examples_are_found_with_their_length_marks() {
        let found = commands(STUDY);
        assert_eq!(found.len(), 5);
        assert!(!found[0].1 && !found[1].1, "the three-cycle study is quick");
        assert!(found[2].1 && found[4].1, "the Monaco shards take minutes");
    }
}
