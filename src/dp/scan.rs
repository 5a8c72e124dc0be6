//! The best candidate at one state, `min_c [g(x, c) + I[J](f(x, c))]`, lowest
//! candidate on ties: one scan for every convention, which differ only in
//! how the transitions are produced and how the next cost-to-go `I[J]` is
//! interpolated.

use super::grid::StateGrid;
use super::lanes::windows;
use super::problem::{Stage, Transition};
use super::row::Row;

/// `(v, c, t)` with `v = min over candidates of t.cost + cost_to_go(t.next_state)`,
/// `c` the first candidate reaching it and `t` its transition; `(+∞, 0,
/// None)` when no candidate gives a value below `+∞`.
#[inline(always)]
pub(super) fn best_candidate(
    candidates: impl Iterator<Item = (usize, Transition)>,
    cost_to_go: impl Fn(f64) -> f64,
) -> (f64, usize, Option<Transition>) {
    let mut best = f64::INFINITY;
    let mut arg = 0;
    let mut chosen = None;
    for (c, tr) in candidates {
        let v = tr.cost + cost_to_go(tr.next_state);
        if v < best {
            best = v;
            arg = c;
            chosen = Some(tr);
        }
    }
    (best, arg, chosen)
}

/// Strict conventions: the transitions of [`Stage::transition`] against
/// `I[next]` = [`StateGrid::interp`].
#[inline(always)]
pub(super) fn best_strict<S: Stage>(
    stage: &S,
    num_candidates: usize,
    grid: &StateGrid,
    next: &[f64],
    x: f64,
) -> (f64, usize, Option<Transition>) {
    best_candidate(
        (0..num_candidates).filter_map(|c| stage.transition(c, x).map(|t| (c, t))),
        |y| grid.interp(next, y),
    )
}

/// Boundary-line method: the transitions of [`Stage::transitions_from`]
/// (`NaN` next state where infeasible) against Ĩ[J_k+1] = [`Row::interp`],
/// the result of [`best_candidate`] over them: every value first
/// ([`Row::values_at`]), their minimum over eight lanes, then the first
/// candidate with that value. `min` is exact and NaN values (+∞ − +∞ in a
/// cell) drop out of both scans, so the candidate and its value are those
/// of the running scan. Inlined into the copies of `kernel::best_in_row`.
#[inline(always)]
pub(super) fn best_in_row_any<S: Stage>(
    stage: &S,
    row: &Row,
    x: f64,
) -> (f64, usize, Option<Transition>) {
    let nc = stage.num_candidates();
    let (mut next, mut cost, mut value) = (vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]);
    stage.transitions_from(x, &mut next, &mut cost);
    row.values_at(&next, &cost, &mut value);
    let best = lowest(&value);
    match value.iter().position(|&v| v == best) {
        Some(c) if best < f64::INFINITY => {
            let t = Transition {
                next_state: next[c],
                cost: cost[c],
            };
            (value[c], c, Some(t))
        }
        _ => (f64::INFINITY, 0, None),
    }
}

/// The least of `values` (NaN ones left out; +∞ when none is left), as
/// eight running minima over the [`windows`] of the slice.
#[inline(always)]
fn lowest(values: &[f64]) -> f64 {
    let mut lanes = [f64::INFINITY; 8];
    for w in windows(values.len()) {
        for chunk in values[w].chunks(8) {
            for (l, &v) in lanes.iter_mut().zip(chunk) {
                *l = l.min(v);
            }
        }
    }
    lanes.into_iter().fold(f64::INFINITY, f64::min)
}

/// DPM conventions: `(min_c Jt(x, c), lowest argmin)` over the transitions
/// of one state (`next_states[c]`, `NaN` where infeasible, and `costs[c]`),
/// with `Jt = min(g + I_clamp[J](f), my_inf)` inside the grid and `my_inf`
/// elsewhere; `(my_inf, 0)` without candidates.
#[inline(always)]
pub(super) fn best_dpm(
    next_states: &[f64],
    costs: &[f64],
    grid: &StateGrid,
    next: &[f64],
    my_inf: f64,
) -> (f64, usize) {
    let mut best = f64::INFINITY;
    let mut arg = 0;
    for (c, (&x, &g)) in next_states.iter().zip(costs).enumerate() {
        let v = if grid.contains(x) {
            (g + grid.interp_clamped(next, x)).min(my_inf)
        } else {
            my_inf
        };
        if v < best {
            best = v;
            arg = c;
        }
    }
    // No candidate at all: DPM would have nothing to take the minimum over;
    // the point is infeasible.
    (if next_states.is_empty() { my_inf } else { best }, arg)
}

