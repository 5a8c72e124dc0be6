//! Removal of altitude artefacts: a Hampel filter on the slope between
//! samples, in the distance domain.
//!
//! Recorded GPS altitude has short drop-and-recover artefacts: tens of metres
//! away from the road and back within a few seconds, or a plateau held for
//! ~100 m. Their edges are far steeper than the road around them; a slope
//! fitted over 30 m turns them into grades of 30–50 %. In the slope domain an
//! artefact is a pair of opposite outliers, while a road's crest, valley or
//! change of grade is a step that a median keeps. So:
//!
//! 1. Every moving step j (s_{j+1} > s_j) has the slope q_j = (z_{j+1} − z_j) /
//!    (s_{j+1} − s_j), the weight w_j = s_{j+1} − s_j and the midpoint c_j.
//! 2. The reference slope is the w-weighted median over a centred window,
//!    m_j = median_w{q_k : |c_k − c_j| ≤ h_j}, h_j = min(H, c_j − s_0, s_N − c_j)
//!    (H = [`DESPIKE_HALF_WINDOW_M`]; the window is cut symmetrically at the ends).
//! 3. The robust spread is σ_j = 1.4826 · median_w{|q_k − m_k|} over the same window.
//! 4. A step with |q_j − m_j| > max(k·σ_j, q_min) is an artefact and gets the
//!    slope m_j (k = [`DESPIKE_K`], q_min = [`DESPIKE_MIN_DEVIATION`]).
//! 5. The altitude is rebuilt from z_0 with the kept and replaced slopes:
//!    z'_{j+1} = z'_j + q'_j·w_j (z'_{j+1} − z'_j = z_{j+1} − z_j at standstill).
//!
//! A plateau loses both edges and so the whole offset; a dip likewise. Steps
//! deviating less than q_min from the median slope around them are never
//! touched, so a road whose slope stays within 15 % of its local median (a
//! straight road, a crest or valley between two grades, a short ramp on the
//! flat) keeps its altitude exactly. Short steep ramps right after a descent,
//! as SUMO's Monaco network has, do deviate by more; the grade step therefore
//! applies this filter to recorded altitude only. Where an edge is only partly
//! replaced, the altitude after it keeps a constant offset (the grade does not
//! change).

/// Half-length H of the distance window of the reference slope, m (longer
/// than twice the longest artefact seen in the recordings, about 250 m).
pub const DESPIKE_HALF_WINDOW_M: f64 = 400.0;
/// Hampel's k: deviations beyond k robust standard deviations are artefacts.
pub const DESPIKE_K: f64 = 3.0;
/// Smallest deviation of a step's slope from the reference slope that counts
/// as an artefact (fraction): 15 %, steeper than any change of grade a car
/// road makes from one second to the next.
pub const DESPIKE_MIN_DEVIATION: f64 = 0.15;
/// σ = MAD_FACTOR · median absolute deviation for normally distributed noise.
const MAD_FACTOR: f64 = 1.4826;

/// Altitude with the artefacts' slopes replaced.
pub struct Despiked {
    /// Altitude per sample, m.
    pub altitude_m: Vec<f64>,
    /// Number of steps whose slope was replaced.
    pub replaced: usize,
}

/// One moving step between two samples.
struct Step {
    /// Index of its first sample.
    first: usize,
    /// Midpoint c, m.
    centre_m: f64,
    /// Length w, m.
    length_m: f64,
    /// Slope q.
    slope: f64,
}

/// Despikes `z` (one value per sample) along the travelled distance `s`
/// (non-decreasing, one value per sample). Returns `z` itself when no step is
/// an artefact.
pub fn despike(s: &[f64], z: &[f64]) -> Despiked {
    let steps: Vec<Step> = (0..s.len().saturating_sub(1))
        .filter(|&j| s[j + 1] > s[j])
        .map(|j| Step {
            first: j,
            centre_m: 0.5 * (s[j] + s[j + 1]),
            length_m: s[j + 1] - s[j],
            slope: (z[j + 1] - z[j]) / (s[j + 1] - s[j]),
        })
        .collect();
    let (start, end) = (s[0], s[s.len() - 1]);
    let slopes: Vec<f64> = steps.iter().map(|st| st.slope).collect();
    let reference = windowed_median(&steps, &slopes, start, end);
    let deviation: Vec<f64> = slopes
        .iter()
        .zip(&reference)
        .map(|(q, m)| (q - m).abs())
        .collect();
    let spread = windowed_median(&steps, &deviation, start, end);
    let mut rise: Vec<f64> = z.windows(2).map(|w| w[1] - w[0]).collect();
    let mut replaced = 0;
    for (k, st) in steps.iter().enumerate() {
        let bound = (DESPIKE_K * MAD_FACTOR * spread[k]).max(DESPIKE_MIN_DEVIATION);
        if deviation[k] > bound {
            rise[st.first] = reference[k] * st.length_m;
            replaced += 1;
        }
    }
    if replaced == 0 {
        return Despiked {
            altitude_m: z.to_vec(),
            replaced,
        };
    }
    let mut altitude_m = Vec::with_capacity(z.len());
    altitude_m.push(z[0]);
    for r in rise {
        altitude_m.push(altitude_m[altitude_m.len() - 1] + r);
    }
    Despiked {
        altitude_m,
        replaced,
    }
}

