//! The readers of [`super::read_cycle_from`]: format detection, FASTSim
//! grades, SUMO FCD exports and emissionsDrivingCycle timelines.

use super::{read_cycle_from, CycleFormat, ReadCycle, ReadOptions};

const TOL: f64 = 1e-12;

fn read(name: &str, text: &str, vehicle: Option<&str>) -> Result<ReadCycle, String> {
    let opts = ReadOptions {
        vehicle_id: vehicle.map(str::to_string),
    };
    read_cycle_from(name, text.as_bytes(), &opts).map_err(|e| e.to_string())
}

fn warnings(r: &ReadCycle) -> Vec<String> {
    r.warnings.iter().map(|w| w.to_string()).collect()
}

fn assert_parts(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "no `{part}` in: {msg}");
    }
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= TOL)
}

#[test]
fn fastsim_grades_are_fractions_kept_as_percent() {
    let r = read(
        "f3.csv",
        "time_seconds,speed_meters_per_second,grade\n0,0,0.01\n1,2,-0.025\n2,4,0\n",
        None,
    )
    .unwrap();
    assert_eq!(r.format, CycleFormat::FastSim3);
    assert!(close(
        r.cycle.grade_pct.as_ref().unwrap(),
        &[1.0, -2.5, 0.0]
    ));
    let r = read(
        "f2.csv",
        "cycSecs,cycMps,cycGrade\n0,0,0.03\n1,2,0.03\n",
        None,
    )
    .unwrap();
    assert_eq!(r.format, CycleFormat::FastSim2);
    assert!(close(r.cycle.grade_pct.as_ref().unwrap(), &[3.0, 3.0]));
    let e = read("f2.csv", "cycSecs,cycMps,cycGrade\n0,0,0\n1,2,5\n", None).unwrap_err();
    assert_parts(
        &e,
        &[
            "line 3, column cycGrade",
            "value 5",
            "[-1, 1] as a fraction",
        ],
    );
}

#[test]
fn a_vehicle_id_for_a_csv_is_a_warning() {
    let r = read("c.csv", "time_s,speed_mps\n0,0\n1,2\n", Some("v1")).unwrap();
    assert_eq!(r.format, CycleFormat::Native);
    assert_eq!(
        warnings(&r),
        ["c.csv: vehicle id `v1` is not used (the file is not a SUMO FCD export; it holds one vehicle)"]
    );
}

fn fcd(vehicles: &[&str]) -> String {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<fcd-export>\n");
    for t in 0..4 {
        text.push_str(&format!("  <timestep time=\"{t}.00\">\n"));
        for v in vehicles {
            text.push_str(&format!(
                "    <vehicle id=\"{v}\" x=\"{t}\" y=\"0\" angle=\"90\" {}/>\n",
                format_args!("speed=\"{}\" z=\"{}\" slope=\"1.5\"", 2 * t, 100 + t)
            ));
        }
        text.push_str("  </timestep>\n");
    }
    text.push_str("</fcd-export>\n");
    text
}

#[test]
fn an_fcd_vehicle_is_read_with_its_altitude_and_every_other_attribute_warned() {
    let r = read("f.fcd.xml", &fcd(&["a"]), None).unwrap();
    assert_eq!(r.format, CycleFormat::SumoFcd);
    assert_eq!(r.cycle.name, "f.fcd");
    assert!(close(&r.cycle.time_s, &[0.0, 1.0, 2.0, 3.0]));
    assert!(close(&r.cycle.speed_mps, &[0.0, 2.0, 4.0, 6.0]));
    assert!(close(
        r.cycle.altitude_m.as_ref().unwrap(),
        &[100.0, 101.0, 102.0, 103.0]
    ));
    assert_eq!(r.cycle.metadata_value("vehicle"), Some("a"));
    let w = warnings(&r);
    assert_eq!(w.len(), 4, "{w:?}");
    assert_eq!(
        w[0],
        "f.fcd.xml: vehicle attribute `x` is ignored (h2hev reads time, speed and z or slope)"
    );
    assert!(w[3].contains("`slope` is ignored (the road profile comes from z)"));
}

#[test]
fn an_fcd_slope_is_a_grade_of_its_tangent() {
    let text = fcd(&["a"]).replace(" z=\"", " zz=\"");
    let r = read("f.xml", &text, None).unwrap();
    let g = r.cycle.grade_pct.unwrap();
    assert!(
        (g[0] - 100.0 * 1.5f64.to_radians().tan()).abs() < TOL,
        "{g:?}"
    );
    assert!(r.cycle.altitude_m.is_none());
}

#[test]
fn several_fcd_vehicles_need_an_id_and_a_wrong_one_lists_them() {
    let text = fcd(&["a", "b&amp;c", "d"]);
    let e = read("f.xml", &text, None).unwrap_err();
    assert_eq!(
        e,
        "f.xml: the FCD export holds 3 vehicles (`a`, `b&c`, `d`); choose one with --vehicle-id ID"
    );
    let r = read("f.xml", &text, Some("b&c")).unwrap();
    assert_eq!(r.cycle.len(), 4);
    let e = read("f.xml", &text, Some("x")).unwrap_err();
    assert_parts(&e, &["no vehicle `x`", "3 vehicle(s): `a`, `b&c`, `d`"]);
    let many: Vec<String> = (0..12).map(|i| format!("v{i}")).collect();
    let many: Vec<&str> = many.iter().map(String::as_str).collect();
    let e = read("f.xml", &fcd(&many), None).unwrap_err();
    assert_parts(&e, &["holds 12 vehicles (`v0`, `v1`", "`v9`, …)"]);
}

