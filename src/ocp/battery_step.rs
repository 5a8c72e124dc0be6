//! The SoC step of the DP transition (MODEL.md §8, paper eqs. 19–20) with
//! the battery constants precomputed for the backward pass's hot loop.
//!
//! ```text
//! SoC' = SoC − I_b·Δt/Q,   I_b = (V_oc − √(V_oc² − 4R·P_b))/(2R),   V_oc = α·SoC + β
//! ```
//!
//! The constants are folded (4R, 1/(2R), Δt/Q), so SoC' may differ from
//! [`Battery::next_soc`] in the last bits (within 10⁻¹⁵ on the default
//! battery; tested).

use crate::components::Battery;
use crate::dp::lanes::windows;

/// Battery constants of the transition.
#[derive(Clone, Copy, Debug)]
pub(super) struct BatteryStep {
    alpha: f64,
    beta: f64,
    four_r: f64,
    inv_two_r: f64,
    dt_over_q: f64,
    i_min: f64,
    i_max: f64,
}

impl BatteryStep {
    pub(super) fn new(b: &Battery, dt: f64) -> Self {
        Self {
            alpha: b.voc_slope_v,
            beta: b.voc_offset_v,
            four_r: 4.0 * b.resistance_ohm,
            inv_two_r: 0.5 / b.resistance_ohm,
            dt_over_q: dt / b.capacity_c(),
            i_min: b.current_min_a,
            i_max: b.current_max_a,
        }
    }

    /// SoC' for a power already within the power limits (as
    /// [`Battery::next_soc`], see the module docs); None where infeasible.
    #[inline(always)]
    pub(super) fn next(&self, p: f64, soc: f64) -> Option<f64> {
        let n = self.next_or_nan(p, soc);
        (!n.is_nan()).then_some(n)
    }

    /// [`BatteryStep::next`] without a branch, NaN where infeasible (the
    /// form the loops below vectorise).
    #[inline(always)]
    pub(super) fn next_or_nan(&self, p: f64, soc: f64) -> f64 {
        let v = self.alpha * soc + self.beta;
        let disc = v * v - self.four_r * p;
        let i = (v - disc.max(0.0).sqrt()) * self.inv_two_r;
        let ok = disc >= 0.0 && i >= self.i_min && i <= self.i_max;
        if ok {
            soc - i * self.dt_over_q
        } else {
            f64::NAN
        }
    }

    /// [`BatteryStep::next_or_nan`] of every power at one SoC.
    #[inline(always)]
    pub(super) fn next_from(&self, soc: f64, powers: &[f64], next: &mut [f64]) {
        for (&p, n) in powers.iter().zip(next.iter_mut()) {
            *n = self.next_or_nan(p, soc);
        }
    }

    /// [`BatteryStep::next_or_nan`] of one power at a batch of SoCs, over
    /// their [`windows`] (a SoC done twice gives the same SoC').
    #[inline(always)]
    pub(super) fn next_batch(&self, p: f64, states: &[f64], next: &mut [f64]) {
        for w in windows(states.len().min(next.len())) {
            for (&x, n) in states[w.clone()].iter().zip(&mut next[w]) {
                *n = self.next_or_nan(p, x);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_follows_the_battery_model_over_its_operating_range() {
        let b = Battery::default();
        let step = BatteryStep::new(&b, 1.0);
        let (mut worst_i, mut worst_soc, mut feasible) = (0.0f64, 0.0f64, 0);
        for ip in 0..=400 {
            let p = b.power_min_w + (b.power_max_w - b.power_min_w) * ip as f64 / 400.0;
            for is in 0..=100 {
                let soc = b.soc_min + (b.soc_max - b.soc_min) * is as f64 / 100.0;
                let (exact, ours) = (b.next_soc(p, soc, 1.0), step.next(p, soc));
                assert_eq!(exact.is_some(), ours.is_some(), "P {p} W, SoC {soc}");
                if let (Some(e), Some(o), Some(i)) = (exact, ours, b.current(p, soc)) {
                    worst_soc = worst_soc.max((e - o).abs());
                    worst_i = worst_i.max((i - (soc - o) / step.dt_over_q).abs());
                    feasible += 1;
                }
            }
        }
        assert!(feasible > 10_000, "{feasible} feasible points");
        assert!(worst_soc <= 1e-15, "SoC off by {worst_soc:e}");
        assert!(worst_i <= 1e-9, "current off by {worst_i:e} A");
    }
}
