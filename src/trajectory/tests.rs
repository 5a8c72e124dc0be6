//! Invariants of trajectories on the WLTC (coarse grid), their detection of
//! broken trajectories, strategy names and point selection.

use super::rows::ALONE_SHARE;
use super::verify::{self, Violation};
use super::*;
use crate::coarse_grid;
use crate::cycle::standard::wltc_class3b;
use crate::pareto::compute_front;

struct Case {
    params: VehicleParams,
    arch: Arch,
    setup: coarse_grid::Setup,
    front: Front,
}

/// The front of `arch` on the WLTC on a coarse grid: quick; the invariants
/// hold on any grid.
fn wltc(arch: Arch) -> Case {
    let params = VehicleParams::default();
    let setup = coarse_grid::Setup::new(&params, &wltc_class3b().unwrap(), arch);
    let front = compute_front(&setup.input(&params), &coarse_grid::sweep()).unwrap();
    Case {
        params,
        arch,
        setup,
        front,
    }
}

impl Case {
    fn trace(&self, strategies: &[Strategy]) -> Vec<Trajectory> {
        let input = TraceInput {
            params: &self.params,
            mission: &self.setup.mission,
            arch: self.arch,
            set: &self.setup.set,
            dp: &self.setup.dp,
            nox_0_g: self.setup.nox_0_g,
        };
        compute(&input, &self.front, strategies).unwrap()
    }
}

const ALL: [Strategy; 5] = [
    Strategy::Star,
    Strategy::Tri,
    Strategy::EqualNox,
    Strategy::MinNox,
    Strategy::Weight(50.0),
];

/// Relative difference, with the scale floored at 1e-300.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn wltc_trajectories_sum_to_their_points_and_keep_soc_and_power_balance() {
    for arch in Arch::HYBRIDS {
        let case = wltc(arch);
        let dt = case.setup.mission.dt_s;
        let b = &case.params.battery;
        for t in case.trace(&ALL) {
            let (rows, info) = (&t.rows, &t.info);
            let what = format!("{arch} {}", info.strategy);
            assert_eq!(rows.len(), case.setup.mission.len(), "{what}");
            let h2: f64 = rows.iter().map(|r| r.h2_gps * dt).sum();
            let nox: f64 = rows.iter().map(|r| r.nox_mgps * 1e-3 * dt).sum();
            assert!(
                rel(h2, info.h2_g) <= 1e-9,
                "{what}: H2 {h2} vs {}",
                info.h2_g
            );
            assert!(
                rel(nox, info.nox_g) <= 1e-9,
                "{what}: NOx {nox} vs {}",
                info.nox_g
            );
            let last = rows.last().unwrap().soc_end;
            assert!(
                (last - info.final_soc).abs() <= 1e-9,
                "{what}: final SoC {last}"
            );
            assert!((rows[0].soc_start - b.soc_target).abs() <= 1e-12, "{what}");
            for (k, r) in rows.iter().enumerate() {
                assert!(
                    (b.soc_min..=b.soc_max).contains(&r.soc_end),
                    "{what}: stage {k} SoC {}",
                    r.soc_end
                );
                let sum = r.motor_power_w + r.generator_power_w + r.aux_power_w;
                // Single-precision controls: 1e-6 of the powers that add up.
                let scale = r.motor_power_w.abs() + r.generator_power_w.abs() + r.aux_power_w;
                assert!(
                    (r.battery_power_w - sum).abs() <= 1e-6 * scale,
                    "{what}: stage {k}: P_b {} vs {sum}",
                    r.battery_power_w
                );
            }
        }
    }
}

#[test]
fn engine_rates_of_the_rows_are_those_of_the_engine_map_at_the_recorded_point() {
    let case = wltc(Arch::Mixed);
    let e = &case.params.engine;
    for t in case.trace(&[Strategy::Star, Strategy::MinNox]) {
        let on: Vec<&TrajectoryRow> = t.rows.iter().filter(|r| r.engine_torque_nm > 0.0).collect();
        assert!(!on.is_empty());
        for r in on {
            // The controls are stored in single precision (1e-5 relative
            // below), which can put a full-load point just above T_max.
            let w = r.engine_speed_radps;
            let t_max = e.max_torque(w).unwrap();
            assert!(
                r.engine_torque_nm <= t_max * (1.0 + 1e-7),
                "T_e {}",
                r.engine_torque_nm
            );
            let (h2, nox) = e.operate(w, r.engine_torque_nm.min(t_max)).unwrap();
            assert!(rel(h2, r.h2_gps) < 1e-5, "H2 {h2} vs {}", r.h2_gps);
            assert!(
                rel(nox * 1e3, r.nox_mgps) < 1e-5,
                "NOx {nox} vs {}",
                r.nox_mgps
            );
            assert!(r.lambda > 1.0 && r.lambda < 4.0, "λ {}", r.lambda);
        }
    }
}

