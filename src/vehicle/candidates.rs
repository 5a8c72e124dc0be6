//! Control candidates per architecture and stage (MODEL.md §1, paper Table 3).
//!
//! Everything here is independent of the SoC and of the NOx weight λ_N, so
//! it is computed once per mission and architecture. Each candidate is one
//! admissible control of one stage, reduced to what the DP needs: the
//! battery terminal power P_b = P_mot + P_gen + P_aux and the H2 and NOx
//! rates, plus the control itself for traces and plots.
//!
//! Discretisation (see [`CandidateGrid`]):
//! - parallel, mode 2: engine torque T_e = T_max(ω_e)·j/n_T, j = 1..n_T, at
//!   the gear's engine speed; the motor supplies the rest (q = 1 − T_e,w/T_req);
//! - series, mode 1: the engine–generator unit on an n_ω × n_T grid of
//!   ω_e ∈ [ω_e,min, ω_e,max], T_e ∈ (0, T_max(ω_e)];
//! - mixed: series mode 1, and mode 2 with T_e as for parallel at the clutch
//!   path's engine speed; the electric torque is split between motor and
//!   generator over n_s fractions and the split with the least electric power
//!   is kept (loss-optimal split);
//! - mode 3 (all hybrids): engine off; braking recovers through the motor
//!   with the regeneration fractions in [`CandidateGrid::regen_fractions`]
//!   (the rest goes to the friction brakes).
//!
//! Candidates that another candidate of the same stage dominates in all three
//! of (P_b, ṁ_H2, ṁ_NOx) are dropped (they can never be optimal for any
//! λ_N ≥ 0 while the cost-to-go does not rise with SoC); `prune: false` keeps them.

use super::architecture::{Arch, Mode};
use super::params::VehicleParams;
use crate::components::driveline::{input_torque, output_torque};
use crate::cycle::STANDSTILL_MPS;
use crate::mission::{Mission, WheelDemand};
use prune::pareto_3d;
use serde::{Deserialize, Serialize};

mod drivetrain;
mod prune;

pub use drivetrain::Drivetrain;

/// Resolution of the control discretisation.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CandidateGrid {
    /// Engine torque levels n_T per engine speed.
    pub engine_torque_steps: usize,
    /// Engine speed levels n_ω of the series generator set.
    pub engine_speed_steps: usize,
    /// Split fractions n_s of the mixed vehicle's electric torque in mode 2.
    pub split_steps: usize,
    /// Regeneration fractions offered in braking stages (mode 3).
    pub regen_fractions: Vec<f64>,
    /// Drop candidates dominated in (P_b, H2, NOx).
    pub prune: bool,
}

impl Default for CandidateGrid {
    fn default() -> Self {
        Self {
            engine_torque_steps: 40,
            engine_speed_steps: 22,
            split_steps: 11,
            regen_fractions: vec![1.0, 0.5, 0.0],
            prune: true,
        }
    }
}

impl CandidateGrid {
    /// The grid with every resolution doubled (for convergence checks).
    pub fn refined(&self) -> Self {
        Self {
            engine_torque_steps: self.engine_torque_steps * 2,
            engine_speed_steps: self.engine_speed_steps * 2 - 1,
            split_steps: self.split_steps * 2 - 1,
            regen_fractions: self.regen_fractions.clone(),
            prune: self.prune,
        }
    }
}

/// The control of one candidate (for traces and plots).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Control {
    /// Operating mode.
    pub mode: Mode,
    /// Engine speed ω_e, rad/s (0 when off).
    pub engine_speed_radps: f32,
    /// Engine torque T_e, Nm (0 when off).
    pub engine_torque_nm: f32,
    /// Motor torque at its shaft, Nm.
    pub motor_torque_nm: f32,
    /// Generator torque at its shaft, Nm.
    pub generator_torque_nm: f32,
    /// Friction brake torque at the wheel, Nm (≥ 0).
    pub brake_torque_nm: f32,
}

/// All candidates of a mission for one architecture, stored flat by stage,
/// each stage sorted by P_b ascending (most charging first).
#[derive(Clone, Debug, Default)]
pub struct CandidateSet {
    offsets: Vec<usize>,
    /// Battery terminal power P_b, W.
    pub p_batt_w: Vec<f64>,
    /// H2 rate, g/s.
    pub h2_gps: Vec<f64>,
    /// NOx rate, g/s.
    pub nox_gps: Vec<f64>,
    /// The controls.
    pub controls: Vec<Control>,
}

