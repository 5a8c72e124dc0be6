//! The invariants that tie a trajectory to its front point.
//!
//! - totals: Σ ṁ_H2·Δt = H2 and Σ ṁ_NOx·Δt = NOx of the point (relative
//!   [`TOTAL_TOLERANCE`]);
//! - SoC: starts at SoC_target, continuous from stage to stage, ends at the
//!   point's final SoC and stays in [SoC_min, SoC_max] (absolute [`SOC_TOLERANCE`]);
//! - power balance per stage: P_b = P_mot + P_gen + P_aux (MODEL.md §6),
//!   within [`BALANCE_TOLERANCE`]·(|P_mot| + |P_gen| + |P_aux|) + [`BALANCE_FLOOR_W`]
//!   (the controls are stored in single precision).

use super::TrajectoryRow;
use crate::components::Battery;
use crate::ocp::OperatingPoint;

/// Relative tolerance of the summed H2 and NOx.
pub const TOTAL_TOLERANCE: f64 = 1e-9;
/// Absolute tolerance of SoC comparisons.
pub const SOC_TOLERANCE: f64 = 1e-9;
/// Relative tolerance of the power balance.
pub const BALANCE_TOLERANCE: f64 = 1e-6;
/// Absolute floor of the power-balance tolerance, W.
pub const BALANCE_FLOOR_W: f64 = 1e-3;

/// A broken invariant.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Violation {
    /// Not one row per chosen candidate.
    #[error("{rows} rows for {stages} stages")]
    Stages {
        /// Rows.
        rows: usize,
        /// Stages of the point.
        stages: usize,
    },
    /// A summed amount differs from the point's total.
    #[error("summed {quantity} {summed_g} g differs from the point's {point_g} g")]
    Total {
        /// `H2` or `NOx`.
        quantity: &'static str,
        /// Σ rate·Δt, g.
        summed_g: f64,
        /// The point's total, g.
        point_g: f64,
    },
    /// The SoC does not start at the target or jumps between stages.
    #[error("stage {stage}: SoC starts at {soc}, expected {expected}")]
    SocStart {
        /// Stage index.
        stage: usize,
        /// The row's start SoC.
        soc: f64,
        /// The previous stage's end SoC (or SoC_target).
        expected: f64,
    },
    /// The last SoC differs from the point's final SoC.
    #[error("the trajectory ends at SoC {soc}, the point at {point}")]
    FinalSoc {
        /// The last row's end SoC.
        soc: f64,
        /// The point's final SoC.
        point: f64,
    },
    /// The SoC leaves [SoC_min, SoC_max].
    #[error("stage {stage}: SoC {soc} outside [{min}, {max}]")]
    SocWindow {
        /// Stage index.
        stage: usize,
        /// The SoC.
        soc: f64,
        /// SoC_min.
        min: f64,
        /// SoC_max.
        max: f64,
    },
    /// P_b ≠ P_mot + P_gen + P_aux.
    #[error("stage {stage}: battery power {battery_w} W, but motor + generator + auxiliaries = {sum_w} W")]
    PowerBalance {
        /// Stage index.
        stage: usize,
        /// P_b, W.
        battery_w: f64,
        /// P_mot + P_gen + P_aux, W.
        sum_w: f64,
    },
}

/// Checks every invariant of the module doc; the first broken one is the error.
pub fn check(
    rows: &[TrajectoryRow],
    point: &OperatingPoint,
    battery: &Battery,
    dt_s: f64,
) -> Result<(), Violation> {
    if rows.len() != point.choices.len() {
        return Err(Violation::Stages {
            rows: rows.len(),
            stages: point.choices.len(),
        });
    }
    totals(rows, point.h2_g, point.nox_g, dt_s)?;
    soc(rows, point.final_soc, battery)?;
    rows.iter().enumerate().try_for_each(balance)
}

/// Σ ṁ·Δt of H2 and NOx against the point's totals.
pub fn totals(rows: &[TrajectoryRow], h2_g: f64, nox_g: f64, dt_s: f64) -> Result<(), Violation> {
    let (h2, nox) = rows.iter().fold((0.0, 0.0), |(h, n), r| {
        (h + r.h2_gps * dt_s, n + r.nox_mgps * 1e-3 * dt_s)
    });
    for (quantity, summed_g, point_g) in [("H2", h2, h2_g), ("NOx", nox, nox_g)] {
        if (summed_g - point_g).abs() > TOTAL_TOLERANCE * point_g.abs().max(f64::MIN_POSITIVE) {
            return Err(Violation::Total {
                quantity,
                summed_g,
                point_g,
            });
        }
    }
    Ok(())
}

/// Start, continuity, end and window of the SoC.
fn soc(rows: &[TrajectoryRow], final_soc: f64, b: &Battery) -> Result<(), Violation> {
    let mut expected = b.soc_target;
    for (stage, r) in rows.iter().enumerate() {
        if (r.soc_start - expected).abs() > SOC_TOLERANCE {
            return Err(Violation::SocStart {
                stage,
                soc: r.soc_start,
                expected,
            });
        }
        for soc in [r.soc_start, r.soc_end] {
            if soc < b.soc_min - SOC_TOLERANCE || soc > b.soc_max + SOC_TOLERANCE {
                return Err(Violation::SocWindow {
                    stage,
                    soc,
                    min: b.soc_min,
                    max: b.soc_max,
                });
            }
        }
        expected = r.soc_end;
    }
    if (expected - final_soc).abs() > SOC_TOLERANCE {
        return Err(Violation::FinalSoc {
            soc: expected,
            point: final_soc,
        });
    }
    Ok(())
}

/// P_b = P_mot + P_gen + P_aux of one stage.
fn balance((stage, r): (usize, &TrajectoryRow)) -> Result<(), Violation> {
    let sum_w = r.motor_power_w + r.generator_power_w + r.aux_power_w;
    let scale = r.motor_power_w.abs() + r.generator_power_w.abs() + r.aux_power_w.abs();
    if (r.battery_power_w - sum_w).abs() > BALANCE_TOLERANCE * scale + BALANCE_FLOOR_W {
        return Err(Violation::PowerBalance {
            stage,
            battery_w: r.battery_power_w,
            sum_w,
        });
    }
    Ok(())
}
