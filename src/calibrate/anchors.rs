//! Quantities of the model itself that a calibration must keep within
//! bounds (MODEL.md §7 anchors and the ultra-lean NOx contour of §4).

use crate::components::Engine;
use crate::cycle::standard;
use crate::mission::Mission;
use crate::simulate::simulate_base;
use crate::vehicle::VehicleParams;
use serde::{Deserialize, Serialize};

/// NOx rate that bounds the ultra-lean region (paper: "below 2 mg/s"), g/s.
pub const ULTRA_LEAN_NOX_GPS: f64 = 2e-3;
/// Engine speeds at which the 2 mg/s contour is checked, rad/s (105–450).
pub const CONTOUR_SPEEDS_RADPS: [f64; 6] = [105.0, 150.0, 200.0, 300.0, 400.0, 450.0];
/// Torque resolution of the contour search and of the efficiency scan, Nm.
const TORQUE_STEP_NM: f64 = 0.5;
/// Engine speed resolution of the efficiency scan, rad/s.
const SPEED_STEP_RADPS: f64 = 5.0;

/// A model quantity that a constraint can bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Largest brake efficiency ω·T/P_f over the whole map.
    PeakEngineEfficiency,
    /// Largest ω·T_max(ω), kW.
    PeakEnginePowerKw,
    /// Lowest torque of the 2 mg/s NOx contour over 105–450 rad/s, Nm.
    NoxContourMinNm,
    /// Highest torque of the 2 mg/s NOx contour over 105–450 rad/s, Nm.
    NoxContourMaxNm,
    /// Engine-out NOx at 352 rad/s and 153 Nm (the 142 km/h point), mg/s.
    #[serde(rename = "nox_at_352_radps_153_nm_mgps")]
    NoxAt142KmhPointMgps,
    /// Engine-out NOx at 352 rad/s and 100 Nm, mg/s.
    #[serde(rename = "nox_at_352_radps_100_nm_mgps")]
    NoxAt352Radps100NmMgps,
    /// Torque of the highest brake efficiency at 200 rad/s, Nm (where the
    /// "preferred maximum engine torque" of the paper sits).
    #[serde(rename = "best_efficiency_torque_at_200_radps_nm")]
    BestEfficiencyTorqueAt200RadpsNm,
    /// The base vehicle's H2 on WLTC class 3b, kg/100 km.
    #[serde(rename = "base_wltc_kg_per_100km")]
    BaseWltcKgPer100km,
}

impl Quantity {
    /// Every quantity, in report order.
    pub const ALL: [Quantity; 8] = [
        Quantity::PeakEngineEfficiency,
        Quantity::PeakEnginePowerKw,
        Quantity::NoxContourMinNm,
        Quantity::NoxContourMaxNm,
        Quantity::NoxAt142KmhPointMgps,
        Quantity::NoxAt352Radps100NmMgps,
        Quantity::BestEfficiencyTorqueAt200RadpsNm,
        Quantity::BaseWltcKgPer100km,
    ];

