//! The state grid and linear interpolation of values stored on it.

use super::error::DpError;

/// Fraction of a grid interval within which a state counts as sitting on a
/// grid point, so that rounding never turns an exact landing next to an
/// infeasible point into +∞: [`StateGrid::interp`] next to infinite values,
/// and the cost-to-go rows of the boundary-line method (which also take the
/// grid bounds to hold within this share of a cell).
pub const ON_POINT_TOL: f64 = 1e-9;

/// A one-dimensional, uniformly spaced state grid `x_0 < x_1 < ... < x_{n-1}`.
///
/// The points are computed like MATLAB/Octave `linspace`:
/// `x_i = lo + (i·(hi − lo))/(n − 1)`, with the last point set to `hi`
/// exactly, so that comparisons against data written for those tools (for
/// example a terminal window `0.55 ≤ x ≤ 0.56`) select the same points.
#[derive(Clone, Debug, PartialEq)]
pub struct StateGrid {
    points: Vec<f64>,
    lo: f64,
    hi: f64,
    step: f64,
    inv_step: f64,
}

impl StateGrid {
    /// `n` points from `lo` to `hi` inclusive (MATLAB `linspace(lo, hi, n)`).
    ///
    /// Requires finite `lo < hi` and `n >= 2`.
    pub fn linspace(lo: f64, hi: f64, n: usize) -> Result<Self, DpError> {
        let bad = |reason| DpError::InvalidGrid { lo, hi, n, reason };
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(bad("bounds are not finite"));
        }
        if lo >= hi {
            return Err(bad("lo is not below hi"));
        }
        if n < 2 {
            return Err(bad("fewer than 2 points"));
        }
        let span = hi - lo;
        let n1 = (n - 1) as f64;
        let mut points: Vec<f64> = (0..n).map(|i| lo + (i as f64 * span) / n1).collect();
        points[n - 1] = hi;
        if points.windows(2).any(|w| w[0] >= w[1]) {
            return Err(bad("points are not strictly increasing in f64"));
        }
        Ok(StateGrid {
            points,
            lo,
            hi,
            step: span / n1,
            inv_step: n1 / span,
        })
    }

    /// Points from `lo` to `hi` spaced by `step`.
    ///
    /// `step` must divide `hi − lo` to 1e-9 relative; the grid is then
    /// `linspace(lo, hi, round((hi − lo)/step) + 1)`.
    pub fn with_step(lo: f64, hi: f64, step: f64) -> Result<Self, DpError> {
        let bad = |reason| DpError::InvalidGridStep {
            lo,
            hi,
            step,
            reason,
        };
        if !(step.is_finite() && step > 0.0) {
            return Err(bad("step is not finite and positive"));
        }
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad("bounds are not finite with lo < hi"));
        }
        let intervals = ((hi - lo) / step).round();
        if intervals < 1.0 {
            return Err(bad("step is larger than the range"));
        }
        if (intervals * step - (hi - lo)).abs() > 1e-9 * (hi - lo) {
            return Err(bad("step does not divide hi - lo"));
        }
        if intervals >= (usize::MAX / 2) as f64 {
            return Err(bad("too many points"));
        }
        Self::linspace(lo, hi, intervals as usize + 1)
    }

    /// The grid points, ascending.
    #[inline]
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Lowest grid point.
    #[inline]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Highest grid point.
    #[inline]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// Nominal spacing `(hi − lo)/(n − 1)`.
    #[inline]
    pub fn step(&self) -> f64 {
        self.step
    }

    /// `1 / step`, as [`StateGrid::locate`] uses it.
    #[inline]
    pub(super) fn inv_step(&self) -> f64 {
        self.inv_step
    }

    /// Number of grid points (at least 2).
    #[inline]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a grid has at least two points.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Whether `lo ≤ x ≤ hi` (false for NaN).
    #[inline]
    pub fn contains(&self, x: f64) -> bool {
        x >= self.lo && x <= self.hi
    }

    /// Interval of `x` after clamping it into `[lo, hi]`: returns `(i, t)`
    /// with `0 ≤ i ≤ n − 2` and `x = x_i + t·(x_{i+1} − x_i)`, `0 ≤ t ≤ 1`.
    ///
    /// `i = floor((x − lo)/step)`, corrected by one against the stored points
    /// so that a state equal to a grid point `x_j` (`j < n − 1`) gives
    /// `(j, 0)`. `x` must not be NaN.
    #[inline]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        debug_assert!(!x.is_nan(), "StateGrid::locate called with NaN");
        let pts = &self.points[..];
        let last = pts.len() - 2;
        let x = x.clamp(self.lo, self.hi);
        // `as usize` saturates; x ≥ lo so the product is ≥ 0.
        let mut i = (((x - self.lo) * self.inv_step) as usize).min(last);
        if x < pts[i] {
            i = i.saturating_sub(1);
        } else if i < last && x >= pts[i + 1] {
            i += 1;
        }
        let (a, b) = (pts[i], pts[i + 1]);
        (i, ((x - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// Linear interpolation of `values` (one per grid point) at `x`, with
    /// h2hev's strict conventions.
    ///
    /// - Outside `[lo, hi]` (or NaN): `+∞` (infeasible).
    /// - Inside an interval `[x_i, x_{i+1}]` at fraction `t`:
    ///   `v_i + t·(v_{i+1} − v_i)` when both ends are finite.
    /// - If an end is infinite the result is `+∞`, except when `x` sits on a
    ///   grid point with a finite value: `t ≤ 1e-9` gives `v_i`,
    ///   `t ≥ 1 − 1e-9` gives `v_{i+1}` (tolerance [`ON_POINT_TOL`] relative
    ///   to the interval width).
    #[inline]
    pub fn interp(&self, values: &[f64], x: f64) -> f64 {
        debug_assert_eq!(values.len(), self.points.len());
        if !self.contains(x) {
            return f64::INFINITY;
        }
        let (i, t) = self.locate(x);
        let (a, b) = (values[i], values[i + 1]);
        if a.is_finite() && b.is_finite() {
            a + t * (b - a)
        } else if t <= ON_POINT_TOL {
            a
        } else if t >= 1.0 - ON_POINT_TOL {
            b
        } else {
            f64::INFINITY
        }
    }

    /// Linear interpolation of `values` at `x` clamped into `[lo, hi]`
    /// (DPM conventions: no special treatment of large values).
    #[inline(always)]
    pub fn interp_clamped(&self, values: &[f64], x: f64) -> f64 {
        debug_assert_eq!(values.len(), self.points.len());
        let (i, t) = self.locate(x);
        let (a, b) = (values[i], values[i + 1]);
        a + t * (b - a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn linspace_matches_matlab_points() {
        let g = StateGrid::linspace(0.4, 0.7, 61).unwrap();
        assert_eq!(g.len(), 61);
        assert!((g.points()[30] - 0.55).abs() < TOL);
        // The upper end of the DPM terminal window is inside it.
        assert!(g.points()[32] <= 0.56);
        assert!(g.points()[60] == 0.7 && g.points()[0] == 0.4);
        assert!((g.step() - 0.005).abs() < TOL);
    }

    #[test]
    fn with_step_builds_the_same_grid() {
        let a = StateGrid::with_step(0.4, 0.7, 0.005).unwrap();
        let b = StateGrid::linspace(0.4, 0.7, 61).unwrap();
        assert_eq!(a.len(), b.len());
        assert!(StateGrid::with_step(0.0, 1.0, 0.3).is_err());
        assert!(StateGrid::with_step(0.0, 1.0, -0.1).is_err());
    }

    #[test]
    fn bad_grids_are_refused_with_a_message() {
        let e = StateGrid::linspace(1.0, 0.0, 5).unwrap_err();
        assert!(e.to_string().contains("linspace(1, 0, 5)"), "{e}");
        assert!(StateGrid::linspace(0.0, 1.0, 1).is_err());
        assert!(StateGrid::linspace(f64::NAN, 1.0, 3).is_err());
    }

    #[test]
    fn locate_puts_grid_points_at_the_start_of_an_interval() {
        let g = StateGrid::linspace(0.4, 0.7, 61).unwrap();
        for (j, &p) in g.points().iter().enumerate() {
            let (i, t) = g.locate(p);
            if j < 60 {
                assert_eq!((i, t), (j, 0.0));
            } else {
                assert_eq!((i, t), (59, 1.0));
            }
        }
    }

    #[test]
    fn strict_interp_handles_infinite_ends() {
        let g = StateGrid::linspace(0.0, 2.0, 3).unwrap();
        let v = [1.0, f64::INFINITY, 3.0];
        assert!((g.interp(&v, 0.0) - 1.0).abs() < TOL);
        assert!(g.interp(&v, 0.5).is_infinite());
        assert!(g.interp(&v, 1.0).is_infinite());
        assert!((g.interp(&v, 2.0) - 3.0).abs() < TOL);
        assert!((g.interp(&v, 2.0 - 1e-14) - 3.0).abs() < TOL);
        assert!(g.interp(&v, 2.0 + 1e-14).is_infinite());
        assert!(g.interp(&v, -1e-300).is_infinite());
        assert!(g.interp(&v, f64::NAN).is_infinite());
        let w = [1.0, 2.0, 4.0];
        assert!((g.interp(&w, 1.5) - 3.0).abs() < TOL);
    }

    #[test]
    fn clamped_interp_extends_the_end_values() {
        let g = StateGrid::linspace(0.0, 2.0, 3).unwrap();
        let v = [1.0, 1000.0, 3.0];
        assert!((g.interp_clamped(&v, -5.0) - 1.0).abs() < TOL);
        assert!((g.interp_clamped(&v, 0.5) - 500.5).abs() < TOL);
        assert!((g.interp_clamped(&v, 7.0) - 3.0).abs() < TOL);
    }
}
