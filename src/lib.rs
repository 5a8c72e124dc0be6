//! h2hev: optimal H2–NOx trade-off of hydrogen hybrid electric vehicles.
//!
//! The crate follows the data flow of the design: cycles → missions →
//! per-architecture control candidates → dynamic programming over the
//! battery state of charge → Pareto fronts → KPIs → bulk studies and reports.
#![warn(missing_docs)]

pub mod analyse;
pub mod bench;
pub mod calibrate;
#[cfg(test)]
mod coarse_grid;
pub mod components;
pub mod csv_text;
pub mod cycle;
pub mod dp;
pub mod evaluate;
pub mod fsutil;
pub mod kpi;
pub mod maps;
pub mod mission;
pub mod numfmt;
pub mod ocp;
pub mod paper;
pub mod parallel;
pub mod pareto;
pub mod realism;
pub mod report;
pub mod simulate;
pub mod study;
#[cfg(feature = "sumo")]
pub mod sumo;
pub mod textfile;
pub mod trajectory;
pub mod vehicle;
