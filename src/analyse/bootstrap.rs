//! The percentile bootstrap and the mission count a confidence interval needs.
//!
//! A bootstrap resample draws n values with replacement from the n observed
//! ones; over B resamples the statistic θ*_b is computed, and the 95 %
//! percentile interval is [θ*_(2.5 %), θ*_(97.5 %)] (Efron & Tibshirani
//! 1993, §13.3), the quantiles taken as [`percentile`] does. Resamples are
//! drawn by ChaCha8 seeded from the user's seed and the name of the group,
//! so every group has its own stream and the result does not depend on the
//! order or the threads the groups are computed in.

use crate::fsutil::fnv1a64;
use crate::report::tables::percentile;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The normal quantile of a two-sided 95 % interval, z₀.₉₇₅.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// How a bootstrap is run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BootstrapSettings {
    /// Resamples B.
    pub resamples: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// Coverage of the interval (0.95).
    pub confidence: f64,
}

impl BootstrapSettings {
    /// The random stream of the group `name`: ChaCha8 seeded with
    /// seed ⊕ FNV-1a(name).
    pub fn rng(&self, name: &str) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(self.seed ^ fnv1a64(name.as_bytes()))
    }

    /// The (lower, upper) quantile levels of the interval, (1 ∓ c)/2.
    pub fn levels(&self) -> (f64, f64) {
        let a = (1.0 - self.confidence) / 2.0;
        (a, 1.0 - a)
    }
}

/// Indices of one resample of n items: n draws with replacement.
pub fn resample_indices(rng: &mut ChaCha8Rng, n: usize, out: &mut Vec<usize>) {
    out.clear();
    out.extend((0..n).map(|_| rng.gen_range(0..n as u64) as usize));
}

/// The percentile interval of the sorted bootstrap replicates `theta`:
/// (θ*_(α/2), θ*_(1−α/2)); NaN when there are none.
pub fn percentile_interval(theta: &mut [f64], s: &BootstrapSettings) -> (f64, f64) {
    theta.sort_by(f64::total_cmp);
    let (lo, hi) = s.levels();
    (percentile(theta, lo), percentile(theta, hi))
}

/// The percentile-bootstrap interval of the mean of `values` for the group
/// `name`; NaN for fewer than 2 values.
pub fn mean_interval(values: &[f64], name: &str, s: &BootstrapSettings) -> (f64, f64) {
    let n = values.len();
    if n < 2 || s.resamples == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = s.rng(name);
    let mut idx = Vec::with_capacity(n);
    let mut means: Vec<f64> = (0..s.resamples)
        .map(|_| {
            resample_indices(&mut rng, n, &mut idx);
            idx.iter().map(|&i| values[i]).sum::<f64>() / n as f64
        })
        .collect();
    percentile_interval(&mut means, s)
}

/// The missions that give a 95 % interval of the mean of half-width `h`
/// for a KPI of standard deviation `s` (same unit):
/// n = ⌈(z₀.₉₇₅·s/h)²⌉, from the normal approximation h = z·s/√n; None when
/// s is not finite or h is not positive.
pub fn needed_missions(std: f64, half_width: f64) -> Option<u64> {
    if !std.is_finite() || half_width.is_nan() || half_width <= 0.0 {
        return None;
    }
    Some(((Z_95 * std / half_width).powi(2)).ceil().max(1.0) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(resamples: usize, seed: u64) -> BootstrapSettings {
        BootstrapSettings {
            resamples,
            seed,
            confidence: 0.95,
        }
    }

    /// n draws of N(μ, σ²) by Box–Muller.
    fn normal_sample(n: usize, mu: f64, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let (u1, u2): (f64, f64) = (1.0 - rng.gen::<f64>(), rng.gen());
                let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                mu + sigma * z
            })
            .collect()
    }

    #[test]
    fn mean_interval_of_a_normal_sample_is_mean_plus_minus_z_s_over_root_n() {
        // 1000 draws of N(3, 2²): the interval must be x̄ ± 1.96·s/√n to 7 %
        // of its half-width, centred on x̄ to 5 % of it, and x̄ within
        // 4·σ/√n = 0.25 of 3.
        let n = 1000;
        let v = normal_sample(n, 3.0, 2.0, 5);
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        let expected = Z_95 * sd / (n as f64).sqrt();
        let (lo, hi) = mean_interval(&v, "normal", &settings(4000, 7));
        let half = 0.5 * (hi - lo);
        assert!((half / expected - 1.0).abs() < 0.07, "{half} vs {expected}");
        assert!(
            (0.5 * (lo + hi) - mean).abs() < 0.05 * expected,
            "[{lo}, {hi}]"
        );
        assert!((mean - 3.0).abs() < 0.25, "{mean}");
    }

    #[test]
    fn the_interval_covers_the_true_mean_about_95_percent_of_the_time() {
        // 300 samples of 40 from an exponential distribution (mean 1), drawn
        // by inversion; the percentile interval's coverage is known to be a
        // little below nominal for skewed data at n = 40 (about 0.93).
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let s = settings(1000, 3);
        let covered = (0..300)
            .filter(|k| {
                let v: Vec<f64> = (0..40).map(|_| -(1.0 - rng.gen::<f64>()).ln()).collect();
                let (lo, hi) = mean_interval(&v, &format!("exp{k}"), &s);
                lo <= 1.0 && 1.0 <= hi
            })
            .count();
        let share = covered as f64 / 300.0;
        assert!((0.88..=0.98).contains(&share), "coverage {share}");
    }

    #[test]
    fn same_seed_same_interval_other_seed_other_interval() {
        let v: Vec<f64> = (0..50).map(|i| ((i * 37) % 11) as f64).collect();
        let a = mean_interval(&v, "g", &settings(500, 1));
        assert_eq!(a, mean_interval(&v, "g", &settings(500, 1)));
        assert_ne!(a, mean_interval(&v, "g", &settings(500, 2)));
        assert_ne!(a, mean_interval(&v, "h", &settings(500, 1)));
        assert!(mean_interval(&[1.0], "g", &settings(500, 1)).0.is_nan());
    }

    #[test]
    fn needed_missions_is_z_s_over_h_squared_rounded_up() {
        // (1.96·5/1)² = 96.04 → 97
        assert_eq!(needed_missions(5.0, 1.0), Some(97));
        // (1.96·10/0.5)² = 1536.6 → 1537
        assert_eq!(needed_missions(10.0, 0.5), Some(1537));
        assert_eq!(needed_missions(0.0, 1.0), Some(1));
        assert_eq!(needed_missions(f64::NAN, 1.0), None);
        assert_eq!(needed_missions(1.0, 0.0), None);
    }
}
