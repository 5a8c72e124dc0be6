//! Driveline (MODEL.md §3): final drive, 7-speed gearbox with a speed-based
//! shift schedule, motor and generator gears, the mixed vehicle's clutch path
//! and the auxiliary load.

use super::checks::{check_len, check_monotone, Limit};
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
            upshift_speeds_kmh: vec![26.1, 39.5, 54.3, 68.2, 81.8, 97.4],
            motor_ratio: 2.00,
            motor_gear_efficiency: 0.98,
            generator_ratio: 2.83,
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
    /// Validates ratios, efficiencies and the shift schedule: every ratio
    /// ω_in/ω_out positive, gears taller (smaller ratio) from one to the next,
    /// one upshift speed fewer than gears, increasing, within the cycles'
    /// speed range. Ratios an architecture does not use are checked too.
    pub fn validate(&self) -> Result<(), ParamError> {
        let ratio = Limit::closed(0.1, 50.0, "", "a gear ratio ω_in/ω_out is positive");
        for (k, v) in [
            ("driveline.final_drive_ratio", self.final_drive_ratio),
            ("driveline.motor_ratio", self.motor_ratio),
            ("driveline.generator_ratio", self.generator_ratio),
            ("driveline.mixed_clutch_ratio", self.mixed_clutch_ratio),
        ] {
            ratio.check(k, v)?;
        }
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
        self.validate_gears()
    }

    fn validate_gears(&self) -> Result<(), ParamError> {
        let (gears, shifts) = (&self.gear_ratios, &self.upshift_speeds_kmh);
        check_len(
            "driveline.gear_ratios",
            gears,
            (1, 16),
            "gears of the gearbox",
        )?;
        Limit::closed(0.1, 20.0, "", "a gear ratio ω_in/ω_out is positive")
            .check_all("driveline.gear_ratios", gears)?;
        check_monotone("driveline.gear_ratios", gears, false, "each gear taller")?;
        let n = gears.len() - 1;
        let one_fewer = (n, n);
        let why = format!("one per upshift of the {} gears", gears.len());
        check_len("driveline.upshift_speeds_kmh", shifts, one_fewer, &why)?;
        Limit::above(0.0, 250.0, "km/h", "a vehicle speed of a cycle")
            .check_all("driveline.upshift_speeds_kmh", shifts)?;
        check_monotone("driveline.upshift_speeds_kmh", shifts, true, "one per gear")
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
        assert_eq!(d.gear(26.0 / 3.6), 0);
        assert_eq!(d.gear(26.2 / 3.6), 1);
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
