//! The parallel-HEV example of the DPM Matlab function (Sundström &
//! Guzzella, "A Generic Dynamic Programming Matlab Function", IEEE CCA 2009)
//! on the Japanese 10-15 mode cycle, as specified in
//! `benchmarks/dpm-hev/README.md`.
//!
//! State `x` = battery state of charge on `linspace(0.4, 0.7, nx)`, control
//! `u` = torque split on `linspace(−1, 1, nu)` (`u = 1`: engine off, motor
//! only; `u < 0`: the engine also charges the battery), 661 stages of 1 s,
//! `x0 = 0.55`, final state in `[0.55, 0.56]`, stage cost = fuel mass (kg).
//!
//! The model is split into a state-independent drivetrain part (engine and
//! motor operating point of a control at a cycle sample: fuel and electric
//! power), precomputed for every stage and candidate, and the battery part
//! (next SoC from the electric power), evaluated per transition. Both
//! [`Stage::transition`] and [`Stage::transition_at_control`] go through the
//! same [`DpmHev::evaluate`].

use std::time::Instant;

use serde::Serialize;

use crate::dp::{
    solve, Conventions, DpError, DpOptions, Problem, Stage, StateGrid, Termination, Transition,
};

mod battery;

use battery::BatteryAt;

/// The benchmark's README (problem statement and DPM conventions).
pub const README: &str = include_str!("../../benchmarks/dpm-hev/README.md");
/// The JN10-15 cycle: `k, speed_mps, accel_mps2, gear` at 1 Hz, 661 samples.
pub const JN1015_CSV: &str = include_str!("../../benchmarks/dpm-hev/jn1015.csv");
/// Motor efficiency (%) of the ADVISOR PM25 map: rows speed 0:50:600 rad/s,
/// columns |torque| 0:10:160 Nm.
pub const MOTOR_EFFICIENCY_CSV: &str =
    include_str!("../../benchmarks/dpm-hev/motor_efficiency_pct.csv");

/// Lower SoC bound of the state grid.
pub const SOC_LO: f64 = 0.4;
/// Upper SoC bound of the state grid.
pub const SOC_HI: f64 = 0.7;
/// Initial SoC.
pub const SOC_0: f64 = 0.55;
/// Final-state window `[lo, hi]` (grid points inside have terminal cost 0).
pub const SOC_FINAL_WINDOW: (f64, f64) = (0.55, 0.56);
/// DPM's finite infinity used by [`run_dpm_hev`].
pub const MY_INF: f64 = 1000.0;
/// Sample time (s).
pub const TS_S: f64 = 1.0;

