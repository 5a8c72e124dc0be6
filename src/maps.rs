//! Validated lookup maps.
//!
//! Maps are checked when they are built (strictly increasing finite axes,
//! finite values, matching sizes) and never extrapolate silently: a query
//! outside the axes returns `None` unless the map was built with
//! [`Extrapolate::Clamp`]. Measured CSV grids (speed × torque) load through
//! [`Map2d::read_csv`].

use std::path::{Path, PathBuf};

use crate::numfmt::Num;
use crate::textfile;
use grid_csv::parse_grid;

mod grid_csv;

/// Largest map file, bytes (16 MiB).
pub const MAX_MAP_BYTES: u64 = 16 << 20;
/// Largest number of points on an axis of a measured map.
pub const MAX_AXIS_POINTS: usize = 10_000;

/// What a map does with a query outside its axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extrapolate {
    /// Return `None`: the caller treats the point as infeasible.
    Refuse,
    /// Hold the value at the nearest axis end.
    Clamp,
}

/// Errors raised while building or loading a map.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// An axis is not strictly increasing and finite.
    #[error(
        "{map}: axis {axis} must be finite and strictly increasing, but entry {index} is {} \
         after {}",
        Num(*.value),
        Num(*.previous)
    )]
    Axis {
        /// Map name or file.
        map: String,
        /// Axis name.
        axis: &'static str,
        /// Position of the bad entry.
        index: usize,
        /// The bad entry.
        value: f64,
        /// The entry before it.
        previous: f64,
    },
    /// Too few points to interpolate.
    #[error("{map}: axis {axis} needs at least 2 points, found {found}")]
    TooShort {
        /// Map name or file.
        map: String,
        /// Axis name.
        axis: &'static str,
        /// Points found.
        found: usize,
    },
    /// Value table does not match the axes.
    #[error("{map}: expected {expected} values, found {found}")]
    Shape {
        /// Map name or file.
        map: String,
        /// Required number of values.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// A value is not finite or violates the map's range.
    #[error(
        "{map}: value {} at speed {} rad/s, torque {} Nm is invalid: {expected}",
        Num(*.value),
        Num(*.speed),
        Num(*.torque)
    )]
    Value {
        /// Map name or file.
        map: String,
        /// Offending value.
        value: f64,
        /// Speed axis coordinate.
        speed: f64,
        /// Torque axis coordinate.
        torque: f64,
        /// What was expected.
        expected: String,
    },
    /// CSV syntax or content error with its location.
    #[error("{file} line {line}: {message}")]
    Csv {
        /// File path.
        file: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What went wrong and how to fix it.
        message: String,
    },
    /// The file could not be read.
    #[error("cannot read map file {file}: {cause}")]
    Io {
        /// File path.
        file: PathBuf,
        /// Underlying error.
        cause: std::io::Error,
    },
}

fn check_axis(map: &str, axis: &'static str, xs: &[f64]) -> Result<(), MapError> {
    if xs.len() < 2 {
        return Err(MapError::TooShort {
            map: map.to_string(),
            axis,
            found: xs.len(),
        });
    }
    for (i, w) in xs.windows(2).enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(MapError::Axis {
                map: map.to_string(),
                axis,
                index: i + 1,
                value: w[1],
                previous: w[0],
            });
        }
    }
    Ok(())
}

/// Position of `x` on a strictly increasing axis: `(i, f)` with
/// `x = xs[i] + f·(xs[i+1] − xs[i])`, `f ∈ [0, 1]`, or `None` outside.
fn locate(xs: &[f64], x: f64, policy: Extrapolate) -> Option<(usize, f64)> {
    let n = xs.len();
    let x = match policy {
        Extrapolate::Clamp => x.clamp(xs[0], xs[n - 1]),
        Extrapolate::Refuse => x,
    };
    if !(x >= xs[0] && x <= xs[n - 1]) {
        return None;
    }
    let i = xs.partition_point(|&v| v <= x).saturating_sub(1).min(n - 2);
    Some((i, (x - xs[i]) / (xs[i + 1] - xs[i])))
}

/// Piecewise-linear 1-D map y(x).
#[derive(Clone, Debug)]
pub struct Map1d {
    xs: Vec<f64>,
    ys: Vec<f64>,
    policy: Extrapolate,
}

