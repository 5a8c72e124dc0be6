//! The bounds on cycle files (see [`super::units`]): each reproducer gives
//! an error naming the file, the line and the limit, before any large
//! allocation.

use super::{Cycle, CycleError, MAX_SAMPLES};

const FILE: &str = "cycles/x.csv";

fn error(text: &str) -> String {
    Cycle::from_reader(FILE, text.as_bytes())
        .expect_err("input must be rejected")
        .to_string()
}

fn assert_parts(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "no `{part}` in: {msg}");
    }
}

#[test]
fn a_gap_of_a_billion_seconds_is_refused_at_its_line() {
    let msg = error("time_s,speed_mps\n0,10\n1,10\n1000000000,10\n");
    assert_eq!(
        msg,
        "cycles/x.csv line 4, column time_s: time jumps from 1 s to 1e9 s, a gap of 1e9 s; \
         expected steps of at most 60 s (shorter gaps are interpolated linearly; split the \
         recording at longer ones)"
    );
}

#[test]
fn a_gap_of_60_s_is_accepted_and_61_s_is_not() {
    let ok = Cycle::from_reader(FILE, "time_s,speed_mps\n0,10\n60,10\n".as_bytes()).unwrap();
    assert_eq!(ok.resample_1hz().unwrap().len(), 61);
    assert_parts(
        &error("time_s,speed_mps\n0,10\n61,10\n"),
        &["line 3", "gap of 61 s"],
    );
}

#[test]
fn a_mission_longer_than_a_day_is_refused() {
    let mut text = String::from("time_s,speed_mps\n");
    for k in 0..=1441 {
        text.push_str(&format!("{},10\n", k * 60));
    }
    let msg = error(&text);
    assert_parts(
        &msg,
        &["line 1443", "value 86460 s", "at most 86400 s (24 h)"],
    );
}

#[test]
fn huge_values_print_in_scientific_notation() {
    let msg = error("time_s,speed_mps\n0,1e308\n1,10\n");
    assert_parts(&msg, &["line 2", "value 1e308 is above the maximum"]);
    let msg = error("time_s,speed_mps\n1e308,1\n1e308,1\n");
    assert_parts(&msg, &["value 1e308 is out of range", "[-1e10, 1e10] s"]);
}

#[test]
fn altitude_and_grade_have_physical_ranges() {
    let msg = error("time_s,speed_mps,altitude_m\n0,10,1e308\n1,10,1e308\n");
    assert_parts(
        &msg,
        &[
            "line 2, column altitude_m",
            "value 1e308 is out of range",
            "[-1000, 9000] m",
        ],
    );
    let msg = error("time_s,speed_mps,grade_pct\n0,10,0\n1,10,-150\n");
    assert_parts(&msg, &["line 3, column grade_pct", "[-100, 100] %"]);
}

#[test]
fn a_parked_cycle_is_refused_with_the_reason() {
    let msg = error("time_s,speed_mps\n0,0\n1,0\n2,0\n");
    assert_eq!(
        msg,
        "cycles/x.csv line 4 (last sample): the cycle covers 0 m in 2 s (a parked vehicle); \
         expected at least 1 m, without which fuel per km and savings are undefined"
    );
}

#[test]
fn cr_only_line_ends_read_like_lf() {
    let text = "# source: old mac\rtime_s,speed_kmh\r0,0\r1,18\r2,18\r";
    let c = Cycle::from_reader(FILE, text.as_bytes()).unwrap();
    assert_eq!(c.len(), 3);
    assert_eq!(c.metadata_value("source"), Some("old mac"));
    let msg = error("time_s,speed_kmh\r0,0\r1,x\r");
    assert_parts(&msg, &["line 3", "\"x\""]);
}

#[test]
fn non_utf8_names_line_and_byte() {
    let err = Cycle::from_reader(FILE, &b"time_s,speed_mps\n0,10\n1,1\xff0\n"[..]).unwrap_err();
    assert!(matches!(&err, CycleError::NotUtf8 { at, .. } if at.line == 3));
    assert_parts(
        &err.to_string(),
        &[FILE, "line 3, byte 4 of the line", "byte offset 25", "0xff"],
    );
}

#[test]
fn a_profile_column_without_unit_is_an_error_not_a_flat_road() {
    for name in ["altitude", "Elevation_ft", "slope", "grade"] {
        let msg = error(&format!("time_s,speed_mps,{name}\n0,10,5\n1,10,6\n"));
        assert_parts(&msg, &["line 1", name, "altitude_m", "grade_pct"]);
    }
    let with_unit = "time_s,speed_mps,altitude_m,elevation_gps\n0,10,5,1\n1,10,6,1\n";
    assert!(Cycle::from_reader(FILE, with_unit.as_bytes()).is_ok());
}

#[test]
fn counts_of_samples_columns_and_metadata_are_bounded() {
    let mut text = String::with_capacity(8 * MAX_SAMPLES);
    text.push_str("time_s,speed_mps\n");
    for k in 0..=MAX_SAMPLES {
        text.push_str(&format!("{},1\n", k as f64 * 0.01));
    }
    let msg = error(&text);
    assert_parts(
        &msg,
        &[&format!("line {}", MAX_SAMPLES + 2), "1000000 samples"],
    );
    let wide = format!("time_s,speed_mps{}\n", ",x".repeat(2000));
    assert_parts(
        &error(&wide),
        &["line 1", "found 2002 columns", "at most 1024"],
    );
    let meta = "# k: v\n".repeat(10_001);
    assert_parts(&error(&meta), &["line 10001", "metadata lines"]);
    let long_row = format!("time_s,speed_mps\n0{}\n", ",".repeat(1 << 20));
    assert_parts(&error(&long_row), &["line 2", "found 1048577 fields"]);
}
