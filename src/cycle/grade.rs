//! Road grade from altitude.
//!
//! Grade here is the fraction dz/ds: rise per metre travelled along the road, as
//! a GPS or a SUMO trace gives it. (dz/ds = sin Γ for the road angle Γ; it
//! differs from tan Γ by less than 0.5 % of its value up to 10 % grade.)
//!
//! Altitude is differentiated against the travelled distance
//! s_i = Σ_{k≤i} ½ (v_k + v_{k−1}) (t_k − t_{k−1}). A raw difference quotient
//! would turn every step in altitude (SUMO junctions, GPS jumps) into a spike,
//! so the slope is taken from a local straight-line fit instead: for each sample
//! i, the window W_i holds the samples j with |s_j − s_i| ≤ w/2 plus, always, the
//! neighbours i−1 and i+1. The least-squares line z ≈ a + b·s over W_i has
//!
//!   b_i = Σ_j (s_j − s̄)(z_j − z̄) / Σ_j (s_j − s̄)²,
//!
//! with s̄, z̄ the window means, and b_i is the grade at i. A step of height h in
//! the middle of a window of length w becomes a bump of height ≈ 1.5·h/w instead
//! of a spike. Where the window spans no distance (Σ (s_j − s̄)² ≈ 0: the whole
//! window at standstill) the previous grade is kept (the next one at the start,
//! zero if the cycle never moves). Finally |b_i| is clipped to
//! `max_abs_grade`.
//!
//!
//! **Recorded altitude** (a cycle with the metadata line
//! `# altitude_source: recorded`, as GPS logs of real drives) first loses its
//! artefacts: the slope of every step between samples that deviates by more
//! than max(3σ, 15 %) from the median slope over ±400 m of road is replaced by
//! that median, and the altitude is rebuilt from the slopes (a Hampel filter in
//! the distance domain, see [`despike`]). Its fitted grade is then capped at
//! ±[`RECORDED_MAX_GRADE`] (within `max_abs_grade`). Altitude that is not
//! marked as recorded (synthetic roads, SUMO networks, whose steep short ramps
//! are part of the road model) is fitted as it is.

mod despike;

use super::Cycle;

/// Metadata key that names where a cycle's altitude comes from.
pub const ALTITUDE_SOURCE_KEY: &str = "altitude_source";
/// Value of [`ALTITUDE_SOURCE_KEY`] for altitude recorded on a real drive.
pub const RECORDED_ALTITUDE: &str = "recorded";
/// Cap on |grade| for recorded altitude: 25 %. Roads that cars use are at
/// most about 20 % steep over more than a few tens of metres (Alpine pass roads
/// reach 10–15 %); anything steeper after the despiking and the 30 m fit is a
/// residue of the recording.
pub const RECORDED_MAX_GRADE: f64 = 0.25;

/// Options of [`Cycle::grade_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeOptions {
    /// Length w of the smoothing window in m (centred: ±w/2). Zero or negative
    /// means the neighbours only. Default 30 m.
    pub window_m: f64,
    /// Largest |grade| as a fraction; larger values are clipped and counted.
    /// Default 0.30.
    pub max_abs_grade: f64,
}

impl Default for GradeOptions {
    fn default() -> Self {
        GradeOptions {
            window_m: 30.0,
            max_abs_grade: 0.30,
        }
    }
}

/// Grade along a cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct GradeProfile {
    /// Grade dz/ds as a fraction, one per sample.
    pub grade: Vec<f64>,
    /// Number of samples whose |grade| was clipped to `max_abs_grade`.
    pub clipped: usize,
    /// Cumulative trapezoid distance s_i in m, one per sample (s_0 = 0).
    pub distance_m: Vec<f64>,
    /// The altitude the grade was fitted to (recorded altitude despiked,
    /// other altitude as it is), m; `None` if the cycle has no altitude.
    pub altitude_m: Option<Vec<f64>>,
    /// Number of steps between altitude samples whose slope was replaced as a
    /// recording artefact.
    pub despiked: usize,
}

/// Cumulative trapezoid distance s_0 = 0, s_i = s_{i−1} + ½ (v_i + v_{i−1}) (t_i − t_{i−1}).
pub fn cumulative_distance_m(time_s: &[f64], speed_mps: &[f64]) -> Vec<f64> {
    let mut s = Vec::with_capacity(time_s.len());
    let mut total = 0.0;
    for i in 0..time_s.len() {
        if i > 0 {
            total += 0.5 * (speed_mps[i] + speed_mps[i - 1]) * (time_s[i] - time_s[i - 1]);
        }
        s.push(total);
    }
    s
}

