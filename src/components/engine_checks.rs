//! Physical validation of every engine parameter (MODEL.md §4): each key has
//! a range with its unit and reason; the curves have matching lengths,
//! increasing speeds and positive torques; and the laws built from the keys
//! stay physical over the whole speed range: the Willans efficiency e(ω) and
//! the rich-mixture factor 1 − p·(λ_iso − λ) stay at least
//! [`MIN_EFFICIENCY`] and [`MIN_RICH_FACTOR`], and λ stays lean (≥ 1).

use std::path::Path;

use super::checks::{check_len, check_monotone, Limit};
use super::engine::EngineError;
use super::{EngineSpec, ParamError};
use crate::maps::Map2d;
use crate::numfmt::Num;

/// Least Willans efficiency e(ω) anywhere in [ω_min, ω_max]; below it the
/// fuel power P_f = ω·T/e(ω) would blow up (and turn negative for e < 0).
pub const MIN_EFFICIENCY: f64 = 0.05;
/// Least rich-mixture efficiency factor 1 − p·max(0, λ_iso − λ) at full load.
pub const MIN_RICH_FACTOR: f64 = 0.5;
/// Breakpoints a full-load or iso curve may have.
const CURVE_POINTS: (usize, usize) = (2, 1000);

const SPEED: Limit = Limit::closed(0.0, 3000.0, "rad/s", "an engine speed");
const FULL_LOAD: Limit = Limit::above(
    0.0,
    5000.0,
    "Nm",
    "full load is the most torque the engine gives",
);
const ISO: Limit = Limit::above(
    0.0,
    5000.0,
    "Nm",
    "λ = λ_iso + Δλ·(1 − T/T_iso) divides by the iso-line torque",
);

/// Largest H2 rate of a measured fuel map, g/s (a 2 MW engine at 20 %
/// brake efficiency burns about 83 g/s).
pub const MAX_H2_GPS: f64 = 100.0;
/// Largest NOx rate of a measured NOx map, mg/s.
pub const MAX_NOX_MGPS: f64 = 1e5;

/// Reads a measured H2 map (g/s): every value in [0, [`MAX_H2_GPS`]] and at
/// least one positive (an all-zero map would drive on nothing).
pub(super) fn read_fuel_map(path: &Path) -> Result<Map2d, EngineError> {
    let map = Map2d::read_csv(
        path,
        |v| (0.0..=MAX_H2_GPS).contains(&v),
        &format!("an H2 rate in [0, {MAX_H2_GPS}] g/s"),
    )?;
    if map.values().iter().all(|&v| v <= 0.0) {
        return Err(EngineError::Param(ParamError {
            key: "engine.fuel_map_csv".into(),
            value: path.display().to_string(),
            expected: "a map with a positive H2 rate somewhere (every value is 0: \
                       the engine would burn nothing)"
                .into(),
        }));
    }
    Ok(map)
}

/// Reads a measured NOx map (mg/s): every value in [0, [`MAX_NOX_MGPS`]].
pub(super) fn read_nox_map(path: &Path) -> Result<Map2d, EngineError> {
    Ok(Map2d::read_csv(
        path,
        |v| (0.0..=MAX_NOX_MGPS).contains(&v),
        &format!("a NOx rate in [0, {MAX_NOX_MGPS}] mg/s"),
    )?)
}

/// Refuses a measured map (`key`) whose speed axis has no point in
/// common with the engine's speed range [ω_e,min, ω_e,max]: every
/// operating point would lie outside it.
pub(super) fn check_map_speeds(
    key: &str,
    path: &Path,
    map: &Map2d,
    speeds: (f64, f64),
) -> Result<(), EngineError> {
    let c = map.coverage();
    if c.speed_radps.1 >= speeds.0 && c.speed_radps.0 <= speeds.1 {
        return Ok(());
    }
    Err(EngineError::Param(ParamError {
        key: key.into(),
        value: path.display().to_string(),
        expected: format!(
            "a map that overlaps the engine's speed range {}–{} rad/s \
             (engine.speed_min_radps, engine.speed_max_radps), but it covers {}–{} rad/s",
            Num(speeds.0),
            Num(speeds.1),
            Num(c.speed_radps.0),
            Num(c.speed_radps.1)
        ),
    }))
}

