//! Physics invariants of the base simulation and of the optimal fronts.

use h2hev::cycle::standard::standard_cycles;
use h2hev::cycle::{Cycle, GradeOptions};
use h2hev::evaluate::{candidates, evaluate_arch, Settings};
use h2hev::mission::Mission;
use h2hev::ocp::{solve_weight, solve_weights};
use h2hev::simulate::simulate_base;
use h2hev::vehicle::{Arch, Convention, VehicleParams};

fn standard(name: &str) -> Mission {
    let c = standard_cycles()
        .unwrap()
        .into_iter()
        .find(|c| c.name == name)
        .unwrap();
    Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
}

#[test]
fn wltc_distance_duration_and_base_consumption_in_band() {
    let m = standard("wltc_class3b");
    assert!(
        (m.features.distance_m - 23_266.3).abs() < 1.0,
        "{}",
        m.features.distance_m
    );
    assert!((m.features.duration_s - 1800.0).abs() < 1e-9);
    let sim = simulate_base(&VehicleParams::default(), &m).unwrap();
    assert!(
        (1.5..=2.5).contains(&sim.h2_kg_per_100km),
        "{} kg/100 km",
        sim.h2_kg_per_100km
    );
}

#[test]
fn base_energy_balance_closes_per_step_and_in_total() {
    let p = VehicleParams::default();
    for name in ["wltc_class3b", "mountain"] {
        let m = standard(name);
        let sim = simulate_base(&p, &m).unwrap();
        let e = &sim.energy;
        // Engine work = H2 energy × efficiency, and it covers wheel, driveline, clutch and auxiliaries.
        let supplied = e.wheel_positive_j + e.driveline_loss_j + e.clutch_loss_j + e.aux_j;
        assert!(
            (e.engine_j - supplied).abs() < 1e-9 * e.engine_j,
            "{name}: {} vs {}",
            e.engine_j,
            supplied
        );
        // Per step: ω_e·T_e equals the brake-efficiency share of the fuel power.
        for r in sim.trace.iter().filter(|r| r.h2_gps > 0.0) {
            let eta = p
                .engine
                .efficiency(r.engine_speed_radps, r.engine_torque_nm)
                .unwrap();
            let fuel_w = r.h2_gps * 1e-3 * p.engine.spec().lower_heating_value_jpkg;
            assert!(
                (fuel_w * eta - r.engine_speed_radps * r.engine_torque_nm).abs() < 1e-6 * fuel_w
            );
        }
        // Wheel energy against an independent integration of the road-load equation (eq. 5).
        let mass = p.masses.base_kg;
        let (mut pos, mut neg) = (0.0, 0.0);
        for s in &m.stages {
            let angle = s.grade.atan();
            let f = 0.0143 * mass * 9.81 * angle.cos()
                + 0.5 * 1.2 * 1.165 * s.speed_mps.powi(2)
                + mass * 9.81 * angle.sin()
                + 1.05 * mass * s.accel_mps2;
            let w = f * s.speed_mps;
            if w > 0.0 {
                pos += w;
            } else {
                neg -= w;
            }
        }
        assert!(
            (e.wheel_positive_j / pos - 1.0).abs() < 1e-3,
            "{name}: wheel {} vs hand {}",
            e.wheel_positive_j,
            pos
        );
        assert!(
            (e.brake_j / neg - 1.0).abs() < 1e-3,
            "{name}: brake {} vs hand {}",
            e.brake_j,
            neg
        );
    }
}

#[test]
fn every_standard_cycle_is_drivable_by_the_base_vehicle() {
    let p = VehicleParams::default();
    for c in standard_cycles().unwrap() {
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        let sim = simulate_base(&p, &m).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        assert!(sim.h2_g > 0.0 && sim.nox_g > 0.0);
    }
}

#[test]
fn too_steep_a_climb_is_an_error_naming_time_and_torque() {
    let t: Vec<f64> = (0..60).map(|i| i as f64).collect();
    let v = vec![25.0; 60];
    let c = Cycle::new("wall", t, v, None, Some(vec![80.0; 60])).unwrap();
    let opts = GradeOptions {
        max_abs_grade: 1.0,
        ..GradeOptions::default()
    };
    let m = Mission::from_cycle(&c, &opts).unwrap();
    let e = simulate_base(&VehicleParams::default(), &m)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t = 0 s") && e.contains("Nm") && e.contains("full-load torque"),
        "{e}"
    );
}

/// A 6-minute urban-like piece of WLTC (its first 360 s).
fn short_wltc() -> Mission {
    let c = standard_cycles()
        .unwrap()
        .into_iter()
        .find(|c| c.name == "wltc_class3b")
        .unwrap();
    let n = 361;
    let c = Cycle::new(
        "wltc_first_360s",
        c.time_s[..n].to_vec(),
        c.speed_mps[..n].to_vec(),
        None,
        None,
    )
    .unwrap();
    Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
}

