//! The report: `README.md`, CSV tables, front files, plots and the manifest.

use super::*;
use crate::evaluate::Settings;
use crate::report::plots::{tradeoff_svg, FrontSeries};
use crate::report::tables::{pct, Format, Table};
use crate::study::write_atomic;
use crate::vehicle::Arch;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `manifest.json` of the paper study.
#[derive(Serialize)]
pub struct PaperManifest<'a> {
    /// Crate name and version.
    pub h2hev_version: String,
    /// Numerical settings.
    pub settings: &'a Settings,
    /// Vehicle parameters.
    pub params: serde_json::Value,
    /// The urban selection rule.
    pub urban_rule: &'static str,
    /// The command that generates the urban candidates.
    pub urban_command: &'static str,
    /// Cycles with features, base values and timing.
    pub cycles: &'a [CycleRun],
    /// Per cycle and hybrid: front points, DP transitions and wall time.
    pub fronts: Vec<FrontTiming>,
    /// Total wall time, s.
    pub wall_s: f64,
    /// Files written, relative to the output folder.
    pub files: Vec<String>,
}

/// Cost of one front.
#[derive(Serialize)]
pub struct FrontTiming {
    /// Cycle key.
    pub cycle: &'static str,
    /// Architecture.
    pub arch: Arch,
    /// Solved points.
    pub points: usize,
    /// Candidates after pruning, summed over stages.
    pub candidates: usize,
    /// DP transitions.
    pub transitions: u64,
    /// Wall time (candidates, front, KPIs), s.
    pub wall_s: f64,
}

fn mkdir(p: &Path) -> Result<(), PaperError> {
    std::fs::create_dir_all(p).map_err(|cause| PaperError::Io {
        path: p.display().to_string(),
        cause,
    })
}

/// Writes the report into `out`: `README.md`, `table5.csv`,
/// `equal_nox_wltc.csv`, `cycles.csv`, `fronts/<cycle>_<arch>.csv`,
/// `plots/<cycle>_tradeoff.svg` and `manifest.json`. Returns the files
/// written (relative to `out`).
pub fn write_report(
    res: &PaperResults,
    out: &Path,
    command: &str,
) -> Result<Vec<PathBuf>, PaperError> {
    mkdir(&out.join("fronts"))?;
    mkdir(&out.join("plots"))?;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut put = |rel: PathBuf, bytes: &[u8]| -> Result<(), PaperError> {
        write_atomic(&out.join(&rel), bytes)?;
        files.push(rel);
        Ok(())
    };
    let tables = [
        ("table5.csv", table5(res)),
        ("equal_nox_wltc.csv", equal_nox_table(res)),
        ("cycles.csv", cycles_table(res)),
    ];
    for (name, t) in &tables {
        put(PathBuf::from(name), t.render(Format::Csv).as_bytes())?;
    }
    for run in &res.runs {
        for r in &run.archs {
            let rel = PathBuf::from("fronts").join(format!("{}_{}.csv", run.which.key(), r.arch));
            put(
                rel,
                r.front.to_csv(run.base.h2_g, run.base.nox_g).as_bytes(),
            )?;
        }
    }
    let mut plots = Vec::new();
    for run in &res.runs {
        let rel = PathBuf::from("plots").join(format!("{}_tradeoff.svg", run.which.key()));
        let series: Vec<FrontSeries> = [Arch::Parallel, Arch::Series, Arch::Mixed]
            .iter()
            .filter_map(|&a| run.arch(a))
            .map(|r| FrontSeries::from_front(r.arch, &r.front, run.base.h2_g, run.base.nox_g))
            .collect();
        let title = format!("H2–NOx trade-off, {} ({})", run.which.label(), run.name);
        tradeoff_svg(&out.join(&rel), &title, &series)?;
        plots.push(rel);
    }
    let readme = render_readme(res, command, &tables[0].1, &tables[1].1, &tables[2].1);
    put(PathBuf::from("README.md"), readme.as_bytes())?;
    files.extend(plots);
    let manifest = PaperManifest {
        h2hev_version: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        settings: &res.settings,
        params: serde_json::to_value(&res.params).unwrap_or(serde_json::Value::Null),
        urban_rule: URBAN_RULE,
        urban_command: URBAN_COMMAND,
        cycles: &res.runs,
        fronts: res
            .runs
            .iter()
            .flat_map(|run| {
                run.archs.iter().map(|r| FrontTiming {
                    cycle: run.which.key(),
                    arch: r.arch,
                    points: r.front.points.len(),
                    candidates: r.candidates,
                    transitions: r.transitions,
                    wall_s: r.wall_s,
                })
            })
            .collect(),
        wall_s: res.wall_s,
        files: files
            .iter()
            .chain([&PathBuf::from("manifest.json")])
            .map(|p| p.display().to_string())
            .collect(),
    };
    let json = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    write_atomic(&out.join("manifest.json"), json.as_bytes())?;
    files.push(PathBuf::from("manifest.json"));
    Ok(files)
}