const WHEEL_RADIUS_M: f64 = 0.3;
const GEAR_RATIOS: [f64; 6] = [17.0, 9.6, 6.3, 4.6, 3.7, 3.5];
const GEAR_EFFICIENCY: f64 = 0.95;
const ENGINE_SPEEDS_RADPS: [f64; 8] = [112.0, 168.0, 224.0, 280.0, 336.0, 392.0, 447.0, 503.0];
const ENGINE_DRAG_NM: [f64; 8] = [22.24, 22.24, 22.47, 23.37, 24.65, 27.27, 29.85, 29.77];
const ENGINE_EFFICIENCY: [f64; 8] = [0.423, 0.420, 0.446, 0.445, 0.446, 0.445, 0.440, 0.423];
const ENGINE_TMAX_NM: [f64; 8] = [129.0, 163.0, 190.0, 194.0, 197.0, 199.0, 198.0, 196.0];
const ENGINE_INERTIA_KGM2: f64 = 0.14;
const MOTOR_INERTIA_KGM2: f64 = 0.03;
const FUEL_LHV_JPKG: f64 = 42.5e6;
const MOTOR_SPEEDS_RADPS: [f64; 13] = [
    0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0, 550.0, 600.0,
];
const MOTOR_TMAX_NM: [f64; 13] = [
    130.0, 130.0, 130.0, 110.0, 105.0, 95.0, 80.0, 70.0, 59.0, 50.0, 40.0, 32.0, 28.0,
];
const BATTERY_SOC: [f64; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
const BATTERY_VOC_V: [f64; 6] = [230.0, 240.0, 245.0, 250.0, 255.0, 257.0];
const BATTERY_R_DIS_OHM: [f64; 6] = [1.75, 0.6, 0.4, 0.3, 0.3, 0.3];
const BATTERY_R_CHG_OHM: [f64; 6] = [0.35, 0.5, 0.85, 1.0, 2.0, 5.0];
const BATTERY_CAPACITY_AS: f64 = 6.0 * 3600.0;
const BATTERY_IMAX_DIS_A: f64 = 100.0;
const BATTERY_IMAX_CHG_A: f64 = 125.0;

/// Index `i` of the interval `[xs[i], xs[i+1]]` used for `x` by a linear
/// interpolation on ascending breakpoints (first/last interval outside).
#[inline]
fn interval(xs: &[f64], x: f64) -> usize {
    let last = xs.len() - 2;
    let mut i = 0;
    while i < last && x >= xs[i + 1] {
        i += 1;
    }
    i
}

/// MATLAB `interp1(xs, ys, x, 'linear', 'extrap')`: linear interpolation on
/// ascending breakpoints `xs` (at least two), extended linearly beyond the
/// first and last intervals.
#[inline]
pub fn interp1_linear_extrap(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    debug_assert!(xs.len() >= 2 && xs.len() == ys.len());
    let i = interval(xs, x);
    ys[i] + (x - xs[i]) * (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
}

/// MATLAB `interp1(xs, ys, x, 'linear')`: linear interpolation, NaN outside
/// `[xs[0], xs[last]]` (and for NaN `x`).
#[inline]
pub fn interp1_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if !(x >= xs[0] && x <= xs[xs.len() - 1]) {
        return f64::NAN;
    }
    interp1_linear_extrap(xs, ys, x)
}

/// MATLAB `interp2(xs, ys, z, x, y)` (bilinear): `z` is row-major with one
/// row per `ys` entry and one column per `xs` entry; NaN outside the table.
#[inline]
pub fn interp2_linear(xs: &[f64], ys: &[f64], z: &[f64], x: f64, y: f64) -> f64 {
    debug_assert_eq!(z.len(), xs.len() * ys.len());
    let inside = |v: &[f64], p: f64| p >= v[0] && p <= v[v.len() - 1];
    if !(inside(xs, x) && inside(ys, y)) {
        return f64::NAN;
    }
    let (i, j) = (interval(xs, x), interval(ys, y));
    let tx = (x - xs[i]) / (xs[i + 1] - xs[i]);
    let ty = (y - ys[j]) / (ys[j + 1] - ys[j]);
    let nx = xs.len();
    let z00 = z[j * nx + i];
    let z01 = z[j * nx + i + 1];
    let z10 = z[(j + 1) * nx + i];
    let z11 = z[(j + 1) * nx + i + 1];
    let lo = z00 + tx * (z01 - z00);
    let hi = z10 + tx * (z11 - z10);
    lo + ty * (hi - lo)
}

/// One 1 Hz sample of the drive cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleSample {
    /// Vehicle speed (m/s).
    pub speed_mps: f64,
    /// Vehicle acceleration as stored in the cycle (m/s²).
    pub accel_mps2: f64,
    /// Gear, 1..=5.
    pub gear: usize,
}

/// Drivetrain operating point of one control at one sample: what does not
/// depend on the SoC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivetrainPoint {
    /// Fuel burnt over the step (kg).
    pub fuel_kg: f64,
    /// Electric power drawn by the motor (W; negative when charging).
    pub motor_pwr_w: f64,
}

/// The DPM parallel-HEV problem on JN10-15 with `nu` control candidates.
#[derive(Clone, Debug)]
pub struct DpmHev {
    samples: Vec<CycleSample>,
    motor_speeds_radps: Vec<f64>,
    motor_torques_nm: Vec<f64>,
    /// Motor efficiency as a fraction, row-major (speed rows, torque columns).
    motor_efficiency: Vec<f64>,
    controls: Vec<f64>,
    /// `operating[n * nu + c]`: drivetrain point of candidate `c` at stage
    /// `n`, None if infeasible.
    operating: Vec<Option<DrivetrainPoint>>,
    /// The motor power of `operating`, NaN where infeasible.
    motor_pwr_w: Vec<f64>,
    /// The fuel of `operating` (the stage cost, the same at every SoC), +∞ where infeasible.
    fuel_kg: Vec<f64>,
}

