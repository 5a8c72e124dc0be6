//! One row per stage of a traced calibration, and its CSV format.

use super::{TraceInput, TrajectoryError};
use crate::ocp::OperatingPoint;
use crate::vehicle::architecture::Mode;
use serde::{Deserialize, Serialize};

/// One stage of a trajectory (the columns of a trajectory CSV, in this
/// order; the first columns are those of the base vehicle's trace,
/// [`crate::simulate::TraceRow`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryRow {
    /// Stage start time, s.
    pub time_s: f64,
    /// Mean speed, m/s.
    pub speed_mps: f64,
    /// Acceleration, m/s².
    pub accel_mps2: f64,
    /// Grade, %.
    pub grade_pct: f64,
    /// Wheel torque demand T_req, Nm.
    pub wheel_torque_nm: f64,
    /// Mode M as in the paper: 1 series, 2 parallel, 3 EV.
    pub mode: u8,
    /// Gear of the engine path (1-based; 0 = engine not coupled).
    pub gear: usize,
    /// Engine speed ω_e, rad/s (0 when off).
    pub engine_speed_radps: f64,
    /// Engine torque T_e, Nm (0 when off).
    pub engine_torque_nm: f64,
    /// Air/fuel equivalence ratio λ (0 when off).
    pub lambda: f64,
    /// The engine's share of the wheel torque in parallel mode, Nm.
    pub engine_wheel_torque_nm: f64,
    /// Motor speed, rad/s.
    pub motor_speed_radps: f64,
    /// Motor torque, Nm.
    pub motor_torque_nm: f64,
    /// Generator speed, rad/s.
    pub generator_speed_radps: f64,
    /// Generator torque, Nm.
    pub generator_torque_nm: f64,
    /// Friction brake torque at the wheel, Nm.
    pub brake_torque_nm: f64,
    /// Motor electric power, W.
    pub motor_power_w: f64,
    /// Generator electric power, W.
    pub generator_power_w: f64,
    /// Auxiliary power P_aux, W.
    pub aux_power_w: f64,
    /// Battery terminal power P_b, W (the DP's; positive discharging).
    pub battery_power_w: f64,
    /// Battery current I_b (eq. 19), A.
    pub battery_current_a: f64,
    /// SoC at the stage start.
    pub soc_start: f64,
    /// SoC at the stage end, SoC − I_b·Δt/Q_max (eq. 20).
    pub soc_end: f64,
    /// H2 rate, g/s.
    pub h2_gps: f64,
    /// NOx rate, mg/s.
    pub nox_mgps: f64,
}

/// Where the power of an engine-on stage goes (the classes of the paper's
/// highway figure, plus load-point shifting).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum EngineUse {
    /// Mode 1: the engine drives the generator.
    Series,
    /// Mode 2 with the engine's wheel torque within ±[`ALONE_SHARE`] of T_req.
    ParallelAlone,
    /// Mode 2 with the motor adding torque (engine below T_req).
    ParallelBoost,
    /// Mode 2 with the engine above T_req, charging (load-point shifting).
    ParallelCharging,
}

/// The engine drives "alone" in parallel mode when its wheel torque is within
/// this share of T_req (about half an engine-torque step of the default grid).
pub const ALONE_SHARE: f64 = 0.05;

impl TrajectoryRow {
    /// The mode of the row (`None` for a number that is no hybrid mode).
    pub fn hybrid_mode(&self) -> Option<Mode> {
        match self.mode {
            1 => Some(Mode::Series),
            2 => Some(Mode::Parallel),
            3 => Some(Mode::Electric),
            _ => None,
        }
    }

    /// How the engine is used; `None` when it is off.
    pub fn engine_use(&self) -> Option<EngineUse> {
        if self.engine_torque_nm <= 0.0 {
            return None;
        }
        match self.hybrid_mode()? {
            Mode::Series => Some(EngineUse::Series),
            Mode::Parallel => {
                let (t_e, t_req) = (self.engine_wheel_torque_nm, self.wheel_torque_nm);
                Some(if (t_e - t_req).abs() <= ALONE_SHARE * t_req.abs() {
                    EngineUse::ParallelAlone
                } else if t_e < t_req {
                    EngineUse::ParallelBoost
                } else {
                    EngineUse::ParallelCharging
                })
            }
            Mode::Electric | Mode::Conventional => None,
        }
    }
}

