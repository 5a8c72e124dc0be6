//! The corpus of malformed inputs in `tests/fixtures/malformed/` (its
//! README says what is wrong with each file) through the command line:
//! every file gives exit code 2 and a message that names the file and the
//! line or the key, and says what was expected.

mod common;

use common::h2hev;
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/malformed")
        .join(name)
}

/// Runs `args` with the fixture `file` last and checks exit code 2 and that
/// stderr names the file (a mission by its file's stem) and holds every part.
fn refused(args: &[&str], file: &str, parts: &[&str]) {
    let out = h2hev().args(args).arg(fixture(file)).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{file}: {err}");
    let stem = file.rsplit_once('.').map_or(file, |(s, _)| s);
    assert!(err.contains(stem), "{file}: no file name in {err}");
    for part in parts {
        assert!(err.contains(part), "{file}: no `{part}` in {err}");
    }
}

#[test]
fn malformed_cycles_are_refused_naming_file_and_line() {
    let cases: [(&str, &[&str]); 12] = [
        ("gap_1e9_s.csv", &["line 4", "gap of 1e9 s", "at most 60 s"]),
        (
            "longer_than_a_day.csv",
            &["line 1443", "at most 86400 s (24 h)"],
        ),
        ("non_utf8.csv", &["line 3", "byte offset 25", "0xff"]),
        (
            "altitude_1e308.csv",
            &["line 2", "altitude_m", "value 1e308", "[-1000, 9000] m"],
        ),
        (
            "speed_1e308.csv",
            &["line 2", "value 1e308 is above the maximum"],
        ),
        ("parked.csv", &["line 4", "covers 0 m", "parked"]),
        (
            "altitude_without_unit.csv",
            &["line 1", "`altitude`", "altitude_m"],
        ),
        ("nan_speed.csv", &["line 3", "NaN is not finite"]),
        (
            "time_not_increasing.csv",
            &["line 4", "strictly increasing"],
        ),
        ("header_only.csv", &["line 1", "0 sample(s)"]),
        ("empty.csv", &["no header line found"]),
        ("fuel_map_all_zero.csv", &["line 2", "no time column"]),
    ];
    for (file, parts) in cases {
        refused(&["mission"], file, parts);
    }
}

#[test]
fn malformed_vehicle_files_are_refused_naming_file_and_key() {
    let cases: [(&str, &[&str]); 17] = [
        (
            "loss_coeffs_8_values.toml",
            &["line 107", "invalid length 8"],
        ),
        ("friction_4_values.toml", &["line 66", "invalid length 4"]),
        ("machine_mass_nan.toml", &["machine.mass_kg = NaN", "kg"]),
        (
            "generator_ratio_negative.toml",
            &["driveline.generator_ratio = -2.4"],
        ),
        (
            "mixed_clutch_ratio_zero.toml",
            &["driveline.mixed_clutch_ratio = 0"],
        ),
        (
            "full_load_torque_negative.toml",
            &["engine.full_load_torque_nm[0] = -120", "Nm"],
        ),
        (
            "lambda_lean_span_nan.toml",
            &["engine.lambda_lean_span = NaN"],
        ),
        (
            "pumping_torque_negative.toml",
            &["engine.pumping_torque_nm = -1000", "Nm"],
        ),
        (
            "nox_ref_negative.toml",
            &["engine.nox_ref_ppm = -100", "ppm"],
        ),
        (
            "willans_high_slope_1.toml",
            &["engine.willans_high_slope = 1", "1/(rad/s)"],
        ),
        (
            "willans_efficiency_negative.toml",
            &["willans_high_slope", "at 630 rad/s"],
        ),
        (
            "upshift_speeds_too_few.toml",
            &["upshift_speeds_kmh = 5 values", "exactly 6"],
        ),
        (
            "stoich_air_fuel_nan.toml",
            &["engine.stoich_air_fuel = NaN"],
        ),
        ("drag_area_1e308.toml", &["road.drag_area_m2 = 1e308", "m²"]),
        (
            "fuel_map_all_zero.toml",
            &["engine.fuel_map_csv", "burn nothing"],
        ),
        ("nox_map_nan.toml", &["nox_map_nan.csv line 4", "`nan`"]),
        (
            "loss_map_non_utf8.toml",
            &["loss_map_non_utf8.csv line 3", "byte 11", "0xff"],
        ),
    ];
    for (file, parts) in cases {
        refused(&["vehicle", "check"], file, parts);
    }
}