impl DpmHev {
    /// Build the problem from the embedded data with controls
    /// `linspace(−1, 1, nu)`.
    ///
    /// # Errors
    /// [`DpError::InvalidProblem`] if `nu < 2` or the embedded data do not
    /// parse.
    pub fn new(nu: usize) -> Result<Self, DpError> {
        if nu < 2 {
            return Err(DpError::InvalidProblem(format!(
                "the DPM-HEV control grid linspace(-1, 1, nu) needs nu >= 2, got nu = {nu}"
            )));
        }
        let samples = parse_cycle(JN1015_CSV)?;
        let (motor_speeds_radps, motor_torques_nm, motor_efficiency) =
            parse_motor_map(MOTOR_EFFICIENCY_CSV)?;
        if motor_speeds_radps != MOTOR_SPEEDS_RADPS {
            return Err(DpError::InvalidProblem(
                "motor_efficiency_pct.csv speeds are not 0:50:600 rad/s".into(),
            ));
        }
        let controls = StateGrid::linspace(-1.0, 1.0, nu)?.points().to_vec();
        let mut problem = DpmHev {
            samples,
            motor_speeds_radps,
            motor_torques_nm,
            motor_efficiency,
            controls,
            operating: Vec::new(),
            motor_pwr_w: Vec::new(),
            fuel_kg: Vec::new(),
        };
        let operating = (0..problem.samples.len())
            .flat_map(|n| {
                let p = &problem;
                p.controls.iter().map(move |&u| p.drivetrain(n, u))
            })
            .collect();
        problem.operating = operating;
        problem.motor_pwr_w = problem
            .operating
            .iter()
            .map(|o| o.map_or(f64::NAN, |o| o.motor_pwr_w))
            .collect();
        problem.fuel_kg = problem
            .operating
            .iter()
            .map(|o| o.map_or(f64::INFINITY, |o| o.fuel_kg))
            .collect();
        Ok(problem)
    }

    /// The cycle samples (stage `n` uses sample `n`).
    pub fn samples(&self) -> &[CycleSample] {
        &self.samples
    }

    /// The control candidates `linspace(−1, 1, nu)`.
    pub fn controls(&self) -> &[f64] {
        &self.controls
    }

    /// Motor efficiency (fraction) at speed `w_radps` and torque magnitude
    /// `t_nm`: bilinear in the PM25 map, NaN outside it.
    pub fn motor_efficiency(&self, w_radps: f64, t_nm: f64) -> f64 {
        interp2_linear(
            &self.motor_torques_nm,
            &self.motor_speeds_radps,
            &self.motor_efficiency,
            t_nm,
            w_radps,
        )
    }

    /// Drivetrain part of the model at sample `n` and torque split `u`
    /// (README "Vehicle" … "Motor"); None if infeasible.
    pub fn drivetrain(&self, n: usize, u: f64) -> Option<DrivetrainPoint> {
        let s = &self.samples[n];
        let (v, a) = (s.speed_mps, s.accel_mps2);
        // Vehicle.
        let wv = v / WHEEL_RADIUS_M;
        let dwv = a / WHEEL_RADIUS_M;
        let tv = (144.0 + 0.48 * v * v + 1800.0 * a) * WHEEL_RADIUS_M;
        // Gearbox.
        let r = GEAR_RATIOS[s.gear - 1];
        let wg = r * wv;
        let dwg = r * dwv;
        let tg = if tv > 0.0 {
            tv / r / GEAR_EFFICIENCY
        } else {
            tv / r * GEAR_EFFICIENCY
        };
        // Torque split. `u == 1` (exactly) switches the engine off.
        let te0 = ENGINE_INERTIA_KGM2 * dwg
            + interp1_linear_extrap(
                &ENGINE_SPEEDS_RADPS,
                &ENGINE_DRAG_NM,
                wg.clamp(ENGINE_SPEEDS_RADPS[0], ENGINE_SPEEDS_RADPS[7]),
            );
        let tm0 = MOTOR_INERTIA_KGM2 * dwg;
        let ttot = if u != 1.0 { te0 } else { 0.0 } + tm0 + tg;
        let spinning = wg > 0.0;
        let te = if spinning && ttot > 0.0 {
            (1.0 - u) * ttot
        } else {
            0.0
        };
        let tm = if spinning { u * ttot } else { 0.0 };
        let mut infeasible = (te > 0.0 && wg < 100.0) || (ttot < 0.0 && tm > 0.0);
        // Engine.
        let fuel_kgps = if te == 0.0 {
            0.0
        } else {
            let eta = interp1_linear_extrap(&ENGINE_SPEEDS_RADPS, &ENGINE_EFFICIENCY, wg);
            te * wg / eta / FUEL_LHV_JPKG
        };
        infeasible |= te > interp1_linear_extrap(&ENGINE_SPEEDS_RADPS, &ENGINE_TMAX_NM, wg);
        // Motor.
        let mut em = if wg == 0.0 {
            1.0
        } else {
            self.motor_efficiency(wg, tm.abs())
        };
        if em.is_nan() {
            infeasible = true;
            em = 1.0;
        }
        let tm_max = interp1_linear_extrap(&MOTOR_SPEEDS_RADPS, &MOTOR_TMAX_NM, wg);
        infeasible |= if tm >= 0.0 { tm > tm_max } else { tm < -tm_max };
        let motor_pwr_w = if tm < 0.0 { wg * tm * em } else { wg * tm / em };
        (!infeasible).then_some(DrivetrainPoint {
            fuel_kg: fuel_kgps * TS_S,
            motor_pwr_w,
        })
    }

