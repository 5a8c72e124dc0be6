//! Why a hybrid cannot drive a mission, from the vehicle's point of view:
//! the DP's [`Infeasibility`] (where the SoC trajectory fails) and the
//! candidates' limits translated into the stage (time, speed, grade), the
//! power the wheels need there, the component limit that stops it and the
//! parameter to change.
//!
//! The battery's usable energy between two SoCs is
//! E = Q_max·∫ V_oc(s) ds = Q_max·[α·(s₁² − s₀²)/2 + β·(s₁ − s₀)]
//! (V_oc = α·SoC + β, eq. 18).

use crate::components::Battery;
use crate::dp::{Infeasibility, InfeasibleCause};
use crate::mission::Mission;
use crate::numfmt::{Approx, Short};
use crate::vehicle::candidates::{unlimited_powers, CandidateGrid, CandidateSet};
use crate::vehicle::limits::{EngineBound, EnginePath, StageLimits};
use crate::vehicle::{Arch, VehicleParams};
use std::fmt;

/// Why a hybrid cannot drive a mission.
#[derive(Clone, Debug, PartialEq)]
pub enum Explanation {
    /// A stage has no admissible control.
    Stage {
        /// The stage.
        limits: StageLimits,
        /// What stops every control there.
        blocker: Blocker,
    },
    /// The battery runs empty: on `stages` stages up to `until_s` even the
    /// most charging control draws from it; `worst` draws the most.
    Drained {
        /// Stages that draw from the battery whatever the control.
        stages: usize,
        /// Where the SoC trajectory fails, s.
        until_s: f64,
        /// The stage that draws the most.
        worst: StageLimits,
        /// What the most charging control of `worst` draws, W.
        draw_w: f64,
        /// The battery's energy between SoC_min and the start, J.
        usable_j: f64,
    },
    /// The battery overfills: on `stages` stages even the least charging
    /// control charges it; `worst` charges the most.
    Overfilled {
        /// Stages that charge the battery whatever the control.
        stages: usize,
        /// Where the SoC trajectory fails, s.
        until_s: f64,
        /// The stage that charges the most.
        worst: StageLimits,
        /// What the least charging control of `worst` charges, W (> 0).
        charge_w: f64,
        /// The battery's room between the start and SoC_max, J.
        room_j: f64,
    },
    /// The current limits refuse every control of a stage.
    Current {
        /// The stage.
        limits: StageLimits,
        /// Least and most battery power of its controls, W.
        powers_w: (f64, f64),
        /// The reachable SoCs there.
        soc: (f64, f64),
        /// battery.current_min_a, battery.current_max_a.
        current_a: (f64, f64),
    },
}

/// What stops every control of a stage.
#[derive(Clone, Debug, PartialEq)]
pub enum Blocker {
    /// Only the motor could drive the wheels, and it cannot.
    Motor,
    /// Engine and motor together give less wheel torque than needed.
    EngineAndMotor {
        /// Most wheel torque of the motor, Nm.
        motor_nm: f64,
        /// Most wheel torque of the engine, Nm.
        engine_nm: f64,
    },
    /// Every control needs a battery power outside [P_min, P_max].
    BatteryPower {
        /// Least and most battery power of the controls, W.
        needed_w: (f64, f64),
        /// The battery power of the control closest to the limits, W.
        closest_w: f64,
        /// battery.power_min_w, battery.power_max_w.
        limits_w: (f64, f64),
    },
}

/// The battery's energy between SoC `a` and `b`, J.
fn energy_j(b: &Battery, a: f64, c: f64) -> f64 {
    b.capacity_c() * (b.voc_slope_v * (c * c - a * a) / 2.0 + b.voc_offset_v * (c - a))
}

/// What stops stage `k`, which has no candidate.
pub(super) fn stage(
    params: &VehicleParams,
    arch: Arch,
    mission: &Mission,
    grid: &CandidateGrid,
    k: usize,
) -> Explanation {
    let limits = StageLimits::at(params, arch, mission, k);
    let powers = unlimited_powers(params, arch, mission, grid, k);
    let b = &params.battery;
    let blocker = match (powers.first(), powers.last()) {
        (Some(&lo), Some(&hi)) => Blocker::BatteryPower {
            needed_w: (lo, hi),
            closest_w: closest(&powers, b.power_min_w, b.power_max_w),
            limits_w: (b.power_min_w, b.power_max_w),
        },
        _ => match (&limits.engine, arch) {
            (Some(e), Arch::Parallel | Arch::Mixed)
                if e.path != EnginePath::Genset && e.power_w() > 0.0 =>
            {
                Blocker::EngineAndMotor {
                    motor_nm: limits.motor_wheel_torque_nm(params),
                    engine_nm: e.power_w() / limits.wheel_speed_radps,
                }
            }
            _ => Blocker::Motor,
        },
    };
    Explanation::Stage { limits, blocker }
}