/// One candidate before it is stored.
#[derive(Clone, Copy, Debug)]
struct Cand {
    p: f64,
    h2: f64,
    nox: f64,
    ctl: Control,
}

impl CandidateSet {
    /// Number of stages.
    pub fn num_stages(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Index range of stage `k` in the flat arrays.
    pub fn range(&self, k: usize) -> std::ops::Range<usize> {
        self.offsets[k]..self.offsets[k + 1]
    }

    /// Total number of candidates.
    pub fn len(&self) -> usize {
        self.p_batt_w.len()
    }

    /// Whether no candidate exists.
    pub fn is_empty(&self) -> bool {
        self.p_batt_w.is_empty()
    }

    /// First stage without any candidate (the mission is not drivable there).
    pub fn first_empty_stage(&self) -> Option<usize> {
        (0..self.num_stages()).find(|&k| self.range(k).is_empty())
    }

    fn push_stage(&mut self, mut cands: Vec<Cand>, prune: bool) {
        if prune {
            cands = pareto_3d(cands);
        } else {
            cands.sort_by(|a, b| a.p.total_cmp(&b.p));
        }
        for c in cands {
            self.p_batt_w.push(c.p);
            self.h2_gps.push(c.h2);
            self.nox_gps.push(c.nox);
            self.controls.push(c.ctl);
        }
        self.offsets.push(self.p_batt_w.len());
    }

    /// Builds the candidates of `arch` on `mission` (not for the base vehicle,
    /// which has no control).
    pub fn build(
        params: &VehicleParams,
        arch: Arch,
        mission: &Mission,
        grid: &CandidateGrid,
    ) -> Self {
        let demand = mission.wheel_demand(&params.road, params.masses.of(arch));
        let genset = Genset::table(params, grid);
        let mut set = CandidateSet {
            offsets: vec![0],
            ..Default::default()
        };
        let b = Builder { p: params, grid };
        for k in 0..mission.len() {
            let mut cands = b.stage(arch, &StageDemand::of(mission, &demand, k), &genset);
            cands.retain(|c| params.battery.power_ok(c.p));
            set.push_stage(cands, grid.prune);
        }
        set
    }
}

/// The battery terminal powers P_b of every control of stage `k` before
/// the battery's power limits [P_min, P_max] apply (for messages on a
/// stage without a candidate), sorted.
pub fn unlimited_powers(
    params: &VehicleParams,
    arch: Arch,
    mission: &Mission,
    grid: &CandidateGrid,
    k: usize,
) -> Vec<f64> {
    let demand = mission.wheel_demand(&params.road, params.masses.of(arch));
    let b = Builder { p: params, grid };
    let cands = b.stage(
        arch,
        &StageDemand::of(mission, &demand, k),
        &Genset::table(params, grid),
    );
    let mut powers: Vec<f64> = cands.iter().map(|c| c.p).collect();
    powers.sort_by(f64::total_cmp);
    powers
}

/// Wheel demand of one stage.
struct StageDemand {
    speed_mps: f64,
    t_req: f64,
    w_wheel: f64,
}

impl StageDemand {
    fn of(mission: &Mission, demand: &WheelDemand, k: usize) -> Self {
        StageDemand {
            speed_mps: mission.stages[k].speed_mps,
            t_req: demand.torque_nm[k],
            w_wheel: demand.speed_radps[k],
        }
    }

