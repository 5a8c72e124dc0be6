//! Reports of studies: tables (Markdown, CSV, LaTeX) and plots (SVG, PNG).

pub mod engine_map;
pub mod figure;
pub mod fonts;
pub mod plots;
pub mod tables;
pub mod trajectory_plots;
