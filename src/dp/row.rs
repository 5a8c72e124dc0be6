//! A cost-to-go row Ĩ[J_k+1] with its feasible interval, and its
//! interpolation at a batch of next states (the backward pass's hot loop).

use super::grid::{StateGrid, ON_POINT_TOL};
use super::lanes::windows;

/// The feasible interval of one stage and the cost-to-go on its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// Lowest feasible state x_l.
    pub lo: f64,
    /// Cost-to-go at x_l.
    pub j_lo: f64,
    /// Highest feasible state x_h.
    pub hi: f64,
    /// Cost-to-go at x_h.
    pub j_hi: f64,
}

impl Boundary {
    pub(super) const EMPTY: Boundary = Boundary {
        lo: f64::INFINITY,
        j_lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
        j_hi: f64::INFINITY,
    };
}

/// A cost-to-go row with its feasible interval, ready for fast interpolation.
///
/// The grid cells cut by a boundary get a virtual end value on the line
/// through the boundary point and the cell's feasible end, so that plain
/// linear interpolation of the adjusted row reproduces Ĩ[J] everywhere in
/// [x_l, x_h] without a branch.
pub(super) struct Row {
    /// The adjusted cost-to-go on the grid points.
    values: Vec<f64>,
    /// The feasible interval and the cost-to-go on its ends.
    bound: Boundary,
    /// First grid point.
    lo: f64,
    /// 1 / grid step.
    inv_step: f64,
    /// Index of the last cell (number of grid points − 2).
    last: usize,
}

impl Row {
    pub(super) fn new(grid: &StateGrid, values: &[f64], bound: Boundary) -> Self {
        let mut v = values.to_vec();
        let pts = grid.points();
        let n = pts.len();
        let cell = |x: f64| pts.partition_point(|&p| p <= x).clamp(1, n - 1) - 1;
        let line = |x0: f64, j0: f64, x1: f64, j1: f64, x: f64| {
            if x1 - x0 <= 0.0 {
                j0.min(j1)
            } else {
                j0 + (x - x0) / (x1 - x0) * (j1 - j0)
            }
        };
        if bound.lo <= bound.hi {
            let (il, ih) = (cell(bound.lo), cell(bound.hi));
            if il == ih && pts[il] < bound.lo && pts[il + 1] > bound.hi {
                v[il] = line(bound.lo, bound.j_lo, bound.hi, bound.j_hi, pts[il]);
                v[il + 1] = line(bound.lo, bound.j_lo, bound.hi, bound.j_hi, pts[il + 1]);
            } else {
                if pts[il] < bound.lo {
                    v[il] = line(bound.lo, bound.j_lo, pts[il + 1], v[il + 1], pts[il]);
                }
                if pts[ih + 1] > bound.hi && pts[ih] <= bound.hi {
                    v[ih + 1] = line(pts[ih], v[ih], bound.hi, bound.j_hi, pts[ih + 1]);
                }
            }
        }
        Row {
            values: v,
            bound,
            lo: grid.lo(),
            inv_step: 1.0 / grid.step(),
            last: n - 2,
        }
    }

    /// The grid cell of x (index of its lower grid point).
    #[inline(always)]
    fn cell(&self, x: f64) -> usize {
        ((((x - self.lo) * self.inv_step).max(0.0)) as usize).min(self.last)
    }

    /// Ĩ[J](x): +∞ outside [x_l, x_h], else linear interpolation of the
    /// adjusted row (a landing on a grid point, within [`ON_POINT_TOL`], takes its value).
    #[inline(always)]
    pub(super) fn interp(&self, x: f64) -> f64 {
        let u = ((x - self.lo) * self.inv_step).max(0.0);
        let i = (u as usize).min(self.last);
        let t = (u - i as f64).min(1.0);
        let bounds = (self.bound.lo, self.bound.hi);
        cell_value(bounds, x, t, self.values[i], self.values[i + 1])
    }

    /// value_c = g_c + Ĩ[J](x'_c) for the transitions of one state (x'_c NaN
    /// where infeasible, which gives +∞): a loop without a dependency from
    /// one candidate to the next.
    #[inline(always)]
    pub(super) fn values_at(&self, next: &[f64], cost: &[f64], value: &mut [f64]) {
        for ((v, &x), &g) in value.iter_mut().zip(next).zip(cost) {
            *v = g + self.interp(x);
        }
    }
}

