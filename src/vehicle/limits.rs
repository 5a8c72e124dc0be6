//! What a vehicle can give at one stage of a mission against what the stage
//! asks, for messages that say which component stops a mission: the wheel
//! demand T_req, ω_w (MODEL.md §2), the engine on the path the architecture
//! gives it (MODEL.md §3–4: gear, clutch or generator set) and the motor.

use super::{Arch, VehicleParams};
use crate::components::driveline::{input_torque, output_torque};
use crate::cycle::STANDSTILL_MPS;
use crate::maps::Coverage;
use crate::mission::Mission;
use crate::numfmt::{Approx, Num, Short};
use std::fmt;

/// Engine speeds scanned for the generator set's best operating speed.
const GENSET_SPEEDS: usize = 200;

/// One stage: what it asks at the wheels and what the engine and the motor
/// can give there.
#[derive(Clone, Debug, PartialEq)]
pub struct StageLimits {
    /// Stage start, s.
    pub time_s: f64,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Acceleration, m/s².
    pub accel_mps2: f64,
    /// Grade, %.
    pub grade_pct: f64,
    /// Wheel torque demand T_req, Nm.
    pub wheel_torque_nm: f64,
    /// Wheel speed ω_w, rad/s.
    pub wheel_speed_radps: f64,
    /// The engine on its path (None at standstill: the engine is off).
    pub engine: Option<EngineLimit>,
    /// The traction motor.
    pub motor: MotorLimit,
}

/// How the engine is coupled at a stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EnginePath {
    /// Through the gearbox in this gear (1-based).
    Gear(usize),
    /// Through the mixed vehicle's clutch path.
    Clutch,
    /// Driving the generator, at the speed of its choice.
    Genset,
}

/// The most the engine gives at a stage, or why it gives nothing.
#[derive(Clone, Debug, PartialEq)]
pub enum EngineBound {
    /// The path's engine speed is outside [ω_e,min, ω_e,max].
    Speed {
        /// Lowest firing speed, rad/s.
        min_radps: f64,
        /// Highest speed, rad/s.
        max_radps: f64,
    },
    /// A measured map does not cover the path's engine speed.
    Map(Coverage),
    /// Full load T_max(ω_e) (capped by a measured map's torque axis).
    FullLoad {
        /// Most torque at the engine shaft, Nm.
        torque_nm: f64,
        /// The power it gives at the wheels (gear or clutch path) or at the
        /// engine shaft (generator set), W.
        power_w: f64,
    },
}

/// The engine at one stage.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineLimit {
    /// Its coupling.
    pub path: EnginePath,
    /// Engine speed, rad/s (the best one for the generator set).
    pub speed_radps: f64,
    /// What it can give.
    pub bound: EngineBound,
}

/// The traction motor at one stage.
#[derive(Clone, Debug, PartialEq)]
pub struct MotorLimit {
    /// Motor speed, rad/s.
    pub speed_radps: f64,
    /// Motor torque that alone meets the wheel demand, Nm.
    pub needed_nm: f64,
    /// Torque limit at that speed, Nm (None above the maximum speed).
    pub max_nm: Option<f64>,
}

impl StageLimits {
    /// The limits of `arch` at stage `k` of `mission`.
    pub fn at(params: &VehicleParams, arch: Arch, mission: &Mission, k: usize) -> Self {
        let st = mission.stages[k];
        let road = &params.road;
        let t_req = road.traction_force(
            params.masses.of(arch),
            st.speed_mps,
            st.accel_mps2,
            st.grade,
        ) * road.wheel_radius_m;
        let w_w = st.speed_mps / road.wheel_radius_m;
        let d = &params.driveline;
        let w_m = w_w * d.motor_total_ratio();
        let standing = st.speed_mps < STANDSTILL_MPS * 0.5;
        StageLimits {
            time_s: k as f64 * mission.dt_s,
            speed_kmh: st.speed_mps * 3.6,
            accel_mps2: st.accel_mps2,
            grade_pct: st.grade * 100.0,
            wheel_torque_nm: t_req,
            wheel_speed_radps: w_w,
            engine: (!standing).then(|| engine_limit(params, arch, st.speed_mps, w_w)),
            motor: MotorLimit {
                speed_radps: w_m,
                needed_nm: input_torque(t_req, d.motor_total_ratio(), d.motor_total_efficiency()),
                max_nm: params.machine.max_torque(w_m),
            },
        }
    }

    /// Wheel power demand T_req·ω_w, W.
    pub fn wheel_power_w(&self) -> f64 {
        self.wheel_torque_nm * self.wheel_speed_radps
    }

    /// The most torque the motor gives at the wheels, Nm (0 above its
    /// maximum speed).
    pub fn motor_wheel_torque_nm(&self, params: &VehicleParams) -> f64 {
        let d = &params.driveline;
        self.motor.max_nm.map_or(0.0, |t| {
            output_torque(t, d.motor_total_ratio(), d.motor_total_efficiency())
        })
    }
}

/// The engine of `arch` at a stage of speed `v` and wheel speed `w_w`.
fn engine_limit(params: &VehicleParams, arch: Arch, v: f64, w_w: f64) -> EngineLimit {
    let d = &params.driveline;
    let (path, w_e, scale) = match arch {
        Arch::Base | Arch::Parallel => {
            let gear = d.gear(v);
            let ratio = d.gearbox_total_ratio(gear);
            let w_e = (w_w * ratio).max(params.engine.spec().speed_min_radps);
            let eff = d.gearbox_total_efficiency();
            (EnginePath::Gear(gear + 1), w_e, w_w * ratio * eff / w_e)
        }
        Arch::Mixed
            if params
                .engine
                .max_torque(w_w * d.mixed_total_ratio())
                .is_some() =>
        {
            (
                EnginePath::Clutch,
                w_w * d.mixed_total_ratio(),
                d.mixed_total_efficiency(),
            )
        }
        Arch::Mixed | Arch::Series => return genset_limit(params),
    };
    EngineLimit {
        path,
        speed_radps: w_e,
        bound: bound_at(params, w_e, scale),
    }
}