impl Map1d {
    /// Builds a map from breakpoints; `name` is used in error messages.
    pub fn new(
        name: &str,
        xs: Vec<f64>,
        ys: Vec<f64>,
        policy: Extrapolate,
    ) -> Result<Self, MapError> {
        check_axis(name, "x", &xs)?;
        if ys.len() != xs.len() {
            return Err(MapError::Shape {
                map: name.to_string(),
                expected: xs.len(),
                found: ys.len(),
            });
        }
        if let Some(&bad) = ys.iter().find(|y| !y.is_finite()) {
            return Err(MapError::Value {
                map: name.to_string(),
                value: bad,
                speed: f64::NAN,
                torque: f64::NAN,
                expected: "a finite number".into(),
            });
        }
        Ok(Self { xs, ys, policy })
    }

    /// y(x) by linear interpolation; `None` outside the axis when refusing.
    pub fn eval(&self, x: f64) -> Option<f64> {
        let (i, f) = locate(&self.xs, x, self.policy)?;
        Some(self.ys[i] + f * (self.ys[i + 1] - self.ys[i]))
    }

    /// The breakpoints.
    pub fn xs(&self) -> &[f64] {
        &self.xs
    }
}

/// The rectangle a measured map covers, for messages:
/// `{name} covers 200–210 rad/s and 0–300 Nm`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Map name (usually the source file).
    pub map: String,
    /// Lowest and highest speed of the grid, rad/s.
    pub speed_radps: (f64, f64),
    /// Lowest and highest torque of the grid, Nm.
    pub torque_nm: (f64, f64),
}

impl std::fmt::Display for Coverage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} covers {}–{} rad/s and {}–{} Nm",
            self.map,
            Num(self.speed_radps.0),
            Num(self.speed_radps.1),
            Num(self.torque_nm.0),
            Num(self.torque_nm.1)
        )
    }
}

/// Bilinear 2-D map z(speed, torque) on a rectangular grid.
#[derive(Clone, Debug)]
pub struct Map2d {
    name: String,
    speeds: Vec<f64>,
    torques: Vec<f64>,
    /// Row-major: `values[i·n_torque + j]` at (speeds[i], torques[j]).
    values: Vec<f64>,
}

