//! The study's tables: Table 5, the equal-NOx comparisons and the cycles.

use super::*;
use crate::report::tables::{Cell, Column, Table};
use crate::vehicle::Arch;

/// Table 5 for every hybrid on the four Table-5 cycles, with the paper's
/// values (mixed only) alongside.
pub fn table5(res: &PaperResults) -> Table {
    let mut rows = Vec::new();
    for run in res.runs.iter().filter(|r| r.which != PaperCycle::Wltc) {
        for arch in [Arch::Mixed, Arch::Series, Arch::Parallel] {
            let Some(r) = run.arch(arch) else { continue };
            let k = &r.kpis;
            let m = !k.s_tri_reachable;
            let paper = (arch == Arch::Mixed)
                .then(|| run.which.paper_table5())
                .flatten();
            let p = |f: fn(&PaperTable5) -> f64, marked: bool| match paper {
                Some(t) => Cell::Pct(f(&t), marked && !t.s_tri_reachable),
                None => Cell::Missing,
            };
            rows.push(vec![
                Cell::text(run.which.label()),
                Cell::text(arch.name()),
                Cell::Pct(k.dh2_add, m),
                Cell::Pct(k.dh2, m),
                Cell::Pct(k.f_x, false),
                p(|t| t.dh2_add, true),
                p(|t| t.dh2, true),
                p(|t| t.f_x, false),
                Cell::text(k.s_tri_reachable.to_string()),
            ]);
        }
    }
    Table {
        caption: "Table 5: KPIs in % (ours, and the paper's for the mixed H2-HEV); ■: S▲ \
                  (NOx = 0.1·NOx₀) is unreachable and S■ stands in for it"
            .into(),
        columns: vec![
            Column::new("cycle", "cycle", false),
            Column::new("arch", "arch", false),
            Column::new("ΔH2_add %", "dh2_add_pct", true),
            Column::new("ΔH2 %", "dh2_pct", true),
            Column::new("f_x %", "f_x_pct", true),
            Column::new("paper ΔH2_add %", "paper_dh2_add_pct", true),
            Column::new("paper ΔH2 %", "paper_dh2_pct", true),
            Column::new("paper f_x %", "paper_f_x_pct", true),
            Column::new("S▲ reachable", "s_tri_reachable", false).csv_only(),
        ],
        rows,
    }
}

/// The equal-NOx comparisons on WLTC, ours against the paper's.
pub fn equal_nox_table(res: &PaperResults) -> Table {
    let run = res.run(PaperCycle::Wltc);
    let rows = PAPER_COMPARISONS
        .iter()
        .map(|&(c, paper)| {
            let ours = run.and_then(|r| compare(r, c)).unwrap_or(f64::NAN);
            let note = run
                .map(|r| {
                    [c.a, c.b]
                        .iter()
                        .filter(|&&a| a != Arch::Base)
                        .map(
                            |&a| match (r.equal_nox_clamped(a), r.equal_nox_bracket(a)) {
                                (true, _) | (_, None) => {
                                    format!("NOx₀ outside the {a} front: its end is used")
                                }
                                (false, Some((lo, hi))) => {
                                    format!("{a}: between NOx/NOx₀ = {lo:.3} and {hi:.3}")
                                }
                            },
                        )
                        .collect::<Vec<_>>()
                        .join("; ")
                })
                .unwrap_or_default();
            let diff_pp = (ours - paper) * 100.0;
            vec![
                Cell::text(format!("{} vs {}", c.a, c.b)),
                Cell::Pct(ours, false),
                Cell::Pct(paper, false),
                match diff_pp.is_finite() {
                    true => Cell::text(format!("{diff_pp:+.1}")),
                    false => Cell::Missing,
                },
                Cell::text(note),
            ]
        })
        .collect();
    Table {
        caption: "WLTC, equal NOx (S⁻⁻, NOx = NOx₀ read off the fronts): \
                  relative H2 difference H2_a/H2_b − 1 in %"
            .into(),
        columns: vec![
            Column::new("comparison", "comparison", false),
            Column::new("ours %", "ours_pct", true),
            Column::new("paper %", "paper_pct", true),
            Column::new("ours − paper (pp)", "diff_pp", true),
            Column::new("S⁻⁻ interpolated", "note", false),
        ],
        rows,
    }
}

