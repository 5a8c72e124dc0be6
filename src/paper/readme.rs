//! The report's `README.md`: tables, plots, the checks against the paper's
//! statements and the acceptance bands, and what the numbers can say.

use super::*;
use crate::report::tables::{Format, Table};
use crate::vehicle::Arch;
use std::fmt::Write as _;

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

/// Table 5's acceptance band: within ±30 % of the paper's value or
/// ±1.5 pp, whichever is larger.
pub fn within_band(ours: f64, paper: f64) -> bool {
    (ours - paper).abs() <= (0.3 * paper.abs()).max(0.015)
}

/// Checks of the mixed H2-HEV's Table 5 and the WLTC numbers against the
/// acceptance bands: ΔH2 signs, values within [`within_band`], the WLTC
/// equal-NOx bands, highway S▲ and f_x.
pub fn acceptance_checks(res: &PaperResults) -> Vec<String> {
    let mut out = Vec::new();
    let yes = |b: bool| if b { "yes" } else { "**no**" };
    let (mut signs, mut within, mut total) = (0, 0, 0);
    for run in res.runs.iter().filter(|r| r.which != PaperCycle::Wltc) {
        let (Some(p), Some(m)) = (run.which.paper_table5(), run.arch(Arch::Mixed)) else {
            continue;
        };
        let k = &m.kpis;
        signs += usize::from((k.dh2 > 0.0) == (p.dh2 > 0.0));
        for (o, q) in [(k.dh2_add, p.dh2_add), (k.dh2, p.dh2), (k.f_x, p.f_x)] {
            total += 1;
            within += usize::from(within_band(o, q));
        }
    }
    out.push(format!(
        "Table 5 (mixed): ΔH2 has the paper's sign on {signs} of {} cycles; {within} of {total} values lie within ±30 % or ±1.5 pp of the paper's (wanted: every sign, at least 10 of 12).",
        total / 3
    ));
    if let Some(w) = res.run(PaperCycle::Wltc) {
        let c = |a, b| compare(w, Comparison { a, b }).unwrap_or(f64::NAN) * 100.0;
        let mb = c(Arch::Mixed, Arch::Base);
        let sp = c(Arch::Series, Arch::Parallel);
        let mp = c(Arch::Mixed, Arch::Parallel);
        let all = Arch::HYBRIDS.iter().all(|&a| c(a, Arch::Base) < 0.0);
        out.push(format!(
            "WLTC at equal NOx: every hybrid beats the base vehicle: {}; series ahead of parallel by 0.3–1.3 pp: {} ({:.1} pp); mixed ahead of parallel by at least 3 pp: {} ({:.1} pp); mixed vs base within ±3 pp of −16.8 %: {} ({mb:.1} %).",
            yes(all),
            yes((-1.3..=-0.3).contains(&sp)),
            -sp,
            yes(mp <= -3.0),
            -mp,
            yes((mb + 16.8).abs() <= 3.0)
        ));
    }
    if let Some(m) = res
        .run(PaperCycle::Highway)
        .and_then(|h| h.arch(Arch::Mixed))
    {
        out.push(format!(
            "Highway (mixed): S▲ unreachable: {}; f_x within ±10 pp of 71.6 %: {} ({:.1} %).",
            yes(!m.kpis.s_tri_reachable),
            yes((m.kpis.f_x * 100.0 - 71.6).abs() <= 10.0),
            m.kpis.f_x * 100.0
        ));
    }
    out
}

/// The report's tables, rendered once for the CSV files and the README.
pub struct ReportTables {
    /// Table 5.
    pub table5: Table,
    /// The WLTC equal-NOx comparisons.
    pub equal_nox: Table,
    /// Cycles and base vehicle.
    pub cycles: Table,
    /// Paper against fair convention.
    pub conventions: Option<Table>,
    /// Distributions over mission sets.
    pub distributions: Option<Table>,
    /// Before → after.
    pub before_after: Option<Table>,
}