/// For every step k, the length-weighted median of `values` over the steps
/// whose centre lies within h_k = min(H, c_k − start, end − c_k) of c_k. Both
/// window ends c_k ∓ h_k are non-decreasing in c_k, so two cursors suffice.
fn windowed_median(steps: &[Step], values: &[f64], start: f64, end: f64) -> Vec<f64> {
    let (mut lo, mut hi) = (0, 0);
    let mut window: Vec<(f64, f64)> = Vec::new();
    steps
        .iter()
        .enumerate()
        .map(|(k, st)| {
            let h = DESPIKE_HALF_WINDOW_M
                .min(st.centre_m - start)
                .min(end - st.centre_m);
            while steps[lo].centre_m < st.centre_m - h {
                lo += 1;
            }
            hi = hi.max(k);
            while hi + 1 < steps.len() && steps[hi + 1].centre_m <= st.centre_m + h {
                hi += 1;
            }
            window.clear();
            window.extend((lo..=hi).map(|i| (values[i], steps[i].length_m)));
            weighted_median(&mut window)
        })
        .collect()
}

/// Lowest value whose cumulative weight reaches half the total (the window
/// always holds its own step, of positive weight).
fn weighted_median(pairs: &mut [(f64, f64)]) -> f64 {
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half = 0.5 * pairs.iter().map(|p| p.1).sum::<f64>();
    let mut acc = 0.0;
    for &(value, weight) in pairs.iter() {
        acc += weight;
        if acc >= half {
            return value;
        }
    }
    pairs[pairs.len() - 1].0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples every `ds` m along a road of `n` samples with altitude z(s).
    fn road(n: usize, ds: f64, z: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let s: Vec<f64> = (0..n).map(|i| i as f64 * ds).collect();
        let alt = s.iter().map(|&s| z(s)).collect();
        (s, alt)
    }

    #[test]
    fn roads_without_artefacts_are_unchanged() {
        for ds in [7.0, 19.4, 36.0] {
            let (s, z) = road(400, ds, |s| 1000.0 + 0.085 * s);
            let d = despike(&s, &z);
            assert_eq!((d.replaced, &d.altitude_m), (0, &z));
            // A sharp crest (+12 % then −12 %) and a short 14 % ramp on the flat.
            let top = 200.0 * ds;
            let (s, z) = road(400, ds, |s| 500.0 - 0.12 * (s - top).abs());
            assert_eq!(despike(&s, &z).replaced, 0, "crest, ds = {ds}");
            let (s, z) = road(400, ds, |s| 0.14 * (s - top).clamp(0.0, 100.0));
            assert_eq!(despike(&s, &z).replaced, 0, "ramp, ds = {ds}");
        }
    }

    #[test]
    fn plateau_and_dip_artefacts_are_removed() {
        // 5 % slope sampled every 12 m; a +18 m plateau over 108 m and a −40 m
        // dip over 36 m further on.
        let (s, mut z) = road(300, 12.0, |s| 400.0 + 0.05 * s);
        let clean = z.clone();
        for zi in &mut z[100..109] {
            *zi += 18.0;
        }
        for zi in &mut z[200..203] {
            *zi -= 40.0;
        }
        let d = despike(&s, &z);
        assert_eq!(d.replaced, 4);
        let worst = d
            .altitude_m
            .iter()
            .zip(&clean)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(worst < 1e-9, "largest error after despiking {worst} m");
    }

    #[test]
    fn standstill_keeps_its_altitude_steps() {
        // Stand still at s = 600 m for 20 samples while the GPS drifts 2 m, with
        // a +10 m jump over one 12 m step afterwards.
        let mut s: Vec<f64> = (0..51).map(|i| i as f64 * 12.0).collect();
        s.extend(std::iter::repeat_n(600.0, 20));
        s.extend((1..50).map(|i| 600.0 + i as f64 * 12.0));
        let mut z: Vec<f64> = s.iter().map(|s| 300.0 + 0.02 * s).collect();
        for (k, zi) in z[51..].iter_mut().enumerate() {
            *zi += 0.1 * (k + 1).min(20) as f64;
        }
        let drift = z[70] - z[50];
        for zi in &mut z[80..] {
            *zi += 10.0;
        }
        let d = despike(&s, &z);
        assert_eq!(d.replaced, 1);
        assert!((d.altitude_m[70] - d.altitude_m[50] - drift).abs() < 1e-9);
        let rise = d.altitude_m[81] - d.altitude_m[79];
        assert!((rise - 0.02 * 24.0).abs() < 1e-9, "rise {rise}");
    }

    #[test]
    fn motionless_cycles_are_returned_as_they_are() {
        let z = vec![1.0, 50.0, 2.0];
        let d = despike(&[0.0, 0.0, 0.0], &z);
        assert_eq!((d.replaced, d.altitude_m), (0, z));
    }
}