#[test]
fn modes_gears_and_machines_follow_the_architecture() {
    let par = wltc(Arch::Parallel).trace(&[Strategy::Star]).remove(0);
    assert!(par.rows.iter().all(|r| r.mode == 2 || r.mode == 3));
    assert!(par.rows.iter().all(|r| r.generator_power_w == 0.0));
    let coupled: Vec<_> = par.rows.iter().filter(|r| r.mode == 2).collect();
    assert!(coupled.iter().all(|r| (1..=7).contains(&r.gear)));
    assert!(
        coupled.iter().any(|r| r.gear >= 5),
        "WLTC reaches the upper gears"
    );
    let series = wltc(Arch::Series);
    let ratio = series.params.driveline.generator_ratio;
    let ser = series.trace(&[Strategy::Star]).remove(0);
    assert!(ser
        .rows
        .iter()
        .all(|r| r.gear == 0 && (r.mode == 1 || r.mode == 3)));
    let gen: Vec<_> = ser.rows.iter().filter(|r| r.mode == 1).collect();
    assert!(!gen.is_empty());
    for r in gen {
        assert!((r.generator_speed_radps / r.engine_speed_radps - ratio).abs() < 1e-9);
        assert!(
            r.generator_power_w < 0.0,
            "the genset charges: {}",
            r.generator_power_w
        );
    }
}

#[test]
fn ev_energy_is_the_positive_motor_energy_of_the_ev_stages() {
    let t = wltc(Arch::Mixed).trace(&[Strategy::Star]).remove(0);
    let by_hand: f64 = t
        .rows
        .iter()
        .filter(|r| r.mode == 3 && r.motor_power_w > 0.0)
        .map(|r| r.motor_power_w)
        .sum();
    assert!(
        by_hand > 1e5,
        "S★ drives electrically on the WLTC: {by_hand} J"
    );
    assert!(rel(t.info.ev_energy_j, by_hand) <= 1e-12);
    assert!(rel(ev_energy_j(&t.rows, 2.0), 2.0 * by_hand) <= 1e-12);
}

#[test]
fn the_csv_reads_back_to_the_same_rows() {
    let t = wltc(Arch::Series).trace(&[Strategy::Tri]).remove(0);
    let text = rows::to_csv(&t.rows);
    assert!(text.starts_with("time_s,speed_mps,accel_mps2,grade_pct,wheel_torque_nm,mode,gear,"));
    assert_eq!(rows::parse_csv(&text).unwrap(), t.rows);
    let e = rows::parse_csv("time_s,speed_mps\n0,x\n").unwrap_err();
    assert!(e.contains("line"), "{e}");
}

#[test]
fn verify_detects_each_broken_invariant() {
    let case = wltc(Arch::Mixed);
    let t = case.trace(&[Strategy::Star]).remove(0);
    let point = &case.front.points[case.front.star];
    let (b, dt) = (&case.params.battery, case.setup.mission.dt_s);
    assert_eq!(verify::check(&t.rows, point, b, dt), Ok(()));
    let broken = |f: &dyn Fn(&mut Vec<TrajectoryRow>)| {
        let mut rows = t.rows.clone();
        f(&mut rows);
        verify::check(&rows, point, b, dt).unwrap_err()
    };
    let k = t.rows.iter().position(|r| r.h2_gps > 0.0).unwrap();
    let e = broken(&|r| r[k].h2_gps += 1e-3);
    assert!(matches!(e, Violation::Total { quantity: "H2", .. }), "{e}");
    let e = broken(&|r| r[k].nox_mgps += 1e-3);
    assert!(
        matches!(
            e,
            Violation::Total {
                quantity: "NOx",
                ..
            }
        ),
        "{e}"
    );
    let e = broken(&|r| r[10].soc_start += 1e-6);
    assert!(matches!(e, Violation::SocStart { stage: 10, .. }), "{e}");
    let e = broken(&|r| r.last_mut().unwrap().soc_end += 1e-6);
    assert!(matches!(e, Violation::FinalSoc { .. }), "{e}");
    let e = broken(&|r| {
        r[3].soc_end = 0.95;
        r[4].soc_start = 0.95;
    });
    assert!(matches!(e, Violation::SocWindow { stage: 3, .. }), "{e}");
    let e = broken(&|r| r[k].generator_power_w += 1.0);
    assert!(matches!(e, Violation::PowerBalance { .. }), "{e}");
    assert!(e.to_string().contains("battery power"), "{e}");
    let e = broken(&|r| {
        r.pop();
    });
    assert!(matches!(e, Violation::Stages { .. }), "{e}");
}

#[test]
fn strategies_parse_from_names_and_weights_without_repetition() {
    let named: Vec<Strategy> = "star,tri,equal_nox,min_nox,star"
        .split(',')
        .map(|n| n.parse().unwrap())
        .collect();
    let weights = [
        Strategy::weight(10.0).unwrap(),
        Strategy::weight(10.0).unwrap(),
    ];
    let s = unique(named.into_iter().chain(weights));
    assert_eq!(
        s,
        [
            Strategy::Star,
            Strategy::Tri,
            Strategy::EqualNox,
            Strategy::MinNox,
            Strategy::Weight(10.0)
        ]
    );
    assert_eq!(Strategy::Weight(1500.0).name(), "weight_1.5e3");
    for (i, n) in STRATEGY_NAMES.iter().enumerate() {
        assert_eq!(s[i].name(), *n);
    }
    let e = "sq".parse::<Strategy>().unwrap_err().to_string();
    assert!(e.contains("`sq`") && e.contains("min_nox"), "{e}");
    let e = Strategy::weight(-1.0).unwrap_err().to_string();
    assert!(e.starts_with("-1: expected a NOx weight"), "{e}");
    assert!(Strategy::weight(f64::NAN).is_err() && Strategy::weight(f64::INFINITY).is_err());
}