fn header(o: &mut String, study: &PaperStudy, command: &str) {
    let res = &study.main;
    let s = &res.settings;
    let _ = writeln!(
        o,
        "# The paper's study, reproduced with h2hev\n\n\
         Written by `{command}` ({} {}; {:.0} s wall). The study of MODEL.md §8–9: \
         H2–NOx fronts of the parallel, series and mixed H2-HEV by dynamic programming over \
         the SoC for a sweep of NOx weights, normalised by the base vehicle (H2₀, NOx₀) on the \
         same cycle. Grid: SoC step {}, {} engine torque levels, {} generator-set speeds, \
         {} split levels, at least {} points per front (see `manifest.json`).\n\n\
         Convention of every table but the side-by-side one: {}.\n",
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION"),
        study.wall_s,
        s.dp.soc_step,
        s.candidates.engine_torque_steps,
        s.candidates.engine_speed_steps,
        s.candidates.split_steps,
        s.sweep.min_points,
        res.convention.describe(),
    );
}

fn wltc_section(o: &mut String, res: &PaperResults, t: &ReportTables) {
    let s = &res.settings;
    let _ = writeln!(o, "## WLTC: the trade-off and the equal-NOx comparisons\n");
    let _ = writeln!(
        o,
        "![H2–NOx trade-off on WLTC](plots/wltc_tradeoff.svg)\n\n\
         [plots/wltc_tradeoff.svg](plots/wltc_tradeoff.svg) \
         ([PNG, 300 dpi](plots/wltc_tradeoff.png)): normalised fronts (x: NOx/NOx₀, \
         log scale; y: H2/H2₀), the base vehicle at (1, 1), S★ (least H2), S⁻⁻ \
         (NOx = NOx₀), S▲ (NOx = 0.1·NOx₀) and S■ (least NOx); hollow points are \
         solved but not Pareto-optimal.\n"
    );
    let _ = writeln!(o, "{}", t.equal_nox.render(Format::Markdown));
    let _ = writeln!(
        o,
        "H2 at NOx = NOx₀ is read off each front by linear interpolation between the two \
         neighbouring computed points (`Kpis::h2_equal_nox_g`); the base vehicle's value is \
         H2₀. The sweep spaces the weights λ_N evenly in log λ_N, not in NOx, so before reading \
         S⁻⁻ each front is refined by a safeguarded secant on ln NOx over ln λ_N until a point lies within \
         {:.0} % of NOx₀ (at most {} extra weights; `h2hev::pareto::refine_at_nox`, as in \
         every `front` and `study`); the last column gives the two points used. CSV: \
         [equal_nox_wltc.csv](equal_nox_wltc.csv).\n",
        s.sweep.equal_nox_tolerance * 100.0,
        s.sweep.equal_nox_max_refinements
    );
}

fn table5_section(o: &mut String, study: &PaperStudy, t: &ReportTables) {
    let _ = writeln!(o, "## Table 5\n");
    let _ = writeln!(o, "{}", t.table5.render(Format::Markdown));
    let _ = writeln!(
        o,
        "ΔH2_add = 1 − H2(S★)/H2(S▲), ΔH2 = 1 − H2(S▲)/H2₀, f_x = 1 − NOx(S■)/NOx₀. The paper \
         gives Table 5 for the mixed H2-HEV only. CSV: [table5.csv](table5.csv).\n"
    );
    for c in acceptance_checks(&study.main) {
        let _ = writeln!(o, "- {c}");
    }
    let _ = writeln!(o);
    if let Some(d) = &t.distributions {
        let _ = writeln!(o, "### Distributions over generated missions\n");
        let _ = writeln!(o, "{}", d.render(Format::Markdown));
        for set in &study.sets {
            let _ = writeln!(
                o,
                "- {}: {} missions of `{}`{}.",
                set.set.label,
                set.missions.len(),
                set.set.dir.display(),
                if set.failures.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; not evaluated ({}): {}",
                        set.failures.len(),
                        set.failures
                            .iter()
                            .map(|(id, e)| format!("{id} ({e})"))
                            .collect::<Vec<_>>()
                            .join("; ")
                    )
                }
            );
        }
        let _ = writeln!(o, "\nCSV: [distributions.csv](distributions.csv).\n");
    }
    if let Some(c) = &t.conventions {
        let _ = writeln!(o, "### The paper's convention and the fair one\n");
        let _ = writeln!(o, "{}", c.render(Format::Markdown));
        let _ = writeln!(
            o,
            "The paper's base vehicle has no battery, and nothing in the paper says it carries \
             an auxiliary load, while the hybrids' battery supplies P_aux (eq. 20); its inertial \
             force is m·a (eq. 6). The fair convention gives the base vehicle the same \
             auxiliaries (through its alternator) and every vehicle the inertia of its \
             rotating parts. `paper` uses the paper's convention; `front`, `study` and the \
             other commands the fair one unless `--convention paper` is given. CSV: \
             [conventions.csv](conventions.csv).\n"
        );
    }
    if let Some(b) = &t.before_after {
        let _ = writeln!(o, "### Before → after\n");
        let _ = writeln!(o, "{}", b.render(Format::Markdown));
        let _ = writeln!(o, "CSV: [before_after.csv](before_after.csv).\n");
    }
}

