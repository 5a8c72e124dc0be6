//! The per-mission KPI table (paper Table 5): mission, arch, ΔH2_add, ΔH2, f_x.

use super::render::{Cell, Column, Table};
use crate::study::TableRow;

/// The per-mission KPI table; a value that is absent or not finite is an
/// empty cell in CSV and "-" otherwise.
pub fn kpi_table(rows: &[TableRow]) -> Table {
    let reach =
        Column::with_tex("S▲ reachable", "S reachable", "s_tri_reachable", false).csv_only();
    Table {
        caption:
            "KPIs per mission in %; ■: S▲ (NOx = 0.1·NOx₀) is unreachable and S■ stands in for it"
                .into(),
        columns: vec![
            Column::with_tex("mission", "mission", "mission_id", false),
            Column::with_tex("arch", "arch", "arch", false),
            Column::with_tex(
                "ΔH2_add %",
                "$\\Delta H_{2,\\mathrm{add}}$ (\\%)",
                "dh2_add_pct",
                true,
            ),
            Column::with_tex("ΔH2 %", "$\\Delta H_2$ (\\%)", "dh2_pct", true),
            Column::with_tex("f_x %", "$f_x$ (\\%)", "f_x_pct", true),
            reach,
        ],
        rows: rows
            .iter()
            .map(|t| {
                let r = &t.row;
                let m = !r.kpis.s_tri_reachable;
                vec![
                    Cell::Text(r.key.mission_id.clone()),
                    Cell::Text(r.key.arch.name().into()),
                    Cell::Pct(r.kpis.dh2_add, m),
                    Cell::Pct(r.kpis.dh2, m),
                    Cell::Pct(r.kpis.f_x, false),
                    Cell::Text(r.kpis.s_tri_reachable.to_string()),
                ]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::render::Format;
    use super::super::testutil::{row, trow};
    use super::*;
    use crate::study::rows_to_csv;
    use crate::vehicle::Arch;

    #[test]
    fn kpi_table_marks_unreachable_triangle_and_rounds() {
        let rows = vec![
            trow("hw", "", Arch::Mixed, 0.185, -0.17, 0.716, false),
            trow("urban", "", Arch::Mixed, 0.02249, 0.612, 0.99, true),
        ];
        let md = kpi_table(&rows).render(Format::Markdown);
        assert!(
            md.contains("| hw      | mixed |     18.5■ | -17.0■ |  71.6 |"),
            "{md}"
        );
        assert!(md.contains("2.2 |"), "{md}");
        let csv = kpi_table(&rows).render(Format::Csv);
        assert_eq!(
            csv,
            "mission_id,arch,dh2_add_pct,dh2_pct,f_x_pct,s_tri_reachable\n\
             hw,mixed,18.5,-17.0,71.6,false\nurban,mixed,2.2,61.2,99.0,true\n"
        );
        let tex = kpi_table(&rows).render(Format::Tex);
        assert!(
            tex.contains("hw & mixed & 18.5$^\\blacksquare$ & -17.0$^\\blacksquare$ & 71.6 \\\\"),
            "{tex}"
        );
        assert!(tex.contains("\\begin{tabular}{llrrr}"), "{tex}");
    }

    #[test]
    fn a_missing_value_is_an_empty_csv_cell() {
        let rows = vec![trow(
            "a",
            "",
            Arch::Mixed,
            f64::NAN,
            0.2,
            f64::INFINITY,
            true,
        )];
        let csv = kpi_table(&rows).render(Format::Csv);
        assert_eq!(csv.lines().nth(1), Some("a,mixed,,20.0,,true"));
    }

    #[test]
    fn row_header_constant_matches_the_serialised_header() {
        let text = rows_to_csv(&[row("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true)]);
        let header = crate::study::row_header();
        assert_eq!(text.lines().next(), Some(header.as_str()));
        let back = crate::study::rows_from_csv("t", &text).unwrap();
        assert_eq!(back[0], row("a", "", Arch::Mixed, 0.1, 0.2, 0.9, true));
    }
}