impl EngineSpec {
    /// Checks every parameter without building anything (measured maps are
    /// checked when [`Engine::new`](super::Engine::new) reads them).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_speeds_and_energy()?;
        self.check_losses()?;
        self.check_curves()?;
        self.check_lambda_and_nox()
    }

    fn check_speeds_and_energy(&self) -> Result<(), ParamError> {
        let speed_min = Limit::closed(1.0, 2000.0, "rad/s", "the lowest firing speed");
        speed_min.check("engine.speed_min_radps", self.speed_min_radps)?;
        let speed_max = Limit::closed(
            self.speed_min_radps + 1.0,
            3000.0,
            "rad/s",
            "above the lowest firing speed",
        );
        speed_max.check("engine.speed_max_radps", self.speed_max_radps)?;
        Limit::closed(1e3, 2e6, "W", "a car engine's rated power")
            .check("engine.rated_power_w", self.rated_power_w)?;
        Limit::closed(1e6, 2e8, "J/kg", "H2 has 1.2e8 J/kg").check(
            "engine.lower_heating_value_jpkg",
            self.lower_heating_value_jpkg,
        )?;
        Limit::closed(1.0, 100.0, "", "kg air per kg fuel; 34.3 for H2")
            .check("engine.stoich_air_fuel", self.stoich_air_fuel)
    }

    fn check_losses(&self) -> Result<(), ParamError> {
        let why = "friction takes power; a negative term would give it";
        let friction = [
            Limit::closed(0.0, 200.0, "Nm", why),
            Limit::closed(0.0, 1.0, "Nm/(rad/s)", why),
            Limit::closed(0.0, 1e-2, "Nm/(rad/s)²", why),
        ];
        for (i, (limit, c)) in friction.iter().zip(self.friction_coeffs).enumerate() {
            limit.check(&format!("engine.friction_coeffs[{i}]"), c)?;
        }
        Limit::closed(
            0.0,
            200.0,
            "Nm",
            "a pumping loss; negative would be free torque",
        )
        .check("engine.pumping_torque_nm", self.pumping_torque_nm)?;
        Limit::above(0.0, 2000.0, "Nm", "T_pump divides the torque by it")
            .check("engine.pumping_load_nm", self.pumping_load_nm)?;
        Limit::closed(0.05, 0.7, "", "the peak Willans efficiency")
            .check("engine.willans_peak", self.willans_peak)?;
        let slope = Limit::closed(
            0.0,
            1e-2,
            "1/(rad/s)",
            "efficiency falls away from the knees",
        );
        slope.check("engine.willans_high_slope", self.willans_high_slope)?;
        slope.check("engine.willans_low_slope", self.willans_low_slope)?;
        SPEED.check(
            "engine.willans_high_knee_radps",
            self.willans_high_knee_radps,
        )?;
        SPEED.check("engine.willans_low_knee_radps", self.willans_low_knee_radps)?;
        self.check_willans_floor()
    }

    /// e(ω) is concave (a peak minus two ramps), so its least value over
    /// [ω_min, ω_max] is at one of the two ends.
    fn check_willans_floor(&self) -> Result<(), ParamError> {
        let ends = [
            (
                self.speed_max_radps,
                "engine.willans_high_slope",
                self.willans_high_slope,
            ),
            (
                self.speed_min_radps,
                "engine.willans_low_slope",
                self.willans_low_slope,
            ),
        ];
        for (speed, key, slope) in ends {
            let e = self.willans_efficiency(speed);
            if e < MIN_EFFICIENCY {
                return Err(ParamError {
                    key: key.into(),
                    value: Num(slope).to_string(),
                    expected: format!(
                        "a slope for which the Willans efficiency stays >= {MIN_EFFICIENCY} \
                         from {} to {} rad/s; it is {:.3} at {} rad/s",
                        Num(self.speed_min_radps),
                        Num(self.speed_max_radps),
                        e,
                        Num(speed)
                    ),
                });
            }
        }
        Ok(())
    }

    fn check_curves(&self) -> Result<(), ParamError> {
        let curves = [
            (
                "engine.full_load_speed_radps",
                &self.full_load_speed_radps,
                "engine.full_load_torque_nm",
                &self.full_load_torque_nm,
                FULL_LOAD,
            ),
            (
                "engine.iso_speed_radps",
                &self.iso_speed_radps,
                "engine.iso_torque_nm",
                &self.iso_torque_nm,
                ISO,
            ),
        ];
        for (speed_key, speeds, torque_key, torques, torque_limit) in curves {
            check_len(speed_key, speeds, CURVE_POINTS, "breakpoints of a curve")?;
            let same = (speeds.len(), speeds.len());
            check_len(
                torque_key,
                torques,
                same,
                &format!("one per entry of {speed_key}"),
            )?;
            SPEED.check_all(speed_key, speeds)?;
            check_monotone(speed_key, speeds, true, "the speeds of a curve")?;
            torque_limit.check_all(torque_key, torques)?;
        }
        Ok(())
    }

    fn check_lambda_and_nox(&self) -> Result<(), ParamError> {
        let lambda = Limit::closed(1.0, 5.0, "", "a lean hydrogen mixture, λ ≥ 1");
        lambda.check("engine.lambda_iso", self.lambda_iso)?;
        lambda.check("engine.lambda_full_load", self.lambda_full_load)?;
        lambda.check("engine.nox_lambda_ref", self.nox_lambda_ref)?;
        Limit::closed(0.0, 5.0, "", "λ rises from the iso-line to zero load")
            .check("engine.lambda_lean_span", self.lambda_lean_span)?;
        Limit::closed(
            0.0,
            self.lambda_full_load - 1.0,
            "",
            "λ at full load, λ_fl − δ, must stay ≥ 1",
        )
        .check("engine.lambda_rich_drop", self.lambda_rich_drop)?;
        let richest = (self.lambda_iso - self.lambda_full_load + self.lambda_rich_drop).max(0.0);
        let p_max = if richest > 0.0 {
            (1.0 - MIN_RICH_FACTOR) / richest
        } else {
            1.0
        };
        Limit::closed(
            0.0,
            p_max.min(1.0),
            "per unit λ",
            "the efficiency factor 1 − p·(λ_iso − λ) must stay ≥ 0.5 down to λ_fl − δ",
        )
        .check(
            "engine.rich_efficiency_penalty",
            self.rich_efficiency_penalty,
        )?;
        let ppm = Limit::closed(0.0, 1e5, "ppm", "a mole fraction; 1e5 ppm is 10 %");
        ppm.check("engine.nox_ref_ppm", self.nox_ref_ppm)?;
        ppm.check("engine.nox_max_ppm", self.nox_max_ppm)?;
        Limit::closed(0.0, 50.0, "", "NOx falls as the mixture leans")
            .check("engine.nox_exp_coeff", self.nox_exp_coeff)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(change: impl Fn(&mut EngineSpec)) -> String {
        let mut e = EngineSpec::default();
        change(&mut e);
        e.validate().expect_err("must be refused").to_string()
    }

    #[test]
    fn the_default_engine_is_valid() {
        EngineSpec::default().validate().unwrap();
    }

    #[test]
    fn nan_and_infinities_are_refused_for_every_scalar() {
        type Set = fn(&mut EngineSpec, f64);
        let keys: [(&str, Set); 23] = [
            ("speed_min_radps", |e, x| e.speed_min_radps = x),
            ("speed_max_radps", |e, x| e.speed_max_radps = x),
            ("rated_power_w", |e, x| e.rated_power_w = x),
            ("lower_heating_value_jpkg", |e, x| {
                e.lower_heating_value_jpkg = x
            }),
            ("stoich_air_fuel", |e, x| e.stoich_air_fuel = x),
            ("friction_coeffs[0]", |e, x| e.friction_coeffs[0] = x),
            ("friction_coeffs[1]", |e, x| e.friction_coeffs[1] = x),
            ("friction_coeffs[2]", |e, x| e.friction_coeffs[2] = x),
            ("pumping_torque_nm", |e, x| e.pumping_torque_nm = x),
            ("pumping_load_nm", |e, x| e.pumping_load_nm = x),
            ("willans_peak", |e, x| e.willans_peak = x),
            ("willans_high_slope", |e, x| e.willans_high_slope = x),
            ("willans_high_knee_radps", |e, x| {
                e.willans_high_knee_radps = x
            }),
            ("willans_low_slope", |e, x| e.willans_low_slope = x),
            ("willans_low_knee_radps", |e, x| {
                e.willans_low_knee_radps = x
            }),
            ("lambda_iso", |e, x| e.lambda_iso = x),
            ("lambda_lean_span", |e, x| e.lambda_lean_span = x),
            ("lambda_full_load", |e, x| e.lambda_full_load = x),
            ("lambda_rich_drop", |e, x| e.lambda_rich_drop = x),
            ("rich_efficiency_penalty", |e, x| {
                e.rich_efficiency_penalty = x
            }),
            ("nox_ref_ppm", |e, x| e.nox_ref_ppm = x),
            ("nox_exp_coeff", |e, x| e.nox_exp_coeff = x),
            ("nox_max_ppm", |e, x| e.nox_max_ppm = x),
        ];
        for (key, set) in keys {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let msg = refused(|e| set(e, x));
                assert!(msg.contains(&format!("engine.{key}")), "{key} = {x}: {msg}");
            }
        }
    }

    #[test]
    fn the_reported_reproducers_name_key_range_and_reason() {
        let msg = refused(|e| e.pumping_torque_nm = -1000.0);
        assert!(msg.contains("pumping_torque_nm = -1000") && msg.contains("[0, 200] Nm"));
        let msg = refused(|e| e.nox_ref_ppm = -100.0);
        assert!(msg.contains("nox_ref_ppm = -100") && msg.contains("ppm"));
        let msg = refused(|e| e.full_load_torque_nm[0] = -120.0);
        assert!(msg.contains("full_load_torque_nm[0] = -120") && msg.contains("(0, 5000] Nm"));
        let msg = refused(|e| e.lambda_lean_span = f64::NAN);
        assert!(msg.contains("lambda_lean_span = NaN"), "{msg}");
    }

    #[test]
    fn the_willans_efficiency_must_stay_positive_over_the_speed_range() {
        let msg = refused(|e| e.willans_high_slope = 2e-3);
        assert!(
            msg.contains("willans_high_slope = 0.002") && msg.contains("at 630 rad/s"),
            "{msg}"
        );
        let msg = refused(|e| e.willans_high_slope = 1.0);
        assert!(msg.contains("[0, 0.01] 1/(rad/s)"), "{msg}");
    }

    #[test]
    fn curves_need_matching_lengths_and_increasing_speeds() {
        let msg = refused(|e| e.full_load_torque_nm.push(300.0));
        assert!(
            msg.contains("engine.full_load_torque_nm = 6 values"),
            "{msg}"
        );
        let msg = refused(|e| e.iso_speed_radps[2] = 100.0);
        assert!(msg.contains("engine.iso_speed_radps[2] = 100"), "{msg}");
        let msg = refused(|e| e.iso_torque_nm[1] = 0.0);
        assert!(msg.contains("engine.iso_torque_nm[1] = 0"), "{msg}");
    }

    #[test]
    fn rich_drop_and_penalty_keep_the_mixture_lean_and_the_factor_positive() {
        let msg = refused(|e| e.lambda_rich_drop = 1.5);
        assert!(
            msg.contains("lambda_rich_drop") && msg.contains("[0, 1]"),
            "{msg}"
        );
        let msg = refused(|e| e.rich_efficiency_penalty = 0.9);
        assert!(msg.contains("rich_efficiency_penalty"), "{msg}");
    }
}