#[test]
fn missions_without_a_defined_saving_are_refused_by_front() {
    refused(
        &["front", "--arch", "mixed"],
        "downhill_coasting.csv",
        &["burns 0 g H2", "no positive traction"],
    );
    let vehicle = fixture("nox_free.toml");
    let out = h2hev()
        .args(["front", "--arch", "mixed", "--vehicle"])
        .arg(&vehicle)
        .arg(fixture("flat_50_kmh.csv"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("flat_50_kmh: the base vehicle") && err.contains("emits 0 g NOx"),
        "{err}"
    );
}

/// Runs `front --arch <arch> --vehicle <vehicle>` on `cycle` and checks
/// exit code 2, that stderr holds every part, and that it holds no Debug
/// text (`Name { field: … }`).
fn cannot_drive(vehicle: &str, cycle: PathBuf, arch: &str, parts: &[&str]) {
    let out = h2hev()
        .args(["front", "--arch", arch, "--vehicle"])
        .arg(fixture(vehicle))
        .arg(&cycle)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{vehicle}: {err}");
    for part in parts {
        assert!(err.contains(part), "{vehicle}: no `{part}` in {err}");
    }
    for debug in ["{ ", " }", "Infeasible"] {
        assert!(
            !err.contains(debug),
            "{vehicle}: Debug text `{debug}` in {err}"
        );
    }
}

fn wltc() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cycles/wltc_class3b.csv")
}

#[test]
fn a_weak_engine_names_the_stage_and_its_full_load_torque() {
    cannot_drive(
        "full_load_torque_too_low.toml",
        wltc(),
        "parallel",
        &[
            "wltc_class3b: at t = 140 s (8.9 km/h",
            "128 rad/s in gear 1",
            "full-load torque there is 55.1 Nm",
            "engine.full_load_torque_nm",
        ],
    );
}

#[test]
fn a_hybrid_whose_engine_cannot_sustain_a_climb_names_the_stage_and_the_engine() {
    cannot_drive(
        "engine_46_kw_battery_8_ah.toml",
        fixture("climb_8pct_90kmh.csv"),
        "series",
        &[
            "climb_8pct_90kmh, series: no charge-sustaining control exists for λ_N = 0",
            "falls below SoC_min = 0.3 at t = 689 s",
            "most at t = 131 s (90 km/h, grade 8 %",
            "the wheels need 45.5 kW",
            "gives at most 46 kW at its shaft",
            "engine.rated_power_w",
            "battery.capacity_ah",
        ],
    );
}

#[test]
fn battery_machine_and_map_limits_are_named() {
    cannot_drive(
        "battery_power_100_w.toml",
        wltc(),
        "mixed",
        &[
            "the mixed vehicle cannot drive the mission: at t = 18 s (23.9 km/h",
            "within battery.power_min_w = -0.1 kW to battery.power_max_w = 0.1 kW",
        ],
    );
    cannot_drive(
        "battery_0_1_ah.toml",
        wltc(),
        "parallel",
        &[
            "rises above SoC_max = 0.9 at t = 44 s",
            "the wheels give back",
            "battery.capacity_ah",
        ],
    );
    cannot_drive(
        "machine_30_nm.toml",
        wltc(),
        "series",
        &[
            "at t = 12 s",
            "only the motor drives the wheels in series mode",
            "gives at most 30 Nm (machine.peak_torque_nm",
        ],
    );
    cannot_drive(
        "fuel_map_200_210_rads.toml",
        wltc(),
        "parallel",
        &[
            "at t = 11 s the base engine runs at 105 rad/s",
            "fuel_map_200_210_rads.csv covers 200–210 rad/s and 0–300 Nm",
            "the mission needs 105–373 rad/s",
        ],
    );
    refused(
        &["vehicle", "check"],
        "fuel_map_700_800_rads.toml",
        &[
            "engine.fuel_map_csv",
            "105–630 rad/s",
            "covers 700–800 rad/s",
        ],
    );
}
