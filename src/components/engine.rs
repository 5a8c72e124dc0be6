//! Hydrogen combustion engine (MODEL.md §4): full load, friction, Willans
//! efficiency, air/fuel ratio λ, H2 consumption and engine-out NOx.

use super::engine_checks::{check_map_speeds, read_fuel_map, read_nox_map};
use super::{EngineSpec, ParamError};
use crate::maps::{Coverage, Extrapolate, Map1d, Map2d, MapError};
use std::path::{Path, PathBuf};

/// An engine ready to evaluate: a validated [`EngineSpec`] with its curves
/// built and its measured maps read. It can only be built by [`Engine::new`],
/// so every `Engine` can be evaluated.
#[derive(Clone, Debug)]
pub struct Engine {
    spec: EngineSpec,
    full_load: Map1d,
    iso: Map1d,
    fuel_map: Option<Map2d>,
    nox_map: Option<Map2d>,
}

impl Default for Engine {
    /// The engine of MODEL.md §4.
    fn default() -> Self {
        Self::new(EngineSpec::default(), Path::new("."))
            .expect("the default engine parameters are valid")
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
    /// Validates `spec` ([`EngineSpec::validate`]), builds the full-load and
    /// iso-line curves and reads the measured maps (paths relative to
    /// `base_dir`).
    pub fn new(spec: EngineSpec, base_dir: &Path) -> Result<Self, EngineError> {
        spec.validate()?;
        let full_load = Map1d::new(
            "engine.full_load",
            spec.full_load_speed_radps.clone(),
            spec.full_load_torque_nm.clone(),
            Extrapolate::Clamp,
        )?;
        let iso = Map1d::new(
            "engine.iso",
            spec.iso_speed_radps.clone(),
            spec.iso_torque_nm.clone(),
            Extrapolate::Clamp,
        )?;
        let speeds = (spec.speed_min_radps, spec.speed_max_radps);
        let read =
            |key: &str, path: &Option<PathBuf>, reader: fn(&Path) -> Result<Map2d, EngineError>| {
                path.as_ref()
                    .map(|p| {
                        let map = reader(&base_dir.join(p))?;
                        check_map_speeds(key, p, &map, speeds)?;
                        Ok::<_, EngineError>(map)
                    })
                    .transpose()
            };
        let fuel_map = read("engine.fuel_map_csv", &spec.fuel_map_csv, read_fuel_map)?;
        let nox_map = read("engine.nox_map_csv", &spec.nox_map_csv, read_nox_map)?;
        Ok(Self {
            spec,
            full_load,
            iso,
            fuel_map,
            nox_map,
        })
    }

    /// An engine built from `spec` without validating it, to test the
    /// checks that guard the results against parameters nobody validated.
    #[cfg(test)]
    pub(crate) fn unvalidated(spec: EngineSpec) -> Self {
        let curve = |x: &[f64], y: &[f64]| {
            Map1d::new("test", x.to_vec(), y.to_vec(), Extrapolate::Clamp).unwrap()
        };
        Self {
            full_load: curve(&spec.full_load_speed_radps, &spec.full_load_torque_nm),
            iso: curve(&spec.iso_speed_radps, &spec.iso_torque_nm),
            fuel_map: None,
            nox_map: None,
            spec,
        }
    }

    /// The parameters this engine was built from.
    pub fn spec(&self) -> &EngineSpec {
        &self.spec
    }

    /// Full-load torque T_max(ω) = min(curve(ω), P_max/ω), Nm; `None` outside [ω_min, ω_max].
    pub fn max_torque(&self, speed: f64) -> Option<f64> {
        if !(speed >= self.spec.speed_min_radps - 1e-9 && speed <= self.spec.speed_max_radps + 1e-9)
        {
            return None;
        }
        let curve = self.full_load.eval(speed)?;
        Some(curve.min(self.spec.rated_power_w / speed))
    }

    /// Friction torque T_fr(ω) = c0 + c1·ω + c2·ω², Nm.
    pub fn friction_torque(&self, speed: f64) -> f64 {
        let [c0, c1, c2] = self.spec.friction_coeffs;
        c0 + c1 * speed + c2 * speed * speed
    }

    /// Low-load pumping torque T_pump(T) = p0·max(0, 1 − T/T_p), Nm.
    pub fn pumping_torque(&self, torque: f64) -> f64 {
        self.spec.pumping_torque_nm * (1.0 - torque / self.spec.pumping_load_nm).max(0.0)
    }

    /// Willans efficiency e(ω) ([`EngineSpec::willans_efficiency`]).
    pub fn willans_efficiency(&self, speed: f64) -> f64 {
        self.spec.willans_efficiency(speed)
    }

    /// Ultra-lean iso-line T_iso(ω), Nm.
    pub fn iso_torque(&self, speed: f64) -> f64 {
        self.iso.eval(speed).unwrap_or(f64::NAN)
    }

    /// Air/fuel equivalence ratio λ(ω, T):
    /// T ≤ T_iso: λ = λ_iso + Δλ·(1 − T/T_iso);
    /// T > T_iso: λ = max(λ_iso·(T_iso + T_fr)/(T + T_fr), λ_fl − δ·(T − T_iso)/(T_max − T_iso)).
    pub fn lambda(&self, speed: f64, torque: f64) -> f64 {
        let t_iso = self.iso_torque(speed);
        if torque <= t_iso {
            return self.spec.lambda_iso + self.spec.lambda_lean_span * (1.0 - torque / t_iso);
        }
        let t_fr = self.friction_torque(speed);
        let t_max = self
            .max_torque(speed)
            .unwrap_or(t_iso + 1.0)
            .max(t_iso + 1e-6);
        let dilution = self.spec.lambda_iso * (t_iso + t_fr) / (torque + t_fr);
        let floor = self.spec.lambda_full_load
            - self.spec.lambda_rich_drop * (torque - t_iso) / (t_max - t_iso);
        dilution.max(floor)
    }

    /// Fuel power P_f = ω·(T + T_fr + T_pump) / (e(ω)·[1 − p·max(0, λ_iso − λ)]), W;
    /// zero for T ≤ 0 (engine off).
    pub fn fuel_power(&self, speed: f64, torque: f64) -> f64 {
        if torque <= 0.0 {
            return 0.0;
        }
        let lambda = self.lambda(speed, torque);
        let penalty =
            1.0 - self.spec.rich_efficiency_penalty * (self.spec.lambda_iso - lambda).max(0.0);
        speed * (torque + self.friction_torque(speed) + self.pumping_torque(torque))
            / (self.willans_efficiency(speed) * penalty)
    }

    /// H2 mass flow ṁ_H2 = P_f / H_l, g/s (the measured map when loaded).
    /// `None` where a measured map does not cover (ω, T).
    pub fn h2_rate_gps(&self, speed: f64, torque: f64) -> Option<f64> {
        if torque <= 0.0 {
            return Some(0.0);
        }
        match &self.fuel_map {
            Some(map) => map.eval(speed, torque),
            None => Some(self.fuel_power(speed, torque) / self.spec.lower_heating_value_jpkg * 1e3),
        }
    }

    /// NOx mole fraction x_NOx = min(x_ref·exp(−k·(λ − λ_ref)), x_max), ppm.
    pub fn nox_ppm(&self, lambda: f64) -> f64 {
        (self.spec.nox_ref_ppm
            * (-self.spec.nox_exp_coeff * (lambda - self.spec.nox_lambda_ref)).exp())
        .min(self.spec.nox_max_ppm)
    }

    /// NOx mass flow ṁ_NOx = x·10⁻⁶·(46/M_exh)·ṁ_H2·(1 + AFR_st·λ), g/s, with
    /// M_exh = (2.016 + 2·AFR_st·… ) = (2.016 + 68.65·λ)/(0.5 + 2.38·λ) g/mol.
    /// The measured map (mg/s) when loaded; `None` where it does not cover (ω, T).
    pub fn nox_rate_gps(&self, speed: f64, torque: f64) -> Option<f64> {
        if torque <= 0.0 {
            return Some(0.0);
        }
        if let Some(map) = &self.nox_map {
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
                * (1.0 + self.spec.stoich_air_fuel * lambda),
        )
    }

    /// Brake efficiency η = ω·T / (ṁ_H2·H_l).
    pub fn efficiency(&self, speed: f64, torque: f64) -> Option<f64> {
        let h2 = self.h2_rate_gps(speed, torque)?;
        (h2 > 0.0).then(|| speed * torque / (h2 * 1e-3 * self.spec.lower_heating_value_jpkg))
    }

    /// The measured maps (fuel first) whose grid does not hold (ω, T), as
    /// the rectangles they cover; empty for the analytic laws.
    pub fn maps_missing(&self, speed: f64, torque: f64) -> Vec<Coverage> {
        [&self.fuel_map, &self.nox_map]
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
        Engine::default()
    }

    #[test]
    fn an_invalid_spec_builds_no_engine() {
        let spec = EngineSpec {
            iso_torque_nm: vec![80.0, 103.4],
            ..EngineSpec::default()
        };
        let m = Engine::new(spec, Path::new(".")).unwrap_err().to_string();
        assert!(m.contains("engine.iso"), "{m}");
        let missing = EngineSpec {
            fuel_map_csv: Some("no/such/map.csv".into()),
            ..EngineSpec::default()
        };
        let m = Engine::new(missing, Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(m.contains("no/such/map.csv"), "{m}");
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
