//! Reports of studies: tables (Markdown, CSV, LaTeX) and SVG plots.

pub mod engine_map;
pub mod plots;
pub mod tables;
