//! The DPM parallel-HEV benchmark (`benchmarks/dpm-hev/README.md`).
//!
//! Plausibility of the pinned numbers, with the same model:
//! - the engine alone (u = 0) burns 0.196 kg on JN10-15 (positive wheel
//!   energy 1.93 MJ, braking energy 0.99 MJ, engine drag ≈ 22–30 Nm whenever
//!   the engine turns, no idle fuel), 0.194 kg without the 14 launch steps on
//!   which it is infeasible (below 100 rad/s);
//! - the hybrid optimum must be below that (engine off at low load,
//!   regenerative braking) and above ≈ 0.08 kg (wheel energy net of a full
//!   round trip of the braking energy at peak efficiencies);
//! - the final SoC must sit in or at the edge of the window [0.55, 0.56].

use h2hev::bench::dpm_hev::{run_dpm_hev, run_dpm_hev_strict, DpmHev};
use h2hev::dp::{InfeasibleCause, Termination};

fn rel_close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn dpm_hev_61x21_dpm_compat_fuel_fwd_and_j0_regression() {
    let r = run_dpm_hev(61, 21).unwrap();
    assert_eq!(r.termination, Termination::Optimal);
    assert_eq!(r.transitions_evaluated, 661 * 61 * 21);
    assert!(
        rel_close(r.fuel_fwd_kg, 0.136_051_958_314_026_86, 1e-9),
        "fuel_fwd_kg = {:.17}",
        r.fuel_fwd_kg
    );
    assert!(
        rel_close(r.j0_kg, 0.134_064_049_635_288_2, 1e-9),
        "j0_kg = {:.17}",
        r.j0_kg
    );
    assert!(
        (0.549..=0.561).contains(&r.final_soc),
        "final_soc = {}",
        r.final_soc
    );
}

#[test]
fn dpm_hev_result_is_below_engine_only_fuel() {
    let p = DpmHev::new(21).unwrap();
    let engine_only: f64 = (0..p.samples().len())
        .filter_map(|n| p.drivetrain(n, 0.0))
        .map(|d| d.fuel_kg)
        .sum();
    // Feasible steps only (the 14 launch steps need the motor).
    assert!(
        (engine_only - 0.1938).abs() < 1e-3,
        "engine only: {engine_only} kg"
    );
    for (nx, nu) in [(61, 21), (121, 41)] {
        let r = run_dpm_hev(nx, nu).unwrap();
        assert!(r.fuel_fwd_kg > 0.08 && r.fuel_fwd_kg < engine_only, "{r:?}");
        assert!((0.549..=0.561).contains(&r.final_soc), "{r:?}");
    }
}

#[test]
fn dpm_hev_strict_is_infeasible_on_the_coarse_grid_and_feasible_on_a_finer_one() {
    // With +∞ outside the window and no finite-MyInf leakage, the coarse grid
    // cannot keep a feasible cost-to-go at x0: one second changes the SoC by
    // far less than the step 0.005, so no point outside [0.55, 0.56] is ever
    // finite, and each motor-only launch second (engine below 100 rad/s,
    // ΔSoC ≈ −5e-4) makes the lowest finite interval infinite; at some stage
    // no grid point is finite at all.
    let coarse = run_dpm_hev_strict(61, 21).unwrap();
    // The states reachable from 0.55 do meet the window: the grid alone
    // stands in the way, and the termination says so.
    match coarse.termination {
        Termination::InfeasibleAtStart { x0, located } => {
            assert_eq!(x0, 0.55);
            assert_eq!(located.cause, InfeasibleCause::Grid);
        }
        t => panic!("expected an infeasible start, got {t:?}"),
    }
    let fine = run_dpm_hev_strict(121, 41).unwrap();
    assert_eq!(fine.termination, Termination::Optimal);
    assert!((0.55..=0.56).contains(&fine.final_soc), "{fine:?}");
    assert!(
        fine.fuel_fwd_kg > 0.08 && fine.fuel_fwd_kg < 0.1958,
        "{fine:?}"
    );
    // The forward pass re-optimises on the true model: it cannot beat the
    // grid optimum by more than the interpolation error.
    assert!(rel_close(fine.fuel_fwd_kg, fine.j0_kg, 0.01), "{fine:?}");
}

#[test]
fn dpm_hev_rejects_a_single_control() {
    let err = run_dpm_hev(61, 1).unwrap_err();
    assert!(err.to_string().contains("nu = 1"), "{err}");
}
