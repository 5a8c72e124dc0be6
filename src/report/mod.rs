//! Reports of studies: tables (Markdown, CSV, LaTeX) and figures (SVG and
//! PNG at print size).

pub mod axes;
pub mod engine_map;
pub mod figure;
pub mod fonts;
pub mod histogram;
pub mod plots;
pub mod style;
pub mod tables;
pub mod tradeoff;
pub mod trajectory_plots;