    /// Battery part of the model (README "Battery"): next SoC from SoC `soc`
    /// and motor electric power `motor_pwr_w`; None if infeasible.
    ///
    /// `I_b = c·(V_oc − √(V_oc² − 4 R P_m))/(2R)`, `x' = x − I_b·T_s/Q`.
    #[inline]
    pub fn battery_next_soc(soc: f64, motor_pwr_w: f64) -> Option<f64> {
        let next = BatteryAt::new(soc).next_or_nan(motor_pwr_w);
        (!next.is_nan()).then_some(next)
    }

    /// The whole model at sample `n`, control `u`, SoC `soc`; None if
    /// infeasible. The state bounds are the solver's business.
    #[inline]
    pub fn evaluate(&self, n: usize, u: f64, soc: f64) -> Option<Transition> {
        Self::apply(self.drivetrain(n, u)?, soc)
    }

    #[inline(always)]
    fn apply(point: DrivetrainPoint, soc: f64) -> Option<Transition> {
        Some(Transition {
            next_state: Self::battery_next_soc(soc, point.motor_pwr_w)?,
            cost: point.fuel_kg,
        })
    }

    /// The SoC grid `linspace(0.4, 0.7, nx)`.
    pub fn soc_grid(nx: usize) -> Result<StateGrid, DpError> {
        StateGrid::linspace(SOC_LO, SOC_HI, nx)
    }

    /// Terminal cost: 0 at grid points with `0.55 ≤ x ≤ 0.56`, `outside`
    /// elsewhere.
    pub fn terminal_cost(grid: &StateGrid, outside: f64) -> Vec<f64> {
        let (lo, hi) = SOC_FINAL_WINDOW;
        grid.points()
            .iter()
            .map(|&x| if x >= lo && x <= hi { 0.0 } else { outside })
            .collect()
    }
}

/// Stage `n` of [`DpmHev`]: the precomputed drivetrain points of every
/// candidate at sample `n`.
#[derive(Clone, Copy, Debug)]
pub struct DpmHevStage<'a> {
    problem: &'a DpmHev,
    n: usize,
    operating: &'a [Option<DrivetrainPoint>],
}

impl Stage for DpmHevStage<'_> {
    #[inline]
    fn num_candidates(&self) -> usize {
        self.operating.len()
    }

    #[inline]
    fn transition(&self, candidate: usize, state: f64) -> Option<Transition> {
        DpmHev::apply(self.operating[candidate]?, state)
    }

    /// The battery's tables are interpolated once for all candidates.
    #[inline(always)]
    fn transitions_from(&self, state: f64, next: &mut [f64], cost: &mut [f64]) {
        let battery = BatteryAt::new(state);
        let at = self.n * self.operating.len();
        let powers = &self.problem.motor_pwr_w[at..][..next.len()];
        for (n, &p) in next.iter_mut().zip(powers) {
            *n = battery.next_or_nan(p);
        }
        cost.copy_from_slice(&self.problem.fuel_kg[at..][..cost.len()]);
    }

    #[inline]
    fn control_value(&self, candidate: usize) -> f64 {
        self.problem.controls[candidate]
    }

    #[inline]
    fn transition_at_control(&self, control: f64, state: f64) -> Option<Transition> {
        self.problem.evaluate(self.n, control, state)
    }
}

