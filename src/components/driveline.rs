//! Driveline (MODEL.md §3): final drive, 7-speed gearbox with a speed-based
//! shift schedule, motor and generator gears, the mixed vehicle's clutch path
//! and the auxiliary load.

use super::{check_range, ParamError};
use serde::{Deserialize, Serialize};

/// Driveline parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Driveline {
    /// Final drive ratio γ_fd.
    pub final_drive_ratio: f64,
    /// Final drive efficiency η_fd.
    pub final_drive_efficiency: f64,
    /// Gear ratios γ_e,1..n of the gearbox (base and parallel vehicles).
    pub gear_ratios: Vec<f64>,
    /// Gearbox efficiency η_GB.
    pub gearbox_efficiency: f64,
    /// Vehicle speeds at which gear g → g+1 is engaged, km/h (n − 1 values).
    pub upshift_speeds_kmh: Vec<f64>,
    /// Motor gear ratio γ_mot (before the final drive).
    pub motor_ratio: f64,
    /// Motor gear efficiency η_GB,mot.
    pub motor_gear_efficiency: f64,
    /// Generator ratio γ_gen: ω_gen = γ_gen·ω_e.
    pub generator_ratio: f64,
    /// Generator gear efficiency η_GB,gen.
    pub generator_gear_efficiency: f64,
    /// Mixed vehicle clutch path ratio γ_e,mix (before the final drive).
    pub mixed_clutch_ratio: f64,
    /// Mixed vehicle clutch path efficiency.
    pub mixed_clutch_efficiency: f64,
    /// Constant auxiliary power P_aux of the hybrids, drawn from the HV
    /// battery (paper eq. 20: P_b = P_mot + P_gen + P_aux), W.
    pub aux_power_w: f64,
    /// Constant auxiliary power of the base vehicle, delivered through the
    /// alternator as extra engine load, W (fair default: the hybrids' P_aux;
    /// the paper's base vehicle carries none, see [`crate::vehicle::Convention`]).
    pub base_aux_power_w: f64,
    /// Alternator efficiency of the base vehicle (aux load on the engine).
    pub alternator_efficiency: f64,
}

impl Default for Driveline {
    fn default() -> Self {
        Self {
            final_drive_ratio: 3.90,
            final_drive_efficiency: 0.97,
            gear_ratios: vec![3.80, 2.35, 1.55, 1.13, 0.90, 0.75, 0.63],
            gearbox_efficiency: 0.97,
            upshift_speeds_kmh: vec![24.8, 37.5, 51.5, 64.7, 77.6, 92.4],
            motor_ratio: 2.00,
            motor_gear_efficiency: 0.98,
            generator_ratio: 2.4,
            generator_gear_efficiency: 0.98,
            mixed_clutch_ratio: 0.6564,
            mixed_clutch_efficiency: 0.98,
            aux_power_w: 500.0,
            base_aux_power_w: 500.0,
            alternator_efficiency: 0.65,
        }
    }
}

/// Input torque of a gear stage with ratio γ and efficiency η that delivers
/// `t_out` at its output: t_out/(γ·η) when driving, t_out·η/γ when braking.
#[inline]
pub fn input_torque(t_out: f64, ratio: f64, efficiency: f64) -> f64 {
    if t_out > 0.0 {
        t_out / (ratio * efficiency)
    } else {
        t_out * efficiency / ratio
    }
}

/// Output torque of a gear stage for input torque `t_in` (inverse of [`input_torque`]).
#[inline]
pub fn output_torque(t_in: f64, ratio: f64, efficiency: f64) -> f64 {
    if t_in > 0.0 {
        t_in * ratio * efficiency
    } else {
        t_in * ratio / efficiency
    }
}

