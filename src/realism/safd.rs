//! The speed–acceleration frequency distribution (SAFD) of a set of 1 Hz
//! samples, and distances between two of them.
//!
//! Cells: speed cell s = min(⌊3.6·v / 10⌋, 14), i.e. 10 km/h wide from 0 to
//! 140 km/h and one open cell from 140 km/h up; acceleration cell
//! c = clamp(⌊(a + 0.25)/0.5⌋, −6, 6), i.e. 0.5 m/s² wide and centred on
//! c·0.5 m/s² (the centre cell is [−0.25, 0.25) m/s²), the end cells open
//! below −2.75 and from 2.75 m/s². The SAFD is p_sc = n_sc/N, the share of the
//! samples in each cell.
//!
//! Distances between two SAFDs p and q (both in [0, 1]; 0 for equal
//! distributions, 1 for disjoint ones):
//!
//! - total variation TV = ½ Σ |p_sc − q_sc|;
//! - Hellinger H = √(½ Σ (√p_sc − √q_sc)²) (= √(1 − Σ √(p_sc·q_sc)) for
//!   normalised p, q; the first form is exact 0 for equal distributions).
//!
//! The urban SAFD keeps the cells below 60 km/h (s < 6) and renormalises them,
//! so that sets with different shares of fast driving compare on their urban
//! driving alone.

use crate::mission::rde::URBAN_MAX_KMH;

/// Width of a speed cell, km/h.
pub const SPEED_STEP_KMH: f64 = 10.0;
/// Number of speed cells (the last one open upwards).
pub const SPEED_CELLS: usize = 15;
/// Width of an acceleration cell, m/s².
pub const ACCEL_STEP_MPS2: f64 = 0.5;
/// Acceleration cells on each side of the centre cell (the outer ones open).
pub const ACCEL_HALF_CELLS: i64 = 6;
/// Number of acceleration cells.
pub const ACCEL_CELLS: usize = 2 * ACCEL_HALF_CELLS as usize + 1;
/// Speed cells of the urban SAFD (below [`URBAN_MAX_KMH`]).
pub const URBAN_SPEED_CELLS: usize = (URBAN_MAX_KMH / SPEED_STEP_KMH) as usize;

/// Counts of samples per (speed, acceleration) cell.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Safd {
    counts: Vec<u64>,
}

impl Default for Safd {
    fn default() -> Safd {
        Safd {
            counts: vec![0; SPEED_CELLS * ACCEL_CELLS],
        }
    }
}

/// Distances between two SAFDs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafdDistance {
    /// Total variation ½ Σ |p − q|.
    pub total_variation: f64,
    /// Hellinger √(½ Σ (√p − √q)²).
    pub hellinger: f64,
}

/// (speed cell, acceleration cell) of a sample (see the module docs).
pub fn cell(speed_mps: f64, accel_mps2: f64) -> (usize, usize) {
    let s = ((speed_mps * 3.6 / SPEED_STEP_KMH).floor().max(0.0) as usize).min(SPEED_CELLS - 1);
    let c = ((accel_mps2 + 0.5 * ACCEL_STEP_MPS2) / ACCEL_STEP_MPS2).floor() as i64;
    let c = c.clamp(-ACCEL_HALF_CELLS, ACCEL_HALF_CELLS) + ACCEL_HALF_CELLS;
    (s, c as usize)
}

/// Lower and upper speed of speed cell `s`, km/h (`None`: open).
pub fn speed_bounds_kmh(s: usize) -> (f64, Option<f64>) {
    let lo = s as f64 * SPEED_STEP_KMH;
    (lo, (s + 1 < SPEED_CELLS).then_some(lo + SPEED_STEP_KMH))
}

/// Lower and upper acceleration of acceleration cell `c`, m/s² (`None`: open).
pub fn accel_bounds_mps2(c: usize) -> (Option<f64>, Option<f64>) {
    let k = c as i64 - ACCEL_HALF_CELLS;
    let centre = k as f64 * ACCEL_STEP_MPS2;
    (
        (k > -ACCEL_HALF_CELLS).then_some(centre - 0.5 * ACCEL_STEP_MPS2),
        (k < ACCEL_HALF_CELLS).then_some(centre + 0.5 * ACCEL_STEP_MPS2),
    )
}

impl Safd {
    /// Adds one sample.
    pub fn add(&mut self, speed_mps: f64, accel_mps2: f64) {
        let (s, c) = cell(speed_mps, accel_mps2);
        self.counts[s * ACCEL_CELLS + c] += 1;
    }

    /// Number of samples in cell (s, c).
    pub fn count(&self, s: usize, c: usize) -> u64 {
        self.counts[s * ACCEL_CELLS + c]
    }

    /// Number of samples.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// Shares of the cells, speed-major; with `urban_only` those of the urban
    /// speed cells, renormalised. All zero when there is no such sample.
    pub fn shares(&self, urban_only: bool) -> Vec<f64> {
        let cells = if urban_only {
            &self.counts[..URBAN_SPEED_CELLS * ACCEL_CELLS]
        } else {
            &self.counts[..]
        };
        let total: u64 = cells.iter().sum();
        cells
            .iter()
            .map(|&n| n as f64 / total.max(1) as f64)
            .collect()
    }

    /// TV and Hellinger distance to `other` (all cells, or urban only).
    pub fn distance(&self, other: &Safd, urban_only: bool) -> SafdDistance {
        let (p, q) = (self.shares(urban_only), other.shares(urban_only));
        SafdDistance {
            total_variation: total_variation(&p, &q),
            hellinger: hellinger(&p, &q),
        }
    }
}

/// TV = ½ Σ |p_i − q_i|.
pub fn total_variation(p: &[f64], q: &[f64]) -> f64 {
    0.5 * p.iter().zip(q).map(|(a, b)| (a - b).abs()).sum::<f64>()
}

/// H = √(½ Σ (√p_i − √q_i)²).
pub fn hellinger(p: &[f64], q: &[f64]) -> f64 {
    let sum: f64 = p
        .iter()
        .zip(q)
        .map(|(a, b)| (a.sqrt() - b.sqrt()).powi(2))
        .sum();
    (0.5 * sum).sqrt()
}