/// The Markdown report.
pub fn render_readme(study: &PaperStudy, command: &str, t: &ReportTables) -> String {
    let res = &study.main;
    let mut o = String::new();
    header(&mut o, study, command);
    wltc_section(&mut o, res, t);
    table5_section(&mut o, study, t);
    let _ = writeln!(o, "## Cycles and base vehicle\n");
    let _ = writeln!(o, "{}", t.cycles.render(Format::Markdown));
    let _ = writeln!(
        o,
        "The urban cycle is `{URBAN_FILE}`: {URBAN_RULE}. See cycles/PROVENANCE.md; \
         `scripts/select_urban.sh` reproduces the choice. Real driving, mountain and highway \
         are the standard cycles (`h2hev cycles standard`, cycles/PROVENANCE.md). CSV: \
         [cycles.csv](cycles.csv).\n"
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
        "\nWhat the numbers can and cannot say:\n\n\
         - The paper's engine, motor and battery maps are test-bench data that were never \
         published. The maps here are synthetic and physically plausible (MODEL.md §4–6), \
         within the paper's published anchors (the 142 km/h operating point, peak power and \
         efficiency, the ultra-lean NOx contour, about 1.9 kg H2/100 km for the base vehicle \
         on WLTC), and calibrated against the numbers of this report by `h2hev calibrate \
         calibration/paper.toml` (README, CALIBRATION: which keys moved, and the targets that \
         pull against each other). Agreement is therefore expected in sign, order and \
         mechanism, not to the decimal.\n\
         - The cycles are built to the paper's descriptions, not copies of its cycles: the \
         urban cycle is a generated Monaco mission picked by the rule above (the paper's \
         route is not published; the distribution over every admissible mission is above), \
         the real-driving cycle is composed of eight recorded pieces of two real drives in \
         RDE order (urban, rural, motorway; 34 min, 8 of the 10 RDE trip rules), the \
         mountain cycle is a synthetic pass (the climb of over 1 270 m and the descent of \
         the same road) and the highway cycle is synthetic. ΔH2 depends on how much the base vehicle wastes on the cycle, \
         so it is the KPI most sensitive to the cycle.\n\
         - KPIs at S▲ and S■ sit at the steep, low-NOx end of the front, where the DP grids \
         matter most; the grid above was chosen by a convergence study on WLTC.\n"
    );
    let _ = writeln!(
        o,
        "## Files\n\n\
         - `table5.csv`, `equal_nox_wltc.csv`, `cycles.csv`, and where computed \
         `distributions.csv`, `conventions.csv`, `before_after.csv`: the tables above.\n\
         - `fronts/<cycle>_<arch>.csv`: every solved point \
         (`weight,h2_g,nox_g,h2_norm,nox_norm,final_soc,pareto`).\n\
         - `plots/<cycle>_tradeoff.svg` and `.png`: the trade-off figure of each cycle \
         (one journal column, 3.5 in wide; the PNG at 300 dpi).\n\
         - `manifest.json`: version, convention, settings, vehicle parameters, cycle hashes \
         and features, per-front cost (points, DP transitions, wall time), the mission sets."
    );
    o
}
