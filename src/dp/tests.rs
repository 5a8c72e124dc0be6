//! Tests of the DP core against brute-force enumeration and hand computation.

use super::*;
use proptest::prelude::*;

const TOL: f64 = 1e-9;

fn close(a: f64, b: f64, tol: f64) -> bool {
    if a.is_infinite() || b.is_infinite() {
        a == b
    } else {
        (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
    }
}

// ---------------------------------------------------------------------------
// (a) Problems whose transitions land exactly on grid points.

/// `Some((j, cost))`: move to grid point `j` at `cost`; `None`: infeasible.
type Move = Option<(usize, f64)>;

/// `table[k][i][c]`: the move of candidate `c` from grid point `i` at stage `k`.
#[derive(Clone, Debug)]
struct OnGrid {
    points: Vec<f64>,
    table: Vec<Vec<Vec<Move>>>,
}

struct OnGridStage<'a> {
    points: &'a [f64],
    rows: &'a [Vec<Move>],
}

impl Stage for OnGridStage<'_> {
    fn num_candidates(&self) -> usize {
        self.rows[0].len()
    }
    fn transition(&self, candidate: usize, state: f64) -> Option<Transition> {
        // States handed to the stage are always exact copies of grid points.
        let i = self.points.iter().position(|&p| p == state)?;
        self.rows[i][candidate].map(|(j, cost)| Transition {
            next_state: self.points[j],
            cost,
        })
    }
}

impl Problem for OnGrid {
    type Stage<'a> = OnGridStage<'a>;
    fn num_stages(&self) -> usize {
        self.table.len()
    }
    fn stage(&self, k: usize) -> OnGridStage<'_> {
        OnGridStage {
            points: &self.points,
            rows: &self.table[k],
        }
    }
}

fn brute_on_grid(p: &OnGrid, terminal: &[f64], k: usize, i: usize) -> f64 {
    if k == p.table.len() {
        return terminal[i];
    }
    p.table[k][i]
        .iter()
        .flatten()
        .map(|&(j, cost)| cost + brute_on_grid(p, terminal, k + 1, j))
        .fold(f64::INFINITY, f64::min)
}

fn on_grid_case() -> impl Strategy<Value = (OnGrid, Vec<f64>, usize)> {
    (2usize..=4, 3usize..=7, 2usize..=4).prop_flat_map(|(n_stages, n_points, n_cand)| {
        let entry = prop_oneof![
            1 => Just(None),
            4 => (0..n_points, -5.0f64..10.0).prop_map(Some),
        ];
        let table = proptest::collection::vec(
            proptest::collection::vec(proptest::collection::vec(entry, n_cand), n_points),
            n_stages,
        );
        let terminal = proptest::collection::vec(
            prop_oneof![1 => Just(f64::INFINITY), 3 => 0.0f64..5.0],
            n_points,
        );
        (table, terminal, 0..n_points).prop_map(move |(table, terminal, i0)| {
            let grid = StateGrid::linspace(0.4, 0.7, n_points).unwrap();
            (
                OnGrid {
                    points: grid.points().to_vec(),
                    table,
                },
                terminal,
                i0,
            )
        })
    })
}

proptest! {
    #[test]
    fn strict_j0_equals_brute_force_on_grid((p, terminal, i0) in on_grid_case()) {
        let grid = StateGrid::linspace(0.4, 0.7, p.points.len()).unwrap();
        let x0 = grid.points()[i0];
        let sol = solve(&p, &grid, &terminal, x0, &DpOptions::strict()).unwrap();
        let brute = brute_on_grid(&p, &terminal, 0, i0);
        prop_assert!(close(sol.j0, brute, TOL), "j0 {} vs brute force {}", sol.j0, brute);
        let n_cand = p.table[0][0].len() as u64;
        prop_assert_eq!(
            sol.transitions_evaluated,
            p.table.len() as u64 * grid.len() as u64 * n_cand
        );
        if brute.is_finite() {
            prop_assert_eq!(&sol.termination, &Termination::Optimal);
            prop_assert!(close(sol.forward.total_cost, sol.j0, TOL),
                "forward {} vs j0 {}", sol.forward.total_cost, sol.j0);
            prop_assert_eq!(sol.forward.states.len(), p.table.len() + 1);
            prop_assert_eq!(sol.forward.candidates.len(), p.table.len());
        } else {
            prop_assert!(
                matches!(sol.termination, Termination::InfeasibleAtStart { x0: x, .. } if x == x0),
                "{:?}", sol.termination
            );
        }
    }
}

