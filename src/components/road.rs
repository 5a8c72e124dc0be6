//! Road load (MODEL.md §2; paper eqs. 5–7): the traction force a mission
//! demands of a vehicle of a given mass.

use super::{check_range, ParamError};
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
        check_range("road.rolling_resistance", self.rolling_resistance, 0.0, 0.1)?;
        check_range("road.air_density_kgpm3", self.air_density_kgpm3, 0.5, 2.0)?;
        check_range("road.drag_area_m2", self.drag_area_m2, 0.0, 20.0)?;
        check_range("road.wheel_radius_m", self.wheel_radius_m, 0.1, 1.0)?;
        check_range("road.gravity_mps2", self.gravity_mps2, 9.0, 10.5)?;
        check_range(
            "road.equivalent_mass_factor",
            self.equivalent_mass_factor,
            1.0,
            1.5,
        )
    }
}
