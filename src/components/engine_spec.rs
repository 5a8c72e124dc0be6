//! The engine's parameter set as written in the vehicle file (MODEL.md §4):
//! plain serde data, checked by [`EngineSpec::validate`] and turned into an
//! evaluable [`Engine`](super::Engine) by [`Engine::new`](super::Engine::new).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Engine parameters as written in the vehicle file; measured fuel and NOx
/// maps may replace the analytic laws. [`Engine::new`] turns them into a model.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    /// Lowest firing speed ω_e,min, rad/s.
    pub speed_min_radps: f64,
    /// Highest speed ω_e,max, rad/s.
    pub speed_max_radps: f64,
    /// Full-load curve breakpoints: speed, rad/s.
    pub full_load_speed_radps: Vec<f64>,
    /// Full-load curve breakpoints: torque, Nm.
    pub full_load_torque_nm: Vec<f64>,
    /// Rated power P_max; T_max(ω) ≤ P_max/ω, W.
    pub rated_power_w: f64,
    /// H2 lower heating value H_l, J/kg.
    pub lower_heating_value_jpkg: f64,
    /// Stoichiometric air/fuel mass ratio.
    pub stoich_air_fuel: f64,
    /// Friction T_fr = c0 + c1·ω + c2·ω² (Nm): [c0, c1, c2].
    #[serde(deserialize_with = "super::checks::exact_array")]
    pub friction_coeffs: [f64; 3],
    /// Pumping torque T_pump = p0·max(0, 1 − T/T_p): p0, Nm.
    pub pumping_torque_nm: f64,
    /// Pumping torque load scale T_p, Nm.
    pub pumping_load_nm: f64,
    /// Willans efficiency e(ω) = e0 − s_hi·max(0, ω − ω_hi) − s_lo·max(0, ω_lo − ω): e0.
    pub willans_peak: f64,
    /// s_hi, 1/(rad/s).
    pub willans_high_slope: f64,
    /// ω_hi, rad/s.
    pub willans_high_knee_radps: f64,
    /// s_lo, 1/(rad/s).
    pub willans_low_slope: f64,
    /// ω_lo, rad/s.
    pub willans_low_knee_radps: f64,
    /// Ultra-lean iso-line T_iso(ω) breakpoints: speed, rad/s.
    pub iso_speed_radps: Vec<f64>,
    /// Ultra-lean iso-line T_iso(ω) breakpoints: torque, Nm.
    pub iso_torque_nm: Vec<f64>,
    /// λ on the iso-line (2.4).
    pub lambda_iso: f64,
    /// λ rise from the iso-line to zero load (0.8).
    pub lambda_lean_span: f64,
    /// λ at full load (2.0).
    pub lambda_full_load: f64,
    /// Drop of the λ floor from the iso-line to full load (0.2).
    pub lambda_rich_drop: f64,
    /// Efficiency penalty per unit λ below λ_iso (0.08).
    pub rich_efficiency_penalty: f64,
    /// NOx law x = min(x_ref·exp(−k·(λ − λ_ref)), x_max): x_ref, ppm.
    pub nox_ref_ppm: f64,
    /// k.
    pub nox_exp_coeff: f64,
    /// λ_ref.
    pub nox_lambda_ref: f64,
    /// x_max, ppm.
    pub nox_max_ppm: f64,
    /// Optional measured H2 map (g/s over rad/s × Nm), path relative to the parameter file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel_map_csv: Option<PathBuf>,
    /// Optional measured NOx map (mg/s over rad/s × Nm), path relative to the parameter file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nox_map_csv: Option<PathBuf>,
}

impl Default for EngineSpec {
    /// The engine of MODEL.md §4.
    fn default() -> Self {
        Self {
            speed_min_radps: 105.0,
            speed_max_radps: 630.0,
            full_load_speed_radps: vec![90.0, 105.0, 150.0, 200.0, 509.0],
            full_load_torque_nm: vec![120.0, 150.0, 260.0, 320.0, 320.0],
            rated_power_w: 163_000.0,
            lower_heating_value_jpkg: 120e6,
            stoich_air_fuel: 34.3,
            friction_coeffs: [14.8, 0.03, 2.03e-5],
            pumping_torque_nm: 10.0,
            pumping_load_nm: 60.0,
            willans_peak: 0.502,
            willans_high_slope: 2.39e-4,
            willans_high_knee_radps: 157.0,
            willans_low_slope: 3e-4,
            willans_low_knee_radps: 120.0,
            iso_speed_radps: vec![0.0, 150.0, 300.0, 400.0, 630.0],
            iso_torque_nm: vec![80.0, 103.4, 110.0, 113.1, 99.2],
            lambda_iso: 2.4,
            lambda_lean_span: 0.8,
            lambda_full_load: 2.0,
            lambda_rich_drop: 0.2,
            rich_efficiency_penalty: 0.131,
            nox_ref_ppm: 100.0,
            nox_exp_coeff: 6.62,
            nox_lambda_ref: 2.0,
            nox_max_ppm: 3000.0,
            fuel_map_csv: None,
            nox_map_csv: None,
        }
    }
}

impl EngineSpec {
    /// Willans efficiency e(ω) = e0 − s_hi·max(0, ω − ω_hi) − s_lo·max(0, ω_lo − ω).
    pub fn willans_efficiency(&self, speed: f64) -> f64 {
        self.willans_peak
            - self.willans_high_slope * (speed - self.willans_high_knee_radps).max(0.0)
            - self.willans_low_slope * (self.willans_low_knee_radps - speed).max(0.0)
    }
}