impl Problem for DpmHev {
    type Stage<'a> = DpmHevStage<'a>;

    fn num_stages(&self) -> usize {
        self.samples.len()
    }

    fn stage(&self, k: usize) -> DpmHevStage<'_> {
        let nu = self.controls.len();
        DpmHevStage {
            problem: self,
            n: k,
            operating: &self.operating[k * nu..(k + 1) * nu],
        }
    }
}

/// Outcome of one DPM-HEV solve.
#[derive(Clone, Debug, Serialize)]
pub struct DpmHevResult {
    /// Fuel of the forward simulation (kg), DPM's `res.C`.
    pub fuel_fwd_kg: f64,
    /// Cost-to-go of stage 1 at `x0 = 0.55` (kg).
    pub j0_kg: f64,
    /// SoC at the end of the forward simulation.
    pub final_soc: f64,
    /// Wall time of problem construction and solve (s).
    pub wall_s: f64,
    /// Backward-pass transition evaluations, `N · nx · nu`.
    pub transitions_evaluated: u64,
    /// Number of SoC grid points.
    pub nx: usize,
    /// Number of control candidates.
    pub nu: usize,
    /// How the solve ended.
    pub termination: Termination,
}

impl DpmHevResult {
    /// Backward-pass transitions per second of wall time.
    pub fn transitions_per_s(&self) -> f64 {
        self.transitions_evaluated as f64 / self.wall_s
    }
}

fn run(nx: usize, nu: usize, options: DpOptions, outside: f64) -> Result<DpmHevResult, DpError> {
    let start = Instant::now();
    let problem = DpmHev::new(nu)?;
    let grid = DpmHev::soc_grid(nx)?;
    let terminal = DpmHev::terminal_cost(&grid, outside);
    let sol = solve(&problem, &grid, &terminal, SOC_0, &options)?;
    let wall_s = start.elapsed().as_secs_f64();
    Ok(DpmHevResult {
        fuel_fwd_kg: sol.forward.stage_cost_sum(),
        j0_kg: sol.j0,
        final_soc: sol.forward.final_state(),
        wall_s,
        transitions_evaluated: sol.transitions_evaluated,
        nx,
        nu,
        termination: sol.termination,
    })
}

/// Solve the benchmark with DPM's conventions
/// (`Conventions::DpmCompat { my_inf: 1000 }`) on `nx` SoC points and `nu`
/// controls, as DPM does; compare with DPM only at identical grids.
pub fn run_dpm_hev(nx: usize, nu: usize) -> Result<DpmHevResult, DpError> {
    let options = DpOptions {
        conventions: Conventions::DpmCompat { my_inf: MY_INF },
        keep_tables: false,
    };
    run(nx, nu, options, MY_INF)
}

/// Solve the benchmark with h2hev's strict conventions: the same terminal
/// window with `+∞` outside it, and a forward pass that re-optimises over the
/// candidates at the true SoC.
pub fn run_dpm_hev_strict(nx: usize, nu: usize) -> Result<DpmHevResult, DpError> {
    run(nx, nu, DpOptions::strict(), f64::INFINITY)
}

fn data_error(file: &str, line: usize, what: impl std::fmt::Display) -> DpError {
    DpError::InvalidProblem(format!("embedded {file}, line {line}: {what}"))
}

fn parse_cycle(text: &str) -> Result<Vec<CycleSample>, DpError> {
    let file = "jn1015.csv";
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let mut samples = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| data_error(file, line, e))?;
        let field = |i: usize| -> Result<f64, DpError> {
            record
                .get(i)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| data_error(file, line, format!("column {} is not a number", i + 1)))
        };
        let gear = field(3)?;
        if !(1.0..=5.0).contains(&gear) || gear.fract() != 0.0 {
            return Err(data_error(file, line, format!("gear {gear} is not 1..5")));
        }
        samples.push(CycleSample {
            speed_mps: field(1)?,
            accel_mps2: field(2)?,
            gear: gear as usize,
        });
    }
    if samples.len() != 661 {
        return Err(data_error(
            file,
            samples.len() + 1,
            format!("expected 661 samples, found {}", samples.len()),
        ));
    }
    Ok(samples)
}