// ---------------------------------------------------------------------------
// (b) Off-grid next states: drifts that are not multiples of the step.

/// Candidate `c` at stage `k` moves by `drift[k][c]` at cost
/// `base[k][c] + slope[k][c]·x`; it is infeasible above `limit[k][c]`.
/// Candidate 0 stays put and candidate 1 moves down by one grid step; both are
/// always feasible, which guarantees that the forward pass never gets stuck.
#[derive(Clone, Debug)]
struct Drift {
    drift: Vec<Vec<f64>>,
    base: Vec<Vec<f64>>,
    slope: Vec<Vec<f64>>,
    limit: Vec<Vec<f64>>,
}

struct DriftStage<'a> {
    drift: &'a [f64],
    base: &'a [f64],
    slope: &'a [f64],
    limit: &'a [f64],
}

impl Stage for DriftStage<'_> {
    fn num_candidates(&self) -> usize {
        self.drift.len()
    }
    fn transition(&self, c: usize, x: f64) -> Option<Transition> {
        (x <= self.limit[c]).then(|| Transition {
            next_state: x + self.drift[c],
            cost: self.base[c] + self.slope[c] * x,
        })
    }
}

impl Problem for Drift {
    type Stage<'a> = DriftStage<'a>;
    fn num_stages(&self) -> usize {
        self.drift.len()
    }
    fn stage(&self, k: usize) -> DriftStage<'_> {
        DriftStage {
            drift: &self.drift[k],
            base: &self.base[k],
            slope: &self.slope[k],
            limit: &self.limit[k],
        }
    }
}

/// Best total over every candidate sequence on the true model, with the
/// terminal cost interpolated at the final state (strict conventions).
fn brute_drift(p: &Drift, grid: &StateGrid, terminal: &[f64], k: usize, x: f64) -> f64 {
    if !grid.contains(x) {
        return f64::INFINITY;
    }
    if k == p.num_stages() {
        return grid.interp(terminal, x);
    }
    let st = p.stage(k);
    (0..st.num_candidates())
        .filter_map(|c| st.transition(c, x))
        .map(|t| t.cost + brute_drift(p, grid, terminal, k + 1, t.next_state))
        .fold(f64::INFINITY, f64::min)
}

fn drift_case() -> impl Strategy<Value = (Drift, usize, Vec<f64>)> {
    (2usize..=4, 4usize..=7, 3usize..=4).prop_flat_map(|(n_stages, n_points, n_cand)| {
        let step = 1.0 / (n_points - 1) as f64;
        let per_stage = |s: proptest::strategy::BoxedStrategy<f64>| {
            proptest::collection::vec(proptest::collection::vec(s, n_cand), n_stages)
        };
        (
            per_stage((-1.5 * step..1.5 * step).boxed()),
            per_stage((0.0f64..3.0).boxed()),
            per_stage((-1.0f64..1.0).boxed()),
            per_stage((0.3f64..1.2).boxed()),
            proptest::collection::vec(0.0f64..2.0, n_points),
        )
            .prop_map(move |(mut drift, base, slope, mut limit, mut terminal)| {
                for k in 0..n_stages {
                    drift[k][0] = 0.0;
                    drift[k][1] = -step;
                    limit[k][0] = f64::INFINITY;
                    limit[k][1] = f64::INFINITY;
                }
                // The top grid point is not an acceptable final state.
                terminal[n_points - 1] = f64::INFINITY;
                (
                    Drift {
                        drift,
                        base,
                        slope,
                        limit,
                    },
                    n_points,
                    terminal,
                )
            })
    })
}