    fn standing(&self) -> bool {
        self.speed_mps < STANDSTILL_MPS * 0.5
    }
}

/// One operating point of the engine–generator unit.
#[derive(Clone, Copy, Debug)]
struct GensetPoint {
    p_gen: f64,
    h2: f64,
    nox: f64,
    w_e: f64,
    t_e: f64,
    t_gen: f64,
}

struct Genset;

impl Genset {
    /// The n_ω × n_T grid of feasible genset points: ω_gen = γ_gen·ω_e,
    /// T_gen = −T_e·η_gen/γ_gen, P_gen = T_gen·ω_gen + P_l(T_gen, ω_gen).
    fn table(p: &VehicleParams, grid: &CandidateGrid) -> Vec<GensetPoint> {
        let e = &p.engine;
        let d = &p.driveline;
        let nw = grid.engine_speed_steps.max(2);
        let mut out = Vec::new();
        for i in 0..nw {
            let w_e = e.spec().speed_min_radps
                + (e.spec().speed_max_radps - e.spec().speed_min_radps) * i as f64
                    / (nw - 1) as f64;
            let Some(t_max) = e.max_torque(w_e) else {
                continue;
            };
            for j in 1..=grid.engine_torque_steps {
                let t_e = t_max * j as f64 / grid.engine_torque_steps as f64;
                let t_gen = -t_e * d.generator_gear_efficiency / d.generator_ratio;
                let w_gen = w_e * d.generator_ratio;
                let (Some((h2, nox)), Some(p_gen)) =
                    (e.operate(w_e, t_e), p.machine.electric_power(w_gen, t_gen))
                else {
                    continue;
                };
                out.push(GensetPoint {
                    p_gen,
                    h2,
                    nox,
                    w_e,
                    t_e,
                    t_gen,
                });
            }
        }
        out
    }
}

struct Builder<'a> {
    p: &'a VehicleParams,
    grid: &'a CandidateGrid,
}

