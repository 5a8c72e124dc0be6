//! Electric machine, used as traction motor and as generator (MODEL.md §5;
//! paper eqs. 15–16): torque limits and the electric power P = T·ω + P_l(ω, T).
//! As every component method, they take the speed first, then the torque.

use super::checks::Limit;
use super::{check_range, ParamError};
use crate::maps::{Map2d, MapError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Largest loss of a measured loss map, W.
pub const MAX_LOSS_W: f64 = 1e7;

/// Machine parameters as written in the vehicle file; a measured loss map
/// may replace the analytic loss law. [`Machine::new`] turns them into a model.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineSpec {
    /// Peak torque |T| ≤ T_peak below the base speed, Nm.
    pub peak_torque_nm: f64,
    /// Rated power: |T| ≤ P_rated/ω above the base speed, W.
    pub rated_power_w: f64,
    /// Maximum speed, rad/s.
    pub speed_max_radps: f64,
    /// Mass of one machine, kg (informative; vehicle masses are given whole).
    pub mass_kg: f64,
    /// Loss law P_l = c0 + c1|T| + c2·T² + c3|ω| + c4·ω² + c5|ω|³ + c6·max(0, |ω| − ω_b)², W:
    /// [c0, c1, c2, c3, c4, c5, c6].
    #[serde(deserialize_with = "super::checks::exact_array")]
    pub loss_coeffs: [f64; 7],
    /// Optional measured loss map (W over rad/s × Nm; a torque axis with no
    /// negative entry is read as |T|), path relative to the parameter file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_map_csv: Option<PathBuf>,
}

impl Default for MachineSpec {
    fn default() -> Self {
        Self {
            peak_torque_nm: 330.0,
            rated_power_w: 173_000.0,
            speed_max_radps: 1571.0,
            mass_kg: 40.0,
            loss_coeffs: [250.0, 12.0, 0.11, 0.4, 3e-4, 1e-8, 2.5e-3],
            loss_map_csv: None,
        }
    }
}

impl MachineSpec {
    /// Checks every parameter (the mass too, though it is informative).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("machine.peak_torque_nm", self.peak_torque_nm, 1.0, 1e4)?;
        check_range("machine.rated_power_w", self.rated_power_w, 1e3, 2e6)?;
        check_range("machine.speed_max_radps", self.speed_max_radps, 10.0, 1e5)?;
        Limit::closed(1.0, 1000.0, "kg", "the mass of one electric machine")
            .check("machine.mass_kg", self.mass_kg)?;
        Limit::closed(0.0, 1e6, "", "a loss term; negative would create power")
            .check_all("machine.loss_coeffs", &self.loss_coeffs)
    }
}

/// An electric machine ready to evaluate: a validated [`MachineSpec`] with
/// its measured loss map read. It can only be built by [`Machine::new`].
#[derive(Clone, Debug)]
pub struct Machine {
    spec: MachineSpec,
    loss_map: Option<Map2d>,
}

impl Default for Machine {
    /// The machine of MODEL.md §5.
    fn default() -> Self {
        Self::new(MachineSpec::default(), Path::new("."))
            .expect("the default machine parameters are valid")
    }
}

impl Machine {
    /// Validates `spec` and reads the measured loss map if one is named
    /// (path relative to `base_dir`; every loss in [0, [`MAX_LOSS_W`]] W).
    pub fn new(spec: MachineSpec, base_dir: &Path) -> Result<Self, MachineError> {
        spec.validate()?;
        let loss_map = match &spec.loss_map_csv {
            Some(p) => Some(Map2d::read_csv(
                &base_dir.join(p),
                |v| (0.0..=MAX_LOSS_W).contains(&v),
                &format!("a loss in [0, {MAX_LOSS_W:e}] W"),
            )?),
            None => None,
        };
        Ok(Self { spec, loss_map })
    }

    /// The parameters this machine was built from.
    pub fn spec(&self) -> &MachineSpec {
        &self.spec
    }

    /// Base speed ω_b = P_rated / T_peak, rad/s (524 rad/s by default).
    pub fn base_speed(&self) -> f64 {
        self.spec.rated_power_w / self.spec.peak_torque_nm
    }

    /// Torque limit T_lim(ω) = min(T_peak, P_rated/|ω|), Nm; `None` above ω_max.
    pub fn max_torque(&self, speed: f64) -> Option<f64> {
        let w = speed.abs();
        (w <= self.spec.speed_max_radps).then(|| {
            self.spec
                .peak_torque_nm
                .min(self.spec.rated_power_w / w.max(1e-9))
        })
    }

    /// Loss P_l(ω, T), W; a machine at rest with no torque is switched off (0 W).
    pub fn loss(&self, speed: f64, torque: f64) -> Option<f64> {
        if torque == 0.0 && speed == 0.0 {
            return Some(0.0);
        }
        if let Some(map) = &self.loss_map {
            let t = if map.torques()[0] >= 0.0 {
                torque.abs()
            } else {
                torque
            };
            return map.eval(speed.abs(), t);
        }
        let [c0, c1, c2, c3, c4, c5, c6] = self.spec.loss_coeffs;
        let (t, w) = (torque.abs(), speed.abs());
        let field = (w - self.base_speed()).max(0.0);
        Some(c0 + c1 * t + c2 * t * t + c3 * w + c4 * w * w + c5 * w * w * w + c6 * field * field)
    }

    /// Electric power P = T·ω + P_l(ω, T), W (positive when motoring);
    /// `None` beyond the torque/speed limits or outside a measured map.
    pub fn electric_power(&self, speed: f64, torque: f64) -> Option<f64> {
        let limit = self.max_torque(speed)?;
        if torque.abs() > limit + 1e-9 {
            return None;
        }
        Some(torque * speed + self.loss(speed, torque)?)
    }
}

/// Errors of machine set-up.
#[derive(Debug, thiserror::Error)]
pub enum MachineError {
    /// A scalar parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The measured loss map is invalid.
    #[error(transparent)]
    Map(#[from] MapError),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn machine() -> Machine {
        Machine::default()
    }

    #[test]
    fn peak_efficiency_is_about_96_5_percent() {
        let m = machine();
        let mut best: f64 = 0.0;
        for i in 1..=157 {
            let w = 10.0 * i as f64;
            let tl = m.max_torque(w).unwrap();
            for j in 1..=50 {
                let t = tl * j as f64 / 50.0;
                best = best.max(t * w / m.electric_power(w, t).unwrap());
            }
        }
        assert!(
            (best - 0.965).abs() < 0.005,
            "peak motoring efficiency {best}"
        );
    }

    #[test]
    fn torque_limit_and_field_weakening() {
        let m = machine();
        assert!((m.max_torque(300.0).unwrap() - 330.0).abs() < 1e-9);
        assert!((m.max_torque(1000.0).unwrap() - 173.0).abs() < 1e-9);
        assert!(m.max_torque(1600.0).is_none());
        assert!(m.electric_power(100.0, 331.0).is_none());
    }

    #[test]
    fn generating_returns_less_than_shaft_power() {
        let m = machine();
        let p = m.electric_power(400.0, -100.0).unwrap();
        assert!(p < 0.0 && -p < 100.0 * 400.0);
    }

    #[test]
    fn idle_machine_is_off() {
        assert_eq!(machine().loss(0.0, 0.0), Some(0.0));
    }
}