/// The power of `powers` closest to [lo, hi] (the first of equals).
fn closest(powers: &[f64], lo: f64, hi: f64) -> f64 {
    let miss = |p: f64| (lo - p).max(p - hi);
    powers
        .iter()
        .copied()
        .rev()
        .min_by(|a, b| miss(*a).total_cmp(&miss(*b)))
        .unwrap_or(f64::NAN)
}

/// The vehicle's side of an infeasible SoC trajectory (None when the DP
/// blames its grid, which the DP's message already says).
pub(super) fn trajectory(
    params: &VehicleParams,
    arch: Arch,
    mission: &Mission,
    grid: &CandidateGrid,
    set: &CandidateSet,
    located: &Infeasibility,
) -> Option<Explanation> {
    let b = &params.battery;
    let until = located.stage.min(set.num_stages().saturating_sub(1));
    let until_s = located.stage as f64 * mission.dt_s;
    // Per stage: the most charging (first) and least charging (last) P_b.
    let ends = (0..=until).filter_map(|k| {
        let r = set.range(k);
        (!r.is_empty()).then(|| (k, set.p_batt_w[r.start], set.p_batt_w[r.end - 1]))
    });
    match &located.cause {
        InfeasibleCause::NoCandidate => Some(stage(params, arch, mission, grid, located.stage)),
        InfeasibleCause::NoTransition => {
            let r = set.range(located.stage);
            Some(Explanation::Current {
                limits: StageLimits::at(params, arch, mission, located.stage),
                powers_w: (set.p_batt_w[r.start], set.p_batt_w[r.end - 1]),
                soc: located.reachable,
                current_a: (b.current_min_a, b.current_max_a),
            })
        }
        InfeasibleCause::BelowGrid { .. } => Some(drained(params, arch, mission, ends, until_s)),
        InfeasibleCause::MissesFinalSet { lo, .. } if located.reachable.1 < *lo => {
            Some(drained(params, arch, mission, ends, until_s))
        }
        InfeasibleCause::AboveGrid { .. } | InfeasibleCause::MissesFinalSet { .. } => {
            let charging: Vec<(usize, f64)> = ends.map(|(k, _, least)| (k, -least)).collect();
            let (k, charge_w) = worst(&charging)?;
            Some(Explanation::Overfilled {
                stages: charging.iter().filter(|e| e.1 > 0.0).count(),
                until_s,
                worst: StageLimits::at(params, arch, mission, k),
                charge_w,
                room_j: energy_j(b, b.soc_target, b.soc_max),
            })
        }
        InfeasibleCause::EmptyFinalSet | InfeasibleCause::Grid => None,
    }
}

/// The stage with the largest value (the first of equals).
fn worst(v: &[(usize, f64)]) -> Option<(usize, f64)> {
    v.iter().copied().rev().max_by(|a, b| a.1.total_cmp(&b.1))
}

fn drained(
    params: &VehicleParams,
    arch: Arch,
    mission: &Mission,
    ends: impl Iterator<Item = (usize, f64, f64)>,
    until_s: f64,
) -> Explanation {
    let most: Vec<(usize, f64)> = ends.map(|e| (e.0, e.1)).collect();
    let (k, draw_w) = worst(&most).unwrap_or((0, 0.0));
    let b = &params.battery;
    Explanation::Drained {
        stages: most.iter().filter(|e| e.1 > 0.0).count(),
        until_s,
        worst: StageLimits::at(params, arch, mission, k),
        draw_w,
        usable_j: energy_j(b, b.soc_min, b.soc_target),
    }
}

fn kw(w: f64) -> Short {
    Short(w / 1e3)
}

fn kwh(j: f64) -> Short {
    Short(j / 3.6e6)
}

