//! Result tables: the per-mission KPI table (paper Table 5 style) and
//! statistics per network/family and architecture, as Markdown, CSV or LaTeX
//! (and the whole report as JSON).
//!
//! KPIs are shown in percent with one decimal. Where S▲ is unreachable,
//! ΔH2_add and ΔH2 are computed with S■ (MODEL.md §8) and marked "■"; the
//! statistics include those values and report the share of missions where
//! S▲ is reachable. Percentiles interpolate linearly between order
//! statistics: p-quantile at rank h = (n − 1)·p of the sorted values.
//!
//! Rows that a KPI cannot use (a non-finite or absent value, a failed
//! mission, a mission of an unfinished shard) are counted per KPI
//! ([`Counts`]); a value that is not finite is an empty cell in CSV, "-"
//! in Markdown and LaTeX.
//!
//! The files: [`render`] (a table as text), [`merge`] (result sets into
//! one), [`missions`] (the KPI table), [`stats`] (statistics and counts),
//! [`notes`] (the unused rows in words) and [`json`].

pub mod json;
pub mod merge;
pub mod missions;
pub mod notes;
pub mod render;
pub mod stats;
#[cfg(test)]
mod testutil;
pub mod tex;

pub use json::{json_report, TableReport};
pub use merge::{merge_results, Merged, TableError};
pub use missions::kpi_table;
pub use notes::{coverage, unused_notes, Coverage};
pub use render::{pct, Cell, Column, Format, Shown, Table};
pub use stats::{
    counts, group_stats, percentile, stats_table, summarize, Counts, GroupStats, KpiStats, Summary,
};
pub use tex::tex_escape;
