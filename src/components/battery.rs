//! High-voltage battery, Thévenin model (MODEL.md §6; paper eqs. 17–20).

use super::{check_range, ParamError};
use serde::{Deserialize, Serialize};

/// Battery parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Battery {
    /// Capacity Q_max, Ah.
    pub capacity_ah: f64,
    /// Open-circuit voltage V_oc = α·SoC + β: α, V.
    pub voc_slope_v: f64,
    /// β, V.
    pub voc_offset_v: f64,
    /// Internal resistance R_i, Ω.
    pub resistance_ohm: f64,
    /// Lowest terminal power (charging), W.
    pub power_min_w: f64,
    /// Highest terminal power (discharging), W.
    pub power_max_w: f64,
    /// Lowest current (charging), A.
    pub current_min_a: f64,
    /// Highest current (discharging), A.
    pub current_max_a: f64,
    /// Lower SoC bound.
    pub soc_min: f64,
    /// Upper SoC bound.
    pub soc_max: f64,
    /// Initial and final SoC (charge sustaining).
    pub soc_target: f64,
}

impl Default for Battery {
    fn default() -> Self {
        Self {
            capacity_ah: 48.0,
            voc_slope_v: 33.5,
            voc_offset_v: 220.2,
            resistance_ohm: 0.065,
            power_min_w: -60e3,
            power_max_w: 80e3,
            current_min_a: -250.0,
            current_max_a: 400.0,
            soc_min: 0.3,
            soc_max: 0.9,
            soc_target: 0.7,
        }
    }
}

impl Battery {
    /// Validates ranges and ordering of the limits.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("battery.capacity_ah", self.capacity_ah, 0.1, 1e4)?;
        super::checks::Limit::closed(0.0, 1000.0, "V", "V_oc = α·SoC + β rises with charge")
            .check("battery.voc_slope_v", self.voc_slope_v)?;
        check_range("battery.resistance_ohm", self.resistance_ohm, 1e-6, 10.0)?;
        check_range("battery.voc_offset_v", self.voc_offset_v, 1.0, 2000.0)?;
        check_range("battery.power_min_w", self.power_min_w, -1e7, 0.0)?;
        check_range("battery.power_max_w", self.power_max_w, 0.0, 1e7)?;
        check_range("battery.current_min_a", self.current_min_a, -1e5, 0.0)?;
        check_range("battery.current_max_a", self.current_max_a, 0.0, 1e5)?;
        check_range("battery.soc_min", self.soc_min, 0.0, 1.0)?;
        check_range("battery.soc_max", self.soc_max, self.soc_min, 1.0)?;
        check_range(
            "battery.soc_target",
            self.soc_target,
            self.soc_min,
            self.soc_max,
        )
    }

    /// Open-circuit voltage V_oc(SoC) = α·SoC + β (eq. 18), V.
    #[inline]
    pub fn open_circuit_voltage(&self, soc: f64) -> f64 {
        self.voc_slope_v * soc + self.voc_offset_v
    }

    /// Capacity in coulombs, Q_max·3600.
    #[inline]
    pub fn capacity_c(&self) -> f64 {
        self.capacity_ah * 3600.0
    }

    /// Whether a terminal power lies within [P_min, P_max].
    #[inline]
    pub fn power_ok(&self, power_w: f64) -> bool {
        power_w >= self.power_min_w && power_w <= self.power_max_w
    }

    /// Current I_b = (V_oc − √(V_oc² − 4·R_i·P_b)) / (2·R_i) (eq. 19), A;
    /// `None` when V_oc² < 4·R_i·P_b or a power/current limit is violated.
    #[inline]
    pub fn current(&self, power_w: f64, soc: f64) -> Option<f64> {
        if !self.power_ok(power_w) {
            return None;
        }
        let v = self.open_circuit_voltage(soc);
        let disc = v * v - 4.0 * self.resistance_ohm * power_w;
        if disc < 0.0 {
            return None;
        }
        let i = (v - disc.sqrt()) / (2.0 * self.resistance_ohm);
        (i >= self.current_min_a && i <= self.current_max_a).then_some(i)
    }

    /// SoC after `dt` seconds at terminal power `P_b`: SoC − I_b·Δt/Q_max (eq. 20, explicit Euler).
    #[inline]
    pub fn next_soc(&self, power_w: f64, soc: f64, dt: f64) -> Option<f64> {
        self.current(power_w, soc)
            .map(|i| soc - i * dt / self.capacity_c())
    }

    /// Internal (ohmic) loss R_i·I², W.
    pub fn ohmic_loss(&self, current_a: f64) -> f64 {
        self.resistance_ohm * current_a * current_a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_balance_of_the_thevenin_model() {
        let b = Battery::default();
        for p in [-50e3, -1e3, 0.0, 10e3, 70e3] {
            let i = b.current(p, 0.6).unwrap();
            let v = b.open_circuit_voltage(0.6);
            // chemical power V_oc·I equals terminal power plus ohmic loss
            assert!((v * i - (p + b.ohmic_loss(i))).abs() < 1e-6 * (1.0 + p.abs()));
        }
    }

    #[test]
    fn limits_make_points_infeasible() {
        let b = Battery::default();
        assert!(b.current(90e3, 0.7).is_none());
        assert!(b.current(-61e3, 0.7).is_none());
        let heavy = Battery {
            power_max_w: 1e9,
            current_max_a: 1e9,
            ..Battery::default()
        };
        assert!(
            heavy.current(1e6, 0.7).is_none(),
            "V_oc² < 4RP must be infeasible"
        );
    }

    #[test]
    fn discharge_lowers_soc() {
        let b = Battery::default();
        let next = b.next_soc(20e3, 0.7, 1.0).unwrap();
        assert!(next < 0.7 && next > 0.699);
    }
}