proptest! {
    #[test]
    fn strict_forward_is_feasible_and_not_better_than_brute_force_off_grid(
        (p, n_points, terminal) in drift_case()
    ) {
        let grid = StateGrid::linspace(0.0, 1.0, n_points).unwrap();
        let x0 = grid.points()[n_points - 2];
        let sol = solve(&p, &grid, &terminal, x0, &DpOptions::strict()).unwrap();
        let brute = brute_drift(&p, &grid, &terminal, 0, x0);
        prop_assert!(brute.is_finite());
        prop_assert_eq!(&sol.termination, &Termination::Optimal);
        let fwd = &sol.forward;
        prop_assert!(fwd.total_cost >= brute - TOL, "forward {} < brute {}", fwd.total_cost, brute);
        prop_assert!(fwd.terminal_cost.is_finite());
        prop_assert!(grid.interp(&terminal, fwd.final_state()).is_finite());
        // The forward pass replays the true model.
        let mut x = x0;
        let mut total = 0.0;
        for (k, &c) in fwd.candidates.iter().enumerate() {
            let t = p.stage(k).transition(c, x).unwrap();
            prop_assert!(close(t.next_state, fwd.states[k + 1], 1e-15));
            total += t.cost;
            x = t.next_state;
        }
        prop_assert!(close(total + grid.interp(&terminal, x), fwd.total_cost, TOL));
    }
}

#[test]
fn strict_off_grid_fixed_case_is_feasible() {
    // Grid 0, 0.25, ..., 1; must end in [0.25, 0.75]. Moves of ±0.1 or 0.
    let grid = StateGrid::linspace(0.0, 1.0, 5).unwrap();
    let inf = f64::INFINITY;
    let terminal = [inf, 1.0, 0.0, 1.0, inf];
    let n = 3;
    let p = Drift {
        drift: vec![vec![0.0, -0.1, 0.1]; n],
        base: vec![vec![0.0, 0.3, 0.3]; n],
        slope: vec![vec![0.0, 0.0, 0.0]; n],
        limit: vec![vec![inf, inf, inf]; n],
    };
    let x0 = 0.25;
    let sol = solve(&p, &grid, &terminal, x0, &DpOptions::strict()).unwrap();
    let brute = brute_drift(&p, &grid, &terminal, 0, x0);
    assert!(sol.is_optimal());
    assert!(sol.forward.total_cost >= brute - TOL);
    assert!(sol.forward.terminal_cost.is_finite());
    let xf = sol.forward.final_state();
    assert!((0.25..=0.75).contains(&xf), "final state {xf}");
    // Moving up twice (0.45, cost 0.6 + terminal 0.2) beats staying (1.0).
    assert!(close(brute, 0.8, 1e-12), "brute {brute}");
}

// ---------------------------------------------------------------------------
// Strict conventions: hand-checked details.

/// One candidate per stage: x' = factor·x, cost 0.
struct Scale(f64);
struct ScaleStage(f64);
impl Stage for ScaleStage {
    fn num_candidates(&self) -> usize {
        1
    }
    fn transition(&self, _c: usize, x: f64) -> Option<Transition> {
        Some(Transition {
            next_state: self.0 * x,
            cost: 0.0,
        })
    }
}
impl Problem for Scale {
    type Stage<'a> = ScaleStage;
    fn num_stages(&self) -> usize {
        1
    }
    fn stage(&self, _k: usize) -> ScaleStage {
        ScaleStage(self.0)
    }
}

#[test]
fn strict_forward_reports_infeasibility_off_grid() {
    // J_0 is finite at grid points 0 and 1, so j0(0.5) is finite, but the
    // true next state 1.0 has an infinite terminal cost.
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let terminal = [0.0, f64::INFINITY, 0.0];
    let sol = solve(&Scale(2.0), &grid, &terminal, 0.5, &DpOptions::strict()).unwrap();
    assert!(close(sol.j0, 0.0, 1e-12));
    assert_eq!(
        sol.termination,
        Termination::ForwardInfeasible {
            stage: 0,
            state: 0.5
        }
    );
    assert!(sol.forward.total_cost.is_infinite());
    assert_eq!(sol.forward.states, vec![0.5]);
}

#[test]
fn strict_infeasible_start_is_a_termination_not_an_error() {
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let terminal = [f64::INFINITY; 3];
    let sol = solve(&Scale(1.0), &grid, &terminal, 1.0, &DpOptions::strict()).unwrap();
    assert!(sol.j0.is_infinite());
    match sol.termination {
        Termination::InfeasibleAtStart { x0, located } => {
            assert_eq!(x0, 1.0);
            assert_eq!(located.cause, InfeasibleCause::EmptyFinalSet);
        }
        t => panic!("expected an infeasible start, got {t:?}"),
    }
}