impl Builder<'_> {
    /// Every control of one stage whose rates and power are finite.
    fn stage(&self, arch: Arch, s: &StageDemand, genset: &[GensetPoint]) -> Vec<Cand> {
        let mut cands = self.electric(s);
        match arch {
            Arch::Base => {}
            Arch::Parallel => cands.extend(self.parallel_gearbox(s)),
            Arch::Series => cands.extend(self.series(s, genset)),
            Arch::Mixed => {
                cands.extend(self.series(s, genset));
                cands.extend(self.mixed_parallel(s));
            }
        }
        cands.retain(|c| c.p.is_finite() && c.h2.is_finite() && c.nox.is_finite());
        cands
    }

    fn aux(&self) -> f64 {
        self.p.driveline.aux_power_w
    }

    fn motor_speed(&self, s: &StageDemand) -> f64 {
        s.w_wheel * self.p.driveline.motor_total_ratio()
    }

    /// Motor torque and electric power for a wheel torque `t_w` through the motor path.
    fn motor(&self, t_w: f64, w_m: f64) -> Option<(f64, f64)> {
        let d = &self.p.driveline;
        let t_m = input_torque(t_w, d.motor_total_ratio(), d.motor_total_efficiency());
        self.p.machine.electric_power(w_m, t_m).map(|pw| (t_m, pw))
    }

    /// Mode 3: engine off. Traction from the motor alone; braking recovers
    /// the fraction r of the demand the motor can take (the rest is friction).
    fn electric(&self, s: &StageDemand) -> Vec<Cand> {
        let off = |t_m: f64, p_m: f64, brake: f64| Cand {
            p: p_m + self.aux(),
            h2: 0.0,
            nox: 0.0,
            ctl: Control {
                mode: Mode::Electric,
                engine_speed_radps: 0.0,
                engine_torque_nm: 0.0,
                motor_torque_nm: t_m as f32,
                generator_torque_nm: 0.0,
                brake_torque_nm: brake as f32,
            },
        };
        if s.standing() {
            return vec![off(0.0, 0.0, s.t_req.max(0.0))];
        }
        let w_m = self.motor_speed(s);
        if s.t_req > 0.0 {
            return self
                .motor(s.t_req, w_m)
                .map(|(t, pw)| off(t, pw, 0.0))
                .into_iter()
                .collect();
        }
        let Some(limit) = self.p.machine.max_torque(w_m) else {
            return vec![];
        };
        let d = &self.p.driveline;
        let t_w_max = -output_torque(-limit, d.motor_total_ratio(), d.motor_total_efficiency());
        self.grid
            .regen_fractions
            .iter()
            .filter_map(|&r| {
                let t_w = (s.t_req * r).max(-t_w_max);
                let (t_m, pw) = self.motor(t_w, w_m)?;
                Some(off(t_m, pw, t_w - s.t_req))
            })
            .collect()
    }

    /// Parallel (P3) mode 2: engine through the gearbox at the scheduled
    /// gear (clutch slipping below ω_e,min), motor supplies T_req − T_e,w.
    fn parallel_gearbox(&self, s: &StageDemand) -> Vec<Cand> {
        if s.standing() {
            return vec![];
        }
        let d = &self.p.driveline;
        let gear = d.gear(s.speed_mps);
        let ratio = d.gearbox_total_ratio(gear);
        let w_e = (s.w_wheel * ratio).max(self.p.engine.spec().speed_min_radps);
        self.engine_on_path(
            s,
            w_e,
            |t_e| output_torque(t_e, ratio, d.gearbox_total_efficiency()),
            |t_e, t_w| {
                let (t_m, p_m) = self.motor(t_w, self.motor_speed(s))?;
                Some((p_m, t_m, 0.0, t_e))
            },
        )
    }

    /// Mixed mode 2: clutch closed, ω_e = γ_mix·ω_w; the electric wheel torque
    /// is split between the motor (wheel side) and the generator (engine
    /// shaft) and the split with the least electric power is taken.
    fn mixed_parallel(&self, s: &StageDemand) -> Vec<Cand> {
        let d = &self.p.driveline;
        let (ratio, eff) = (d.mixed_total_ratio(), d.mixed_total_efficiency());
        let w_e = s.w_wheel * ratio;
        if s.standing()
            || w_e < self.p.engine.spec().speed_min_radps
            || w_e > self.p.engine.spec().speed_max_radps
        {
            return vec![];
        }
        let w_m = self.motor_speed(s);
        let w_g = w_e * d.generator_ratio;
        let n_s = self.grid.split_steps.max(1);
        self.engine_on_path(
            s,
            w_e,
            |t_e| output_torque(t_e, ratio, eff),
            |t_e, t_el| {
                (0..n_s)
                    .filter_map(|i| {
                        let share = if n_s == 1 {
                            0.0
                        } else {
                            i as f64 / (n_s - 1) as f64
                        };
                        let t_gs = input_torque(share * t_el, ratio, eff);
                        let t_g =
                            input_torque(t_gs, d.generator_ratio, d.generator_gear_efficiency);
                        let t_cw = output_torque(t_e + t_gs, ratio, eff);
                        let (t_m, p_m) = self.motor(s.t_req - t_cw, w_m)?;
                        let p_g = self.p.machine.electric_power(w_g, t_g)?;
                        Some((p_m + p_g, t_m, t_g, t_e))
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0))
            },
        )
    }

    /// Engine on at speed `w_e` with T_e = T_max·j/n_T; `to_wheel` maps T_e to
    /// its wheel torque and `electric(T_e, T_req − T_e,w)` returns
    /// (P_el, T_mot, T_gen, T_e) for the electric remainder.
    fn engine_on_path(
        &self,
        s: &StageDemand,
        w_e: f64,
        to_wheel: impl Fn(f64) -> f64,
        electric: impl Fn(f64, f64) -> Option<(f64, f64, f64, f64)>,
    ) -> Vec<Cand> {
        let e = &self.p.engine;
        let Some(t_max) = e.max_torque(w_e) else {
            return vec![];
        };
        let n = self.grid.engine_torque_steps;
        (1..=n)
            .filter_map(|j| {
                let t_e = t_max * j as f64 / n as f64;
                let (h2, nox) = e.operate(w_e, t_e)?;
                let (p_el, t_m, t_g, _) = electric(t_e, s.t_req - to_wheel(t_e))?;
                Some(Cand {
                    p: p_el + self.aux(),
                    h2,
                    nox,
                    ctl: Control {
                        mode: Mode::Parallel,
                        engine_speed_radps: w_e as f32,
                        engine_torque_nm: t_e as f32,
                        motor_torque_nm: t_m as f32,
                        generator_torque_nm: t_g as f32,
                        brake_torque_nm: 0.0,
                    },
                })
            })
            .collect()
    }

    /// Series mode 1: the motor drives the wheels (full regeneration when
    /// braking, within its limit), the genset runs at one of its grid points.
    fn series(&self, s: &StageDemand, genset: &[GensetPoint]) -> Vec<Cand> {
        let (t_m, p_m, brake) = if s.standing() {
            (0.0, 0.0, 0.0)
        } else {
            let Some(ev) = self.electric(s).into_iter().next() else {
                return vec![];
            };
            let c = ev.ctl;
            (
                c.motor_torque_nm as f64,
                ev.p - self.aux(),
                c.brake_torque_nm as f64,
            )
        };
        genset
            .iter()
            .map(|g| Cand {
                p: p_m + g.p_gen + self.aux(),
                h2: g.h2,
                nox: g.nox,
                ctl: Control {
                    mode: Mode::Series,
                    engine_speed_radps: g.w_e as f32,
                    engine_torque_nm: g.t_e as f32,
                    motor_torque_nm: t_m as f32,
                    generator_torque_nm: g.t_gen as f32,
                    brake_torque_nm: brake as f32,
                },
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{Cycle, GradeOptions};

    fn constant(kmh: f64, secs: usize) -> Mission {
        let t: Vec<f64> = (0..secs).map(|i| i as f64).collect();
        let c = Cycle::new("c", t, vec![kmh / 3.6; secs], None, None).unwrap();
        Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
    }

    #[test]
    fn mixed_at_142_kmh_has_parallel_mode_at_352_radps() {
        let p = VehicleParams::default();
        let set = CandidateSet::build(
            &p,
            Arch::Mixed,
            &constant(142.0, 3),
            &CandidateGrid {
                prune: false,
                ..Default::default()
            },
        );
        let r = set.range(0);
        let w = set.controls[r]
            .iter()
            .find(|c| c.mode == Mode::Parallel)
            .map(|c| c.engine_speed_radps as f64)
            .unwrap();
        assert!((w / 352.0 - 1.0).abs() < 0.01, "engine speed {w}");
    }

    #[test]
    fn engine_alone_at_142_kmh_needs_153_nm() {
        let p = VehicleParams::default();
        let d = &p.driveline;
        let t_w = p
            .road
            .traction_force(p.masses.mixed_kg, 142.0 / 3.6, 0.0, 0.0)
            * p.road.wheel_radius_m;
        let t_e = input_torque(t_w, d.mixed_total_ratio(), d.mixed_total_efficiency());
        assert!((t_e / 153.0 - 1.0).abs() < 0.01, "engine torque {t_e}");
    }

    #[test]
    fn pruning_keeps_only_non_dominated_points() {
        let set_full = CandidateSet::build(
            &VehicleParams::default(),
            Arch::Series,
            &constant(50.0, 3),
            &CandidateGrid {
                prune: false,
                ..Default::default()
            },
        );
        let set = CandidateSet::build(
            &VehicleParams::default(),
            Arch::Series,
            &constant(50.0, 3),
            &CandidateGrid::default(),
        );
        assert!(set.range(0).len() < set_full.range(0).len());
        let r = set.range(0);
        for i in r.clone() {
            for j in r.clone() {
                let dom = set.p_batt_w[j] <= set.p_batt_w[i]
                    && set.h2_gps[j] <= set.h2_gps[i]
                    && set.nox_gps[j] <= set.nox_gps[i]
                    && (set.p_batt_w[j], set.h2_gps[j], set.nox_gps[j])
                        != (set.p_batt_w[i], set.h2_gps[i], set.nox_gps[i]);
                assert!(!dom, "candidate {i} dominated by {j}");
            }
        }
    }

    #[test]
    fn electric_candidate_balances_wheel_torque() {
        let p = VehicleParams::default();
        let set = CandidateSet::build(
            &p,
            Arch::Parallel,
            &constant(60.0, 3),
            &CandidateGrid::default(),
        );
        let ev = set.controls[set.range(0)]
            .iter()
            .find(|c| c.mode == Mode::Electric)
            .copied()
            .unwrap();
        let d = &p.driveline;
        let t_w = output_torque(
            ev.motor_torque_nm as f64,
            d.motor_total_ratio(),
            d.motor_total_efficiency(),
        );
        let t_req = p
            .road
            .traction_force(p.masses.parallel_kg, 60.0 / 3.6, 0.0, 0.0)
            * p.road.wheel_radius_m;
        assert!((t_w - t_req).abs() < 1e-3);
    }
}
