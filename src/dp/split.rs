//! The states of one DPM-convention stage split across the worker threads.
//!
//! J_k(x_i) = min_c min(g_k(x_i, c) + I_clamp[J_k+1](f_k(x_i, c)), my_inf)
//! depends only on x_i, the stage and J_k+1, so the grid states of a stage
//! can be cut into parts that threads compute at the same time
//! (`rayon::join`): every state gets the bits and the argmin it gets unsplit,
//! whatever the number of parts (tested).
//! A stage is split into at most one part per thread of the current pool and
//! only when each part holds at least [`MIN_PART_WORK`] transitions; inside
//! a pool whose threads are all busy (a study evaluating missions in
//! parallel), the parts run one after the other on the calling thread.

use super::grid::StateGrid;
use super::kernel::dpm_stage;
use super::problem::Stage;

/// Least transitions (states × candidates) that make a part of their own.
pub(super) const MIN_PART_WORK: usize = 8 * 1024;

/// Parts for `work` transitions: one per thread, at most one per [`MIN_PART_WORK`].
fn parts_for(work: usize) -> usize {
    (work / MIN_PART_WORK).clamp(1, rayon::current_num_threads())
}

/// [`dpm_stage`] for every grid point, with the points cut into parts
/// computed in parallel.
pub(super) fn dpm_stage_split<S: Stage + Sync>(
    stage: &S,
    grid: &StateGrid,
    next: &[f64],
    my_inf: f64,
    out: &mut [f64],
    args: &mut [usize],
) {
    let parts = parts_for(out.len() * stage.num_candidates());
    dpm_in_parts(stage, (grid, next, my_inf), 0, out, args, parts);
}

fn dpm_in_parts<S: Stage + Sync>(
    stage: &S,
    (grid, next, my_inf): (&StateGrid, &[f64], f64),
    first: usize,
    out: &mut [f64],
    args: &mut [usize],
    parts: usize,
) {
    if parts <= 1 || out.len() < 2 {
        dpm_stage(stage, grid, next, my_inf, first, out, args);
        return;
    }
    let left = parts / 2;
    let mid = out.len() * left / parts;
    let (o_lo, o_hi) = out.split_at_mut(mid);
    let (a_lo, a_hi) = args.split_at_mut(mid);
    let ctx = (grid, next, my_inf);
    rayon::join(
        || dpm_in_parts(stage, ctx, first, o_lo, a_lo, left),
        || dpm_in_parts(stage, ctx, first + mid, o_hi, a_hi, parts - left),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dp::scan::best_dpm;
    use crate::dp::Transition;
    use proptest::prelude::*;

    /// Candidates that move the state by `shift[c]` at cost `cost[c]`;
    /// infeasible (NaN next state) where `x < pull[c]`.
    #[derive(Debug)]
    struct Shifts {
        shift: Vec<f64>,
        cost: Vec<f64>,
        pull: Vec<f64>,
    }

    impl Stage for Shifts {
        fn num_candidates(&self) -> usize {
            self.shift.len()
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            (x >= self.pull[c]).then(|| Transition {
                next_state: x + self.shift[c],
                cost: self.cost[c],
            })
        }
    }

    /// The unsplit, scalar DPM stage: [`best_dpm`] state by state.
    fn scalar(stage: &Shifts, grid: &StateGrid, next: &[f64], my_inf: f64) -> Vec<(u64, usize)> {
        let nc = stage.num_candidates();
        let (mut x_next, mut cost) = (vec![0.0; nc], vec![0.0; nc]);
        grid.points()
            .iter()
            .map(|&x| {
                stage.transitions_from(x, &mut x_next, &mut cost);
                let (v, a) = best_dpm(&x_next, &cost, grid, next, my_inf);
                (v.to_bits(), a)
            })
            .collect()
    }

    fn stage_and_grid() -> impl Strategy<Value = (Shifts, usize, Vec<f64>, f64)> {
        (0usize..40, 2usize..300).prop_flat_map(|(nc, nx)| {
            (
                prop::collection::vec(-0.3f64..0.3, nc),
                // Few distinct costs, so that ties (lowest argmin) occur.
                prop::collection::vec(0u8..4, nc),
                prop::collection::vec(-0.2f64..1.2, nc),
                prop::collection::vec(0u8..6, nx),
                1.0f64..20.0,
            )
                .prop_map(move |(shift, cost, pull, j, my_inf)| {
                    let cost = cost.into_iter().map(f64::from).collect();
                    let j = j.into_iter().map(|v| f64::from(v) * 0.5).collect();
                    (Shifts { shift, cost, pull }, nx, j, my_inf)
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// Any split into parts, on any vector unit, gives the bits and the
        /// argmin of the scalar, unsplit stage (ties and infeasible
        /// candidates included).
        #[test]
        fn a_split_dpm_stage_gives_the_bits_and_argmins_of_the_scalar_one(
            (stage, nx, next, my_inf) in stage_and_grid(),
            parts in 1usize..9,
        ) {
            let grid = StateGrid::linspace(0.0, 1.0, nx).unwrap();
            let want = scalar(&stage, &grid, &next, my_inf);
            let (mut out, mut args) = (vec![0.0; nx], vec![0; nx]);
            dpm_in_parts(&stage, (&grid, &next, my_inf), 0, &mut out, &mut args, parts);
            let got: Vec<(u64, usize)> = out.iter().map(|v| v.to_bits()).zip(args).collect();
            prop_assert_eq!(got, want);
        }
    }
}
