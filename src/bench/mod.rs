//! Reference problems that check the DP core against published tools.
//!
//! - [`dpm_hev`]: the parallel-HEV example of the DPM Matlab function
//!   (Sundström & Guzzella 2009) on the Japanese 10-15 mode cycle.
//! - [`memory`]: the process's peak resident memory.

pub mod dpm_hev;
pub mod memory;
