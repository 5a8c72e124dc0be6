//! Resampling onto a 1 Hz grid.

use super::units::MAX_DURATION_S;
use super::{Cycle, CycleError, Location};

/// Tolerance when deciding whether the last whole second is inside the cycle.
const GRID_EPS_S: f64 = 1e-9;

impl Cycle {
    /// The cycle on the 1 Hz grid t_k = k, k = 0, 1, …, ⌊t_last − t_0⌋ (time
    /// re-based so that the first sample is at 0 s). Every column is linearly
    /// interpolated: y(t_0 + k) = y_j + (y_{j+1} − y_j)·(t_0 + k − t_j)/(t_{j+1} − t_j)
    /// with t_j ≤ t_0 + k ≤ t_{j+1}. A tail shorter than 1 s is dropped.
    /// Returns an unchanged copy when the cycle is already at t_i = i.
    /// Name and metadata are kept.
    ///
    /// Gaps between samples (at most [`MAX_TIME_STEP_S`](super::MAX_TIME_STEP_S)
    /// in a valid cycle) are bridged by the same straight lines, so the
    /// vehicle drives through a gap at the interpolated speed.
    ///
    /// The result is valid whenever the input is: interpolated speeds stay in
    /// range and the 1 s mean acceleration is a mean of the input accelerations.
    /// It fails if the cycle is shorter than 1 s (fewer than 2 samples), and,
    /// before allocating the grid, if its time span is not within
    /// [`MAX_DURATION_S`] (possible only for a cycle whose public columns were
    /// changed after validation).
    pub fn resample_1hz(&self) -> Result<Cycle, CycleError> {
        if self.time_s.iter().enumerate().all(|(i, &t)| t == i as f64) {
            return Ok(self.clone());
        }
        let t0 = self.time_s[0];
        let duration_s = self.duration_s();
        if duration_s.is_nan() || duration_s > MAX_DURATION_S {
            return Err(CycleError::TooLong {
                column: "time_s",
                at: Location {
                    source_name: self.name.clone(),
                    line: None,
                    sample: self.len() - 1,
                },
                time_s: self.time_s[self.len() - 1],
                duration_s,
            });
        }
        let steps = (duration_s + GRID_EPS_S).floor() as usize;
        let grid: Vec<f64> = (0..=steps).map(|k| t0 + k as f64).collect();
        let on_grid = |y: &Vec<f64>| interpolate(&self.time_s, y, &grid);
        let time_s = (0..=steps).map(|k| k as f64).collect();
        let mut cycle = Cycle::new(
            self.name.clone(),
            time_s,
            on_grid(&self.speed_mps),
            self.altitude_m.as_ref().map(on_grid),
            self.grade_pct.as_ref().map(on_grid),
        )?;
        cycle.metadata = self.metadata.clone();
        Ok(cycle)
    }
}

/// Linear interpolation of (t, y) at increasing `at` points, clamped to the
/// ends of `t`.
fn interpolate(t: &[f64], y: &[f64], at: &[f64]) -> Vec<f64> {
    let mut j = 0;
    at.iter()
        .map(|&x| {
            while j + 2 < t.len() && t[j + 1] < x {
                j += 1;
            }
            let f = ((x - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
            y[j] + (y[j + 1] - y[j]) * f
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn half_hertz_input_is_interpolated_to_1hz() {
        let c = Cycle::new(
            "r",
            vec![0.0, 2.0, 4.0],
            vec![0.0, 4.0, 2.0],
            Some(vec![10.0, 12.0, 16.0]),
            None,
        )
        .unwrap()
        .with_metadata("source", "test");
        let r = c.resample_1hz().unwrap();
        assert!(close(&r.time_s, &[0.0, 1.0, 2.0, 3.0, 4.0]));
        assert!(close(&r.speed_mps, &[0.0, 2.0, 4.0, 3.0, 2.0]));
        assert!(close(
            r.altitude_m.as_ref().unwrap(),
            &[10.0, 11.0, 12.0, 14.0, 16.0]
        ));
        assert_eq!(r.metadata_value("source"), Some("test"));
        assert_eq!(r.name, "r");
    }

    #[test]
    fn non_integer_start_is_rebased_and_tail_dropped() {
        let c = Cycle::new(
            "r",
            vec![10.5, 11.0, 12.5, 13.0],
            vec![1.0, 2.0, 5.0, 5.0],
            None,
            Some(vec![0.0, 1.0, 4.0, 4.0]),
        )
        .unwrap();
        let r = c.resample_1hz().unwrap();
        assert!(close(&r.time_s, &[0.0, 1.0, 2.0]));
        assert!(close(&r.speed_mps, &[1.0, 3.0, 5.0]));
        assert!(close(r.grade_pct.as_ref().unwrap(), &[0.0, 2.0, 4.0]));
    }

    #[test]
    fn one_hertz_from_zero_is_identity_and_shorter_than_1s_fails() {
        let c = Cycle::new("r", vec![0.0, 1.0, 2.0], vec![0.3, 0.1, 0.7], None, None).unwrap();
        assert_eq!(c.resample_1hz().unwrap(), c);
        let short = Cycle::new("r", vec![0.0, 0.5], vec![0.0, 1.0], None, None).unwrap();
        assert!(short.resample_1hz().is_err());
    }

    #[test]
    fn a_span_beyond_a_day_is_refused_before_allocating() {
        let mut c = Cycle::new("r", vec![0.0, 1.0], vec![1.0, 1.0], None, None).unwrap();
        c.time_s[1] = 1e12;
        let e = c.resample_1hz().unwrap_err().to_string();
        assert!(
            e.contains("cycle r sample 1") && e.contains("86400 s"),
            "{e}"
        );
    }

    #[test]
    fn shifted_1hz_grid_keeps_values_exactly() {
        let c = Cycle::new("r", vec![5.0, 6.0, 7.0], vec![0.3, 0.1, 0.7], None, None).unwrap();
        let r = c.resample_1hz().unwrap();
        assert!(close(&r.time_s, &[0.0, 1.0, 2.0]));
        assert!(close(&r.speed_mps, &c.speed_mps));
    }
}