#[test]
fn strict_next_state_outside_grid_is_infeasible() {
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let terminal = [0.0; 3];
    let opts = DpOptions {
        keep_tables: true,
        ..DpOptions::strict()
    };
    let sol = solve(&Scale(1.5), &grid, &terminal, 0.0, &opts).unwrap();
    let j = sol.cost_to_go.unwrap();
    assert_eq!(j.num_rows(), 2);
    assert!(close(j.row(0)[1], 0.0, 1e-12)); // 1.5 is inside
    assert!(j.row(0)[2].is_infinite()); // 3.0 is outside
}

// ---------------------------------------------------------------------------
// (c) DPM conventions on a hand-computed problem.

/// Grid {0, 1, 2}; `my_inf` = 100; terminal [0, ∞, 0] (clipped to 100).
///
/// Stage 1: u ∈ {−1, 0, 1}, x' = x + u/2, cost 1, infeasible if u > 1/2 and
/// x < 1/2. Stage 0: `Shift` (u ∈ {0, 1}, x' = x + u) or `Push` (only u = 0,
/// x' = x + 0.6); cost 0.5.
#[derive(Clone, Copy)]
enum First {
    Shift,
    Push,
}
struct Hand(First);
struct HandStage {
    k: usize,
    first: First,
}
impl HandStage {
    fn model(&self, u: f64, x: f64) -> Option<Transition> {
        match (self.k, self.first) {
            (0, First::Shift) => Some(Transition {
                next_state: x + u,
                cost: 0.5,
            }),
            (0, First::Push) => Some(Transition {
                next_state: x + 0.6 + u,
                cost: 0.5,
            }),
            _ => (!(u > 0.5 && x < 0.5)).then_some(Transition {
                next_state: x + 0.5 * u,
                cost: 1.0,
            }),
        }
    }
}
impl Stage for HandStage {
    fn num_candidates(&self) -> usize {
        match (self.k, self.first) {
            (0, First::Shift) => 2,
            (0, First::Push) => 1,
            _ => 3,
        }
    }
    fn control_value(&self, c: usize) -> f64 {
        if self.k == 0 {
            c as f64
        } else {
            c as f64 - 1.0
        }
    }
    fn transition(&self, c: usize, x: f64) -> Option<Transition> {
        self.model(self.control_value(c), x)
    }
    fn transition_at_control(&self, u: f64, x: f64) -> Option<Transition> {
        self.model(u, x)
    }
}
impl Problem for Hand {
    type Stage<'a> = HandStage;
    fn num_stages(&self) -> usize {
        2
    }
    fn stage(&self, k: usize) -> HandStage {
        HandStage { k, first: self.0 }
    }
}

fn dpm_opts() -> DpOptions {
    DpOptions {
        conventions: Conventions::DpmCompat { my_inf: 100.0 },
        keep_tables: true,
    }
}

fn assert_row(row: &[f64], expected: &[f64]) {
    for (a, b) in row.iter().zip(expected) {
        assert!(close(*a, *b, 1e-12), "{row:?} vs {expected:?}");
    }
}

#[test]
fn dpm_compat_matches_hand_computation() {
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let terminal = [0.0, f64::INFINITY, 0.0];
    let sol = solve(&Hand(First::Shift), &grid, &terminal, 1.5, &dpm_opts()).unwrap();
    let j = sol.cost_to_go.as_ref().unwrap();
    let pol = sol.policy.as_ref().unwrap();
    // Terminal clipped to my_inf.
    assert_row(j.row(2), &[0.0, 100.0, 0.0]);
    // Stage 1. x=0: u=-1 out of bounds (100), u=0 -> 1, u=1 infeasible (100).
    // x=1: u=-1 -> 1 + 50, u=0 -> min(1 + 100, 100), u=1 -> 1 + 50: tie, lowest u.
    // x=2: u=-1 -> 1 + 50, u=0 -> 1, u=1 out of bounds.
    assert_row(j.row(1), &[1.0, 51.0, 1.0]);
    assert_eq!(
        (
            pol.candidate(1, 0),
            pol.candidate(1, 1),
            pol.candidate(1, 2)
        ),
        (1, 0, 1)
    );
    // Stage 0. x=0: u=0 -> 1.5; x=1: u=1 -> 1.5; x=2: u=0 -> 1.5 (u=1 out).
    assert_row(j.row(0), &[1.5, 1.5, 1.5]);
    assert_eq!(
        (
            pol.candidate(0, 0),
            pol.candidate(0, 1),
            pol.candidate(0, 2)
        ),
        (0, 1, 0)
    );
    assert!(close(sol.j0, 1.5, 1e-12));
    assert_eq!(sol.transitions_evaluated, 3 * 2 + 3 * 3);
    // Forward from 1.5: u_0 = interp of [0, 1, 0] = 0.5 -> x_1 = 2; u_1 at the
    // upper grid point = 0 -> x_2 = 2.
    let f = &sol.forward;
    assert_eq!(sol.termination, Termination::Optimal);
    assert_row(&f.controls, &[0.5, 0.0]);
    assert_row(&f.states, &[1.5, 2.0, 2.0]);
    assert_row(&f.stage_costs, &[0.5, 1.0]);
    assert!(f.candidates.is_empty());
    assert!(close(f.total_cost, 1.5, 1e-12));
}

