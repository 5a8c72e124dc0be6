//! Road load (MODEL.md §2; paper eqs. 5–7): the traction force a mission
//! demands of a vehicle of a given mass.

use super::checks::Limit;
use super::ParamError;
use serde::{Deserialize, Serialize};

/// Road-load parameters (MODEL.md §2; paper eqs. 5–7).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Rolling resistance coefficient c_r.
    pub rolling_resistance: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kgpm3: f64,
    /// Drag area c_d·A, m².
    pub drag_area_m2: f64,
    /// Wheel radius r_w, m.
    pub wheel_radius_m: f64,
    /// Gravity g, m/s².
    pub gravity_mps2: f64,
    /// Equivalent-mass factor e_m for rotating parts.
    pub equivalent_mass_factor: f64,
}

impl Default for Road {
    fn default() -> Self {
        Self {
            rolling_resistance: 0.0143,
            air_density_kgpm3: 1.20,
            drag_area_m2: 1.165,
            wheel_radius_m: 0.2866,
            gravity_mps2: 9.81,
            equivalent_mass_factor: 1.05,
        }
    }
}

impl Road {
    /// Required traction force (eq. 5):
    /// F = c_r·m·g·cos Γ + ½·ρ·c_dA·v² + m·g·sin Γ + e_m·m·a, N.
    pub fn traction_force(&self, mass_kg: f64, speed_mps: f64, accel_mps2: f64, grade: f64) -> f64 {
        let angle = grade.atan();
        let mg = mass_kg * self.gravity_mps2;
        self.rolling_resistance * mg * angle.cos()
            + 0.5 * self.air_density_kgpm3 * self.drag_area_m2 * speed_mps * speed_mps
            + mg * angle.sin()
            + self.equivalent_mass_factor * mass_kg * accel_mps2
    }

    /// Checks every parameter against its plausible range.
    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        let checks = [
            (
                "road.rolling_resistance",
                self.rolling_resistance,
                Limit::closed(0.0, 0.1, "", "tyres on a road: about 0.01"),
            ),
            (
                "road.air_density_kgpm3",
                self.air_density_kgpm3,
                Limit::closed(0.5, 2.0, "kg/m³", "air from sea level to high passes"),
            ),
            (
                "road.drag_area_m2",
                self.drag_area_m2,
                Limit::closed(0.0, 20.0, "m²", "c_d·A of a road vehicle"),
            ),
            (
                "road.wheel_radius_m",
                self.wheel_radius_m,
                Limit::closed(0.1, 1.0, "m", "a road wheel"),
            ),
            (
                "road.gravity_mps2",
                self.gravity_mps2,
                Limit::closed(9.0, 10.5, "m/s²", "on Earth: 9.78 to 9.83"),
            ),
            (
                "road.equivalent_mass_factor",
                self.equivalent_mass_factor,
                Limit::closed(1.0, 1.5, "", "rotating parts add to the mass"),
            ),
        ];
        for (key, value, limit) in checks {
            limit.check(key, value)?;
        }
        Ok(())
    }
}