impl fmt::Display for Explanation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Explanation::Stage { limits, blocker } => {
                write!(f, "at {limits} and no control gives it: ")?;
                blocker.describe(f, limits)
            }
            Explanation::Drained {
                stages,
                until_s,
                worst,
                draw_w,
                usable_j,
            } => {
                write!(
                    f,
                    "on {stages} of the stages up to t = {} s even the most charging control \
                     draws from the battery; most at {worst}, where ",
                    Approx(*until_s)
                )?;
                match &worst.engine {
                    Some(e) => write!(f, "{e}")?,
                    None => write!(f, "the engine is off at standstill")?,
                }
                write!(
                    f,
                    ", so the battery must give at least {} kW; it holds {} kWh between \
                     battery.soc_min and the start. Change: ",
                    kw(*draw_w),
                    kwh(*usable_j)
                )?;
                match worst.engine.as_ref().map(|e| &e.bound) {
                    Some(EngineBound::Speed { .. }) => write!(
                        f,
                        "the engine's speed range or the gear ratios (driveline.gear_ratios)"
                    )?,
                    Some(EngineBound::Map(_)) => {
                        write!(f, "a measured map that covers the engine's operating range")?
                    }
                    _ => write!(
                        f,
                        "a stronger engine (engine.full_load_torque_nm, engine.rated_power_w)"
                    )?,
                }
                write!(
                    f,
                    ", a larger battery (battery.capacity_ah, battery.soc_min), or a less \
                     demanding cycle"
                )
            }
            Explanation::Overfilled {
                stages,
                until_s,
                worst,
                charge_w,
                room_j,
            } => write!(
                f,
                "on {stages} of the stages up to t = {} s every control the vehicle keeps \
                 charges the battery (braking or descending); most at {worst}, where at \
                 least {} kW go into the battery; it holds {} kWh between the start and \
                 battery.soc_max. Change: a larger battery (battery.capacity_ah, \
                 battery.soc_max)",
                Approx(*until_s),
                kw(*charge_w),
                kwh(*room_j)
            ),
            Explanation::Current {
                limits,
                powers_w,
                soc,
                current_a,
            } => write!(
                f,
                "at {limits} every control needs {} to {} kW from the battery, and at SoC \
                 {} to {} that takes a current outside battery.current_min_a = {} A to \
                 battery.current_max_a = {} A. Change: those limits, or a less demanding cycle",
                kw(powers_w.0),
                kw(powers_w.1),
                Approx(soc.0),
                Approx(soc.1),
                Approx(current_a.0),
                Approx(current_a.1)
            ),
        }
    }
}