/// [`best_dpm`] with AVX-512, eight candidates at a time: the same
/// operations ([`StateGrid::locate`] with its one-cell correction, then
/// [`StateGrid::interp_clamped`]), the grid points and the cost-to-go read
/// by gathers, and the lowest argmin kept per lane; the bits of [`best_dpm`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,avx")]
pub(super) fn best_dpm_avx512(
    next_states: &[f64],
    costs: &[f64],
    grid: &StateGrid,
    next: &[f64],
    my_inf: f64,
) -> (f64, usize) {
    use std::arch::x86_64::*;
    let pts = grid.points();
    assert_eq!(next.len(), pts.len(), "one cost-to-go per grid point");
    let n8 = next_states.len() / 8 * 8;
    let last = _mm512_set1_epi64((pts.len() - 2) as i64);
    let one = _mm512_set1_epi64(1);
    let (lo, hi) = (_mm512_set1_pd(grid.lo()), _mm512_set1_pd(grid.hi()));
    let inv = _mm512_set1_pd(grid.inv_step());
    let cap = _mm512_set1_pd(my_inf);
    let mut best = _mm512_set1_pd(f64::INFINITY);
    let mut arg = _mm512_setzero_si512();
    let mut lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
    /// `base[idx]` of 8 lanes.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn gather(base: &[f64], idx: __m512i) -> __m512d {
        // SAFETY: every index lies in 0..=last + 1 = pts.len() − 1, and
        // `next` has as many values as `pts`.
        unsafe { _mm512_i64gather_pd::<8>(idx, base.as_ptr()) }
    }
    for c in (0..n8).step_by(8) {
        // SAFETY: c + 8 ≤ n8 ≤ the lengths of both slices.
        let (x, g) = unsafe {
            (
                _mm512_loadu_pd(next_states.as_ptr().add(c)),
                _mm512_loadu_pd(costs.as_ptr().add(c)),
            )
        };
        let inside =
            _mm512_cmp_pd_mask::<_CMP_GE_OQ>(x, lo) & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(x, hi);
        let x = _mm512_mask_blend_pd(inside, lo, x);
        let i0 = _mm512_min_epu64(
            _mm512_cvttpd_epu64(_mm512_mul_pd(_mm512_sub_pd(x, lo), inv)),
            last,
        );
        let below = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(x, gather(pts, i0));
        let above = !below
            & _mm512_cmplt_epu64_mask(i0, last)
            & _mm512_cmp_pd_mask::<_CMP_GE_OQ>(x, gather(pts, _mm512_add_epi64(i0, one)));
        let down = below & _mm512_cmpgt_epu64_mask(i0, _mm512_setzero_si512());
        let i = _mm512_mask_sub_epi64(i0, down, i0, one);
        let i = _mm512_mask_add_epi64(i, above, i, one);
        let i1 = _mm512_add_epi64(i, one);
        let (a, b) = (gather(pts, i), gather(pts, i1));
        let t = _mm512_div_pd(_mm512_sub_pd(x, a), _mm512_sub_pd(b, a));
        let t = _mm512_min_pd(_mm512_max_pd(t, _mm512_setzero_pd()), _mm512_set1_pd(1.0));
        let (va, vb) = (gather(next, i), gather(next, i1));
        let v = _mm512_add_pd(va, _mm512_mul_pd(t, _mm512_sub_pd(vb, va)));
        let jt = _mm512_mask_blend_pd(inside, cap, _mm512_min_pd(_mm512_add_pd(g, v), cap));
        let better = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(jt, best);
        best = _mm512_mask_blend_pd(better, best, jt);
        arg = _mm512_mask_blend_epi64(better, arg, lane);
        lane = _mm512_add_epi64(lane, _mm512_set1_epi64(8));
    }
    let (mut b, mut a) = ([0.0; 8], [0i64; 8]);
    // SAFETY: both arrays hold 8 lanes.
    unsafe {
        _mm512_storeu_pd(b.as_mut_ptr(), best);
        _mm512_storeu_si512(a.as_mut_ptr().cast(), arg);
    }
    let (mut best, mut arg) = (f64::INFINITY, 0);
    for (&v, &c) in b.iter().zip(&a) {
        if v < best || (v == best && (c as usize) < arg) {
            best = v;
            arg = c as usize;
        }
    }
    let (tail_best, tail_arg) = best_dpm(&next_states[n8..], &costs[n8..], grid, next, my_inf);
    if tail_best < best {
        (best, arg) = (tail_best, n8 + tail_arg);
    }
    (if next_states.is_empty() { my_inf } else { best }, arg)
}