/// The engine at `w_e` rad/s; `scale` turns its shaft power into the power
/// it gives (at the wheels through the path's efficiency and slip).
fn bound_at(params: &VehicleParams, w_e: f64, scale: f64) -> EngineBound {
    let e = &params.engine;
    let Some(t_max) = e.max_torque(w_e) else {
        return EngineBound::Speed {
            min_radps: e.spec().speed_min_radps,
            max_radps: e.spec().speed_max_radps,
        };
    };
    let missing = e.maps_missing(w_e, t_max);
    let torque = match missing.first() {
        None => t_max,
        Some(c) if (c.speed_radps.0..=c.speed_radps.1).contains(&w_e) => c.torque_nm.1.min(t_max),
        Some(c) => return EngineBound::Map(c.clone()),
    };
    EngineBound::FullLoad {
        torque_nm: torque,
        power_w: torque * w_e * scale,
    }
}

/// The generator set at the engine speed of its highest full-load power.
fn genset_limit(params: &VehicleParams) -> EngineLimit {
    let e = &params.engine;
    let best = (0..GENSET_SPEEDS)
        .map(|i| {
            let f = i as f64 / (GENSET_SPEEDS - 1) as f64;
            e.spec().speed_min_radps + f * (e.spec().speed_max_radps - e.spec().speed_min_radps)
        })
        .map(|w| (w, bound_at(params, w, 1.0)))
        .max_by(|a, b| power(&a.1).total_cmp(&power(&b.1)));
    let (w, bound) = best.unwrap_or((
        e.spec().speed_min_radps,
        bound_at(params, e.spec().speed_min_radps, 1.0),
    ));
    EngineLimit {
        path: EnginePath::Genset,
        speed_radps: w,
        bound,
    }
}

fn power(b: &EngineBound) -> f64 {
    match b {
        EngineBound::FullLoad { power_w, .. } => *power_w,
        _ => f64::NEG_INFINITY,
    }
}

impl EngineLimit {
    /// The power the engine gives at this stage (0 when it cannot run), W.
    pub fn power_w(&self) -> f64 {
        power(&self.bound).max(0.0)
    }
}

impl fmt::Display for StageLimits {
    /// `t = 1530 s (90 km/h, grade 8 %, acceleration 0 m/s²): the wheels
    /// need 45.6 kW (523 Nm at 87.2 rad/s)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "t = {} s ({} km/h, grade {} %, acceleration {} m/s²): ",
            Approx(self.time_s),
            Short(self.speed_kmh),
            Short(self.grade_pct),
            Short(self.accel_mps2),
        )?;
        let (p, t, w) = (
            self.wheel_power_w() / 1e3,
            self.wheel_torque_nm,
            Short(self.wheel_speed_radps),
        );
        if p < 0.0 {
            write!(
                f,
                "the wheels give back {} kW (braking, {} Nm at {w} rad/s)",
                Short(-p),
                Short(-t)
            )
        } else {
            write!(
                f,
                "the wheels need {} kW ({} Nm at {w} rad/s)",
                Short(p),
                Short(t)
            )
        }
    }
}

impl fmt::Display for EngineLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = Short(self.speed_radps);
        match self.path {
            EnginePath::Gear(g) => write!(f, "the engine, in gear {g} at {w} rad/s, ")?,
            EnginePath::Clutch => write!(f, "the engine, on the clutch path at {w} rad/s, ")?,
            EnginePath::Genset => write!(f, "the engine driving the generator ")?,
        }
        match &self.bound {
            EngineBound::Speed {
                min_radps,
                max_radps,
            } => write!(
                f,
                "would run outside its speed range {}–{} rad/s (engine.speed_min_radps, \
                 engine.speed_max_radps)",
                Num(*min_radps),
                Num(*max_radps)
            ),
            EngineBound::Map(c) => write!(
                f,
                "is outside its measured map: {c} (engine.fuel_map_csv, engine.nox_map_csv)"
            ),
            EngineBound::FullLoad { torque_nm, power_w } => {
                let full_load = "its full-load torque there: engine.full_load_torque_nm, \
                                 engine.rated_power_w";
                let (t, p) = (Short(*torque_nm), Short(power_w / 1e3));
                match self.path {
                    EnginePath::Genset => write!(
                        f,
                        "gives at most {p} kW at its shaft ({t} Nm at {w} rad/s, {full_load})"
                    ),
                    _ => write!(
                        f,
                        "gives at most {t} Nm ({full_load}), {p} kW at the wheels"
                    ),
                }
            }
        }
    }
}

impl fmt::Display for MotorLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = Short(self.speed_radps);
        match self.max_nm {
            Some(max) => write!(
                f,
                "the motor at {w} rad/s would need {} Nm alone and gives at most {} Nm \
                 (machine.peak_torque_nm, machine.rated_power_w)",
                Short(self.needed_nm),
                Short(max)
            ),
            None => write!(
                f,
                "the motor would turn at {w} rad/s, above machine.speed_max_radps"
            ),
        }
    }
}