/// out_j = min(out_j, g_j + Ĩ[J](x'_j)) for the states first + j, run by
/// run ([`Runs`]), so the result is exactly that of [`Row::interp`].
#[inline(always)]
pub(super) fn accumulate(
    row: &Row,
    first: usize,
    xn: &[f64],
    frac: &mut [f64],
    g: impl Fn(usize) -> f64,
    out: &mut [f64],
) {
    let bounds = (row.bound.lo, row.bound.hi);
    for (r, base) in Runs::new(row, first, xn, bounds) {
        let (xs, o) = (&xn[r.clone()], &mut out[r.clone()]);
        let t = &mut frac[r.clone()];
        let g = |m: usize| g(r.start + m);
        if follows_cells(row, base, xs, bounds, t) {
            interpolate_run::<true>(row, base, xs, t, g, o);
        } else {
            interpolate_points(row, xs, g, o);
        }
    }
}

/// The runs of the next states `xn` of the grid points `first..` that lie
/// in [lo, hi]: `(run, base)`.
///
/// One candidate moves neighbouring states by almost the same amount, so
/// the cell of x'_j is the cell of state j shifted by a constant over long
/// runs of j. Where the first and the last state in [lo, hi] have the same
/// shift, they bound one run (states outside [lo, hi] between them take
/// +∞ as anywhere); otherwise each run is found by bisection. `base` is the
/// cell of a run's first state. [`follows_cells`] then tells whether every
/// state of the run in [lo, hi] lies in its cell base + m (then the run is
/// interpolated with contiguous loads, a loop the compiler vectorises;
/// else point by point). A run's states take the values of
/// [`Row::interp`] either way, so how the states are cut into runs
/// changes no bit. An
/// iterator rather than a callback, so that the caller's loop body is
/// compiled in the caller (with its vector unit).
struct Runs<'a> {
    grid: &'a Row,
    first: usize,
    xn: &'a [f64],
    bounds: (f64, f64),
    j: usize,
}

impl<'a> Runs<'a> {
    #[inline(always)]
    fn new(grid: &'a Row, first: usize, xn: &'a [f64], bounds: (f64, f64)) -> Self {
        Runs {
            grid,
            first,
            xn,
            bounds,
            j: 0,
        }
    }

    #[inline(always)]
    fn inside(&self, m: usize) -> bool {
        let x = self.xn[m];
        x >= self.bounds.0 && x <= self.bounds.1
    }

    #[inline(always)]
    fn shift(&self, m: usize) -> isize {
        self.grid.cell(self.xn[m]) as isize - (self.first + m) as isize
    }
}

impl Iterator for Runs<'_> {
    type Item = (std::ops::Range<usize>, usize);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        let n = self.xn.len();
        while self.j < n && !self.inside(self.j) {
            self.j += 1;
        }
        let j = self.j;
        if j == n {
            return None;
        }
        let shift = self.shift(j);
        let mut last = n - 1;
        while !self.inside(last) {
            last -= 1;
        }
        let hi = if self.shift(last) == shift {
            // One shift from the first state inside to the last (the usual
            // case): one run, and every state after it lies outside.
            self.j = n;
            last + 1
        } else {
            let (mut lo, mut hi) = (j, n);
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if self.inside(mid) && self.shift(mid) == shift {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            self.j = hi;
            hi
        };
        let base = ((self.first + j) as isize + shift) as usize;
        Some((j..hi, base))
    }
}

/// out_m = min(out_m, g_m + Ĩ[J](x'_m)), one [`Row::interp`] per state.
#[inline(always)]
fn interpolate_points(row: &Row, xn: &[f64], g: impl Fn(usize) -> f64, out: &mut [f64]) {
    for (m, (o, &x)) in out.iter_mut().zip(xn).enumerate() {
        *o = keep_lower(*o, g(m) + row.interp(x));
    }
}

/// min(o, v) for a running minimum `o` that is never NaN: a NaN `v` leaves
/// `o`. As `f64::min` the vector loops compile it to a min, a NaN fix-up
/// and a plain store. The branch `if v < o { o = v }` and the select
/// `if v < o { v } else { o }` both compile to a compare and a masked
/// store, which ran slower (README "Performance"). They differ only when
/// `o` and `v` are zeros of opposite signs, equal values.
#[inline(always)]
fn keep_lower(o: f64, v: f64) -> f64 {
    o.min(v)
}

