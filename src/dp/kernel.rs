//! The backward pass's hot loop, J_k(x_i) = min_c [g_k(x_i, c) + Ĩ[J_k+1](f_k(x_i, c))]
//! over a slice of grid states, compiled for the widest vector unit the CPU has:
//! for one problem, and for a [`Family`](super::family::Family) of problems
//! that share f_k (each next state computed once for every member).
//!
//! The same source is compiled three times: for AVX-512, for AVX2 and for the
//! x86-64 baseline (SSE2); the choice is made once per call from the CPU's
//! features. The results are bit-identical: only additions, multiplications,
//! square roots and comparisons are used, which IEEE 754 rounds the same at
//! every vector width, and floating-point contraction into fused
//! multiply-adds is never enabled by the compiler.

use super::grid::StateGrid;
use super::problem::Transition;
use super::problem::{BatchCost, SharedStage, Stage};
pub(super) use super::row::Target;
use super::row::{accumulate, accumulate_shared, Row};
#[cfg(target_arch = "x86_64")]
use super::scan::best_dpm_avx512;
use super::scan::{best_dpm, best_in_row_any};

/// The vector units the hot loop is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Unit {
    Avx512,
    Avx2,
    Baseline,
}

/// The widest unit this CPU has every feature of (detected once, then cached by std).
pub(super) fn unit() -> Unit {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx512dq") && has!("avx512vl") && has!("avx2") {
            return Unit::Avx512;
        }
        if has!("avx2") {
            return Unit::Avx2;
        }
    }
    Unit::Baseline
}

/// The copy of the hot loop this CPU runs: `"avx512"`, `"avx2"` or `"baseline"`.
pub fn vector_width() -> &'static str {
    match unit() {
        Unit::Avx512 => "avx512",
        Unit::Avx2 => "avx2",
        Unit::Baseline => "baseline",
    }
}

