//! Results are checked before they are used: the base vehicle must burn H2
//! and emit NOx (every KPI is relative to both), every front point must be a
//! finite amount ≥ 0, and every KPI finite. A failure is an [`EvalError`]
//! naming the mission, the value and its likely cause, never a NaN or an
//! infinity in a file or a table.

use super::EvalError;
use crate::kpi::Kpis;
use crate::pareto::Front;
use crate::simulate::Simulation;
use crate::vehicle::Arch;

/// Refuses a base simulation against which savings are undefined
/// (H2₀ or NOx₀ not > 0, or not finite).
pub(super) fn check_base(base: &Simulation) -> Result<(), EvalError> {
    let (h2, nox) = (base.h2_g, base.nox_g);
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if positive(h2) && positive(nox) {
        return Ok(());
    }
    let cause = if !h2.is_finite() || !nox.is_finite() {
        "an engine parameter or measured map outside its physical range"
    } else if h2 <= 0.0 {
        "the mission asks for no positive traction (parked, or coasting and downhill only)"
    } else {
        "the NOx law gives none (engine.nox_ref_ppm = 0 or an all-zero NOx map)"
    };
    Err(EvalError::DegenerateBase {
        mission: base.mission.clone(),
        h2_g: h2,
        nox_g: nox,
        cause,
    })
}

/// Refuses a front with a point whose H2 or NOx is not a finite amount ≥ 0.
pub(super) fn check_front(mission: &str, arch: Arch, front: &Front) -> Result<(), EvalError> {
    let physical = |x: f64| x.is_finite() && x >= 0.0;
    match front
        .points
        .iter()
        .find(|p| !(physical(p.h2_g) && physical(p.nox_g)))
    {
        Some(p) => Err(EvalError::UnphysicalFront {
            mission: mission.to_string(),
            arch,
            weight: p.weight,
            h2_g: p.h2_g,
            nox_g: p.nox_g,
        }),
        None => Ok(()),
    }
}

/// Refuses KPIs with a value that is not finite.
pub(super) fn check_kpis(mission: &str, arch: Arch, k: &Kpis) -> Result<(), EvalError> {
    let values = [
        ("H2★", k.h2_star_g),
        ("NOx★", k.nox_star_g),
        ("NOx■", k.nox_min_g),
        ("H2■", k.h2_square_g),
        ("H2▲", k.h2_tri_g),
        ("NOx▲", k.nox_tri_g),
        ("ΔH2_add", k.dh2_add),
        ("ΔH2", k.dh2),
        ("f_x", k.f_x),
        ("H2 at NOx₀", k.h2_equal_nox_g),
        ("equal-NOx saving", k.equal_nox_h2_saving),
    ];
    match values.into_iter().find(|(_, v)| !v.is_finite()) {
        Some((name, value)) => Err(EvalError::UndefinedKpi {
            mission: mission.to_string(),
            arch,
            name,
            value,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{evaluate_arch, Settings};
    use super::*;
    use crate::cycle::{Cycle, GradeOptions};
    use crate::mission::Mission;
    use crate::simulate::{simulate_base, SimulateError};
    use crate::vehicle::VehicleParams;
    use std::path::Path;

    /// 60 s at a steady 50 km/h, flat or down a 10 % slope.
    fn mission(down: bool) -> Mission {
        let t: Vec<f64> = (0..=60).map(f64::from).collect();
        let v = vec![50.0 / 3.6; t.len()];
        let z = t
            .iter()
            .map(|s| if down { 500.0 - 1.4 * s } else { 500.0 })
            .collect();
        let c = Cycle::new("m", t, v, Some(z), None).unwrap();
        Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
    }

    fn evaluate(params: &VehicleParams, m: &Mission) -> Result<(), EvalError> {
        let base = simulate_base(params, m).unwrap();
        evaluate_arch(params, m, &base, Arch::Mixed, &Settings::standard()).map(|_| ())
    }

    #[test]
    fn a_downhill_mission_without_traction_is_refused_with_the_reason() {
        let p = VehicleParams::default();
        let m = mission(true);
        assert_eq!(simulate_base(&p, &m).unwrap().h2_g, 0.0);
        let msg = evaluate(&p, &m).unwrap_err().to_string();
        assert_eq!(
            msg,
            "m: the base vehicle burns 0 g H2 and emits 0 g NOx, so the savings relative to \
             it are undefined; likely cause: the mission asks for no positive traction \
             (parked, or coasting and downhill only)"
        );
    }

    #[test]
    fn a_base_without_nox_is_refused_instead_of_a_nan_f_x() {
        let mut spec = crate::vehicle::VehicleSpec::default();
        spec.engine.nox_ref_ppm = 0.0;
        let p = VehicleParams::new(spec, Path::new("."), Path::new("t.toml")).unwrap();
        let msg = evaluate(&p, &mission(false)).unwrap_err().to_string();
        assert!(
            msg.contains("emits 0 g NOx") && msg.contains("nox_ref_ppm = 0"),
            "{msg}"
        );
    }

    #[test]
    fn an_engine_rate_that_is_nan_is_an_error_naming_the_stage() {
        let spec = crate::components::EngineSpec {
            stoich_air_fuel: f64::NAN,
            ..Default::default()
        };
        let p = VehicleParams {
            engine: crate::components::Engine::unvalidated(spec),
            ..VehicleParams::default()
        };
        assert!(p.validate().is_err());
        let err = simulate_base(&p, &mission(false)).unwrap_err();
        assert!(matches!(err, SimulateError::Unphysical { .. }));
        let msg = err.to_string();
        assert!(
            msg.contains("m: at t = 0 s") && msg.contains("NOx NaN g/s"),
            "{msg}"
        );
    }

    #[test]
    fn fronts_and_kpis_with_nan_or_negative_values_are_refused() {
        let p = VehicleParams::default();
        let m = mission(false);
        let base = simulate_base(&p, &m).unwrap();
        let r = evaluate_arch(&p, &m, &base, Arch::Mixed, &Settings::standard()).unwrap();
        let mut front = r.front.clone();
        check_front("m", Arch::Mixed, &front).unwrap();
        front.points[0].h2_g = -1.0;
        let msg = check_front("m", Arch::Mixed, &front)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("m, mixed") && msg.contains("H2 -1 g"), "{msg}");
        let mut kpis = r.kpis.clone();
        check_kpis("m", Arch::Mixed, &kpis).unwrap();
        kpis.f_x = f64::NEG_INFINITY;
        let msg = check_kpis("m", Arch::Mixed, &kpis).unwrap_err().to_string();
        assert!(msg.contains("KPI f_x is -inf"), "{msg}");
    }
}