#[test]
fn dpm_compat_clamps_states_outside_the_grid() {
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let terminal = [0.0, f64::INFINITY, 0.0];
    let sol = solve(&Hand(First::Push), &grid, &terminal, 1.5, &dpm_opts()).unwrap();
    let j = sol.cost_to_go.as_ref().unwrap();
    // x'=0.6: 0.5 + (1 + 0.6·50); x'=1.6: 0.5 + (51 − 0.6·50); x'=2.6 is out.
    assert_row(j.row(0), &[31.5, 21.5, 100.0]);
    // j0 interpolates the finite my_inf: 21.5 + 0.5·(100 − 21.5).
    assert!(close(sol.j0, 60.75, 1e-12));
    // Forward: x_1 = 2.1 leaves the grid; the policy is read at 2 (u = 0)
    // and the terminal cost at 2 (0).
    let f = &sol.forward;
    assert_eq!(sol.termination, Termination::Optimal);
    assert_row(&f.states, &[1.5, 2.1, 2.1]);
    assert_row(&f.controls, &[0.0, 0.0]);
    assert!(close(f.terminal_cost, 0.0, 1e-12));
    assert!(close(f.total_cost, 1.5, 1e-12));
}

// ---------------------------------------------------------------------------
// (e) Refused inputs.

#[test]
fn terminal_length_mismatch_is_refused_with_a_clear_message() {
    let grid = StateGrid::linspace(0.0, 2.0, 5).unwrap();
    let err = solve(&Scale(1.0), &grid, &[0.0; 3], 1.0, &DpOptions::strict()).unwrap_err();
    assert_eq!(
        err,
        DpError::TerminalCostLength {
            expected: 5,
            found: 3
        }
    );
    let msg = err.to_string();
    assert!(
        msg.contains("3 entries") && msg.contains("5 points"),
        "{msg}"
    );
}

#[test]
fn initial_state_outside_grid_is_refused_with_a_clear_message() {
    let grid = StateGrid::linspace(0.4, 0.7, 61).unwrap();
    let err = solve(&Scale(1.0), &grid, &[0.0; 61], 0.75, &DpOptions::strict()).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("x0 = 0.75") && msg.contains("[0.4, 0.7]"),
        "{msg}"
    );
    let err = solve(
        &Scale(1.0),
        &grid,
        &[0.0; 61],
        f64::NAN,
        &DpOptions::strict(),
    )
    .unwrap_err();
    assert!(matches!(err, DpError::InitialStateOutsideGrid { .. }));
}