impl Blocker {
    fn describe(&self, f: &mut fmt::Formatter<'_>, limits: &StageLimits) -> fmt::Result {
        let nm = Short;
        match self {
            Blocker::Motor => {
                match &limits.engine {
                    Some(e) if e.path == EnginePath::Genset => {
                        write!(f, "only the motor drives the wheels in series mode")?
                    }
                    Some(e) => write!(f, "{e}, so only the motor can drive the wheels")?,
                    None => write!(f, "only the motor drives the wheels at standstill")?,
                }
                write!(
                    f,
                    ", and {}. Change: a stronger machine, or a less demanding cycle",
                    limits.motor
                )
            }
            Blocker::EngineAndMotor {
                motor_nm,
                engine_nm,
            } => {
                write!(f, "{}, {} Nm at the wheels; ", limits.motor, nm(*motor_nm))?;
                if let Some(e) = &limits.engine {
                    write!(f, "{e}, {} Nm at the wheels; ", nm(*engine_nm))?;
                }
                write!(
                    f,
                    "{} Nm together. Change: a stronger engine or machine, or a less \
                     demanding cycle",
                    nm(motor_nm + engine_nm)
                )
            }
            Blocker::BatteryPower {
                needed_w,
                closest_w,
                limits_w,
            } => write!(
                f,
                "no control keeps the battery power within battery.power_min_w = {} kW to \
                 battery.power_max_w = {} kW (the controls need {} to {} kW, the closest {} \
                 kW). Change: those limits",
                kw(limits_w.0),
                kw(limits_w.1),
                kw(needed_w.0),
                kw(needed_w.1),
                kw(*closest_w)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{evaluate_arch, EvalError, Settings};
    use super::*;
    use crate::cycle::{Cycle, GradeOptions};
    use crate::simulate::simulate_base;
    use crate::vehicle::limits::EngineBound;
    use std::path::Path;

    /// 1 Hz speeds (km/h), on the grade `grade` from second `from` on.
    fn mission(kmh: &[f64], grade: f64, from: usize) -> Mission {
        let t: Vec<f64> = (0..kmh.len()).map(|i| i as f64).collect();
        let v: Vec<f64> = kmh.iter().map(|v| v / 3.6).collect();
        let mut z = vec![100.0];
        for (i, w) in v.windows(2).enumerate() {
            let g = if i >= from { grade } else { 0.0 };
            z.push(z[z.len() - 1] + 0.5 * (w[0] + w[1]) * g);
        }
        let c = Cycle::new("m", t, v, Some(z), None).unwrap();
        Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
    }

    fn failure(p: &VehicleParams, m: &Mission, arch: Arch) -> EvalError {
        let base = simulate_base(p, m).unwrap();
        match evaluate_arch(p, m, &base, arch, &Settings::standard()) {
            Err(e) => e,
            Ok(_) => panic!("the {arch} vehicle must fail"),
        }
    }

    /// 0 to 60 km/h in 12 s, then 20 s at 60 km/h.
    fn launch() -> Mission {
        let mut v: Vec<f64> = (0..=12).map(|i| 5.0 * i as f64).collect();
        v.extend([60.0; 20]);
        mission(&v, 0.0, 0)
    }

    #[test]
    fn a_weak_motor_blocks_the_series_launch() {
        let mut spec = crate::vehicle::VehicleSpec::default();
        spec.machine.peak_torque_nm = 30.0;
        let p = VehicleParams::new(spec, Path::new("."), Path::new("t.toml")).unwrap();
        let EvalError::NotDrivable { why, .. } = failure(&p, &launch(), Arch::Series) else {
            panic!("expected a stage without a control");
        };
        let Explanation::Stage { limits, blocker } = *why else {
            panic!("expected a stage explanation, got {why:?}");
        };
        assert_eq!(blocker, Blocker::Motor);
        assert_eq!(limits.motor.max_nm, Some(30.0));
        assert!(limits.motor.needed_nm > 30.0, "{limits:?}");
        assert!(limits.wheel_power_w() > 0.0);
    }

    #[test]
    fn battery_power_limits_block_every_control_and_are_named() {
        let mut p = VehicleParams::default();
        (p.battery.power_min_w, p.battery.power_max_w) = (-100.0, 100.0);
        let EvalError::NotDrivable { why, .. } = failure(&p, &launch(), Arch::Parallel) else {
            panic!("expected a stage without a control");
        };
        let Explanation::Stage { blocker, .. } = *why else {
            panic!("expected a stage explanation, got {why:?}");
        };
        let Blocker::BatteryPower {
            needed_w,
            closest_w,
            limits_w,
        } = blocker
        else {
            panic!("expected the battery power, got {blocker:?}");
        };
        assert_eq!(limits_w, (-100.0, 100.0));
        assert!(needed_w.0 <= closest_w && closest_w <= needed_w.1);
        assert!(!(-100.0..=100.0).contains(&closest_w), "{closest_w}");
    }

    #[test]
    fn a_climb_beyond_the_engine_drains_the_battery_at_the_named_stage() {
        let mut spec = crate::vehicle::VehicleSpec::default();
        spec.engine.rated_power_w = 46e3;
        spec.battery.capacity_ah = 2.0;
        let p = VehicleParams::new(spec, Path::new("."), Path::new("t.toml")).unwrap();
        let mut v: Vec<f64> = (0..=120).map(|i| 0.75 * i as f64).collect();
        v.extend([90.0; 400]);
        let m = mission(&v, 0.08, 130);
        let EvalError::Infeasible { cause, why, .. } = failure(&p, &m, Arch::Series) else {
            panic!("expected no charge-sustaining control");
        };
        assert!(
            matches!(cause.located.cause, InfeasibleCause::BelowGrid { .. }),
            "{cause:?}"
        );
        let Some(Explanation::Drained { worst, draw_w, .. }) = why.map(|w| *w) else {
            panic!("expected a drained battery");
        };
        assert!(worst.time_s <= cause.time_s());
        assert!((worst.speed_kmh - 90.0).abs() < 1.0 && (worst.grade_pct - 8.0).abs() < 0.5);
        let engine = worst.engine.expect("the engine runs at 90 km/h");
        let EngineBound::FullLoad { power_w, .. } = engine.bound else {
            panic!("expected the engine's full load, got {engine:?}");
        };
        assert!((power_w - 46e3).abs() < 1.0, "{power_w}");
        assert!(draw_w > 1e3, "{draw_w}");
    }
}