impl Cycle {
    /// Whether the altitude is marked as recorded on a real drive
    /// (metadata `altitude_source: recorded`).
    pub fn altitude_is_recorded(&self) -> bool {
        self.metadata_value(ALTITUDE_SOURCE_KEY) == Some(RECORDED_ALTITUDE)
    }

    /// Grade per sample: from the altitude (despiked and capped if it is
    /// recorded, then a local linear fit, see the module documentation), else
    /// `grade_pct / 100`, else zeros; then clipped to ±`max_abs_grade`.
    pub fn grade_profile(&self, opts: &GradeOptions) -> GradeProfile {
        let distance_m = cumulative_distance_m(&self.time_s, &self.speed_mps);
        let recorded = self.altitude_is_recorded();
        let altitude = self.altitude_m.as_ref().map(|z| match recorded {
            true => despike::despike(&distance_m, z),
            false => despike::Despiked {
                altitude_m: z.clone(),
                replaced: 0,
            },
        });
        let raw = match (&altitude, &self.grade_pct) {
            (Some(d), _) => smoothed_slope(&distance_m, &d.altitude_m, opts.window_m),
            (None, Some(g)) => g.iter().map(|p| p / 100.0).collect(),
            (None, None) => vec![0.0; self.len()],
        };
        let cap = match recorded && altitude.is_some() {
            true => opts.max_abs_grade.min(RECORDED_MAX_GRADE),
            false => opts.max_abs_grade,
        };
        let (grade, clipped) = clip(raw, cap);
        GradeProfile {
            grade,
            clipped,
            distance_m,
            despiked: altitude.as_ref().map_or(0, |d| d.replaced),
            altitude_m: altitude.map(|d| d.altitude_m),
        }
    }
}

/// Clips |g| to `max` and counts the clipped values (a NaN `max` clips nothing).
fn clip(mut grade: Vec<f64>, max: f64) -> (Vec<f64>, usize) {
    let mut clipped = 0;
    for g in &mut grade {
        if g.abs() > max {
            *g = max.copysign(*g);
            clipped += 1;
        }
    }
    (grade, clipped)
}

/// Slope of the local least-squares line of z against s at every sample.
fn smoothed_slope(s: &[f64], z: &[f64], window_m: f64) -> Vec<f64> {
    let n = s.len();
    let half = if window_m > 0.0 { 0.5 * window_m } else { 0.0 };
    let (mut lo, mut hi) = (0, 0);
    let mut slopes = Vec::with_capacity(n);
    for i in 0..n {
        while s[lo] < s[i] - half {
            lo += 1;
        }
        while hi + 1 < n && s[hi + 1] <= s[i] + half {
            hi += 1;
        }
        let first = lo.min(i.saturating_sub(1));
        let last = hi.max((i + 1).min(n - 1));
        slopes.push(fit_slope(&s[first..=last], &z[first..=last]));
    }
    fill_gaps(slopes)
}

/// Least-squares slope b = Σ (s − s̄)(z − z̄) / Σ (s − s̄)²; `None` if the
/// samples span (almost) no distance.
fn fit_slope(s: &[f64], z: &[f64]) -> Option<f64> {
    let n = s.len() as f64;
    let s_mean = s.iter().sum::<f64>() / n;
    let z_mean = z.iter().sum::<f64>() / n;
    let (mut sxx, mut sxz) = (0.0, 0.0);
    for (si, zi) in s.iter().zip(z) {
        let ds = si - s_mean;
        sxx += ds * ds;
        sxz += ds * (zi - z_mean);
    }
    (sxx > 1e-9).then(|| sxz / sxx)
}

