//! Forward simulation of the base H2 vehicle (no control freedom).
//!
//! Per stage: T_req, ω_w from the mission; gear from the vehicle speed; the
//! engine runs at ω_e = max(γ_g·γ_fd·ω_w, ω_e,min) (the clutch slips at
//! launch) and delivers T_e = T_req/(γ_g·γ_fd·η_GB·η_fd) + P_alt/ω_e. With
//! T_req ≤ 0 the engine is off and the clutch open (no idling, no engine
//! braking); the friction brakes take the negative demand. When full load
//! in the scheduled gear is not enough, the next lower gear is tried
//! (kick-down) as long as the engine speed stays below ω_e,max.
//!
//! Auxiliaries: the alternator has to deliver the whole mission's auxiliary
//! energy P_aux,base·T while the engine runs, so its input power while firing
//! is P_alt = P_aux,base·(T/T_on)/η_alt (the 12 V buffer covers engine-off
//! time). P_aux,base is `driveline.base_aux_power_w` (0 under the paper's
//! convention, see [`crate::vehicle::Convention`]).

use crate::maps::Coverage;
use crate::mission::{Mission, WheelDemand};
use crate::vehicle::{Arch, VehicleParams};
use serde::Serialize;

mod error;

pub use error::SimulateError;

/// Whether a rate or an amount is finite and ≥ 0.
fn physical(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

/// One stage of the base vehicle.
#[derive(Clone, Debug, Serialize)]
pub struct TraceRow {
    /// Stage start time, s.
    pub time_s: f64,
    /// Mean speed, m/s.
    pub speed_mps: f64,
    /// Acceleration, m/s².
    pub accel_mps2: f64,
    /// Grade, %.
    pub grade_pct: f64,
    /// Wheel torque demand, Nm.
    pub wheel_torque_nm: f64,
    /// Gear (1-based; 0 = engine off).
    pub gear: usize,
    /// Engine speed, rad/s (0 when off).
    pub engine_speed_radps: f64,
    /// Engine torque, Nm.
    pub engine_torque_nm: f64,
    /// Air/fuel equivalence ratio λ (0 when off).
    pub lambda: f64,
    /// H2 rate, g/s.
    pub h2_gps: f64,
    /// NOx rate, mg/s.
    pub nox_mgps: f64,
}

/// Energy terms of a simulation, J (all ≥ 0).
#[derive(Clone, Debug, Default, Serialize)]
pub struct EnergyBalance {
    /// H2 chemical energy Σ ṁ_H2·H_l·Δt.
    pub fuel_j: f64,
    /// Engine brake work Σ ω_e·T_e·Δt (= fuel × efficiency).
    pub engine_j: f64,
    /// Positive wheel work Σ max(0, F·v̄)·Δt.
    pub wheel_positive_j: f64,
    /// Gearbox and final-drive losses.
    pub driveline_loss_j: f64,
    /// Clutch slip losses at launch.
    pub clutch_loss_j: f64,
    /// Alternator input (auxiliaries and alternator losses).
    pub aux_j: f64,
    /// Friction brake work Σ max(0, −F·v̄)·Δt.
    pub brake_j: f64,
}

/// Result of a base-vehicle simulation.
#[derive(Clone, Debug, Serialize)]
pub struct Simulation {
    /// Architecture (always base).
    pub arch: Arch,
    /// Mission name.
    pub mission: String,
    /// Total H2, g.
    pub h2_g: f64,
    /// Total engine-out NOx, g.
    pub nox_g: f64,
    /// H2 per distance, kg/100 km.
    pub h2_kg_per_100km: f64,
    /// NOx per distance, mg/km.
    pub nox_mg_per_km: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Energy terms.
    pub energy: EnergyBalance,
    /// Per-stage trace.
    #[serde(skip)]
    pub trace: Vec<TraceRow>,
}

/// Simulates the base vehicle on a mission.
pub fn simulate_base(
    params: &VehicleParams,
    mission: &Mission,
) -> Result<Simulation, SimulateError> {
    let demand = mission.wheel_demand(&params.road, params.masses.base_kg);
    let on = demand
        .torque_nm
        .iter()
        .zip(&mission.stages)
        .filter(|(t, s)| **t > 0.0 && s.speed_mps > 0.0)
        .count();
    let aux_scale = if on == 0 {
        0.0
    } else {
        mission.len() as f64 / on as f64
    };
    let p_alt =
        params.driveline.base_aux_power_w * aux_scale / params.driveline.alternator_efficiency;
    let mut energy = EnergyBalance::default();
    let mut trace = Vec::with_capacity(mission.len());
    for k in 0..mission.len() {
        trace.push(stage(params, mission, &demand, k, p_alt, &mut energy)?);
    }
    let (h2_g, nox_g) = trace.iter().fold((0.0, 0.0), |(h, n), r| {
        (
            h + r.h2_gps * mission.dt_s,
            n + r.nox_mgps * 1e-3 * mission.dt_s,
        )
    });
    let distance_m = mission.features.distance_m;
    Ok(Simulation {
        arch: Arch::Base,
        mission: mission.name.clone(),
        h2_g,
        nox_g,
        h2_kg_per_100km: h2_g * 1e-3 / (distance_m / 1e5).max(1e-12),
        nox_mg_per_km: nox_g * 1e3 / (distance_m / 1e3).max(1e-12),
        distance_m,
        duration_s: mission.features.duration_s,
        energy,
        trace,
    })
}

fn stage(
    p: &VehicleParams,
    mission: &Mission,
    demand: &WheelDemand,
    k: usize,
    p_alt: f64,
    energy: &mut EnergyBalance,
) -> Result<TraceRow, SimulateError> {
    let s = mission.stages[k];
    let dt = mission.dt_s;
    let (t_req, w_w) = (demand.torque_nm[k], demand.speed_radps[k]);
    let mut row = TraceRow {
        time_s: k as f64 * dt,
        speed_mps: s.speed_mps,
        accel_mps2: s.accel_mps2,
        grade_pct: s.grade * 100.0,
        wheel_torque_nm: t_req,
        gear: 0,
        engine_speed_radps: 0.0,
        engine_torque_nm: 0.0,
        lambda: 0.0,
        h2_gps: 0.0,
        nox_mgps: 0.0,
    };
    let wheel_w = t_req * w_w;
    let Some(op) = engine_point(p, mission, demand, k, p_alt)? else {
        energy.brake_j += (-wheel_w).max(0.0) * dt;
        return Ok(row);
    };
    let (gear, w_in, w_e, t_in, t_e) = (op.gear, op.w_in, op.w_e, op.t_in, op.t_e);
    let e = &p.engine;
    // Speed and full load are checked, so only a measured map can refuse the
    // point (named by `map_error`); were it otherwise, the check below
    // refuses the NaN.
    let (h2, nox) = match e.operate(w_e, t_e) {
        Some(rates) => rates,
        None => match e.maps_missing(w_e, t_e).into_iter().next() {
            Some(map) => return Err(map_error(p, mission, demand, k, p_alt, (w_e, t_e), map)),
            None => (f64::NAN, f64::NAN),
        },
    };
    if !(physical(h2) && physical(nox)) {
        return Err(SimulateError::Unphysical {
            mission: mission.name.clone(),
            time_s: row.time_s,
            speed: w_e,
            torque: t_e,
            h2_gps: h2,
            nox_gps: nox,
        });
    }
    energy.fuel_j += h2 * 1e-3 * e.spec().lower_heating_value_jpkg * dt;
    energy.engine_j += w_e * t_e * dt;
    energy.wheel_positive_j += wheel_w * dt;
    energy.driveline_loss_j += (w_in * t_in - wheel_w) * dt;
    energy.clutch_loss_j += (w_e - w_in) * t_in * dt;
    energy.aux_j += p_alt * dt;
    row.gear = gear + 1;
    row.engine_speed_radps = w_e;
    row.engine_torque_nm = t_e;
    row.lambda = e.lambda(w_e, t_e);
    row.h2_gps = h2;
    row.nox_mgps = nox * 1e3;
    Ok(row)
}

/// Where the engine runs at one firing stage.
struct EnginePoint {
    gear: usize,
    w_in: f64,
    w_e: f64,
    t_in: f64,
    t_e: f64,
}

/// The engine's operating point at stage `k` (None when it is off): the
/// scheduled gear, or a lower one while full load is not enough and the
/// engine stays below ω_e,max; an error when no gear gives the torque or
/// the speed is above ω_e,max.
fn engine_point(
    p: &VehicleParams,
    mission: &Mission,
    demand: &WheelDemand,
    k: usize,
    p_alt: f64,
) -> Result<Option<EnginePoint>, SimulateError> {
    let s = mission.stages[k];
    let (t_req, w_w) = (demand.torque_nm[k], demand.speed_radps[k]);
    if t_req <= 0.0 || s.speed_mps <= 0.0 {
        return Ok(None);
    }
    let d = &p.driveline;
    let e = &p.engine;
    let scheduled = d.gear(s.speed_mps);
    let mut gear = scheduled;
    let op = loop {
        let w_in = w_w * d.gearbox_total_ratio(gear);
        let w_e = w_in.max(e.spec().speed_min_radps);
        let t_in = t_req / (d.gearbox_total_ratio(gear) * d.gearbox_total_efficiency());
        let t_e = t_in + p_alt / w_e;
        let fits = e.max_torque(w_e).is_some_and(|t_max| t_e <= t_max);
        let lower_fits =
            gear > 0 && w_w * d.gearbox_total_ratio(gear - 1) <= e.spec().speed_max_radps;
        if fits || !lower_fits {
            break EnginePoint {
                gear,
                w_in,
                w_e,
                t_in,
                t_e,
            };
        }
        gear -= 1;
    };
    let time_s = k as f64 * mission.dt_s;
    let Some(t_max) = e.max_torque(op.w_e) else {
        return Err(SimulateError::Speed {
            mission: mission.name.clone(),
            time_s,
            speed_kmh: s.speed_mps * 3.6,
            required: op.w_e,
            available: e.spec().speed_max_radps,
            gear: op.gear + 1,
        });
    };
    if op.t_e > t_max {
        return Err(SimulateError::Torque {
            mission: mission.name.clone(),
            time_s,
            speed_kmh: s.speed_mps * 3.6,
            grade_pct: s.grade * 100.0,
            required: op.t_e,
            available: t_max,
            speed: op.w_e,
            gear: op.gear + 1,
            scheduled_gear: scheduled + 1,
        });
    }
    Ok(Some(op))
}

/// The error for stage `k`, whose point (ω_e, T_e) a measured map does not
/// cover: the map's grid and the range of points the whole mission needs.
fn map_error(
    p: &VehicleParams,
    mission: &Mission,
    demand: &WheelDemand,
    k: usize,
    p_alt: f64,
    (w_e, t_e): (f64, f64),
    coverage: Coverage,
) -> SimulateError {
    let points = (0..mission.len())
        .filter_map(|j| engine_point(p, mission, demand, j, p_alt).ok().flatten());
    let (lo, hi, t_hi) = points.fold((w_e, w_e, t_e), |(lo, hi, t), op| {
        (lo.min(op.w_e), hi.max(op.w_e), t.max(op.t_e))
    });
    SimulateError::Map {
        mission: mission.name.clone(),
        time_s: k as f64 * mission.dt_s,
        speed: w_e,
        torque: t_e,
        coverage: Box::new(coverage),
        needed_radps: (lo, hi),
        needed_max_nm: t_hi,
    }
}

/// Writes the per-stage trace as CSV.
pub fn write_trace(trace: &[TraceRow], path: &std::path::Path) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for r in trace {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{Cycle, GradeOptions};

    #[test]
    fn a_torque_error_reports_need_and_full_load_at_the_same_gear_and_speed() {
        let mut spec = crate::vehicle::VehicleSpec::default();
        spec.engine.rated_power_w = 20e3;
        let p = VehicleParams::new(
            spec,
            std::path::Path::new("."),
            std::path::Path::new("t.toml"),
        )
        .unwrap();
        let t: Vec<f64> = (0..=10).map(f64::from).collect();
        let v: Vec<f64> = t.iter().map(|s| s * 1.5).collect();
        let c = Cycle::new("m", t, v, None, None).unwrap();
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        let Err(SimulateError::Torque {
            required,
            available,
            speed,
            gear,
            scheduled_gear,
            ..
        }) = simulate_base(&p, &m)
        else {
            panic!("a 20 kW engine cannot accelerate the car at 1.5 m/s² to 54 km/h");
        };
        assert!(required > available, "{required} <= {available}");
        let t_max = p.engine.max_torque(speed).unwrap();
        assert!((available - t_max).abs() < 1e-9, "{available} vs {t_max}");
        assert!(gear <= scheduled_gear);
    }
}
