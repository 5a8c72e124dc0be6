//! Hydrogen combustion engine (MODEL.md §4): full load, friction, Willans
//! efficiency, air/fuel ratio λ, H2 consumption and engine-out NOx.

use super::engine_checks::{check_map_speeds, read_fuel_map, read_nox_map};
use super::ParamError;
use crate::maps::{Coverage, Extrapolate, Map1d, Map2d, MapError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Engine parameters; measured fuel and NOx maps may replace the analytic laws.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Engine {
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
    #[serde(skip)]
    derived: Option<Derived>,
}

#[derive(Clone, Debug)]
struct Derived {
    full_load: Map1d,
    iso: Map1d,
    fuel_map: Option<Map2d>,
    nox_map: Option<Map2d>,
}

impl Default for Engine {
    /// The engine of MODEL.md §4, prepared: its curves are built, so it can
    /// be evaluated at once.
    fn default() -> Self {
        let mut engine = Self {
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
            derived: None,
        };
        engine
            .prepare(Path::new("."))
            .expect("the default engine parameters are valid");
        engine
    }
}

/// Errors of engine set-up.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// A scalar parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A curve or a measured map is invalid.
    #[error(transparent)]
    Map(#[from] MapError),
}

impl Engine {
    /// Validates the parameters ([`Engine::validate`]) and builds the curves
    /// and measured maps (paths relative to `base_dir`). Must be called
    /// before evaluation.
    pub fn prepare(&mut self, base_dir: &Path) -> Result<(), EngineError> {
        self.validate()?;
        let full_load = Map1d::new(
            "engine.full_load",
            self.full_load_speed_radps.clone(),
            self.full_load_torque_nm.clone(),
            Extrapolate::Clamp,
        )?;
        let iso = Map1d::new(
            "engine.iso",
            self.iso_speed_radps.clone(),
            self.iso_torque_nm.clone(),
            Extrapolate::Clamp,
        )?;
        let speeds = (self.speed_min_radps, self.speed_max_radps);
        let fuel_map = match &self.fuel_map_csv {
            Some(p) => {
                let map = read_fuel_map(&base_dir.join(p))?;
                check_map_speeds("engine.fuel_map_csv", p, &map, speeds)?;
                Some(map)
            }
            None => None,
        };
        let nox_map = match &self.nox_map_csv {
            Some(p) => {
                let map = read_nox_map(&base_dir.join(p))?;
                check_map_speeds("engine.nox_map_csv", p, &map, speeds)?;
                Some(map)
            }
            None => None,
        };
        self.derived = Some(Derived {
            full_load,
            iso,
            fuel_map,
            nox_map,
        });
        Ok(())
    }

    /// The curves and maps built by [`Engine::prepare`]. Every engine of a
    /// [`VehicleParams`](crate::vehicle::VehicleParams) is prepared when the
    /// parameters are loaded, and [`Engine::default`] is prepared.
    fn derived(&self) -> &Derived {
        self.derived
            .as_ref()
            .expect("Engine::prepare must be called before evaluating the engine")
    }

    /// Full-load torque T_max(ω) = min(curve(ω), P_max/ω), Nm; `None` outside [ω_min, ω_max].
    pub fn max_torque(&self, speed: f64) -> Option<f64> {
        if !(speed >= self.speed_min_radps - 1e-9 && speed <= self.speed_max_radps + 1e-9) {
            return None;
        }
        let curve = self.derived().full_load.eval(speed)?;
        Some(curve.min(self.rated_power_w / speed))
    }

    /// Friction torque T_fr(ω) = c0 + c1·ω + c2·ω², Nm.
    pub fn friction_torque(&self, speed: f64) -> f64 {
        let [c0, c1, c2] = self.friction_coeffs;
        c0 + c1 * speed + c2 * speed * speed
    }

    /// Low-load pumping torque T_pump(T) = p0·max(0, 1 − T/T_p), Nm.
    pub fn pumping_torque(&self, torque: f64) -> f64 {
        self.pumping_torque_nm * (1.0 - torque / self.pumping_load_nm).max(0.0)
    }

    /// Willans efficiency e(ω) = e0 − s_hi·max(0, ω − ω_hi) − s_lo·max(0, ω_lo − ω).
    pub fn willans_efficiency(&self, speed: f64) -> f64 {
        self.willans_peak
            - self.willans_high_slope * (speed - self.willans_high_knee_radps).max(0.0)
            - self.willans_low_slope * (self.willans_low_knee_radps - speed).max(0.0)
    }

    /// Ultra-lean iso-line T_iso(ω), Nm.
    pub fn iso_torque(&self, speed: f64) -> f64 {
        self.derived().iso.eval(speed).unwrap_or(f64::NAN)
    }

    /// Air/fuel equivalence ratio λ(ω, T):
    /// T ≤ T_iso: λ = λ_iso + Δλ·(1 − T/T_iso);
    /// T > T_iso: λ = max(λ_iso·(T_iso + T_fr)/(T + T_fr), λ_fl − δ·(T − T_iso)/(T_max − T_iso)).
    pub fn lambda(&self, speed: f64, torque: f64) -> f64 {
        let t_iso = self.iso_torque(speed);
        if torque <= t_iso {
            return self.lambda_iso + self.lambda_lean_span * (1.0 - torque / t_iso);
        }
        let t_fr = self.friction_torque(speed);
        let t_max = self
            .max_torque(speed)
            .unwrap_or(t_iso + 1.0)
            .max(t_iso + 1e-6);
        let dilution = self.lambda_iso * (t_iso + t_fr) / (torque + t_fr);
        let floor =
            self.lambda_full_load - self.lambda_rich_drop * (torque - t_iso) / (t_max - t_iso);
        dilution.max(floor)
    }

    /// Fuel power P_f = ω·(T + T_fr + T_pump) / (e(ω)·[1 − p·max(0, λ_iso − λ)]), W;
    /// zero for T ≤ 0 (engine off).
    pub fn fuel_power(&self, speed: f64, torque: f64) -> f64 {
        if torque <= 0.0 {
            return 0.0;
        }
        let lambda = self.lambda(speed, torque);
        let penalty = 1.0 - self.rich_efficiency_penalty * (self.lambda_iso - lambda).max(0.0);
        speed * (torque + self.friction_torque(speed) + self.pumping_torque(torque))
            / (self.willans_efficiency(speed) * penalty)
    }

    /// H2 mass flow ṁ_H2 = P_f / H_l, g/s (the measured map when loaded).
    /// `None` where a measured map does not cover (ω, T).
    pub fn h2_rate_gps(&self, speed: f64, torque: f64) -> Option<f64> {
        if torque <= 0.0 {
            return Some(0.0);
        }
        match &self.derived().fuel_map {
            Some(map) => map.eval(speed, torque),
            None => Some(self.fuel_power(speed, torque) / self.lower_heating_value_jpkg * 1e3),
        }
    }

    /// NOx mole fraction x_NOx = min(x_ref·exp(−k·(λ − λ_ref)), x_max), ppm.
    pub fn nox_ppm(&self, lambda: f64) -> f64 {
        (self.nox_ref_ppm * (-self.nox_exp_coeff * (lambda - self.nox_lambda_ref)).exp())
            .min(self.nox_max_ppm)
    }

    /// NOx mass flow ṁ_NOx = x·10⁻⁶·(46/M_exh)·ṁ_H2·(1 + AFR_st·λ), g/s, with
    /// M_exh = (2.016 + 2·AFR_st·… ) = (2.016 + 68.65·λ)/(0.5 + 2.38·λ) g/mol.
    /// The measured map (mg/s) when loaded; `None` where it does not cover (ω, T).
    pub fn nox_rate_gps(&self, speed: f64, torque: f64) -> Option<f64> {
        if torque <= 0.0 {
            return Some(0.0);
        }
        if let Some(map) = &self.derived().nox_map {
            return map.eval(speed, torque).map(|mg| mg * 1e-3);
        }
        let lambda = self.lambda(speed, torque);
        let h2 = self.h2_rate_gps(speed, torque)?;
        let m_exh = (2.016 + 68.65 * lambda) / (0.5 + 2.38 * lambda);
        Some(
            self.nox_ppm(lambda)
                * 1e-6
                * (46.0 / m_exh)
                * h2
                * (1.0 + self.stoich_air_fuel * lambda),
        )
    }

    /// Brake efficiency η = ω·T / (ṁ_H2·H_l).
    pub fn efficiency(&self, speed: f64, torque: f64) -> Option<f64> {
        let h2 = self.h2_rate_gps(speed, torque)?;
        (h2 > 0.0).then(|| speed * torque / (h2 * 1e-3 * self.lower_heating_value_jpkg))
    }

    /// The measured maps (fuel first) whose grid does not hold (ω, T), as
    /// the rectangles they cover; empty for the analytic laws.
    pub fn maps_missing(&self, speed: f64, torque: f64) -> Vec<Coverage> {
        let d = self.derived();
        [&d.fuel_map, &d.nox_map]
            .into_iter()
            .flatten()
            .filter(|m| m.eval(speed, torque).is_none())
            .map(Map2d::coverage)
            .collect()
    }

    /// Both rates (H2 g/s, NOx g/s) at a feasible operating point, else `None`
    /// (speed outside the range, torque above full load or outside a measured map).
    pub fn operate(&self, speed: f64, torque: f64) -> Option<(f64, f64)> {
        let t_max = self.max_torque(speed)?;
        if torque > t_max + 1e-9 {
            return None;
        }
        Some((
            self.h2_rate_gps(speed, torque)?,
            self.nox_rate_gps(speed, torque)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        let mut e = Engine::default();
        e.prepare(Path::new(".")).unwrap();
        e
    }

    #[test]
    fn the_default_engine_is_prepared() {
        let (h2, nox) = Engine::default().operate(300.0, 100.0).unwrap();
        let (h2_p, nox_p) = engine().operate(300.0, 100.0).unwrap();
        assert!((h2 - h2_p).abs() < 1e-12 && (nox - nox_p).abs() < 1e-12);
    }

    #[test]
    fn peak_power_is_163_kw_within_1_percent() {
        let e = engine();
        let peak = (1050..=6300)
            .map(|i| i as f64 * 0.1)
            .map(|w| w * e.max_torque(w).unwrap())
            .fold(0.0, f64::max);
        assert!((peak / 163e3 - 1.0).abs() < 0.01, "peak {peak}");
    }

    #[test]
    fn peak_efficiency_between_43_and_45_percent() {
        let e = engine();
        let mut best: f64 = 0.0;
        for i in 0..=105 {
            let w = 105.0 + 5.0 * i as f64;
            let tmax = e.max_torque(w).unwrap();
            for j in 1..=100 {
                best = best.max(e.efficiency(w, tmax * j as f64 / 100.0).unwrap());
            }
        }
        assert!((0.43..=0.45).contains(&best), "peak efficiency {best}");
    }

    /// Brake efficiencies of the calibrated map (README, CALIBRATION step 4):
    /// MODEL.md §4's values at 200 rad/s up to 100 Nm; above the ultra-lean
    /// iso-line the efficiency stays flat (0.405 at 150 Nm, 0.424 at 300 Nm
    /// against MODEL.md's 0.44), and 0.362 at 352 rad/s/150 Nm (MODEL.md: 0.365).
    #[test]
    fn brake_efficiency_anchors_of_the_calibrated_map() {
        let e = engine();
        for (w, t, eta) in [
            (200.0, 20.0, 0.20),
            (200.0, 45.0, 0.32),
            (200.0, 100.0, 0.40),
            (200.0, 150.0, 0.405),
            (200.0, 300.0, 0.424),
            (352.0, 150.0, 0.362),
        ] {
            let got = e.efficiency(w, t).unwrap();
            assert!(
                (got - eta).abs() < 0.005,
                "η({w},{t}) = {got}, expected {eta}"
            );
        }
    }

    /// The paper's S★ keeps "a preferred maximum engine torque": rich,
    /// high-NOx full load must not be much more efficient than the top of the
    /// ultra-lean region: at most 2.5 points above η at T_iso from 150 to
    /// 400 rad/s (above, friction dominates at T_iso: 3.2 points at 500 rad/s).
    #[test]
    fn full_load_is_not_much_more_efficient_than_the_ultra_lean_limit() {
        let e = engine();
        for w in [150.0, 200.0, 300.0, 400.0] {
            let lean = e.efficiency(w, e.iso_torque(w)).unwrap();
            let full = e.efficiency(w, e.max_torque(w).unwrap() - 0.5).unwrap();
            assert!(
                full - lean <= 0.025,
                "at {w} rad/s: η {lean} at T_iso, {full} at full load"
            );
        }
    }

    #[test]
    fn nox_anchor_at_352_radps() {
        let e = engine();
        let high = e.nox_rate_gps(352.0, 153.0).unwrap() * 1e3;
        let low = e.nox_rate_gps(352.0, 100.0).unwrap() * 1e3;
        assert!(
            high > 2.0 * 2.0,
            "NOx at 153 Nm is {high} mg/s, expected well above 2 mg/s"
        );
        assert!(
            low < 2.0,
            "NOx at 100 Nm is {low} mg/s, expected below 2 mg/s"
        );
    }

    #[test]
    fn two_mg_contour_lies_between_94_and_119_nm() {
        let e = engine();
        for w in [105.0, 150.0, 200.0, 300.0, 400.0, 450.0] {
            let contour = (0..3000)
                .map(|j| j as f64 * 0.1)
                .find(|&t| e.nox_rate_gps(w, t).unwrap() > 2e-3)
                .unwrap();
            assert!(
                (93.5..=119.5).contains(&contour),
                "2 mg/s contour at {w} rad/s: {contour} Nm"
            );
        }
    }

    #[test]
    fn nox_rises_monotonically_with_torque() {
        let e = engine();
        for w in [120.0, 250.0, 400.0, 600.0] {
            let tmax = e.max_torque(w).unwrap();
            let mut last = 0.0;
            for j in 1..=200 {
                let n = e.nox_rate_gps(w, tmax * j as f64 / 200.0).unwrap();
                assert!(n >= last - 1e-15, "NOx falls at {w} rad/s");
                last = n;
            }
        }
    }

    #[test]
    fn engine_off_burns_nothing_and_overload_is_infeasible() {
        let e = engine();
        assert_eq!(e.operate(300.0, 0.0), Some((0.0, 0.0)));
        assert!(e.operate(300.0, 330.0).is_none());
        assert!(e.operate(100.0, 50.0).is_none());
        assert!(e.operate(700.0, 50.0).is_none());
    }
}