#[test]
fn nan_terminal_cost_and_bad_my_inf_are_refused() {
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let err = solve(
        &Scale(1.0),
        &grid,
        &[0.0, f64::NAN, 0.0],
        1.0,
        &DpOptions::strict(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("grid point 1 (x = 1)"), "{err}");
    let err = solve(
        &Scale(1.0),
        &grid,
        &[0.0; 3],
        1.0,
        &DpOptions::dpm_compat(f64::INFINITY),
    )
    .unwrap_err();
    assert_eq!(
        err,
        DpError::InvalidMyInf {
            my_inf: f64::INFINITY
        }
    );
}

#[test]
fn zero_stage_problem_returns_the_terminal_cost() {
    struct Empty;
    impl Problem for Empty {
        type Stage<'a> = ScaleStage;
        fn num_stages(&self) -> usize {
            0
        }
        fn stage(&self, _k: usize) -> ScaleStage {
            unreachable!()
        }
    }
    let grid = StateGrid::linspace(0.0, 2.0, 3).unwrap();
    let sol = solve(&Empty, &grid, &[1.0, 2.0, 4.0], 1.5, &DpOptions::strict()).unwrap();
    assert!(close(sol.j0, 3.0, 1e-12));
    assert!(close(sol.forward.total_cost, 3.0, 1e-12));
}

#[test]
fn dpm_policy_widens_to_u32_for_many_candidates() {
    /// Many candidates that stay put; the last one is the cheapest.
    struct Many;
    struct ManyStage;
    const N: usize = 70_000;
    impl Stage for ManyStage {
        fn num_candidates(&self) -> usize {
            N
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            Some(Transition {
                next_state: x,
                cost: (N - 1 - c) as f64,
            })
        }
        fn transition_at_control(&self, u: f64, x: f64) -> Option<Transition> {
            Some(Transition {
                next_state: x,
                cost: N as f64 - 1.0 - u,
            })
        }
    }
    impl Problem for Many {
        type Stage<'a> = ManyStage;
        fn num_stages(&self) -> usize {
            1
        }
        fn stage(&self, _k: usize) -> ManyStage {
            ManyStage
        }
    }
    let grid = StateGrid::linspace(0.0, 1.0, 2).unwrap();
    let opts = DpOptions {
        conventions: Conventions::DpmCompat { my_inf: 1e9 },
        keep_tables: true,
    };
    let sol = solve(&Many, &grid, &[0.0, 0.0], 0.5, &opts).unwrap();
    let pol = sol.policy.unwrap();
    assert_eq!((pol.candidate(0, 0), pol.candidate(0, 1)), (N - 1, N - 1));
    assert_eq!(pol.memory_bytes(), 2 * 4);
    assert!(close(sol.forward.controls[0], (N - 1) as f64, 1e-12));
    assert!(close(sol.forward.total_cost, 0.0, 1e-12));
}

// ---------------------------------------------------------------------------
// Final-state window with the boundary-line method, on problems that shift
// the state by whole grid steps (every landing is a grid point).

#[derive(Clone, Debug)]
struct Shift {
    step: f64,
    /// `moves[k][c] = (shift in grid steps, cost)`.
    moves: Vec<Vec<(i32, f64)>>,
}

struct ShiftStage<'a> {
    step: f64,
    moves: &'a [(i32, f64)],
}

impl Stage for ShiftStage<'_> {
    fn num_candidates(&self) -> usize {
        self.moves.len()
    }
    fn transition(&self, c: usize, x: f64) -> Option<Transition> {
        let (s, cost) = self.moves[c];
        Some(Transition {
            next_state: x + f64::from(s) * self.step,
            cost,
        })
    }
}

impl Problem for Shift {
    type Stage<'a> = ShiftStage<'a>;
    fn num_stages(&self) -> usize {
        self.moves.len()
    }
    fn stage(&self, k: usize) -> ShiftStage<'_> {
        ShiftStage {
            step: self.step,
            moves: &self.moves[k],
        }
    }
}

/// Least cost from grid index `i` at stage `k`, staying on the grid and
/// ending in the index window `[wa, wb]`.
fn brute_shift(p: &Shift, n: i32, (wa, wb): (i32, i32), k: usize, i: i32) -> f64 {
    if k == p.moves.len() {
        return if (wa..=wb).contains(&i) {
            0.0
        } else {
            f64::INFINITY
        };
    }
    p.moves[k]
        .iter()
        .filter(|(s, _)| (0..n).contains(&(i + s)))
        .map(|&(s, cost)| cost + brute_shift(p, n, (wa, wb), k + 1, i + s))
        .fold(f64::INFINITY, f64::min)
}

fn shift_case() -> impl Strategy<Value = (Shift, i32, i32, (i32, i32))> {
    (2usize..=4, 5i32..=9, 1usize..=4).prop_flat_map(|(n_stages, n, n_cand)| {
        let mv = (-2i32..=2, 0.0f64..10.0);
        let moves = proptest::collection::vec(proptest::collection::vec(mv, n_cand), n_stages);
        (moves, Just(n), 0..n, 0..n, 0..=1i32).prop_map(|(moves, n, i0, wa, width)| {
            let wb = (wa + width).min(n - 1);
            (Shift { step: 0.1, moves }, n, i0, (wa, wb))
        })
    })
}