    /// The snake_case name used in specs and reports.
    pub fn name(self) -> String {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    /// The quantity for a parameter set (NaN when it cannot be computed,
    /// e.g. a map that does not cover the point).
    pub fn of(self, params: &VehicleParams) -> f64 {
        let e = &params.engine;
        match self {
            Quantity::PeakEngineEfficiency => peak_efficiency(e).0,
            Quantity::PeakEnginePowerKw => peak_power_w(e) / 1e3,
            Quantity::NoxContourMinNm => contour_range_nm(e).0,
            Quantity::NoxContourMaxNm => contour_range_nm(e).1,
            Quantity::NoxAt142KmhPointMgps => nox_mgps(e, 352.0, 153.0),
            Quantity::NoxAt352Radps100NmMgps => nox_mgps(e, 352.0, 100.0),
            Quantity::BestEfficiencyTorqueAt200RadpsNm => best_torque_at(e, 200.0),
            Quantity::BaseWltcKgPer100km => base_wltc(params),
        }
    }
}

fn torques(e: &Engine, speed: f64) -> impl Iterator<Item = f64> {
    let t_max = e.max_torque(speed).unwrap_or(0.0);
    (1..)
        .map(|j| j as f64 * TORQUE_STEP_NM)
        .take_while(move |t| *t <= t_max)
}

/// Largest brake efficiency over a 5 rad/s × 0.5 Nm scan, and its speed.
fn peak_efficiency(e: &Engine) -> (f64, f64) {
    let mut best = (f64::NAN, f64::NAN);
    let mut w = e.spec().speed_min_radps;
    while w <= e.spec().speed_max_radps {
        for t in torques(e, w) {
            if let Some(eta) = e.efficiency(w, t) {
                if best.0.is_nan() || eta > best.0 {
                    best = (eta, w);
                }
            }
        }
        w += SPEED_STEP_RADPS;
    }
    best
}

fn best_torque_at(e: &Engine, speed: f64) -> f64 {
    let mut best = (f64::NEG_INFINITY, f64::NAN);
    for t in torques(e, speed) {
        if let Some(eta) = e.efficiency(speed, t) {
            if eta > best.0 {
                best = (eta, t);
            }
        }
    }
    best.1
}

fn peak_power_w(e: &Engine) -> f64 {
    let mut best = 0.0_f64;
    let mut w = e.spec().speed_min_radps;
    while w <= e.spec().speed_max_radps {
        best = best.max(w * e.max_torque(w).unwrap_or(0.0));
        w += 1.0;
    }
    best
}

fn nox_mgps(e: &Engine, speed: f64, torque: f64) -> f64 {
    e.nox_rate_gps(speed, torque).map_or(f64::NAN, |n| n * 1e3)
}

/// Lowest torque above 2 mg/s at each contour speed; (min, max) over the speeds.
fn contour_range_nm(e: &Engine) -> (f64, f64) {
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    for w in CONTOUR_SPEEDS_RADPS {
        let c = torques(e, w)
            .find(|&t| e.nox_rate_gps(w, t).is_some_and(|n| n > ULTRA_LEAN_NOX_GPS))
            .unwrap_or(f64::NAN);
        range = (range.0.min(c), range.1.max(c));
        if c.is_nan() {
            return (f64::NAN, f64::NAN);
        }
    }
    range
}

fn base_wltc(params: &VehicleParams) -> f64 {
    let grade = crate::cycle::GradeOptions::default();
    standard::wltc_class3b()
        .ok()
        .and_then(|c| Mission::from_cycle(&c, &grade).ok())
        .and_then(|m| simulate_base(params, &m).ok())
        .map_or(f64::NAN, |s| s.h2_kg_per_100km)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_set_meets_the_model_anchors() {
        let p = VehicleParams::default();
        let eta = Quantity::PeakEngineEfficiency.of(&p);
        assert!((0.43..=0.45).contains(&eta), "peak efficiency {eta}");
        let kw = Quantity::PeakEnginePowerKw.of(&p);
        assert!((kw / 163.0 - 1.0).abs() < 0.01, "peak power {kw} kW");
        let (lo, hi) = (
            Quantity::NoxContourMinNm.of(&p),
            Quantity::NoxContourMaxNm.of(&p),
        );
        assert!(lo >= 93.5 && hi <= 119.5, "contour {lo}..{hi} Nm");
        assert!(Quantity::NoxAt142KmhPointMgps.of(&p) > 4.0);
        assert!(Quantity::NoxAt352Radps100NmMgps.of(&p) < 2.0);
        let h2 = Quantity::BaseWltcKgPer100km.of(&p);
        assert!((1.5..=2.5).contains(&h2), "base WLTC {h2} kg/100 km");
    }

    #[test]
    fn every_quantity_has_a_name() {
        for q in Quantity::ALL {
            assert!(!q.name().is_empty());
        }
    }
}