#[test]
fn fcd_errors_name_the_line() {
    let text = fcd(&["a"]).replace("speed=\"4\"", "speed=\"fast\"");
    let e = read("f.xml", &text, None).unwrap_err();
    assert_parts(
        &e,
        &["f.xml line 10, column speed", "\"fast\" is not a number"],
    );
    let text = fcd(&["a"]).replace(" speed=\"4\"", "");
    let e = read("f.xml", &text, None).unwrap_err();
    assert_parts(&e, &["line 10", "no `speed` attribute"]);
    let text = fcd(&["a"]).replace(" z=\"102\"", "");
    let e = read("f.xml", &text, None).unwrap_err();
    assert_parts(
        &e,
        &["line 10", "no `z` attribute", "as in the earlier samples"],
    );
    let text = fcd(&["a"]).replace("<timestep time=\"2.00\">", "<timestep time=\"1.00\">");
    let e = read("f.xml", &text, None).unwrap_err();
    assert_parts(&e, &["line 10, column time", "strictly increasing"]);
    let e = read(
        "f.xml",
        "<fcd-export>\n<timestep time=\"0\">\n<vehicle id=\"a\" speed=\"1\"\n",
        None,
    )
    .unwrap_err();
    assert_parts(&e, &["f.xml line 3", "malformed XML"]);
    let e = read("f.xml", "<?xml version=\"1.0\"?>\n<net>\n</net>\n", None).unwrap_err();
    assert_parts(
        &e,
        &["f.xml line 2", "root element is <net>", "<fcd-export>"],
    );
    let e = read(
        "f.xml",
        "<fcd-export>\n<vehicle id=\"a\" speed=\"1\"/>\n</fcd-export>",
        None,
    )
    .unwrap_err();
    assert_parts(&e, &["line 2", "outside a <timestep>"]);
    let e = read("f.xml", "<fcd-export>\n</fcd-export>\n", None).unwrap_err();
    assert_parts(&e, &["f.xml", "holds no <vehicle>"]);
}

#[test]
fn persons_and_containers_are_counted_and_warned_about() {
    let text = fcd(&["a"])
        .replace(
            "    <vehicle id=\"a\" x=\"1\"",
            "    <person id=\"p\" speed=\"1\"/>\n    <vehicle id=\"a\" x=\"1\"",
        )
        .replace(
            "<timestep time=\"3.00\">",
            "<timestep time=\"3.00\"><container id=\"c\"/>",
        );
    let w = warnings(&read("f.xml", &text, None).unwrap());
    assert!(
        w.contains(
            &"f.xml: 1 <person> element(s) are ignored (only <vehicle> elements are read)".into()
        ),
        "{w:?}"
    );
    assert!(w.iter().any(|w| w.contains("1 <container>")), "{w:?}");
}

#[test]
fn a_timeline_without_header_is_read_in_metres_per_second_with_a_warning() {
    let r = read("t.csv", "0;0;0\n1;2;2\n2;4;2\n", None).unwrap();
    assert_eq!(r.format, CycleFormat::Timeline);
    assert!(close(&r.cycle.speed_mps, &[0.0, 2.0, 4.0]));
    let w = warnings(&r);
    assert_eq!(w.len(), 2, "{w:?}");
    assert_parts(
        &w[0],
        &[
            "t.csv: the timeline has no header line",
            "m/s",
            "time_s;speed_kmh",
        ],
    );
    assert_parts(&w[1], &["column `number 3` is ignored", "--compute-a"]);
    let e = read("t.csv", "0;0\n1;50\n2;100\n", None).unwrap_err();
    assert_parts(
        &e,
        &[
            "t.csv line 2, column speed",
            "read in m/s",
            "time_s;speed_kmh",
        ],
    );
}

#[test]
fn a_timeline_header_states_km_h_and_the_slope_is_in_degrees() {
    let text = "# source: test\ntime_s;speed_kmh;acc;slope_deg;extra\n0;0;0;2;x\n2;36;5;-3;y\n";
    let r = read("t.csv", text, None).unwrap();
    assert!(close(&r.cycle.speed_mps, &[0.0, 10.0]));
    let g = r.cycle.grade_pct.as_ref().unwrap();
    assert!((g[1] - 100.0 * (-3f64).to_radians().tan()).abs() < TOL);
    assert_eq!(r.cycle.metadata_value("source"), Some("test"));
    let w = warnings(&r);
    assert_eq!(w.len(), 2, "{w:?}");
    assert_parts(&w[0], &["column `acc` is ignored"]);
    assert_parts(
        &w[1],
        &["column `extra` is ignored", "at most four columns"],
    );
}

#[test]
fn timeline_errors_name_the_line_and_the_accepted_names() {
    let e = read("t.csv", "time;speed\n0;0\n1;1\n", None).unwrap_err();
    assert_parts(
        &e,
        &[
            "line 1",
            "`speed` holds the speed without a unit",
            "speed_mps, speed_kmh",
        ],
    );
    let e = read(
        "t.csv",
        "time;speed_mps;a;grade_pct\n0;0;0;1\n1;1;1;1\n",
        None,
    )
    .unwrap_err();
    assert_parts(
        &e,
        &[
            "column 4 of the timeline header is `grade_pct`",
            "slope_deg",
        ],
    );
    let e = read("t.csv", "0;0\n1;1;1\n", None).unwrap_err();
    assert_parts(&e, &["line 2", "found 3 fields; expected 2"]);
    let e = read("t.csv", "0;0\n1;x\n", None).unwrap_err();
    assert_parts(&e, &["line 2, column speed", "\"x\" is not a number"]);
    let e = read("t.csv", "# a: b\n0;\n1;1\n", None).unwrap_err();
    assert_parts(&e, &["line 2, column speed", "\"\" is not a number"]);
}