/// Defines `$name`, which runs `$body` (an `#[inline(always)]` loop)
/// compiled for the CPU's widest unit: `$avx512` and `$avx2` are copies of
/// it compiled with those target features, picked by [`unit`].
macro_rules! dispatched {
    (
        $(#[$doc:meta])*
        fn $name:ident<S: $bound:path>($($arg:ident: $ty:ty),*) $(-> $ret:ty)?
            = $body:ident in $avx512:ident, $avx2:ident
    ) => {
        $(#[$doc])*
        pub(super) fn $name<S: $bound>($($arg: $ty),*) $(-> $ret)? {
            match unit() {
                // SAFETY: unit() found every feature this copy is compiled with.
                #[cfg(target_arch = "x86_64")]
                Unit::Avx512 => unsafe { $avx512($($arg),*) },
                // SAFETY: as above.
                #[cfg(target_arch = "x86_64")]
                Unit::Avx2 => unsafe { $avx2($($arg),*) },
                _ => $body($($arg),*),
            }
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
        unsafe fn $avx512<S: $bound>($($arg: $ty),*) $(-> $ret)? {
            $body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,avx")]
        unsafe fn $avx2<S: $bound>($($arg: $ty),*) $(-> $ret)? {
            $body($($arg),*)
        }
    };
}

dispatched! {
    /// out_i = min_c [g(x_i, c) + Ĩ[J_k+1](f(x_i, c))] for the grid states
    /// `states` = grid points `first..first + states.len()`.
    fn min_over_candidates<S: Stage>(stage: &S, next: &Row, first: usize, states: &[f64], out: &mut [f64])
        = min_over_candidates_any in min_over_candidates_avx512, min_over_candidates_avx2
}

dispatched! {
    /// For every target m: out_i = min_c [g_m(c) + Ĩ[J_m,k+1](f_k(x_i, c))] over
    /// the candidates member m offers, with f_k computed once per candidate
    /// for all members (`points` is the whole grid).
    fn min_over_shared<S: SharedStage>(stage: &S, points: &[f64], targets: &mut [Target<'_>])
        = min_over_shared_any in min_over_shared_avx512, min_over_shared_avx2
}

dispatched! {
    /// The best candidate at state `x` against Ĩ[J_k+1] = `next`
    /// ([`best_in_row_any`]: its value, index and transition).
    fn best_in_row<S: Stage>(stage: &S, next: &Row, x: f64) -> (f64, usize, Option<Transition>)
        = best_in_row_any in best_in_row_avx512, best_in_row_avx2
}

/// DPM conventions: out_i = min_c Jt(x_i, c) and args_i its lowest argmin
/// ([`best_dpm`]) for the grid points `first..first + out.len()`; with
/// AVX-512 the candidates of a state are scanned eight at a time
/// ([`best_dpm_avx512`], the same bits).
pub(super) fn dpm_stage<S: Stage>(
    stage: &S,
    grid: &StateGrid,
    next: &[f64],
    my_inf: f64,
    first: usize,
    out: &mut [f64],
    args: &mut [usize],
) {
    let ctx = (grid, next, my_inf, first);
    match unit() {
        // SAFETY: unit() found every feature this copy is compiled with.
        #[cfg(target_arch = "x86_64")]
        Unit::Avx512 => unsafe { dpm_stage_avx512(stage, ctx, out, args) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Unit::Avx2 => unsafe { dpm_stage_avx2(stage, ctx, out, args) },
        _ => dpm_stage_any(stage, ctx, out, args, best_dpm),
    }
}

/// What a DPM stage reads: the grid, J_k+1 on it, `my_inf` and the first grid point.
type DpmContext<'a> = (&'a StateGrid, &'a [f64], f64, usize);

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
unsafe fn dpm_stage_avx512<S: Stage>(
    stage: &S,
    ctx: DpmContext<'_>,
    out: &mut [f64],
    args: &mut [usize],
) {
    // The closure inherits this copy's features, which `best_dpm_avx512`
    // needs, so the call is safe here; the copy runs only where unit() found them.
    dpm_stage_any(stage, ctx, out, args, |x, c, g, j, m| {
        best_dpm_avx512(x, c, g, j, m)
    })
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx")]
unsafe fn dpm_stage_avx2<S: Stage>(
    stage: &S,
    ctx: DpmContext<'_>,
    out: &mut [f64],
    args: &mut [usize],
) {
    dpm_stage_any(stage, ctx, out, args, best_dpm)
}

/// The DPM loop: state by state, the candidates' transitions from
/// [`Stage::transitions_from`], then the scan `best`.
#[inline(always)]
fn dpm_stage_any<S: Stage>(
    stage: &S,
    (grid, next, my_inf, first): DpmContext<'_>,
    out: &mut [f64],
    args: &mut [usize],
    best: impl Fn(&[f64], &[f64], &StateGrid, &[f64], f64) -> (f64, usize),
) {
    let nc = stage.num_candidates();
    let (mut x_next, mut cost) = (vec![0.0; nc], vec![0.0; nc]);
    let states = &grid.points()[first..];
    for ((o, a), &x) in out.iter_mut().zip(args.iter_mut()).zip(states) {
        stage.transitions_from(x, &mut x_next, &mut cost);
        (*o, *a) = best(&x_next, &cost, grid, next, my_inf);
    }
}

/// The loop itself; inlined into each of the feature-specific copies.
/// Candidate-major order: the inner loops over states have no dependency
/// from one state to the next and their branches (feasible or not, interior
/// or boundary interval) change rarely.
#[inline(always)]
fn min_over_candidates_any<S: Stage>(
    stage: &S,
    next: &Row,
    first: usize,
    states: &[f64],
    out: &mut [f64],
) {
    out.fill(f64::INFINITY);
    let mut x_next = vec![0.0; states.len()];
    let mut cost = vec![0.0; states.len()];
    let mut frac = vec![0.0; states.len()];
    for c in 0..stage.num_candidates() {
        match stage.transition_batch(c, states, &mut x_next, &mut cost) {
            BatchCost::Uniform(g) => accumulate(next, first, &x_next, &mut frac, |_| g, out),
            BatchCost::PerState => accumulate(next, first, &x_next, &mut frac, |m| cost[m], out),
        }
    }
}

/// The shared loop: candidate-major as [`min_over_candidates_any`]; the next
/// states of a candidate cover the union of the targets' grid points and
/// each target reads its part. A member sees its candidates in the same
/// order, with the same next states and costs, as its own solve: the results
/// are bit-identical.
#[inline(always)]
fn min_over_shared_any<S: SharedStage>(stage: &S, points: &[f64], targets: &mut [Target<'_>]) {
    let Some(lo) = targets.iter().map(|t| t.first).min() else {
        return;
    };
    let hi = targets
        .iter()
        .map(|t| t.first + t.out.len())
        .max()
        .unwrap_or(lo);
    for t in targets.iter_mut() {
        t.out.fill(f64::INFINITY);
    }
    let states = &points[lo..hi];
    let mut x_next = vec![0.0; states.len()];
    let mut frac = vec![0.0; states.len()];
    let members = targets.iter().map(|t| t.member + 1).max().unwrap_or(0);
    let mut target_of = vec![usize::MAX; members];
    for (i, t) in targets.iter().enumerate() {
        target_of[t.member] = i;
    }
    let mut offers = Vec::with_capacity(targets.len());
    for c in 0..stage.num_candidates() {
        offers.clear();
        stage.for_each_offer(c, members, |m, g| {
            if target_of[m] != usize::MAX {
                offers.push((target_of[m], g));
            }
        });
        if offers.is_empty() {
            continue;
        }
        stage.next_batch(c, states, &mut x_next);
        accumulate_shared(targets, &offers, lo, &x_next, &mut frac);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dp::{Boundary, StateGrid, Transition};

    /// Candidates that move the state by a state-dependent amount (some
    /// across several cells, some infeasible at low states) with costs that
    /// depend on the state.
    struct Curved {
        pull: Vec<f64>,
    }

    impl Stage for Curved {
        fn num_candidates(&self) -> usize {
            self.pull.len()
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            let p = self.pull[c];
            let disc = 1.0 + x - p;
            (disc >= 0.0).then(|| Transition {
                next_state: x + 0.1 * (1.0 - disc.sqrt()),
                cost: (c as f64 * 0.37).sin() + x * p,
            })
        }
    }

    /// Ĩ[J] of J = `j` on `grid`, with the feasible interval [lo, hi] and
    /// the cost-to-go (j_lo, j_hi) on its ends.
    fn row_of(
        grid: &StateGrid,
        j: impl Fn(f64) -> f64,
        (lo, j_lo, hi, j_hi): (f64, f64, f64, f64),
    ) -> Row {
        let values: Vec<f64> = grid.points().iter().map(|&x| j(x)).collect();
        Row::new(grid, &values, Boundary { lo, j_lo, hi, j_hi })
    }

    /// min_c [g(c, f(x, c)) + Ĩ[J](f(x, c))] by [`Row::interp`] at each
    /// state, over the candidates feasible at x for which `cost` gives a g.
    fn reference(
        stage: &Curved,
        row: &Row,
        states: &[f64],
        cost: impl Fn(usize, &Transition) -> Option<f64>,
    ) -> Vec<f64> {
        states
            .iter()
            .map(|&x| {
                (0..Stage::num_candidates(stage))
                    .filter_map(|c| {
                        let t = stage.transition(c, x)?;
                        Some(cost(c, &t)? + row.interp(t.next_state))
                    })
                    .filter(|v| !v.is_nan())
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }

    #[test]
    fn every_vector_width_gives_the_bits_of_the_scalar_interpolation() {
        let grid = StateGrid::linspace(0.0, 1.0, 101).unwrap();
        let row = row_of(&grid, |x| (7.0 * x).cos() + x * x, (0.123, 0.9, 0.871, 1.4));
        let stage = Curved {
            pull: (0..60).map(|i| -0.8 + 0.06 * i as f64).collect(),
        };
        let (first, states) = (2, &grid.points()[2..]);
        let expected = reference(&stage, &row, states, |_, t| Some(t.cost));
        assert!(expected.iter().any(|v| v.is_finite()));
        assert!(expected.iter().any(|v| v.is_infinite()));
        let mut out = vec![0.0; states.len()];
        min_over_candidates_any(&stage, &row, first, states, &mut out);
        assert_eq!(bits(&out), bits(&expected), "portable loop");
        min_over_candidates(&stage, &row, first, states, &mut out);
        assert_eq!(bits(&out), bits(&expected), "dispatched loop");
        #[cfg(target_arch = "x86_64")]
        {
            if unit() != Unit::Baseline {
                // SAFETY: AVX2 is available (unit() checked it).
                unsafe { min_over_candidates_avx2(&stage, &row, first, states, &mut out) };
                assert_eq!(bits(&out), bits(&expected), "AVX2 loop");
            }
            if unit() == Unit::Avx512 {
                // SAFETY: AVX-512F, DQ and VL are available (unit() checked them).
                unsafe { min_over_candidates_avx512(&stage, &row, first, states, &mut out) };
                assert_eq!(bits(&out), bits(&expected), "AVX-512 loop");
            }
        }
    }

    /// Every candidate of [`Curved`] twice in a row: each value is reached
    /// by two candidates, and the first of them must be chosen.
    struct Twice(Curved);

    impl Stage for Twice {
        fn num_candidates(&self) -> usize {
            2 * Stage::num_candidates(&self.0)
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            self.0.transition(c / 2, x)
        }
    }

    #[test]
    fn the_best_candidate_in_a_row_is_that_of_the_running_scan() {
        let grid = StateGrid::linspace(0.0, 1.0, 41).unwrap();
        let row = row_of(&grid, |x| (4.0 * x).sin() + 1.5, (0.21, 1.9, 0.64, 1.1));
        let stage = Twice(Curved {
            pull: (0..37).map(|i| -0.8 + 0.07 * i as f64).collect(),
        });
        let (mut chosen, mut none) = (0, 0);
        for i in 0..=400 {
            let x = i as f64 / 400.0;
            let n = Stage::num_candidates(&stage);
            let expected = super::super::scan::best_candidate(
                (0..n).filter_map(|c| stage.transition(c, x).map(|t| (c, t))),
                |y| row.interp(y),
            );
            let got = best_in_row(&stage, &row, x);
            let key = |(v, c, t): (f64, usize, Option<Transition>)| {
                (
                    v.to_bits(),
                    c,
                    t.map(|t| (t.next_state.to_bits(), t.cost.to_bits())),
                )
            };
            assert_eq!(key(got), key(expected), "state {x}");
            assert_eq!(
                key(best_in_row_any(&stage, &row, x)),
                key(expected),
                "state {x}"
            );
            if got.2.is_some() {
                assert_eq!(got.1 % 2, 0, "state {x}: the first of two equal candidates");
                chosen += 1;
            } else {
                none += 1;
            }
        }
        assert!(
            chosen > 50 && none > 50,
            "{chosen} states with a choice, {none} without"
        );
    }

    /// [`Curved`]'s candidates shared by two members: the first offers the
    /// even ones at their cost, the second every one at twice the cost.
    impl SharedStage for Curved {
        fn num_candidates(&self) -> usize {
            self.pull.len()
        }
        fn next_batch(&self, c: usize, states: &[f64], next: &mut [f64]) {
            for (n, &x) in next.iter_mut().zip(states) {
                *n = self.transition(c, x).map_or(f64::NAN, |t| t.next_state);
            }
        }
        fn cost(&self, member: usize, c: usize) -> Option<f64> {
            let g = (c as f64 * 0.37).sin();
            match member {
                0 => c.is_multiple_of(2).then_some(g),
                _ => Some(2.0 * g),
            }
        }
    }

    /// One copy of the family loop.
    type SharedLoop = dyn Fn(&Curved, &[f64], &mut [Target<'_>]);

    #[test]
    fn every_vector_width_gives_the_same_bits_for_a_family() {
        let grid = StateGrid::linspace(0.0, 1.0, 101).unwrap();
        let j = |m: f64| move |x: f64| (7.0 * x + m).cos() + x * x;
        let rows = [
            row_of(&grid, j(0.0), (0.123, 0.9, 0.871, 1.4)),
            row_of(&grid, j(1.0), (0.05, 0.2, 0.6, 0.3)),
        ];
        let stage = Curved {
            pull: (0..60).map(|i| -0.8 + 0.06 * i as f64).collect(),
        };
        let run = |f: &SharedLoop| {
            let mut outs = [vec![0.0; 90], vec![0.0; 70]];
            let [a, b] = &mut outs;
            let mut targets = [
                Target {
                    member: 0,
                    next: &rows[0],
                    first: 5,
                    out: a,
                },
                Target {
                    member: 1,
                    next: &rows[1],
                    first: 20,
                    out: b,
                },
            ];
            f(&stage, grid.points(), &mut targets);
            outs.map(|o| bits(&o))
        };
        let portable = run(&|s, p, t| min_over_shared_any(s, p, t));
        // Each member against Ĩ[J] of its own row: the members' intervals
        // differ, so the even candidates (offered by both) test each state
        // against the member's interval, and the odd ones (the second
        // member's only) read the fractions marked against it.
        for (m, (first, len)) in [(5, 90), (20, 70)].into_iter().enumerate() {
            let states = &grid.points()[first..first + len];
            let expected = reference(&stage, &rows[m], states, |c, _| stage.cost(m, c));
            assert_eq!(portable[m], bits(&expected), "member {m} against its row");
        }
        assert!(portable
            .iter()
            .flatten()
            .any(|&b| f64::from_bits(b).is_finite()));
        assert!(portable
            .iter()
            .flatten()
            .any(|&b| f64::from_bits(b).is_infinite()));
        assert_eq!(
            run(&|s, p, t| min_over_shared(s, p, t)),
            portable,
            "dispatched loop"
        );
        #[cfg(target_arch = "x86_64")]
        {
            if unit() != Unit::Baseline {
                // SAFETY: AVX2 is available (unit() checked it).
                let avx2 = run(&|s, p, t| unsafe { min_over_shared_avx2(s, p, t) });
                assert_eq!(avx2, portable, "AVX2 loop");
            }
            if unit() == Unit::Avx512 {
                // SAFETY: AVX-512F, DQ and VL are available (unit() checked them).
                let avx512 = run(&|s, p, t| unsafe { min_over_shared_avx512(s, p, t) });
                assert_eq!(avx512, portable, "AVX-512 loop");
            }
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }
}