proptest! {
    #[test]
    fn final_window_solve_equals_brute_force_on_grid((p, n, i0, (wa, wb)) in shift_case()) {
        let grid = StateGrid::linspace(0.0, 0.1 * f64::from(n - 1), n as usize).unwrap();
        let pad = 1e-9;
        let window = (grid.points()[wa as usize] - pad, grid.points()[wb as usize] + pad);
        let x0 = grid.points()[i0 as usize];
        let sol = solve_with_final_window(&p, &grid, window, x0).unwrap();
        let brute = brute_shift(&p, n, (wa, wb), 0, i0);
        prop_assert!(close(sol.j0, brute, 1e-9), "j0 {} vs brute force {}", sol.j0, brute);
        if brute.is_finite() {
            prop_assert!(sol.is_optimal(), "{:?}", sol.termination);
            prop_assert!(close(sol.forward.total_cost, brute, 1e-9), "forward {} vs brute force {}", sol.forward.total_cost, brute);
            let xf = sol.forward.final_state();
            prop_assert!(xf >= window.0 && xf <= window.1, "final state {xf} outside {window:?}");
        }
    }
}

#[test]
fn final_window_survives_slow_drift_below_one_grid_step() {
    // 50 stages that can only drift down by a tenth of a grid step (standstill
    // with auxiliaries), after one stage that can charge: plain interpolation
    // loses the window, the boundary-line method keeps it.
    let mut moves = vec![vec![(1, 1.0), (0, 0.0)]];
    moves.extend(std::iter::repeat_n(vec![(0, 0.0)], 50));
    struct Drift(Shift);
    struct DriftStage<'a>(ShiftStage<'a>, bool);
    impl Stage for DriftStage<'_> {
        fn num_candidates(&self) -> usize {
            self.0.num_candidates()
        }
        fn transition(&self, c: usize, x: f64) -> Option<Transition> {
            let t = self.0.transition(c, x)?;
            let drift = if self.1 { 0.0 } else { -0.001 };
            Some(Transition {
                next_state: t.next_state + drift,
                cost: t.cost,
            })
        }
    }
    impl Problem for Drift {
        type Stage<'a> = DriftStage<'a>;
        fn num_stages(&self) -> usize {
            self.0.num_stages()
        }
        fn stage(&self, k: usize) -> DriftStage<'_> {
            DriftStage(self.0.stage(k), k == 0)
        }
    }
    let p = Drift(Shift { step: 0.1, moves });
    let grid = StateGrid::linspace(0.0, 1.0, 11).unwrap();
    let sol = solve_with_final_window(&p, &grid, (0.549, 0.556), 0.5).unwrap();
    assert!(sol.is_optimal(), "{:?}", sol.termination);
    assert!((sol.forward.total_cost - 1.0).abs() < 1e-12);
    let xf = sol.forward.final_state();
    assert!((0.549..=0.556).contains(&xf), "final state {xf}");
}

// ---------------------------------------------------------------------------
// Families: members that share next states and differ in costs and in the
// candidates they offer, solved in one pass, against their own solves.

/// Next state of shared move `d` at `x`: off the grid, rising with `x`,
/// infeasible below `x = −d` (so members' feasible intervals differ).
fn curved(d: f64, x: f64) -> f64 {
    if x < -d {
        f64::NAN
    } else {
        x + d + 0.05 * x * x
    }
}

#[derive(Clone, Debug)]
struct Curved {
    /// `moves[k]` = shared moves of stage k.
    moves: Vec<Vec<f64>>,
    /// `offers[m][k][c]` = member m's cost of move c at stage k, if offered.
    offers: Vec<Vec<Vec<Option<f64>>>>,
}

/// Member `m` of a [`Curved`] family as a problem of its own.
struct CurvedMember(std::sync::Arc<Curved>, usize);

struct CurvedMemberStage {
    moves: Vec<(f64, f64)>,
}

impl Stage for CurvedMemberStage {
    fn num_candidates(&self) -> usize {
        self.moves.len()
    }
    fn transition(&self, c: usize, x: f64) -> Option<Transition> {
        let (d, cost) = self.moves[c];
        let next_state = curved(d, x);
        (!next_state.is_nan()).then_some(Transition { next_state, cost })
    }
}

impl Problem for CurvedMember {
    type Stage<'a> = CurvedMemberStage;
    fn num_stages(&self) -> usize {
        self.0.moves.len()
    }
    fn stage(&self, k: usize) -> CurvedMemberStage {
        let offers = &self.0.offers[self.1][k];
        CurvedMemberStage {
            moves: self.0.moves[k]
                .iter()
                .zip(offers)
                .filter_map(|(&d, g)| g.map(|g| (d, g)))
                .collect(),
        }
    }
}