fn point(weight: f64, h2_g: f64, nox_g: f64) -> OperatingPoint {
    OperatingPoint {
        weight,
        h2_g,
        nox_g,
        final_soc: 0.7,
        j0_g: h2_g,
        forward_cost_g: h2_g,
        choices: Vec::new(),
        transitions: 0,
    }
}

#[test]
fn selection_takes_exact_points_nearest_pareto_points_or_s_square() {
    let mut f = Front {
        points: vec![
            point(0.0, 100.0, 1.0),
            point(1.0, 101.0, 0.5),
            point(2.0, 110.0, 0.45),
            point(4.0, 104.0, 0.1),
            point(8.0, 109.0, 0.05),
        ],
        star: 0,
        square: 4,
        triangle: None,
        triangle_h2_g: 103.0,
        triangle_nox_g: 0.12,
        triangle_reachable: true,
    };
    assert_eq!(select(&f, Strategy::Star, 0.6), Some((0, Selection::Exact)));
    assert_eq!(
        select(&f, Strategy::MinNox, 0.6),
        Some((4, Selection::Exact))
    );
    assert_eq!(
        select(&f, Strategy::Tri, 0.6),
        Some((3, Selection::NearestPoint))
    );
    // Point 2 (NOx 0.45) is dominated by point 3: S⁻⁻ near 0.46 takes point 1.
    assert_eq!(
        select(&f, Strategy::EqualNox, 0.46),
        Some((1, Selection::NearestPoint))
    );
    f.triangle = Some(3);
    assert_eq!(select(&f, Strategy::Tri, 0.6), Some((3, Selection::Exact)));
    f.triangle = None;
    f.triangle_reachable = false;
    assert_eq!(
        select(&f, Strategy::Tri, 0.6),
        Some((4, Selection::SquareForTri))
    );
    assert_eq!(select(&f, Strategy::Weight(3.0), 0.6), None);
}

#[test]
fn engine_use_separates_series_alone_boost_and_charging() {
    let t = wltc(Arch::Mixed).trace(&[Strategy::Star]).remove(0);
    let mut r = t.rows.iter().find(|r| r.mode == 2).unwrap().clone();
    r.wheel_torque_nm = 200.0;
    for (engine, want) in [
        (200.0 * (1.0 + ALONE_SHARE * 0.9), EngineUse::ParallelAlone),
        (200.0 * (1.0 - ALONE_SHARE * 0.9), EngineUse::ParallelAlone),
        (150.0, EngineUse::ParallelBoost),
        (260.0, EngineUse::ParallelCharging),
    ] {
        r.engine_wheel_torque_nm = engine;
        assert_eq!(r.engine_use(), Some(want), "engine {engine} Nm");
    }
    r.mode = 1;
    assert_eq!(r.engine_use(), Some(EngineUse::Series));
    r.engine_torque_nm = 0.0;
    assert_eq!(r.engine_use(), None, "engine off");
}

#[test]
fn a_written_folder_reads_back_and_a_short_file_is_named() {
    let case = wltc(Arch::Series);
    let t = case.trace(&[Strategy::Star, Strategy::MinNox]);
    let manifest = TrajectoryManifest {
        mission: case.setup.mission.name.clone(),
        dt_s: case.setup.mission.dt_s,
        stages: case.setup.mission.len(),
        vehicle: None,
        convention: Convention::Fair,
        h2_0_g: 1.0,
        nox_0_g: case.setup.nox_0_g,
        trajectories: Vec::new(),
    };
    let d = tempfile::tempdir().unwrap();
    let written = files::write(d.path(), manifest, &t).unwrap();
    assert_eq!(written.len(), 3);
    let back = files::read(d.path()).unwrap();
    assert_eq!(back.len(), 1);
    assert_eq!(back[0].rows[1], t[1].rows);
    assert_eq!(
        back[0].manifest.trajectories[0].file.as_deref(),
        Some("wltc_class3b_series_star.csv")
    );
    let p = d.path().join("wltc_class3b_series_min_nox.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let short: String = text.lines().take(11).map(|l| format!("{l}\n")).collect();
    std::fs::write(&p, short).unwrap();
    let e = files::read(d.path()).unwrap_err().to_string();
    assert!(
        e.contains("min_nox.csv") && e.contains("10 rows") && e.contains("1800 stages"),
        "{e}"
    );
    let empty = tempfile::tempdir().unwrap();
    let e = files::read(empty.path()).unwrap_err().to_string();
    assert!(e.contains("no *_trajectories.json"), "{e}");
}