impl Map2d {
    /// Builds a map; every value must be finite and satisfy `valid`
    /// (described by `expected` in the error).
    pub fn new(
        name: &str,
        speeds: Vec<f64>,
        torques: Vec<f64>,
        values: Vec<f64>,
        valid: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<Self, MapError> {
        check_axis(name, "speed_radps", &speeds)?;
        check_axis(name, "torque_nm", &torques)?;
        if values.len() != speeds.len() * torques.len() {
            return Err(MapError::Shape {
                map: name.to_string(),
                expected: speeds.len() * torques.len(),
                found: values.len(),
            });
        }
        for (k, &v) in values.iter().enumerate() {
            if !(v.is_finite() && valid(v)) {
                return Err(MapError::Value {
                    map: name.to_string(),
                    value: v,
                    speed: speeds[k / torques.len()],
                    torque: torques[k % torques.len()],
                    expected: expected.to_string(),
                });
            }
        }
        Ok(Self {
            name: name.to_string(),
            speeds,
            torques,
            values,
        })
    }

    /// z(ω, T) by bilinear interpolation; `None` outside the grid (never extrapolates).
    pub fn eval(&self, speed: f64, torque: f64) -> Option<f64> {
        let (i, fi) = locate(&self.speeds, speed, Extrapolate::Refuse)?;
        let (j, fj) = locate(&self.torques, torque, Extrapolate::Refuse)?;
        let n = self.torques.len();
        let z = |a: usize, b: usize| self.values[a * n + b];
        let lo = z(i, j) + fj * (z(i, j + 1) - z(i, j));
        let hi = z(i + 1, j) + fj * (z(i + 1, j + 1) - z(i + 1, j));
        Some(lo + fi * (hi - lo))
    }

    /// The rectangle of the grid.
    pub fn coverage(&self) -> Coverage {
        let ends = |a: &[f64]| (a[0], a[a.len() - 1]);
        Coverage {
            map: self.name.clone(),
            speed_radps: ends(&self.speeds),
            torque_nm: ends(&self.torques),
        }
    }

    /// The speed axis, rad/s.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// The torque axis, Nm.
    pub fn torques(&self) -> &[f64] {
        &self.torques
    }

    /// The values, row-major: `values()[i·n + j]` at (speeds[i], torques[j]).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Name (usually the source file).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Reads a grid CSV: optional `#` comment lines, a header whose first cell
    /// is `speed_radps\torque_nm` followed by the torque axis, then one row per
    /// speed: the speed followed by one value per torque. At most
    /// [`MAX_MAP_BYTES`] are read; see [`Map2d::from_csv_str`] for the checks.
    pub fn read_csv(
        path: &Path,
        valid: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<Self, MapError> {
        let io = |cause| MapError::Io {
            file: path.to_path_buf(),
            cause,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let bytes = textfile::read_limited(file, MAX_MAP_BYTES)
            .map_err(io)?
            .ok_or_else(|| MapError::Csv {
                file: path.to_path_buf(),
                line: 1,
                message: format!("the file has more than {MAX_MAP_BYTES} bytes; expected a map"),
            })?;
        let text = textfile::decode(&bytes).map_err(|at| MapError::Csv {
            file: path.to_path_buf(),
            line: at.line,
            message: at.detail(),
        })?;
        Self::from_csv_str(path, text, valid, expected)
    }

    /// Parses grid CSV text (the format of [`Map2d::read_csv`]); `path` names
    /// the source in messages. Every error names the line: axes must be
    /// finite, strictly increasing and at most [`MAX_AXIS_POINTS`] long,
    /// every row must have one value per torque, and every value must be
    /// finite and satisfy `valid` (described by `expected`).
    pub fn from_csv_str(
        path: &Path,
        text: &str,
        valid: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<Self, MapError> {
        let (speeds, torques, values) = parse_grid(path, text, &valid, expected)?;
        Self::new(
            &path.display().to_string(),
            speeds,
            torques,
            values,
            valid,
            expected,
        )
    }

    /// Writes the grid in the format [`Map2d::read_csv`] reads.
    pub fn to_csv_string(&self, comment: &str) -> String {
        let mut s = format!("# {comment}\nspeed_radps\\torque_nm");
        for t in &self.torques {
            s.push_str(&format!(",{t}"));
        }
        s.push('\n');
        for (i, w) in self.speeds.iter().enumerate() {
            s.push_str(&w.to_string());
            for j in 0..self.torques.len() {
                s.push_str(&format!(",{}", self.values[i * self.torques.len() + j]));
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map1d_interpolates_and_refuses_outside() {
        let m = Map1d::new(
            "t",
            vec![0.0, 1.0, 3.0],
            vec![0.0, 2.0, 0.0],
            Extrapolate::Refuse,
        )
        .unwrap();
        assert!((m.eval(0.5).unwrap() - 1.0).abs() < 1e-12);
        assert!((m.eval(2.0).unwrap() - 1.0).abs() < 1e-12);
        assert!(m.eval(3.5).is_none());
        assert!(m.eval(f64::NAN).is_none());
    }

    #[test]
    fn map1d_clamps_when_told() {
        let m = Map1d::new("t", vec![0.0, 1.0], vec![5.0, 7.0], Extrapolate::Clamp).unwrap();
        assert!((m.eval(-1.0).unwrap() - 5.0).abs() < 1e-12);
        assert!((m.eval(9.0).unwrap() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn non_monotone_axis_is_rejected() {
        let e =
            Map1d::new("t", vec![0.0, 2.0, 1.0], vec![0.0; 3], Extrapolate::Refuse).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
    }

    #[test]
    fn map2d_bilinear_exact_on_plane() {
        let sp = vec![0.0, 100.0, 200.0];
        let tq = vec![0.0, 50.0];
        let vals: Vec<f64> = sp
            .iter()
            .flat_map(|w| tq.iter().map(move |t| 2.0 * w + 3.0 * t))
            .collect();
        let m = Map2d::new("p", sp, tq, vals, |_| true, "").unwrap();
        assert!((m.eval(150.0, 20.0).unwrap() - 360.0).abs() < 1e-9);
        assert!(m.eval(250.0, 20.0).is_none());
        assert!(m.eval(150.0, -1.0).is_none());
    }

    #[test]
    fn map_csv_round_trip() {
        let m = Map2d::new(
            "x",
            vec![1.0, 2.0],
            vec![0.0, 10.0, 20.0],
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.5],
            |_| true,
            "",
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.csv");
        std::fs::write(&p, m.to_csv_string("unit: g/s")).unwrap();
        let r = Map2d::read_csv(&p, |_| true, "").unwrap();
        assert!((r.eval(1.5, 15.0).unwrap() - m.eval(1.5, 15.0).unwrap()).abs() < 1e-12);
    }
}