/// Whether every next state in [lo, hi] lies in its cell base + m, with
/// `frac` set to the fractions t_m = (x'_m − x_lo)/Δx − (base + m) at
/// which [`interpolate_run`] reads the cells (x_lo the first grid point, Δx
/// the grid step; the same for every member of a family), and to NaN for
/// the states outside [lo, hi] (and the infeasible ones, x'_m NaN). Over
/// the [`windows`] of the run: a state done twice writes the same t_m.
#[inline(always)]
fn follows_cells(
    row: &Row,
    base: usize,
    xn: &[f64],
    (b_lo, b_hi): (f64, f64),
    frac: &mut [f64],
) -> bool {
    let mut bad = false;
    for w in windows(xn.len()) {
        let s = w.start;
        for (m, (f, &x)) in frac[w.clone()].iter_mut().zip(&xn[w]).enumerate() {
            let t = (x - row.lo) * row.inv_step - (base as f64 + (s + m) as f64);
            let inside = x >= b_lo && x <= b_hi;
            *f = if inside { t } else { f64::NAN };
            bad |= inside & !(0.0..=1.0).contains(&t);
        }
    }
    !bad
}

/// out_m = min(out_m, g_m + Ĩ[J](x'_m)) for a run whose states inside the
/// row's feasible interval lie in the cells base + m, at the fractions
/// `frac` of [`follows_cells`]. Over the [`windows`] of the run: a state
/// done twice meets its own value in the running minimum.
///
/// `MARKED`: `frac` was computed against the row's own feasible interval,
/// so its NaN marks exactly the states outside it. Their values are NaN,
/// which the running minimum passes over as it does +∞, and the loop reads
/// neither x'_m nor the interval. Else each state is tested against the
/// row's interval ([`cell_value`]).
#[inline(always)]
fn interpolate_run<const MARKED: bool>(
    row: &Row,
    base: usize,
    xn: &[f64],
    frac: &[f64],
    g: impl Fn(usize) -> f64,
    out: &mut [f64],
) {
    let bounds = (row.bound.lo, row.bound.hi);
    for w in windows(xn.len()) {
        let (s, e) = (w.start, w.end);
        // Zipped slices: an index j[m + 1] kept a bounds check, and with it
        // the last chunk of every loop scalar.
        let ends = row.values[base + s..base + e]
            .iter()
            .zip(&row.values[base + s + 1..base + e + 1]);
        let states = xn[s..e].iter().zip(&frac[s..e]);
        let outs = out[s..e].iter_mut().zip(states).zip(ends);
        for (m, ((o, (&x, &t)), (&j0, &j1))) in outs.enumerate() {
            let v = if MARKED {
                lerp(t, j0, j1)
            } else {
                cell_value(bounds, x, t, j0, j1)
            };
            *o = keep_lower(*o, g(s + m) + v);
        }
    }
}

/// Ĩ[J](x') at the fraction t of the cell with end values j0, j1: +∞
/// outside [lo, hi], else [`lerp`]. [`Row::interp`] and the run loops share it.
#[inline(always)]
fn cell_value((lo, hi): (f64, f64), x: f64, t: f64, j0: f64, j1: f64) -> f64 {
    if x >= lo && x <= hi {
        lerp(t, j0, j1)
    } else {
        f64::INFINITY
    }
}

/// The value at the fraction t of a cell with end values j0, j1: an end
/// value within [`ON_POINT_TOL`] of it, else j0 + t·(j1 − j0); NaN for a
/// NaN t.
#[inline(always)]
fn lerp(t: f64, j0: f64, j1: f64) -> f64 {
    if t <= ON_POINT_TOL {
        j0
    } else if t >= 1.0 - ON_POINT_TOL {
        j1
    } else {
        j0 + t * (j1 - j0)
    }
}

/// One member's part of [`accumulate_shared`]: its Ĩ[J_k+1], and its
/// output row for the grid points `first..first + out.len()`.
pub(super) struct Target<'a> {
    /// The member's index in its family.
    pub(super) member: usize,
    /// The member's cost-to-go of the next stage.
    pub(super) next: &'a Row,
    /// First grid point of `out`.
    pub(super) first: usize,
    /// The member's J_k on its feasible grid points.
    pub(super) out: &'a mut [f64],
}

