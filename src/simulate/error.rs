//! A stage the base vehicle cannot drive, in the vehicle's terms: the
//! stage (time, speed, grade), what the engine would have to give and the
//! limit that stops it, with the parameter to change.

use crate::maps::Coverage;
use crate::numfmt::{Approx, Num, Short};

/// A stage the vehicle cannot drive.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SimulateError {
    /// The engine torque needed exceeds full load in every gear the engine
    /// speed allows.
    #[error(
        "{mission}: at t = {} s ({} km/h, grade {} %) the base vehicle needs {} Nm engine \
         torque at {} rad/s in gear {gear}{}, but its full-load torque there is {} Nm \
         (engine.full_load_torque_nm, engine.rated_power_w) and {}; change: a stronger \
         engine, or a less demanding cycle",
        Approx(*.time_s),
        Short(*.speed_kmh),
        Short(*.grade_pct),
        Short(*.required),
        Short(*.speed),
        kicked_down(*.gear, *.scheduled_gear),
        Short(*.available),
        no_lower(*.gear)
    )]
    Torque {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Vehicle speed, km/h.
        speed_kmh: f64,
        /// Grade, %.
        grade_pct: f64,
        /// Required engine torque, Nm.
        required: f64,
        /// Full-load torque at `speed`, Nm.
        available: f64,
        /// Engine speed, rad/s.
        speed: f64,
        /// The gear tried last (1-based).
        gear: usize,
        /// The gear the schedule gives (1-based).
        scheduled_gear: usize,
    },
    /// The engine gives a rate that is not a finite amount ≥ 0.
    #[error(
        "{mission}: at t = {} s the base engine at {} rad/s and {} Nm \
         gives H2 {} g/s and NOx {} g/s, not finite amounts >= 0; likely cause: an engine \
         parameter or measured map outside its physical range (`h2hev vehicle check` names it)",
        Approx(*.time_s),
        Approx(*.speed),
        Approx(*.torque),
        Approx(*.h2_gps),
        Approx(*.nox_gps)
    )]
    Unphysical {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Engine speed, rad/s.
        speed: f64,
        /// Engine torque, Nm.
        torque: f64,
        /// H2 rate, g/s.
        h2_gps: f64,
        /// NOx rate, g/s.
        nox_gps: f64,
    },
    /// The engine speed exceeds its maximum.
    #[error(
        "{mission}: at t = {} s ({} km/h) the base vehicle needs {} rad/s engine speed in \
         gear {gear}, above engine.speed_max_radps = {} rad/s; change: \
         engine.speed_max_radps or the gear ratios (driveline.gear_ratios, \
         driveline.upshift_speeds_kmh)",
        Approx(*.time_s),
        Short(*.speed_kmh),
        Short(*.required),
        Num(*.available)
    )]
    Speed {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Vehicle speed, km/h.
        speed_kmh: f64,
        /// Required engine speed, rad/s.
        required: f64,
        /// Maximum engine speed, rad/s.
        available: f64,
        /// Gear (1-based).
        gear: usize,
    },
    /// A measured map does not cover an operating point the mission needs.
    #[error(
        "{mission}: at t = {} s the base engine runs at {} rad/s and {} Nm, outside its \
         measured map: {coverage}; the mission needs {}–{} rad/s and up to {} Nm; change: \
         a map that covers them (engine.fuel_map_csv, engine.nox_map_csv)",
        Approx(*.time_s),
        Short(*.speed),
        Short(*.torque),
        Short(.needed_radps.0),
        Short(.needed_radps.1),
        Short(*.needed_max_nm)
    )]
    Map {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Engine speed, rad/s.
        speed: f64,
        /// Engine torque, Nm.
        torque: f64,
        /// What the map covers.
        coverage: Box<Coverage>,
        /// Lowest and highest engine speed of the mission's firing stages, rad/s.
        needed_radps: (f64, f64),
        /// Highest engine torque of the mission, Nm.
        needed_max_nm: f64,
    },
}

/// Why no lower gear helps.
fn no_lower(gear: usize) -> &'static str {
    if gear == 1 {
        "there is no lower gear"
    } else {
        "a lower gear would turn the engine above engine.speed_max_radps"
    }
}

/// ` (kicked down from gear 6)` when the gear differs from the schedule's.
fn kicked_down(gear: usize, scheduled: usize) -> String {
    if gear == scheduled {
        String::new()
    } else {
        format!(" (kicked down from gear {scheduled})")
    }
}
