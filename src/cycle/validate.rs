//! Validation of cycle columns.
//!
//! A valid cycle has at least [`MIN_SAMPLES`] samples, strictly increasing finite
//! time, finite speed in [0, [`MAX_SPEED_KMH`]] km/h, finite altitude or grade, and
//! between consecutive samples |a| = |v_i − v_{i−1}| / (t_i − t_{i−1}) ≤
//! [`MAX_ACCEL_MPS2`]. Checks run sample by sample, so the first error in file
//! order is the one reported. Values in messages are in the column's own unit.

use super::error::{CycleError, Location};
use super::units::{SpeedUnit, MAX_ACCEL_MPS2, MAX_SPEED_KMH, MIN_SAMPLES};

/// Slack on the range limits so values written at a limit read back as valid.
const SLACK: f64 = 1e-9;

/// Which road profile column a cycle carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// `altitude_m`: altitude in m.
    AltitudeM,
    /// `grade_pct`: grade in percent.
    GradePct,
}

impl ProfileKind {
    /// Column name.
    pub fn column(self) -> &'static str {
        match self {
            ProfileKind::AltitudeM => "altitude_m",
            ProfileKind::GradePct => "grade_pct",
        }
    }
}

/// Borrowed columns to validate, in the units of their columns.
pub(crate) struct Columns<'a> {
    pub time_s: &'a [f64],
    pub speed: &'a [f64],
    pub speed_unit: SpeedUnit,
    pub profile: Option<(ProfileKind, &'a [f64])>,
}

/// Validates `cols`; `at(i)` gives the location of sample `i` (for `i` past the
/// end it must still return a sensible location, used for "too few samples").
pub(crate) fn validate(cols: &Columns, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    let n = cols.time_s.len();
    for i in 0..n {
        check_time(cols.time_s, i, at)?;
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

fn check_time(time: &[f64], i: usize, at: &dyn Fn(usize) -> Location) -> Result<(), CycleError> {
    let t = time[i];
    if !t.is_finite() {
        let expected = "a finite time in s, strictly increasing".to_string();
        return Err(invalid(at(i), "time_s", t, "is not finite", expected));
    }
    if i > 0 && t <= time[i - 1] {
        return Err(CycleError::TimeNotIncreasing {
            at: at(i),
            time_s: t,
            previous_s: time[i - 1],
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
        unit.column(),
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
    let Some((kind, values)) = cols.profile else {
        return Ok(());
    };
    let x = values[i];
    if x.is_finite() {
        return Ok(());
    }
    let expected = match kind {
        ProfileKind::AltitudeM => "a finite altitude in m",
        ProfileKind::GradePct => "a finite grade in percent",
    };
    Err(invalid(
        at(i),
        kind.column(),
        x,
        "is not finite",
        expected.into(),
    ))
}