impl Driveline {
    /// Validates ratios, efficiencies and the shift schedule.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range(
            "driveline.final_drive_ratio",
            self.final_drive_ratio,
            0.1,
            50.0,
        )?;
        for (k, v) in [
            (
                "driveline.final_drive_efficiency",
                self.final_drive_efficiency,
            ),
            ("driveline.gearbox_efficiency", self.gearbox_efficiency),
            (
                "driveline.motor_gear_efficiency",
                self.motor_gear_efficiency,
            ),
            (
                "driveline.generator_gear_efficiency",
                self.generator_gear_efficiency,
            ),
            (
                "driveline.mixed_clutch_efficiency",
                self.mixed_clutch_efficiency,
            ),
            (
                "driveline.alternator_efficiency",
                self.alternator_efficiency,
            ),
        ] {
            check_range(k, v, 0.1, 1.0)?;
        }
        check_range("driveline.aux_power_w", self.aux_power_w, 0.0, 1e5)?;
        check_range(
            "driveline.base_aux_power_w",
            self.base_aux_power_w,
            0.0,
            1e5,
        )?;
        if self.gear_ratios.is_empty()
            || self
                .gear_ratios
                .iter()
                .any(|g| !(g.is_finite() && *g > 0.0))
        {
            return Err(ParamError {
                key: "driveline.gear_ratios".into(),
                value: format!("{:?}", self.gear_ratios),
                expected: "at least one positive ratio".into(),
            });
        }
        let shifts = &self.upshift_speeds_kmh;
        if shifts.len() + 1 != self.gear_ratios.len() || shifts.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ParamError {
                key: "driveline.upshift_speeds_kmh".into(),
                value: format!("{shifts:?}"),
                expected: format!(
                    "{} strictly increasing speeds (one fewer than gears)",
                    self.gear_ratios.len() - 1
                ),
            });
        }
        Ok(())
    }

    /// Gear (0-based index) for vehicle speed v: the number of upshift speeds ≤ v.
    pub fn gear(&self, speed_mps: f64) -> usize {
        let kmh = speed_mps * 3.6;
        self.upshift_speeds_kmh
            .iter()
            .filter(|&&s| kmh >= s)
            .count()
    }

    /// Total ratio from gearbox input to wheel, γ_e,g·γ_fd.
    pub fn gearbox_total_ratio(&self, gear: usize) -> f64 {
        self.gear_ratios[gear] * self.final_drive_ratio
    }

    /// Total efficiency from gearbox input to wheel, η_GB·η_fd.
    pub fn gearbox_total_efficiency(&self) -> f64 {
        self.gearbox_efficiency * self.final_drive_efficiency
    }

    /// Total ratio from motor to wheel, γ_mot·γ_fd.
    pub fn motor_total_ratio(&self) -> f64 {
        self.motor_ratio * self.final_drive_ratio
    }

    /// Total efficiency from motor to wheel, η_GB,mot·η_fd.
    pub fn motor_total_efficiency(&self) -> f64 {
        self.motor_gear_efficiency * self.final_drive_efficiency
    }

    /// Total ratio of the mixed clutch path, γ_e,mix·γ_fd.
    pub fn mixed_total_ratio(&self) -> f64 {
        self.mixed_clutch_ratio * self.final_drive_ratio
    }

    /// Total efficiency of the mixed clutch path.
    pub fn mixed_total_efficiency(&self) -> f64 {
        self.mixed_clutch_efficiency * self.final_drive_efficiency
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gear_schedule_follows_vehicle_speed() {
        let d = Driveline::default();
        assert_eq!(d.gear(0.0), 0);
        assert_eq!(d.gear(24.0 / 3.6), 0);
        assert_eq!(d.gear(25.0 / 3.6), 1);
        assert_eq!(d.gear(142.0 / 3.6), 6);
    }

    #[test]
    fn gear_stage_round_trip() {
        for t in [-120.0, -1.0, 3.0, 250.0] {
            let back = output_torque(input_torque(t, 3.9, 0.97), 3.9, 0.97);
            assert!((back - t).abs() < 1e-9);
        }
    }

    #[test]
    fn mixed_path_overall_ratio_is_2_56() {
        assert!((Driveline::default().mixed_total_ratio() - 2.56).abs() < 1e-3);
    }
}