/// The rows of `point`'s chosen candidates: the controls of the candidate
/// set, the machines' speeds and powers of [`crate::vehicle::candidates::Control::drivetrain`],
/// the DP's battery power, and the SoC integrated from SoC_target with the
/// battery model (eqs. 19–20).
pub(super) fn build(
    input: &TraceInput,
    strategy: &str,
    point: &OperatingPoint,
) -> Result<Vec<TrajectoryRow>, TrajectoryError> {
    let (p, m, set) = (input.params, input.mission, input.set);
    let fail = |stage: usize, reason: String| TrajectoryError::Stage {
        mission: m.name.clone(),
        arch: input.arch,
        strategy: strategy.to_string(),
        stage,
        time_s: stage as f64 * m.dt_s,
        reason,
    };
    if point.choices.len() != m.len() || set.num_stages() != m.len() {
        return Err(fail(
            point.choices.len().min(set.num_stages()),
            format!(
                "{} chosen candidates and {} candidate stages for {} stages",
                point.choices.len(),
                set.num_stages(),
                m.len()
            ),
        ));
    }
    let demand = m.wheel_demand(&p.road, p.masses.of(input.arch));
    let b = &p.battery;
    let mut soc = b.soc_target;
    let mut rows = Vec::with_capacity(m.len());
    for (k, &i) in point.choices.iter().enumerate() {
        if !set.range(k).contains(&i) {
            return Err(fail(k, format!("candidate {i} is not one of this stage")));
        }
        let s = m.stages[k];
        let c = set.controls[i];
        let d = c
            .drivetrain(p, input.arch, s.speed_mps, demand.speed_radps[k])
            .ok_or_else(|| fail(k, "a machine's point is outside its loss map".into()))?;
        let p_b = set.p_batt_w[i];
        let current = b.current(p_b, soc).ok_or_else(|| {
            fail(
                k,
                format!("battery power {p_b:.1} W infeasible at SoC {soc:.6}"),
            )
        })?;
        let soc_end = soc - current * m.dt_s / b.capacity_c();
        let (w_e, t_e) = (
            f64::from(c.engine_speed_radps),
            f64::from(c.engine_torque_nm),
        );
        rows.push(TrajectoryRow {
            time_s: k as f64 * m.dt_s,
            speed_mps: s.speed_mps,
            accel_mps2: s.accel_mps2,
            grade_pct: s.grade * 100.0,
            wheel_torque_nm: demand.torque_nm[k],
            mode: c.mode.number(),
            gear: d.gear,
            engine_speed_radps: w_e,
            engine_torque_nm: t_e,
            lambda: if t_e > 0.0 {
                p.engine.lambda(w_e, t_e)
            } else {
                0.0
            },
            engine_wheel_torque_nm: d.engine_wheel_torque_nm,
            motor_speed_radps: d.motor_speed_radps,
            motor_torque_nm: f64::from(c.motor_torque_nm),
            generator_speed_radps: d.generator_speed_radps,
            generator_torque_nm: f64::from(c.generator_torque_nm),
            brake_torque_nm: f64::from(c.brake_torque_nm),
            motor_power_w: d.motor_power_w,
            generator_power_w: d.generator_power_w,
            aux_power_w: p.driveline.aux_power_w,
            battery_power_w: p_b,
            battery_current_a: current,
            soc_start: soc,
            soc_end,
            h2_gps: set.h2_gps[i],
            nox_mgps: set.nox_gps[i] * 1e3,
        });
        soc = soc_end;
    }
    Ok(rows)
}

/// Positive electric energy through the motor in EV mode, Σ max(0, P_mot)·Δt, J
/// (the paper's "positive electric energy throughput in EV mode").
pub fn ev_energy_j(rows: &[TrajectoryRow], dt_s: f64) -> f64 {
    rows.iter()
        .filter(|r| r.hybrid_mode() == Some(Mode::Electric))
        .map(|r| r.motor_power_w.max(0.0) * dt_s)
        .sum()
}

/// The rows as CSV with a header ([`TrajectoryRow`]'s fields; floats in
/// their shortest round-trip form).
pub fn to_csv(rows: &[TrajectoryRow]) -> String {
    crate::csv_text::to_csv(rows)
}

/// Reads the rows of a trajectory CSV; the error names the line, for the
/// caller to name the file.
pub fn parse_csv(text: &str) -> Result<Vec<TrajectoryRow>, String> {
    crate::csv_text::parse_rows(text)
}