fn pp(x: f64) -> String {
    format!("{:+.1} pp", x * 100.0)
}

/// Data-driven checks of the paper's qualitative statements.
fn qualitative_checks(res: &PaperResults) -> Vec<String> {
    let mut out = Vec::new();
    let yes = |b: bool| if b { "yes" } else { "**no**" };
    if let Some(w) = res.run(PaperCycle::Wltc) {
        let all_beat = Arch::HYBRIDS
            .iter()
            .all(|&a| w.h2_equal_nox_g(a).is_some_and(|h| h < w.base.h2_g));
        out.push(format!(
            "Every hybrid beats the base vehicle on WLTC at equal NOx (paper: yes): {}.",
            yes(all_beat)
        ));
        let sp = compare(
            w,
            Comparison {
                a: Arch::Series,
                b: Arch::Parallel,
            },
        );
        if let Some(sp) = sp {
            out.push(format!(
                "Series better than parallel on WLTC at equal NOx (paper: yes, by 0.8 %): {} ({}).",
                yes(sp < 0.0),
                if sp < 0.0 {
                    format!("by {:.1} %", -sp * 100.0)
                } else {
                    format!("series uses {:.1} % more", sp * 100.0)
                }
            ));
        }
        let mp = compare(
            w,
            Comparison {
                a: Arch::Mixed,
                b: Arch::Parallel,
            },
        );
        let ms = compare(
            w,
            Comparison {
                a: Arch::Mixed,
                b: Arch::Series,
            },
        );
        if let (Some(mp), Some(ms)) = (mp, ms) {
            out.push(format!(
                "Mixed is the best hybrid on WLTC at equal NOx (paper: yes): {}.",
                yes(mp <= 0.0 && ms <= 0.0)
            ));
        }
    }
    for run in res.runs.iter().filter(|r| r.which != PaperCycle::Wltc) {
        let (Some(paper), Some(m)) = (run.which.paper_table5(), run.arch(Arch::Mixed)) else {
            continue;
        };
        let k = &m.kpis;
        let mut s = format!(
            "{} (mixed): ΔH2_add {}, ΔH2 {}, f_x {} against the paper",
            run.which.label(),
            pp(k.dh2_add - paper.dh2_add),
            pp(k.dh2 - paper.dh2),
            pp(k.f_x - paper.f_x)
        );
        if k.s_tri_reachable != paper.s_tri_reachable {
            let _ = write!(
                s,
                "; S▲ is {} here but {} in the paper",
                if k.s_tri_reachable {
                    "reachable"
                } else {
                    "unreachable"
                },
                if paper.s_tri_reachable {
                    "reachable"
                } else {
                    "unreachable"
                }
            );
        } else {
            let _ = write!(
                s,
                "; S▲ {} as in the paper",
                if k.s_tri_reachable {
                    "reachable"
                } else {
                    "unreachable"
                }
            );
        }
        s.push('.');
        out.push(s);
    }
    out
}

