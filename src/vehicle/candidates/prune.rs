//! Dominance pruning of one stage's candidates: a candidate is dropped when
//! another is no worse in all three of battery power P_b, ṁ_H2 and ṁ_NOx.

use super::Cand;

/// Candidates not dominated in (P_b, H2, NOx), sorted by P_b ascending
/// (all three finite). `a` dominates `b` when it is no worse in all three
/// (so of equal candidates the first in P_b, H2, NOx order is kept).
///
/// After the sort every kept candidate has P_b no higher than the next
/// one, so only (H2, NOx) decides: x is dominated when some kept k has
/// k.h2 ≤ x.h2 and k.nox ≤ x.nox. The kept candidates' two-dimensional
/// Pareto staircase (H2 rising, NOx falling) answers that by bisection:
/// O(n log n) instead of O(n²).
pub(super) fn pareto_3d(mut c: Vec<Cand>) -> Vec<Cand> {
    sort_by_power_h2_nox(&mut c);
    let mut kept: Vec<Cand> = Vec::with_capacity(c.len());
    let mut stairs = Staircase::default();
    for x in c {
        if !stairs.dominates(x.h2, x.nox) {
            stairs.insert(x.h2, x.nox);
            kept.push(x);
        }
    }
    kept
}

/// Sorts by P_b, then H2, then NOx (the order in which dominance is decided).
fn sort_by_power_h2_nox(c: &mut [Cand]) {
    c.sort_by(|a, b| {
        a.p.total_cmp(&b.p)
            .then(a.h2.total_cmp(&b.h2))
            .then(a.nox.total_cmp(&b.nox))
    });
}

/// The (H2, NOx) points not dominated by one another, by H2 ascending
/// (so NOx descending).
#[derive(Default)]
struct Staircase {
    points: Vec<(f64, f64)>,
}

impl Staircase {
    /// Whether some point has h2' ≤ h2 and nox' ≤ nox: the one with the
    /// largest h2' ≤ h2 has the lowest NOx of those.
    fn dominates(&self, h2: f64, nox: f64) -> bool {
        let i = self.points.partition_point(|&(h, _)| h <= h2);
        i > 0 && self.points[i - 1].1 <= nox
    }

    /// Adds a point no point dominates, dropping the points it dominates.
    fn insert(&mut self, h2: f64, nox: f64) {
        let i = self.points.partition_point(|&(h, _)| h < h2);
        let end = i + self.points[i..].partition_point(|&(_, n)| n >= nox);
        self.points.splice(i..end, [(h2, nox)]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::architecture::Mode;
    use crate::vehicle::candidates::Control;
    use proptest::prelude::*;

    /// The O(n²) definition: x is kept when no earlier candidate (in the
    /// sorted order) is no worse in P_b, H2 and NOx.
    fn pareto_brute(mut c: Vec<Cand>) -> Vec<Cand> {
        sort_by_power_h2_nox(&mut c);
        let mut kept: Vec<Cand> = Vec::new();
        for x in c {
            if !kept
                .iter()
                .any(|k| k.p <= x.p && k.h2 <= x.h2 && k.nox <= x.nox)
            {
                kept.push(x);
            }
        }
        kept
    }

    fn cand(p: i8, h2: i8, nox: i8) -> Cand {
        // Small integer grids make ties and duplicates common.
        Cand {
            p: f64::from(p) * 1e3,
            h2: f64::from(h2) * 0.1,
            nox: f64::from(nox) * 1e-3,
            ctl: Control {
                mode: Mode::Electric,
                engine_speed_radps: 0.0,
                engine_torque_nm: 0.0,
                motor_torque_nm: 0.0,
                generator_torque_nm: 0.0,
                brake_torque_nm: 0.0,
            },
        }
    }

    proptest! {
        #[test]
        fn staircase_pruning_equals_the_quadratic_definition(
            pts in proptest::collection::vec((-5i8..5, 0i8..8, 0i8..8), 0..120)
        ) {
            let c: Vec<Cand> = pts.iter().map(|&(p, h, n)| cand(p, h, n)).collect();
            let key = |v: &[Cand]| v.iter().map(|c| (c.p, c.h2, c.nox)).collect::<Vec<_>>();
            prop_assert_eq!(key(&pareto_3d(c.clone())), key(&pareto_brute(c)));
        }
    }
}