/// Replaces `None` by the previous value (by the first value at the start, by 0
/// if there is none).
fn fill_gaps(slopes: Vec<Option<f64>>) -> Vec<f64> {
    let first = slopes.iter().flatten().next().copied().unwrap_or(0.0);
    let mut last = first;
    slopes
        .into_iter()
        .map(|b| {
            last = b.unwrap_or(last);
            last
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Constant 10 m/s at 1 Hz with the given altitude function of distance.
    fn cycle_with_altitude(n: usize, z: impl Fn(f64) -> f64) -> Cycle {
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let alt = t.iter().map(|&ti| z(10.0 * ti)).collect();
        Cycle::new("g", t, vec![10.0; n], Some(alt), None).unwrap()
    }

    #[test]
    fn constant_slope_gives_that_grade() {
        let c = cycle_with_altitude(100, |s| 400.0 + 0.07 * s);
        let p = c.grade_profile(&GradeOptions::default());
        assert!(
            p.grade.iter().all(|g| (g - 0.07).abs() < 1e-6),
            "{:?}",
            p.grade
        );
        assert_eq!(p.clipped, 0);
        assert!((p.distance_m[99] - 990.0).abs() < 1e-9);
    }

    #[test]
    fn altitude_step_is_smoothed_below_bound() {
        // A 1 m step between s = 490 and 500 m: the raw slope there is 10 %.
        let c = cycle_with_altitude(100, |s| if s < 495.0 { 200.0 } else { 201.0 });
        let p = c.grade_profile(&GradeOptions::default());
        let max = p.grade.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        // Continuous estimate 1.5·h/w = 5 %; the discrete window holds 3-4 samples.
        assert!(max < 0.06, "max grade {max}");
        assert!(max > 0.02, "the step must still show: {max}");
    }

    #[test]
    fn clipping_is_counted() {
        let c = cycle_with_altitude(20, |s| 0.5 * s);
        let p = c.grade_profile(&GradeOptions::default());
        assert_eq!(p.clipped, 20);
        assert!(p.grade.iter().all(|g| (g - 0.30).abs() < 1e-12));
        let g = Cycle::new(
            "g",
            vec![0.0, 1.0],
            vec![1.0; 2],
            None,
            Some(vec![-40.0, 5.0]),
        )
        .unwrap();
        let p = g.grade_profile(&GradeOptions::default());
        assert_eq!(p.clipped, 1);
        assert!((p.grade[0] + 0.30).abs() < 1e-12 && (p.grade[1] - 0.05).abs() < 1e-12);
    }

    #[test]
    fn only_recorded_altitude_is_despiked_and_capped() {
        // 5 % road at 10 m/s with a +15 m plateau over 80 m.
        let plateau = |s: f64| {
            0.05 * s
                + if (400.0..480.0).contains(&s) {
                    15.0
                } else {
                    0.0
                }
        };
        let plain = cycle_with_altitude(100, plateau);
        let recorded = plain
            .clone()
            .with_metadata(ALTITUDE_SOURCE_KEY, RECORDED_ALTITUDE);
        assert!(recorded.altitude_is_recorded() && !plain.altitude_is_recorded());
        let opts = GradeOptions::default();
        let max = |p: &GradeProfile| p.grade.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        let (a, b) = (plain.grade_profile(&opts), recorded.grade_profile(&opts));
        assert_eq!((a.despiked, b.despiked), (0, 2));
        assert!(max(&a) > 0.25, "{}", max(&a));
        assert!(
            b.grade.iter().all(|g| (g - 0.05).abs() < 1e-9),
            "{:?}",
            b.grade
        );
        let z = b.altitude_m.unwrap();
        assert!((z[45] - 0.05 * 450.0).abs() < 1e-9, "{}", z[45]);
        // A steady 28 % is clipped to 25 % only when recorded.
        let steep = cycle_with_altitude(30, |s| 0.28 * s);
        assert_eq!(steep.grade_profile(&opts).clipped, 0);
        let steep = steep.with_metadata(ALTITUDE_SOURCE_KEY, RECORDED_ALTITUDE);
        let p = steep.grade_profile(&opts);
        assert_eq!((p.clipped, max(&p)), (30, RECORDED_MAX_GRADE));
    }

    #[test]
    fn standstill_keeps_previous_grade() {
        // Drive 5 s up a 4 % slope, stand 100 s, drive on. With no window only
        // the neighbours are fitted, which share s during the stop.
        let mut t = Vec::new();
        let mut v = Vec::new();
        for i in 0..120 {
            t.push(i as f64);
            v.push(if (5..105).contains(&i) { 0.0 } else { 4.0 });
        }
        let s = cumulative_distance_m(&t, &v);
        let z: Vec<f64> = s.iter().map(|s| 0.04 * s).collect();
        let c = Cycle::new("g", t, v, Some(z), None).unwrap();
        for window_m in [30.0, 0.0] {
            let opts = GradeOptions {
                window_m,
                ..GradeOptions::default()
            };
            let p = c.grade_profile(&opts);
            assert!(
                p.grade.iter().all(|g| (g - 0.04).abs() < 1e-9),
                "{:?}",
                p.grade
            );
        }
    }

    #[test]
    fn no_motion_and_no_profile_give_zero_grade() {
        let c = Cycle::new(
            "g",
            vec![0.0, 1.0, 2.0],
            vec![0.0; 3],
            Some(vec![1.0, 2.0, 3.0]),
            None,
        )
        .unwrap();
        let zero = |c: &Cycle| {
            let p = c.grade_profile(&GradeOptions::default());
            p.grade.len() == c.len() && p.grade.iter().all(|g| g.abs() < 1e-12)
        };
        assert!(zero(&c));
        let flat = Cycle::new("g", vec![0.0, 1.0], vec![3.0; 2], None, None).unwrap();
        assert!(zero(&flat));
    }
}