struct CurvedFamily {
    family: std::sync::Arc<Curved>,
    members: Vec<CurvedMember>,
}

struct CurvedShared<'a> {
    family: &'a Curved,
    k: usize,
}

impl SharedStage for CurvedShared<'_> {
    fn num_candidates(&self) -> usize {
        self.family.moves[self.k].len()
    }
    fn next_batch(&self, c: usize, states: &[f64], next: &mut [f64]) {
        let d = self.family.moves[self.k][c];
        for (n, &x) in next.iter_mut().zip(states) {
            *n = curved(d, x);
        }
    }
    fn cost(&self, member: usize, c: usize) -> Option<f64> {
        self.family.offers[member][self.k][c]
    }
}

impl Family for CurvedFamily {
    type Member = CurvedMember;
    type Shared<'a> = CurvedShared<'a>;
    fn members(&self) -> &[CurvedMember] {
        &self.members
    }
    fn shared(&self, k: usize) -> CurvedShared<'_> {
        CurvedShared {
            family: &self.family,
            k,
        }
    }
}

fn curved_case() -> impl Strategy<Value = (Curved, usize, usize)> {
    (2usize..=6, 1usize..=8, 1usize..=5, 11usize..=41).prop_flat_map(
        |(stages, cands, members, n)| {
            let moves =
                proptest::collection::vec(proptest::collection::vec(-0.3f64..0.3, cands), stages);
            let offer = proptest::option::weighted(0.7, 0.0f64..5.0);
            let offers = proptest::collection::vec(
                proptest::collection::vec(proptest::collection::vec(offer, cands), stages),
                members,
            );
            (moves, offers, Just(n), 0..n)
                .prop_map(|(moves, offers, n, i0)| (Curved { moves, offers }, n, i0))
        },
    )
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

proptest! {
    #[test]
    fn family_members_equal_their_own_solves_bit_for_bit((c, n, i0) in curved_case()) {
        let grid = StateGrid::linspace(0.0, 1.0, n).unwrap();
        let window = (0.4, 0.43);
        let x0 = grid.points()[i0];
        let family = std::sync::Arc::new(c);
        let fam = CurvedFamily {
            members: (0..family.offers.len()).map(|m| CurvedMember(family.clone(), m)).collect(),
            family,
        };
        let together = solve_family_with_final_window(&fam, &grid, window, x0).unwrap();
        prop_assert_eq!(together.len(), fam.members.len());
        for (m, (p, t)) in fam.members.iter().zip(&together).enumerate() {
            let alone = solve_with_final_window(p, &grid, window, x0).unwrap();
            prop_assert_eq!(t.j0.to_bits(), alone.j0.to_bits(), "member {} j0", m);
            prop_assert_eq!(&t.termination, &alone.termination, "member {}", m);
            prop_assert_eq!(t.transitions_evaluated, alone.transitions_evaluated, "member {}", m);
            prop_assert_eq!(&t.forward.candidates, &alone.forward.candidates, "member {}", m);
            prop_assert_eq!(bits(&t.forward.states), bits(&alone.forward.states), "member {}", m);
        }
    }
}

#[test]
fn family_of_members_with_different_stage_counts_is_refused() {
    let short = Shift {
        step: 0.1,
        moves: vec![vec![(0, 0.0)]],
    };
    struct Two(Vec<Shift>);
    struct NoShared;
    impl SharedStage for NoShared {
        fn num_candidates(&self) -> usize {
            0
        }
        fn next_batch(&self, _c: usize, _s: &[f64], _n: &mut [f64]) {}
        fn cost(&self, _m: usize, _c: usize) -> Option<f64> {
            None
        }
    }
    impl Family for Two {
        type Member = Shift;
        type Shared<'a> = NoShared;
        fn members(&self) -> &[Shift] {
            &self.0
        }
        fn shared(&self, _k: usize) -> NoShared {
            NoShared
        }
    }
    let long = Shift {
        step: 0.1,
        moves: vec![vec![(0, 0.0)]; 2],
    };
    let grid = StateGrid::linspace(0.0, 1.0, 11).unwrap();
    let err = solve_family_with_final_window(&Two(vec![short, long]), &grid, (0.5, 0.5), 0.5)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("member 1 has 2 stages, member 0 has 1"),
        "{err}"
    );
}