#[test]
fn fronts_are_monotone_charge_sustaining_and_forward_matches_backward() {
    let p = VehicleParams::default();
    let m = short_wltc();
    let base = simulate_base(&p, &m).unwrap();
    for arch in Arch::HYBRIDS {
        let r = evaluate_arch(&p, &m, &base, arch, &Settings::standard()).unwrap();
        let pts = &r.front.points;
        let nox_span = r.kpis.nox_star_g - r.kpis.nox_min_g;
        let h2_span = r.kpis.h2_square_g - r.kpis.h2_star_g;
        assert!(pts.len() >= 20, "{arch}: {} points", pts.len());
        for w in pts.windows(2) {
            // A larger NOx weight never buys more NOx or less H2; slack of
            // 1 % of the front's span for the SoC-grid interpolation.
            assert!(
                w[1].nox_g <= w[0].nox_g + 0.01 * nox_span,
                "{arch}: NOx rises with the weight: {} -> {}",
                w[0].nox_g,
                w[1].nox_g
            );
            assert!(
                w[1].h2_g >= w[0].h2_g - 0.01 * h2_span,
                "{arch}: H2 falls with the weight: {} -> {}",
                w[0].h2_g,
                w[1].h2_g
            );
        }
        for q in pts {
            assert!(
                (q.final_soc - 0.7).abs() <= 1e-3,
                "{arch}: final SoC {}",
                q.final_soc
            );
            assert!(
                q.final_soc >= 0.7 - 1e-12,
                "{arch}: ends below the start: {}",
                q.final_soc
            );
            // The forward pass re-optimises at the true SoC: it never does worse
            // than the backward pass promised (1 % slack) and may beat the
            // interpolated cost-to-go at extreme weights, where the cost is
            // almost all λ_N·NOx (on this piece by up to 11 % with the SoC
            // step 0.004 at λ_N ≈ 4e6, 7 % with 0.002).
            let rel = (q.forward_cost_g - q.j0_g) / q.j0_g.max(1e-9);
            assert!(
                rel < 0.01 && rel > -0.15,
                "{arch} weight {}: forward {} vs backward {}",
                q.weight,
                q.forward_cost_g,
                q.j0_g
            );
        }
    }
}

/// The front's sweep solves weights as one family per thread: each weight's
/// point must be that of its own solve, bit for bit, so that the result does
/// not depend on the number of threads.
#[test]
fn weights_solved_together_equal_weights_solved_alone() {
    let p = VehicleParams::default();
    let m = short_wltc();
    let s = Settings::standard();
    let weights = [0.0, 0.4, 3.0, 25.0, 400.0, 1e5];
    for arch in Arch::HYBRIDS {
        let set = candidates(&p, &m, arch, &s.candidates).unwrap();
        let together = solve_weights(&set, &p.battery, m.dt_s, &s.dp, &weights).unwrap();
        assert_eq!(together.len(), weights.len());
        for (t, &w) in together.iter().zip(&weights) {
            let alone = solve_weight(&set, &p.battery, m.dt_s, &s.dp, w).unwrap();
            assert_eq!(t.weight, w);
            assert_eq!(t.choices, alone.choices, "{arch} weight {w}");
            assert_eq!(t.j0_g.to_bits(), alone.j0_g.to_bits(), "{arch} weight {w}");
            assert_eq!(
                t.final_soc.to_bits(),
                alone.final_soc.to_bits(),
                "{arch} weight {w}"
            );
            assert_eq!(t.transitions, alone.transitions, "{arch} weight {w}");
        }
        assert!(
            together.windows(2).any(|q| q[0].choices != q[1].choices),
            "{arch}: the weights must lead to different controls"
        );
    }
}

