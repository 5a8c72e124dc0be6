//! Validation of cycle columns.
//!
//! A valid cycle has [`MIN_SAMPLES`] to [`MAX_SAMPLES`] samples; strictly
//! increasing time with |t| ≤ [`MAX_ABS_TIME_S`], steps t_i − t_{i−1} ≤
//! [`MAX_TIME_STEP_S`] and t_last − t_first ≤ [`MAX_DURATION_S`]; speed in
//! [0, [`MAX_SPEED_KMH`]] km/h; altitude in
//! [`ALTITUDE_RANGE_M`](super::ALTITUDE_RANGE_M) or |grade| ≤
//! [`MAX_ABS_GRADE_PCT`](super::MAX_ABS_GRADE_PCT) % (or the same grade as a
//! fraction or a slope angle, see [`ProfileUnit`]); between consecutive samples
//! |a| = |v_i − v_{i−1}| / (t_i − t_{i−1}) ≤ [`MAX_ACCEL_MPS2`]. NaN and
//! infinities are refused everywhere. Checks run sample by sample, so the
//! first error in file order is the one reported. Values in messages are in
//! the column's own unit.
//!
//! A cycle read from a file must also cover a trapezoid distance of at least
//! [`MIN_DISTANCE_M`] ([`check_distance`]): a parked vehicle is no mission.
//! Cycles built in memory may stand still (pieces of trips, tests); an
//! evaluation refuses them where the base vehicle burns no fuel.

use super::error::{CycleError, Location};
use super::units::{
    SpeedUnit, MAX_ABS_TIME_S, MAX_ACCEL_MPS2, MAX_DURATION_S, MAX_SAMPLES, MAX_SPEED_KMH,
    MAX_TIME_STEP_S, MIN_DISTANCE_M, MIN_SAMPLES,
};

/// Slack on the range limits so values written at a limit read back as valid.
const SLACK: f64 = 1e-9;

pub use super::units::{ProfileKind, ProfileUnit};

/// Borrowed columns to validate, in the units of their columns, with the
/// names their file gives them (for the messages).
pub(crate) struct Columns<'a> {
    pub time_s: &'a [f64],
    pub time_name: &'static str,
    pub speed: &'a [f64],
    pub speed_unit: SpeedUnit,
    pub speed_name: &'static str,
    pub profile: Option<Profile<'a>>,
}

/// A road profile column to validate.
#[derive(Clone, Copy)]
pub(crate) struct Profile<'a> {
    pub unit: ProfileUnit,
    pub name: &'static str,
    pub values: &'a [f64],
}

/// Validates `cols`; `at(i)` gives the location of sample `i` (for `i` past the
/// end it must still return a sensible location, used for "too few samples").
pub(crate) fn validate(cols: &Columns, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    let n = cols.time_s.len();
    if n > MAX_SAMPLES {
        return Err(CycleError::TooManySamples {
            at: at(MAX_SAMPLES),
        });
    }
    for i in 0..n {
        check_time(cols, i, at)?;
        check_speed(cols, i, at)?;
        check_accel(cols, i, at)?;
        check_profile(cols, i, at)?;
    }
    if n < MIN_SAMPLES {
        return Err(CycleError::TooFewSamples {
            at: at(n.saturating_sub(1)),
            found: n,
            min: MIN_SAMPLES,
        });
    }
    Ok(())
}

/// Refuses a cycle whose trapezoid distance
/// s = Σ_i ½ (v_i + v_{i−1}) (t_i − t_{i−1}) is below [`MIN_DISTANCE_M`]
/// (`cols` must have passed [`validate`]).
pub(crate) fn check_distance(
    cols: &Columns,
    at: &dyn Fn(usize) -> Location,
) -> Result<(), CycleError> {
    let (t, v) = (cols.time_s, cols.speed);
    let distance_m: f64 = (1..t.len())
        .map(|i| 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]))
        .sum::<f64>()
        * cols.speed_unit.to_mps();
    if distance_m >= MIN_DISTANCE_M {
        return Ok(());
    }
    Err(CycleError::NoDistance {
        at: at(t.len() - 1),
        distance_m,
        duration_s: t[t.len() - 1] - t[0],
    })
}

fn invalid(
    at: Location,
    column: &'static str,
    value: f64,
    problem: &'static str,
    expected: String,
) -> CycleError {
    CycleError::InvalidValue {
        at,
        column,
        value,
        problem,
        expected,
    }
}

fn check_time(cols: &Columns, i: usize, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    let (time, column) = (cols.time_s, cols.time_name);
    let t = time[i];
    let problem = if !t.is_finite() {
        "is not finite"
    } else if t.abs() > MAX_ABS_TIME_S {
        "is out of range"
    } else {
        ""
    };
    if !problem.is_empty() {
        let expected = format!("a time in [-{MAX_ABS_TIME_S:e}, {MAX_ABS_TIME_S:e}] s");
        return Err(invalid(at(i), column, t, problem, expected));
    }
    if i == 0 {
        return Ok(());
    }
    let previous_s = time[i - 1];
    if t <= previous_s {
        return Err(CycleError::TimeNotIncreasing {
            at: at(i),
            column,
            time_s: t,
            previous_s,
        });
    }
    if t - previous_s > MAX_TIME_STEP_S + SLACK {
        return Err(CycleError::TimeStep {
            at: at(i),
            column,
            time_prev_s: previous_s,
            time_s: t,
        });
    }
    let duration_s = t - time[0];
    if duration_s > MAX_DURATION_S + SLACK {
        return Err(CycleError::TooLong {
            at: at(i),
            column,
            time_s: t,
            duration_s,
        });
    }
    Ok(())
}

fn check_speed(cols: &Columns, i: usize, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    let v = cols.speed[i];
    let unit = cols.speed_unit;
    let v_kmh = v * unit.to_mps() * 3.6;
    let problem = if !v.is_finite() {
        "is not finite"
    } else if v < 0.0 {
        "is negative"
    } else if v_kmh > MAX_SPEED_KMH + SLACK {
        "is above the maximum"
    } else {
        return Ok(());
    };
    Err(invalid(
        at(i),
        cols.speed_name,
        v,
        problem,
        unit.expected_range(),
    ))
}

fn check_accel(cols: &Columns, i: usize, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    if i == 0 {
        return Ok(());
    }
    let (t0, t1) = (cols.time_s[i - 1], cols.time_s[i]);
    let (v0, v1) = (cols.speed[i - 1], cols.speed[i]);
    let unit = cols.speed_unit;
    let accel = (v1 - v0) * unit.to_mps() / (t1 - t0);
    if accel.abs() <= MAX_ACCEL_MPS2 + SLACK {
        return Ok(());
    }
    Err(CycleError::Acceleration {
        at: at(i),
        column: cols.speed_name,
        unit,
        time_prev_s: t0,
        time_s: t1,
        speed_prev: v0,
        speed: v1,
        accel_mps2: accel,
    })
}

fn check_profile(
    cols: &Columns,
    i: usize,
    at: &dyn Fn(usize) -> Location,
) -> Result<(), CycleError> {
    let Some(p) = cols.profile else {
        return Ok(());
    };
    let x = p.values[i];
    let (lo, hi) = p.unit.range();
    let problem = if !x.is_finite() {
        "is not finite"
    } else if !(lo - SLACK..=hi + SLACK).contains(&x) {
        "is out of range"
    } else {
        return Ok(());
    };
    Err(invalid(at(i), p.name, x, problem, p.unit.expected()))
}