type Map2 = (Vec<f64>, Vec<f64>, Vec<f64>);

fn parse_motor_map(text: &str) -> Result<Map2, DpError> {
    let file = "motor_efficiency_pct.csv";
    let num = |s: &str, line: usize| -> Result<f64, DpError> {
        s.trim()
            .parse::<f64>()
            .map_err(|_| data_error(file, line, format!("`{}` is not a number", s.trim())))
    };
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| data_error(file, 1, e))?
        .clone();
    let torques = header
        .iter()
        .skip(1)
        .map(|s| num(s, 1))
        .collect::<Result<Vec<_>, _>>()?;
    let mut speeds = Vec::new();
    let mut eff = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| data_error(file, line, e))?;
        if record.len() != torques.len() + 1 {
            return Err(data_error(file, line, "wrong number of columns"));
        }
        speeds.push(num(&record[0], line)?);
        for s in record.iter().skip(1) {
            eff.push(num(s, line)? / 100.0);
        }
    }
    Ok((speeds, torques, eff))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp1_helpers_follow_matlab_semantics() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 2.0, 3.0];
        assert!((interp1_linear_extrap(&xs, &ys, 2.0) - 2.5).abs() < 1e-12);
        assert!((interp1_linear_extrap(&xs, &ys, -1.0) + 2.0).abs() < 1e-12);
        assert!((interp1_linear_extrap(&xs, &ys, 5.0) - 4.0).abs() < 1e-12);
        assert!(interp1_linear(&xs, &ys, 3.5).is_nan());
        assert!((interp1_linear(&xs, &ys, 3.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn motor_map_is_bilinear_and_nan_outside() {
        let p = DpmHev::new(3).unwrap();
        assert!((p.motor_efficiency(50.0, 10.0) - 0.70).abs() < 1e-12);
        // Between speeds 50 and 100 at 10 Nm: (0.70 + 0.75)/2.
        assert!((p.motor_efficiency(75.0, 10.0) - 0.725).abs() < 1e-12);
        // Centre of the cell speeds 50..100, torques 10..20: mean of 70 71 75 80.
        assert!((p.motor_efficiency(75.0, 15.0) - 0.74).abs() < 1e-12);
        assert!(p.motor_efficiency(600.0, 160.0).is_finite());
        assert!(p.motor_efficiency(601.0, 10.0).is_nan());
        assert!(p.motor_efficiency(100.0, 160.5).is_nan());
    }

    #[test]
    fn embedded_data_parse() {
        let p = DpmHev::new(21).unwrap();
        assert_eq!(p.samples().len(), 661);
        assert_eq!(p.controls().len(), 21);
        assert!(p.controls()[20] == 1.0 && p.controls()[10] == 0.0);
        let vmax = p.samples().iter().map(|s| s.speed_mps).fold(0.0, f64::max);
        assert!(
            (vmax - 70.0 / 3.6).abs() < 0.1,
            "JN10-15 top speed is 70 km/h, got {vmax}"
        );
        assert!(DpmHev::new(1).is_err());
    }

    #[test]
    fn standstill_costs_nothing_and_keeps_the_soc() {
        let p = DpmHev::new(21).unwrap();
        for &u in p.controls() {
            let t = p.evaluate(0, u, 0.55).unwrap();
            assert!(t.cost.abs() < 1e-15);
            assert!((t.next_state - 0.55).abs() < 1e-15);
        }
    }

    #[test]
    fn battery_model_hand_check() {
        // Discharging 10 kW at SoC 0.5: Voc = 247.5 V, R = 0.35 Ω.
        let voc: f64 = 247.5;
        let r = 0.35;
        let ib = (voc - (voc * voc - 4.0 * r * 10e3).sqrt()) / (2.0 * r);
        let x = DpmHev::battery_next_soc(0.5, 10e3).unwrap();
        assert!((x - (0.5 - ib / 21600.0)).abs() < 1e-15);
        assert!((ib - 43.02).abs() < 0.01, "ib = {ib}");
        // 30 kW would need more than 100 A.
        assert!(DpmHev::battery_next_soc(0.5, 30e3).is_none());
        // Charging raises the SoC with a 0.9 coulombic factor.
        assert!(DpmHev::battery_next_soc(0.5, -5e3).unwrap() > 0.5);
    }
}