/// A thread reuses the buffers of its last solve: a solve after a longer
/// mission with more weights (other stages, staircases and table sizes)
/// must give the bits of the same solve on a thread that solved nothing.
#[test]
fn a_solve_does_not_depend_on_what_its_thread_solved_before() {
    let p = VehicleParams::default();
    let s = Settings::standard();
    let weights = [0.2, 5.0, 80.0];
    let solve = |earlier: bool| {
        let (p, s) = (p.clone(), s.clone());
        std::thread::spawn(move || {
            if earlier {
                let long = standard("wltc_class3b");
                let set = candidates(&p, &long, Arch::Series, &s.candidates).unwrap();
                let many = [0.0, 0.1, 1.0, 3.0, 10.0, 30.0, 100.0, 1e3, 1e4];
                solve_weights(&set, &p.battery, long.dt_s, &s.dp, &many).unwrap();
                solve_weight(&set, &p.battery, long.dt_s, &s.dp, 2.0).unwrap();
            }
            let m = short_wltc();
            let set = candidates(&p, &m, Arch::Mixed, &s.candidates).unwrap();
            let mut points = solve_weights(&set, &p.battery, m.dt_s, &s.dp, &weights).unwrap();
            points.push(solve_weight(&set, &p.battery, m.dt_s, &s.dp, 1.0).unwrap());
            points
                .iter()
                .map(|q| (q.choices.clone(), q.j0_g.to_bits(), q.final_soc.to_bits()))
                .collect::<Vec<_>>()
        })
        .join()
        .unwrap()
    };
    assert_eq!(solve(true), solve(false));
}

/// The H2 saving at NOx₀ of the parallel, series and mixed vehicle on WLTC
/// under `convention`.
fn wltc_equal_nox_savings(convention: Convention) -> [f64; 3] {
    let p = convention.apply(&VehicleParams::default());
    let m = standard("wltc_class3b");
    let base = simulate_base(&p, &m).unwrap();
    Arch::HYBRIDS.map(|a| {
        evaluate_arch(&p, &m, &base, a, &Settings::standard())
            .unwrap()
            .kpis
            .equal_nox_h2_saving
    })
}

/// MODEL.md §9's qualitative picture on WLTC at equal NOx, under the
/// paper's convention: every hybrid saves H2, the series one more than the
/// parallel one, the mixed one most.
#[test]
fn on_wltc_every_hybrid_beats_base_at_equal_nox_series_beats_parallel_and_mixed_is_best() {
    let [par, ser, mix] = wltc_equal_nox_savings(Convention::Paper);
    assert!(
        par > 0.0 && ser > 0.0 && mix > 0.0,
        "savings {par} {ser} {mix}"
    );
    assert!(
        mix > par && mix > ser,
        "mixed {mix} not the best (parallel {par}, series {ser})"
    );
    assert!(ser > par, "series {ser} not ahead of parallel {par}");
}

/// Under the fair convention the mixed vehicle still saves most, while the
/// series and parallel ones tie: 0.09 pp apart on the SoC step 0.001, less
/// than `--check-convergence` moves either (README "Convergence").
#[test]
fn under_the_fair_convention_mixed_is_best_and_series_ties_parallel_on_wltc() {
    let [par, ser, mix] = wltc_equal_nox_savings(Convention::Fair);
    assert!(par > 0.0 && ser > 0.0, "savings {par} {ser}");
    assert!(
        mix > par + 0.01 && mix > ser + 0.01,
        "mixed {mix} not ahead by 1 pp (parallel {par}, series {ser})"
    );
    assert!(
        (ser - par).abs() <= 0.003,
        "series {ser} and parallel {par} more than 0.3 pp apart"
    );
}

#[test]
fn on_the_highway_s_triangle_is_unreachable_and_square_is_used() {
    let p = VehicleParams::default();
    let m = standard("highway");
    let base = simulate_base(&p, &m).unwrap();
    let r = evaluate_arch(&p, &m, &base, Arch::Mixed, &Settings::standard()).unwrap();
    let k = &r.kpis;
    assert!(
        !k.s_tri_reachable,
        "S▲ reachable on the highway (NOx min {} vs target {})",
        k.nox_min_g,
        0.1 * k.nox_0_g
    );
    assert!(
        (k.h2_tri_g - k.h2_square_g).abs() < 1e-9,
        "■ fallback not used"
    );
    assert!((k.dh2 - (1.0 - k.h2_square_g / k.h2_0_g)).abs() < 1e-12);
}

#[test]
fn wltc_kpis_are_grid_converged_to_0_3_percentage_points() {
    let p = VehicleParams::default();
    let m = standard("wltc_class3b");
    let base = simulate_base(&p, &m).unwrap();
    let s = Settings::standard();
    for arch in Arch::HYBRIDS {
        let a = evaluate_arch(&p, &m, &base, arch, &s).unwrap().kpis;
        let b = evaluate_arch(&p, &m, &base, arch, &s.refined())
            .unwrap()
            .kpis;
        for (name, x, y) in [
            ("dh2_add", a.dh2_add, b.dh2_add),
            ("dh2", a.dh2, b.dh2),
            ("f_x", a.f_x, b.f_x),
            (
                "equal_nox_h2_saving",
                a.equal_nox_h2_saving,
                b.equal_nox_h2_saving,
            ),
        ] {
            assert!(
                (x - y).abs() <= 0.003,
                "{arch} {name}: {x} on the default grid, {y} refined"
            );
        }
    }
}