/// [`accumulate`] of one candidate for several members at once: the next
/// states `xn` of the grid points `first..` are cut into runs of constant
/// cell shift, and their fractions `frac` computed, once (against the union
/// of the members' feasible intervals), and each member offering the
/// candidate (`offers`: target index and its cost) interpolates its own row
/// on its part of each run. Every value is that of the member's
/// [`Row::interp`], as in its own solve.
#[inline(always)]
pub(super) fn accumulate_shared(
    targets: &mut [Target<'_>],
    offers: &[(usize, f64)],
    first: usize,
    xn: &[f64],
    frac: &mut [f64],
) {
    let Some(&(t0, _)) = offers.first() else {
        return;
    };
    let bounds = offers
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(t, _)| {
            let r = &targets[t].next.bound;
            (a.min(r.lo), b.max(r.hi))
        });
    for (run, base) in Runs::new(targets[t0].next, first, xn, bounds) {
        let t_run = &mut frac[run.clone()];
        let dense = follows_cells(targets[t0].next, base, &xn[run.clone()], bounds, t_run);
        for &(ti, g) in offers {
            let t = &mut targets[ti];
            let from = t.first - first;
            let (a, b) = (run.start.max(from), run.end.min(from + t.out.len()));
            if a >= b {
                continue;
            }
            let (xs, out) = (&xn[a..b], &mut t.out[a - from..b - from]);
            if dense {
                let (ts, cell) = (&frac[a..b], base + (a - run.start));
                // The fractions mark the states outside the union of the
                // intervals: the member's own, when it is that union.
                if (t.next.bound.lo, t.next.bound.hi) == bounds {
                    interpolate_run::<true>(t.next, cell, xs, ts, |_| g, out);
                } else {
                    interpolate_run::<false>(t.next, cell, xs, ts, |_| g, out);
                }
            } else {
                interpolate_points(t.next, xs, |_| g, out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Next states of the grid points 0..10 of [0, 1]: shifted up by half a
    /// cell, except three in the middle shifted by one and a half cells,
    /// one infeasible (NaN) and the last two beyond the feasible interval.
    fn next_states(grid: &StateGrid) -> Vec<f64> {
        grid.points()[..10]
            .iter()
            .enumerate()
            .map(|(m, &x)| match m {
                4..=6 => x + 0.15,
                2 => f64::NAN,
                8 | 9 => 0.97,
                _ => x + 0.05,
            })
            .collect()
    }

    #[test]
    fn every_cut_into_runs_gives_the_values_of_the_row() {
        let grid = StateGrid::linspace(0.0, 1.0, 11).unwrap();
        let values: Vec<f64> = grid
            .points()
            .iter()
            .map(|x| (5.0 * x).sin() + 2.0)
            .collect();
        let bound = Boundary {
            lo: 0.02,
            j_lo: 2.1,
            hi: 0.93,
            j_hi: 1.0,
        };
        let row = Row::new(&grid, &values, bound);
        let xn = next_states(&grid);
        // The ends of the feasible next states share a shift, the middle
        // does not: the one run from end to end is not dense.
        let runs: Vec<_> = Runs::new(&row, 0, &xn, (bound.lo, bound.hi)).collect();
        assert_eq!(runs, vec![(0..8, 0)]);
        let (mut frac, mut out) = (vec![0.0; 10], vec![f64::INFINITY; 10]);
        assert!(!follows_cells(
            &row,
            0,
            &xn[..8],
            (bound.lo, bound.hi),
            &mut frac
        ));
        accumulate(&row, 0, &xn, &mut frac, |m| 0.25 * m as f64, &mut out);
        let expected: Vec<f64> = xn
            .iter()
            .enumerate()
            .map(|(m, &x)| 0.25 * m as f64 + row.interp(x))
            .collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&out), bits(&expected));
        assert!(out[2].is_infinite() && out[8].is_infinite() && out[3].is_finite());
        // Without the middle, the states follow their cells: one dense run.
        let mut even = xn.clone();
        even[4..=6].iter_mut().for_each(|x| *x -= 0.1);
        assert!(follows_cells(
            &row,
            0,
            &even[..8],
            (bound.lo, bound.hi),
            &mut frac
        ));
        let mut out = vec![f64::INFINITY; 10];
        accumulate(&row, 0, &even, &mut frac, |_| 0.0, &mut out);
        let expected: Vec<f64> = even.iter().map(|&x| row.interp(x)).collect();
        assert_eq!(bits(&out), bits(&expected));
    }
}
