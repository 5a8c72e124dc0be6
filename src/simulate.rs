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

use crate::mission::{Mission, WheelDemand};
use crate::numfmt::Approx;
use crate::vehicle::{Arch, VehicleParams};
use serde::Serialize;

/// A stage the vehicle cannot drive.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SimulateError {
    /// The engine torque needed exceeds full load.
    #[error("{mission}: at t = {time_s} s the base vehicle needs {required:.1} Nm engine torque at {speed:.1} rad/s (gear {gear}), but full load is {available:.1} Nm; the cycle is too demanding for this vehicle")]
    Torque {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Required engine torque, Nm.
        required: f64,
        /// Full-load torque, Nm.
        available: f64,
        /// Engine speed, rad/s.
        speed: f64,
        /// Gear (1-based).
        gear: usize,
    },
    /// The engine gives a rate that is not a finite amount ≥ 0.
    #[error(
        "{mission}: at t = {time_s} s the base engine at {speed:.1} rad/s and {torque:.1} Nm \
         gives H2 {} g/s and NOx {} g/s, not finite amounts >= 0; likely cause: an engine \
         parameter or measured map outside its physical range (`h2hev vehicle check` names it)",
        Approx(*.h2_gps),
        Approx(*.nox_gps)
    )]
    Unphysical {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Engine speed, rad/s.
        speed: f64,
        /// Engine torque, Nm.
        torque: f64,
        /// H2 rate, g/s.
        h2_gps: f64,
        /// NOx rate, g/s.
        nox_gps: f64,
    },
    /// The engine speed exceeds its maximum.
    #[error("{mission}: at t = {time_s} s the base vehicle needs {required:.1} rad/s engine speed in gear {gear}, above the maximum {available:.1} rad/s")]
    Speed {
        /// Mission name.
        mission: String,
        /// Stage start time, s.
        time_s: f64,
        /// Required engine speed, rad/s.
        required: f64,
        /// Maximum engine speed, rad/s.
        available: f64,
        /// Gear (1-based).
        gear: usize,
    },
}

impl SimulateError {
    /// The error for a stage whose H2 or NOx rate is not a finite amount ≥ 0.
    fn unphysical(mission: &str, time_s: f64, speed: f64, torque: f64, rates: (f64, f64)) -> Self {
        SimulateError::Unphysical {
            mission: mission.to_string(),
            time_s,
            speed,
            torque,
            h2_gps: rates.0,
            nox_gps: rates.1,
        }
    }
}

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
    if t_req <= 0.0 || s.speed_mps <= 0.0 {
        energy.brake_j += (-wheel_w).max(0.0) * dt;
        return Ok(row);
    }
    let d = &p.driveline;
    let e = &p.engine;
    let scheduled = d.gear(s.speed_mps);
    let mut gear = scheduled;
    let (w_in, w_e, t_in, t_e) = loop {
        let w_in = w_w * d.gearbox_total_ratio(gear);
        let w_e = w_in.max(e.spec().speed_min_radps);
        let t_in = t_req / (d.gearbox_total_ratio(gear) * d.gearbox_total_efficiency());
        let t_e = t_in + p_alt / w_e;
        let fits = e.max_torque(w_e).is_some_and(|t_max| t_e <= t_max);
        let lower_fits =
            gear > 0 && w_w * d.gearbox_total_ratio(gear - 1) <= e.spec().speed_max_radps;
        if fits || !lower_fits {
            break (w_in, w_e, t_in, t_e);
        }
        gear -= 1;
    };
    let err_speed = || SimulateError::Speed {
        mission: mission.name.clone(),
        time_s: row.time_s,
        required: w_e,
        available: e.spec().speed_max_radps,
        gear: gear + 1,
    };
    let t_max = e.max_torque(w_e).ok_or_else(err_speed)?;
    if t_e > t_max {
        return Err(SimulateError::Torque {
            mission: mission.name.clone(),
            time_s: row.time_s,
            required: t_e,
            available: e
                .max_torque(w_w * d.gearbox_total_ratio(scheduled))
                .unwrap_or(t_max),
            speed: w_e,
            gear: scheduled + 1,
        });
    }
    let (h2, nox) = e.operate(w_e, t_e).ok_or_else(err_speed)?;
    if !(physical(h2) && physical(nox)) {
        let name = &mission.name;
        return Err(SimulateError::unphysical(
            name,
            row.time_s,
            w_e,
            t_e,
            (h2, nox),
        ));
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

/// Writes the per-stage trace as CSV.
pub fn write_trace(trace: &[TraceRow], path: &std::path::Path) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for r in trace {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}