/// Base-vehicle values, mission features and per-hybrid H2 at equal NOx of every cycle.
pub fn cycles_table(res: &PaperResults) -> Table {
    let rows = res
        .runs
        .iter()
        .map(|run| {
            let f = &run.features;
            let sav = |a: Arch| {
                run.arch(a).map_or(Cell::Missing, |r| {
                    Cell::Pct(r.kpis.equal_nox_h2_saving, false)
                })
            };
            vec![
                Cell::text(run.which.label()),
                Cell::text(&run.name),
                Cell::Num(f.duration_s, 0),
                Cell::Num(f.distance_m / 1e3, 1),
                Cell::Num(f.mean_speed_kmh, 1),
                Cell::Num(f.elevation_gain_per_km, 1),
                Cell::Num(run.base.h2_kg_per_100km, 2),
                Cell::Num(run.base.nox_mg_per_km, 1),
                sav(Arch::Mixed),
                sav(Arch::Series),
                sav(Arch::Parallel),
            ]
        })
        .collect();
    Table {
        caption: "Cycles, the base vehicle (H2₀, NOx₀) and the H2 saving at equal NOx, \
                  1 − H2(S⁻⁻)/H2₀ in %"
            .into(),
        columns: vec![
            Column::new("cycle", "cycle", false),
            Column::new("file", "file", false),
            Column::new("duration s", "duration_s", true),
            Column::new("distance km", "distance_km", true),
            Column::new("mean speed km/h", "mean_speed_kmh", true),
            Column::new("ascent m/km", "elevation_gain_per_km", true),
            Column::new("H2₀ kg/100 km", "h2_0_kg_per_100km", true),
            Column::new("NOx₀ mg/km", "nox_0_mg_per_km", true),
            Column::new("mixed saving %", "mixed_equal_nox_saving_pct", true),
            Column::new("series saving %", "series_equal_nox_saving_pct", true),
            Column::new("parallel saving %", "parallel_equal_nox_saving_pct", true),
        ],
        rows,
    }
}

// ---------------------------------------------------------------------------
// Writing the report
// ---------------------------------------------------------------------------

/// The mixed H2-HEV's Table 5 and the WLTC comparisons under the paper's
/// convention (`main`) and the fair one (`fair`), side by side.
pub fn convention_table(main: &PaperResults, fair: &PaperResults) -> Table {
    let both =
        |f: &dyn Fn(&PaperResults) -> f64| [Cell::Pct(f(main), false), Cell::Pct(f(fair), false)];
    let mut rows = Vec::new();
    for which in PaperCycle::ALL
        .into_iter()
        .filter(|w| *w != PaperCycle::Wltc)
    {
        let k = |r: &PaperResults, g: fn(&crate::kpi::Kpis) -> f64| {
            r.run(which)
                .and_then(|c| c.arch(Arch::Mixed))
                .map_or(f64::NAN, |m| g(&m.kpis))
        };
        let mut row = vec![Cell::text(format!("{}, mixed", which.label()))];
        row.extend(both(&|r| k(r, |x| x.dh2_add)));
        row.extend(both(&|r| k(r, |x| x.dh2)));
        row.extend(both(&|r| k(r, |x| x.f_x)));
        rows.push(row);
    }
    for (c, _) in PAPER_COMPARISONS {
        let v = |r: &PaperResults| {
            r.run(PaperCycle::Wltc)
                .and_then(|w| compare(w, c))
                .unwrap_or(f64::NAN)
        };
        let mut row = vec![Cell::text(format!("WLTC, {} vs {} at equal NOx", c.a, c.b))];
        row.extend(both(&v));
        row.extend([
            Cell::text(""),
            Cell::text(""),
            Cell::text(""),
            Cell::text(""),
        ]);
        rows.push(row);
    }
    Table {
        caption: "The paper's convention (base vehicle without auxiliary load, inertia m·a) \
                  against the fair one (the parameter set as given), in %; WLTC rows: \
                  H2_a/H2_b − 1 in the first pair"
            .into(),
        columns: vec![
            Column::new("cycle", "cycle", false),
            Column::new("ΔH2_add paper conv.", "dh2_add_pct_paper_convention", true),
            Column::new("ΔH2_add fair", "dh2_add_pct_fair", true),
            Column::new("ΔH2 paper conv.", "dh2_pct_paper_convention", true),
            Column::new("ΔH2 fair", "dh2_pct_fair", true),
            Column::new("f_x paper conv.", "f_x_pct_paper_convention", true),
            Column::new("f_x fair", "f_x_pct_fair", true),
        ],
        rows,
    }
}
