//! The next weight of a search for NOx(λ_N) = target (S▲, S⁻⁻) between two
//! neighbouring points a < b of a front whose NOx brackets the target
//! (NOx_a > target ≥ NOx_b).
//!
//! NOx falls with λ_N roughly as a power law, so a step is the secant of
//! ln NOx over ln λ_N:
//!
//! ```text
//! ln λ = ln λ_a + f·(ln λ_b − ln λ_a),   f = (ln NOx_a − ln target)/(ln NOx_a − ln NOx_b) ∈ [0.05, 0.95]
//! ```
//!
//! A secant stalls when one end is held (NOx jumps across the target: the
//! front has a gap there), so the step after one that did not halve the
//! bracket takes its midpoint in ln λ_N (f = ½): the bracket at least halves
//! every second step. A bracket that starts at λ_N = 0 (S★) steps to
//! λ_b/[`LADDER_STEP`].

use super::{LADDER_STEP, NOX_FLOOR_G};
use crate::ocp::OperatingPoint;

/// Share of the bracket a secant step keeps at least on either side.
const SECANT_CLAMP: f64 = 0.05;

/// The state of one search: the width (in ln λ_N) of the bracket its last step cut.
pub(super) struct Bracketing {
    last_width: f64,
}

impl Bracketing {
    pub(super) fn new() -> Self {
        Bracketing {
            last_width: f64::INFINITY,
        }
    }

    /// The weight to solve next inside the bracket (a, b) (see the module docs).
    pub(super) fn next(&mut self, a: &OperatingPoint, b: &OperatingPoint, target: f64) -> f64 {
        if a.weight <= 0.0 {
            return b.weight / LADDER_STEP;
        }
        let (la, lb) = (a.weight.ln(), b.weight.ln());
        let width = lb - la;
        let stalled = width > 0.5 * self.last_width;
        self.last_width = width;
        let f = if stalled {
            0.5
        } else {
            let ln = |nox: f64| nox.max(NOX_FLOOR_G).ln();
            let f = (ln(a.nox_g) - ln(target)) / (ln(a.nox_g) - ln(b.nox_g));
            if f.is_nan() {
                0.5
            } else {
                f.clamp(SECANT_CLAMP, 1.0 - SECANT_CLAMP)
            }
        };
        (la + f * width).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(weight: f64, nox_g: f64) -> OperatingPoint {
        OperatingPoint {
            weight,
            h2_g: 0.0,
            nox_g,
            final_soc: 0.7,
            j0_g: 0.0,
            forward_cost_g: 0.0,
            choices: Vec::new(),
            transitions: 0,
        }
    }

    /// NOx = 10·λ^-1.5: one secant step in ln–ln lands on the target.
    #[test]
    fn a_power_law_is_solved_in_one_step() {
        let nox = |w: f64| 10.0 * w.powf(-1.5);
        let (a, b) = (point(1.0, nox(1.0)), point(64.0, nox(64.0)));
        let w = Bracketing::new().next(&a, &b, 0.1);
        assert!((nox(w) / 0.1 - 1.0).abs() < 1e-9, "NOx {} at λ {w}", nox(w));
    }

    /// NOx jumps across the target at λ = 3: the held end forces midpoints,
    /// so the bracket is below 0.1 % wide within 30 steps.
    #[test]
    fn a_jump_across_the_target_is_bracketed_by_halving() {
        let nox = |w: f64| if w < 3.0 { 2.0 } else { 0.5 };
        let (mut a, mut b) = (point(1.0, 2.0), point(100.0, 0.5));
        let mut search = Bracketing::new();
        let mut steps = 0;
        while b.weight / a.weight >= 1.001 {
            let w = search.next(&a, &b, 1.9);
            assert!(
                w > a.weight && w < b.weight,
                "step {w} outside ({}, {})",
                a.weight,
                b.weight
            );
            if nox(w) > 1.9 {
                a = point(w, nox(w));
            } else {
                b = point(w, nox(w));
            }
            steps += 1;
            assert!(
                steps <= 30,
                "bracket ({}, {}) after 30 steps",
                a.weight,
                b.weight
            );
        }
        assert!(a.weight < 3.0 && b.weight >= 3.0);
    }

    #[test]
    fn a_bracket_from_the_h2_optimum_steps_down_the_ladder() {
        let w = Bracketing::new().next(&point(0.0, 5.0), &point(8.0, 1.0), 2.0);
        assert_eq!(w, 8.0 / LADDER_STEP);
    }
}