/// The Markdown report.
pub fn render_readme(
    res: &PaperResults,
    command: &str,
    table5: &Table,
    equal_nox: &Table,
    cycles: &Table,
) -> String {
    let s = &res.settings;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# The paper's study, reproduced with h2hev\n\n\
         Written by `{command}` ({} {}; {:.0} s wall). The study of MODEL.md §8–9: \
         H2–NOx fronts of the parallel, series and mixed H2-HEV by dynamic programming over \
         the SoC for a sweep of NOx weights, normalised by the base vehicle (H2₀, NOx₀) on the \
         same cycle. Grid: SoC step {}, {} engine torque levels, {} generator-set speeds, \
         {} split levels, at least {} points per front (see `manifest.json`).\n",
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION"),
        res.wall_s,
        s.dp.soc_step,
        s.candidates.engine_torque_steps,
        s.candidates.engine_speed_steps,
        s.candidates.split_steps,
        s.sweep.min_points,
    );
    let _ = writeln!(o, "## WLTC: the trade-off and the equal-NOx comparisons\n");
    let _ = writeln!(
        o,
        "![H2–NOx trade-off on WLTC](plots/wltc_tradeoff.svg)\n\n\
         [plots/wltc_tradeoff.svg](plots/wltc_tradeoff.svg): normalised fronts (x: NOx/NOx₀, \
         log scale; y: H2/H2₀), the base vehicle at (1, 1), S★ (least H2), S▲ \
         (NOx = 0.1·NOx₀) and S■ (least NOx).\n"
    );
    let _ = writeln!(o, "{}", equal_nox.render(Format::Markdown));
    let _ = writeln!(
        o,
        "H2 at NOx = NOx₀ is read off each front by linear interpolation between the two \
         neighbouring computed points (`Kpis::h2_equal_nox_g`); the base vehicle's value is \
         H2₀. The sweep spaces the weights λ_N evenly in log λ_N, not in NOx, so before reading \
         S⁻⁻ each front is refined by bisection on log λ_N until a point lies within \
         {:.0} % of NOx₀ (at most {} extra weights; `h2hev::pareto::refine_at_nox`, as in \
         every `front` and `study`); the last column gives the two points used. CSV: \
         [equal_nox_wltc.csv](equal_nox_wltc.csv).\n",
        s.sweep.equal_nox_tolerance * 100.0,
        s.sweep.equal_nox_max_refinements
    );
    let _ = writeln!(o, "## Table 5\n");
    let _ = writeln!(o, "{}", table5.render(Format::Markdown));
    let _ = writeln!(
        o,
        "ΔH2_add = 1 − H2(S★)/H2(S▲), ΔH2 = 1 − H2(S▲)/H2₀, f_x = 1 − NOx(S■)/NOx₀. The paper \
         gives Table 5 for the mixed H2-HEV only. CSV: [table5.csv](table5.csv).\n"
    );
    let _ = writeln!(o, "## Cycles and base vehicle\n");
    let _ = writeln!(o, "{}", cycles.render(Format::Markdown));
    let _ = writeln!(
        o,
        "The urban cycle is `{URBAN_FILE}`: {URBAN_RULE}. See cycles/PROVENANCE.md; \
         `scripts/select_urban.sh` reproduces the choice. Real driving, mountain and highway \
         are the standard cycles (`h2hev cycles standard`). CSV: [cycles.csv](cycles.csv).\n"
    );
    let _ = writeln!(o, "## Trade-off plots of the Table-5 cycles\n");
    for run in res.runs.iter().filter(|r| r.which != PaperCycle::Wltc) {
        let k = run.which.key();
        let _ = writeln!(
            o,
            "- {}: [plots/{k}_tradeoff.svg](plots/{k}_tradeoff.svg)\n\n  ![{}](plots/{k}_tradeoff.svg)\n",
            run.which.label(),
            run.which.label()
        );
    }
    let _ = writeln!(o, "## Comparison with the paper\n");
    for c in qualitative_checks(res) {
        let _ = writeln!(o, "- {c}");
    }
    let _ = writeln!(
        o,
        "\nWhy the numbers differ, and what they can and cannot say:\n\n\
         - The paper's engine, motor and battery maps are test-bench data that were never \
         published. The maps here are synthetic and physically plausible (MODEL.md §4–6), \
         calibrated to the paper's published anchors (the 142 km/h operating point, peak \
         power and efficiency, the ultra-lean NOx contour, about 1.9 kg H2/100 km for the \
         base vehicle on WLTC). Agreement is therefore expected in sign, order and mechanism, \
         not to the decimal.\n\
         - Three calibration changes have been made (README, CALIBRATION): the ultra-lean \
         iso-line T_iso at 630 rad/s was raised from 70 to 93 Nm, which sets the highway NOx \
         floor (the most power the engine can give while ultra-lean against the electric \
         power 142 km/h needs in series mode); T_iso at 150 rad/s from 80 to 102 Nm, \
         which lets the mixed vehicle's low engine speeds run ultra-lean at urban loads; and \
         the Willans efficiency now falls from 180 rad/s instead of 230 rad/s, with friction \
         rising faster with speed (unchanged at 200 rad/s), which makes the gearbox's engine \
         speeds of 220–360 rad/s less efficient than the generator set's 130–200 rad/s and \
         puts the series vehicle ahead of the parallel one on WLTC. Everything else is the \
         default parameter set of MODEL.md.\n\
         - The cycles are not the paper's: the urban cycle is a generated Monaco mission \
         picked by the rule above (the paper's is a SUMO cycle with a large elevation profile \
         whose route is not published), the real-driving cycle is a different recorded trip \
         (87.8 min, 69 % of the distance on the motorway), and the mountain and highway cycles \
         are synthetic cycles built to the paper's description. ΔH2 in particular depends on \
         how much the base vehicle wastes on the cycle, so it is the KPI most sensitive to the \
         cycle.\n\
         - Where ΔH2 is negative, the hybrid at 90 % less NOx (or at its least NOx, ■) uses \
         more H2 than the base vehicle at NOx₀. Two effects of this parameter set push that \
         way on the long, high-load cycles: the hybrids are 160–200 kg heavier (MODEL.md §1), \
         which costs H2 on every climb, and below the ultra-lean iso-line the engine gives at \
         most T_iso(ω)·ω (about 44 kW at 400 rad/s, 59 kW at 630 rad/s where it is least \
         efficient), so sustained high power at low NOx means high engine speed, the lossy \
         path through generator, battery and motor, or both. The \
         base vehicle's own NOx₀ is high on such cycles, so the NOx reductions f_x stay large \
         while the H2 cost of reaching them is far larger than in the paper.\n\
         - KPIs at S▲ and S■ sit at the steep, low-NOx end of the front, where the DP grids \
         matter most; the grid above was chosen by a convergence study on WLTC.\n"
    );
    let _ = writeln!(
        o,
        "## Files\n\n\
         - `table5.csv`, `equal_nox_wltc.csv`, `cycles.csv`: the tables above.\n\
         - `fronts/<cycle>_<arch>.csv`: every solved point \
         (`weight,h2_g,nox_g,h2_norm,nox_norm,final_soc,pareto`).\n\
         - `plots/<cycle>_tradeoff.svg`: the trade-off figure of each cycle.\n\
         - `manifest.json`: version, settings, vehicle parameters, cycle hashes and features, \
         per-front cost (points, DP transitions, wall time)."
    );
    o
}

/// One-line summary of a run (for progress output).
pub fn run_summary(run: &CycleRun) -> String {
    let mut s = format!(
        "{}: H2₀ {:.1} g, NOx₀ {:.3} g;",
        run.which.label(),
        run.base.h2_g,
        run.base.nox_g
    );
    for r in &run.archs {
        let k = &r.kpis;
        let _ = write!(
            s,
            " {} ΔH2_add {}% ΔH2 {}% f_x {}% S⁻⁻ {}%;",
            r.arch,
            pct(k.dh2_add),
            pct(k.dh2),
            pct(k.f_x),
            pct(-k.equal_nox_h2_saving)
        );
    }
    let _ = write!(s, " {:.1} s", run.wall_s);
    s
}
