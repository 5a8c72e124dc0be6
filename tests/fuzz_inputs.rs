//! Property-based fuzzing of the input readers: the cycle readers (random
//! bytes and near-valid CSVs in h2hev's and FASTSim's headers, SUMO FCD
//! exports and emissionsDrivingCycle timelines), the vehicle TOML loader
//! (perturbed keys, values and lengths) and the measured-map reader
//! (perturbed grids).
//!
//! Each input must give either a valid result, which is then carried on
//! (cycle → mission → base simulation, parameters → base simulation) and
//! must stay finite and non-negative, or an error naming the file and the
//! line or the key. No input may panic, and none may allocate more than
//! [`ALLOC_BOUND`] bytes above what was live when it started (counted per
//! thread by the allocator below). 14 800 inputs in all; the case counts are
//! the `cases` of each harness.

mod alloc_count;

use std::path::Path;

use h2hev::cycle::{read_cycle_from, Cycle, CycleError, GradeOptions, ReadOptions};
use h2hev::evaluate::{evaluate_arch, Settings};
use h2hev::maps::Map2d;
use h2hev::mission::Mission;
use h2hev::simulate::simulate_base;
use h2hev::vehicle::{Arch, VehicleParams};
use proptest::prelude::*;

/// Largest allocation growth accepted while one input is processed.
const ALLOC_BOUND: usize = 64 << 20;

const CYCLE: &str = "fuzz/cycle.csv";
const FCD: &str = "fuzz/fcd.xml";
const VEHICLE: &str = "fuzz/vehicle.toml";

/// Values that stress a number parser or a range check.
const TOKENS: [&str; 24] = [
    "nan", "NaN", "inf", "-inf", "1e308", "-1e308", "-1", "0", "", "abc", "1e-320", "0x10", "+5",
    "1_000", "\"3\"", "1e10", "86401", "61", "-0", "9e9", "250", "70", "1e5", "\"",
];

/// Runs `f` and checks that it allocated at most [`ALLOC_BOUND`] bytes more
/// than were live when it started.
fn bounded<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let start = alloc_count::reset_peak();
    let out = f();
    let grew = alloc_count::peak().saturating_sub(start);
    assert!(grew <= ALLOC_BOUND, "{what}: allocated {grew} bytes");
    out
}

/// Messages about a whole file rather than one of its lines.
const WHOLE_FILE: [&str; 5] = [
    "no header",
    "more than",
    "holds no <vehicle>",
    "choose one with --vehicle-id",
    "no vehicle `",
];

/// Reads `bytes` as a cycle of any format (as the commands do).
fn read_any(name: &str, bytes: &[u8], vehicle_id: Option<&str>) -> Result<Cycle, CycleError> {
    let opts = ReadOptions {
        vehicle_id: vehicle_id.map(str::to_string),
    };
    read_cycle_from(name, bytes, &opts).map(|r| r.cycle)
}

/// A read cycle must be valid and carry on to a mission and a base
/// simulation with finite, non-negative totals; an error must name the
/// file `name` (and the line, when it is about a line).
fn check_cycle(name: &str, result: Result<Cycle, CycleError>) {
    let c = match result {
        Ok(c) => c,
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(name), "no file in: {msg}");
            let whole_file = WHOLE_FILE.iter().any(|w| msg.contains(w));
            assert!(whole_file || msg.contains(" line "), "no line in: {msg}");
            return;
        }
    };
    assert!(c.len() >= 2 && c.distance_m() >= 1.0);
    Cycle::new(
        "again",
        c.time_s.clone(),
        c.speed_mps.clone(),
        c.altitude_m.clone(),
        c.grade_pct.clone(),
    )
    .expect("a read cycle validates again");
    let Ok(m) = Mission::from_cycle(&c, &GradeOptions::default()) else {
        return;
    };
    let f = &m.features;
    assert!(f.duration_s.is_finite() && f.distance_m.is_finite() && f.rpa_mps2.is_finite());
    if let Ok(sim) = simulate_base(&VehicleParams::default(), &m) {
        assert!(sim.h2_g.is_finite() && sim.h2_g >= 0.0, "H2 {}", sim.h2_g);
        assert!(
            sim.nox_g.is_finite() && sim.nox_g >= 0.0,
            "NOx {}",
            sim.nox_g
        );
    }
}

/// Bytes that make CSV-like text with a few stray ones.
fn csvish_byte() -> impl Strategy<Value = u8> {
    prop_oneof![
        8 => prop::sample::select(b"0123456789,.\n-e#: \r\"".to_vec()),
        1 => any::<u8>(),
    ]
}

/// A drivable cycle as CSV lines (header first), in km/h or m/s, with an
/// optional profile.
fn valid_lines() -> impl Strategy<Value = Vec<String>> {
    let steps = prop::collection::vec((0.2f64..3.0, -2.5f64..2.5, -50f64..50.0), 2..40);
    (steps, 0u8..3, any::<bool>(), 0.0f64..30.0).prop_map(|(steps, profile, kmh, v0)| {
        let header = match profile {
            0 => "time_s,speed_mps".to_string(),
            1 => "time_s,speed_mps,altitude_m".to_string(),
            _ => "time_s,speed_mps,grade_pct".to_string(),
        };
        let header = if kmh {
            header.replace("speed_mps", "speed_kmh")
        } else {
            header
        };
        let mut lines = vec!["# source: fuzz".to_string(), header];
        let (mut t, mut v, mut z) = (0.0, v0, 500.0);
        for (dt, a, dz) in steps {
            let speed = if kmh { v * 3.6 } else { v };
            let mut line = format!("{t},{speed}");
            match profile {
                0 => {}
                1 => line.push_str(&format!(",{z}")),
                _ => line.push_str(&format!(",{}", dz / 10.0)),
            }
            lines.push(line);
            t += dt;
            v = (v + a * dt).clamp(0.0, 60.0);
            z += dz * 0.1;
        }
        lines
    })
}

/// One change to a list of lines.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace field `field` of line `line` with a token.
    Token {
        line: usize,
        field: usize,
        token: usize,
    },
    /// Delete a line.
    Delete(usize),
    /// Duplicate a line.
    Duplicate(usize),
    /// Swap two lines.
    Swap(usize, usize),
    /// Insert a stray line.
    Insert(usize, usize),
    /// Multiply field `field` of line `line` by a large factor.
    Scale { line: usize, field: usize },
}

const STRAY: [&str; 8] = [
    "",
    "#",
    "# k: v",
    "time_s,speed_mps",
    ",,,",
    "\"",
    "1,2,3,4,5",
    "# :x",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let n = 0usize..64;
    prop_oneof![
        4 => (n.clone(), 0usize..4, 0..TOKENS.len())
            .prop_map(|(line, field, token)| Mutation::Token { line, field, token }),
        1 => n.clone().prop_map(Mutation::Delete),
        1 => n.clone().prop_map(Mutation::Duplicate),
        1 => (n.clone(), n.clone()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        1 => (n.clone(), 0..STRAY.len()).prop_map(|(a, s)| Mutation::Insert(a, s)),
        1 => (n, 0usize..4).prop_map(|(line, field)| Mutation::Scale { line, field }),
    ]
}

fn mutate(lines: &mut Vec<String>, m: &Mutation) {
    let len = lines.len().max(1);
    let edit_field =
        |lines: &mut Vec<String>, line: usize, field: usize, f: &dyn Fn(&str) -> String| {
            let Some(l) = lines.get_mut(line % len) else {
                return;
            };
            let mut fields: Vec<String> = l.split(',').map(str::to_string).collect();
            let i = field % fields.len();
            fields[i] = f(&fields[i]);
            *l = fields.join(",");
        };
    match *m {
        Mutation::Token { line, field, token } => {
            edit_field(lines, line, field, &|_| TOKENS[token].to_string())
        }
        Mutation::Scale { line, field } => edit_field(lines, line, field, &|x| {
            x.parse::<f64>()
                .map_or(x.to_string(), |v| (v * 1e7).to_string())
        }),
        Mutation::Delete(i) if !lines.is_empty() => {
            lines.remove(i % len);
        }
        Mutation::Duplicate(i) if !lines.is_empty() => {
            let l = lines[i % len].clone();
            lines.insert(i % len, l);
        }
        Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % len, b % len),
        Mutation::Insert(i, s) => lines.insert(i % (lines.len() + 1), STRAY[s].to_string()),
        _ => {}
    }
}

/// Joins lines with LF, CRLF or CR and may put one byte that is not UTF-8 in.
fn to_bytes(lines: &[String], ending: u8, bad_byte: Option<usize>) -> Vec<u8> {
    let sep = ["\n", "\r\n", "\r"][ending as usize % 3];
    let mut bytes = lines.join(sep).into_bytes();
    bytes.extend(sep.as_bytes());
    if let Some(at) = bad_byte {
        let at = at % (bytes.len() + 1);
        bytes.insert(at, 0xff);
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_crash_the_cycle_reader(
        prefix in prop::sample::select(vec![
            "", "time_s,speed_mps\n", "time_s,speed_kmh,altitude_m\n", "time_s,speed_mps,grade_pct\n",
            "cycSecs,cycMps,cycGrade,cycRoadType\n", "time_seconds,speed_meters_per_second,grade\n",
        ]),
        body in prop_oneof![
            prop::collection::vec(csvish_byte(), 0..600),
            prop::collection::vec(prop::sample::select(b"0123456789,.\n-e#: ".to_vec()), 0..600),
        ],
    ) {
        let mut bytes = prefix.as_bytes().to_vec();
        bytes.extend(body);
        bounded("cycle bytes", || check_cycle(CYCLE, read_any(CYCLE, &bytes, None)));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn near_valid_cycles_are_read_or_refused_with_file_and_line(
        lines in valid_lines(),
        mutations in prop::collection::vec(mutation(), 0..4),
        ending in 0u8..3,
        bad_byte in prop::option::weighted(0.1, 0usize..4000),
    ) {
        let mut lines = lines;
        for m in &mutations {
            mutate(&mut lines, m);
        }
        let bytes = to_bytes(&lines, ending, bad_byte);
        bounded("near-valid cycle", || check_cycle(CYCLE, read_any(CYCLE, &bytes, None)));
    }
}

/// A drivable FCD export as lines: 1 to 3 vehicles over 2 to 30 timesteps,
/// each with `z`, `slope` or neither, and the id of one of them.
fn fcd_lines() -> impl Strategy<Value = (Vec<String>, String)> {
    let steps = prop::collection::vec((0.2f64..2.0, -2.0f64..2.0, -1.0f64..1.0), 2..30);
    (steps, 1usize..4, 0u8..3, 0.0f64..20.0).prop_map(|(steps, n, profile, v0)| {
        let mut lines = vec![
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>".to_string(),
            "<fcd-export>".to_string(),
        ];
        let (mut t, mut v, mut z) = (0.0, v0, 300.0);
        for (dt, a, dz) in steps {
            lines.push(format!("<timestep time=\"{t:.2}\">"));
            for k in 0..n {
                let profile = match profile {
                    0 => format!(" z=\"{:.2}\" slope=\"0.5\"", z + k as f64),
                    1 => format!(" slope=\"{:.2}\"", dz * 5.0),
                    _ => String::new(),
                };
                lines.push(format!(
                    "<vehicle id=\"v{k}\" x=\"1\" y=\"2\" angle=\"90\" speed=\"{v:.2}\"{profile}/>"
                ));
            }
            lines.push("</timestep>".to_string());
            t += dt;
            v = (v + a * dt).clamp(0.0, 40.0);
            z += dz;
        }
        lines.push("</fcd-export>".to_string());
        (lines, format!("v{}", n - 1))
    })
}

/// Stray lines for XML.
const XML_STRAY: [&str; 10] = [
    "",
    "<",
    "</timestep>",
    "<timestep time=\"1e308\">",
    "<vehicle id=\"v0\" speed=\"nan\"/>",
    "<vehicle speed=\"1\"/>",
    "&bogus;",
    "<!--",
    "<person id=\"p\"/>",
    "<fcd-export>",
];

/// One change to an XML line: an attribute value becomes a token, or a
/// line is deleted, duplicated, swapped or inserted.
#[derive(Debug, Clone)]
enum XmlMutation {
    Value {
        line: usize,
        nth: usize,
        token: usize,
    },
    Lines(Mutation),
    Stray(usize, usize),
}

fn xml_mutation() -> impl Strategy<Value = XmlMutation> {
    let n = 0usize..200;
    prop_oneof![
        3 => (n.clone(), 0usize..6, 0..TOKENS.len())
            .prop_map(|(line, nth, token)| XmlMutation::Value { line, nth, token }),
        2 => mutation().prop_map(XmlMutation::Lines),
        1 => (n, 0..XML_STRAY.len()).prop_map(|(a, s)| XmlMutation::Stray(a, s)),
    ]
}

fn mutate_xml(lines: &mut Vec<String>, m: &XmlMutation) {
    match m {
        XmlMutation::Value { line, nth, token } => {
            let i = line % lines.len().max(1);
            let Some(l) = lines.get_mut(i) else { return };
            let mut parts: Vec<String> = l.split('"').map(str::to_string).collect();
            let values = parts.len() / 2;
            if values > 0 {
                parts[1 + 2 * (nth % values)] = TOKENS[*token].replace('"', "&quot;");
                *l = parts.join("\"");
            }
        }
        XmlMutation::Lines(Mutation::Token { .. } | Mutation::Scale { .. }) => {}
        XmlMutation::Lines(m) => mutate(lines, m),
        XmlMutation::Stray(at, s) => {
            lines.insert(at % (lines.len() + 1), XML_STRAY[*s].to_string())
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn near_valid_fcd_exports_are_read_or_refused_with_file_and_line(
        (lines, last) in fcd_lines(),
        mutations in prop::collection::vec(xml_mutation(), 0..4),
        choose in 0u8..3,
        bad_byte in prop::option::weighted(0.1, 0usize..4000),
    ) {
        let mut lines = lines;
        for m in &mutations {
            mutate_xml(&mut lines, m);
        }
        let bytes = to_bytes(&lines, 0, bad_byte);
        let id = match choose {
            0 => None,
            1 => Some(last.as_str()),
            _ => Some("v0"),
        };
        bounded("near-valid FCD", || check_cycle(FCD, read_any(FCD, &bytes, id)));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_crash_the_fcd_reader(
        body in prop::collection::vec(prop_oneof![
            8 => prop::sample::select(b"<>/=\" fcdexporttimestepvehicleidspeedz0123456789.\n&;!-?".to_vec()),
            1 => any::<u8>(),
        ], 0..600),
    ) {
        let mut bytes = b"<fcd-export><timestep time=\"0\">".to_vec();
        bytes.extend(body);
        bounded("FCD bytes", || check_cycle(FCD, read_any(FCD, &bytes, None)));
    }
}

/// A drivable timeline as lines: `time;speed[;acceleration[;slope]]` in
/// m/s or km/h, with a header line stating the unit or none (m/s).
fn timeline_lines() -> impl Strategy<Value = Vec<String>> {
    let steps = prop::collection::vec((0.2f64..3.0, -2.5f64..2.5, -8f64..8.0), 2..40);
    (steps, 2usize..5, 0u8..3, 0.0f64..30.0).prop_map(|(steps, width, header, v0)| {
        let kmh = header == 2;
        let names = [
            "time_s",
            if kmh { "speed_kmh" } else { "speed_mps" },
            "acceleration",
            "slope_deg",
        ];
        let mut lines = vec!["# source: fuzz".to_string()];
        if header > 0 {
            lines.push(names[..width].join(";"));
        }
        let (mut t, mut v) = (0.0, v0);
        for (dt, a, slope) in steps {
            let speed = if kmh { v * 3.6 } else { v };
            let fields = [
                format!("{t}"),
                format!("{speed}"),
                format!("{a}"),
                format!("{slope}"),
            ];
            lines.push(fields[..width].join(";"));
            t += dt;
            v = (v + a * dt).clamp(0.0, 60.0);
        }
        lines
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 800, ..ProptestConfig::default() })]

    #[test]
    fn near_valid_timelines_are_read_or_refused_with_file_and_line(
        lines in timeline_lines(),
        mutations in prop::collection::vec(mutation(), 0..4),
        ending in 0u8..3,
    ) {
        // `mutate` edits `,`-separated fields: mutate in commas, write in `;`.
        let mut lines: Vec<String> = lines.iter().map(|l| l.replace(';', ",")).collect();
        for m in &mutations {
            mutate(&mut lines, m);
        }
        let lines: Vec<String> = lines.iter().map(|l| l.replace(',', ";")).collect();
        let bytes = to_bytes(&lines, ending, None);
        bounded("near-valid timeline", || check_cycle(CYCLE, read_any(CYCLE, &bytes, None)));
    }
}

/// The default vehicle file as lines, and for every numeric value (scalar
/// or array entry) its line index and dotted key.
fn vehicle_lines() -> (Vec<String>, Vec<(usize, String)>) {
    let text = VehicleParams::default().to_toml_string();
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    let (mut section, mut array, mut index) = (String::new(), String::new(), 0);
    let mut numbers = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let t = line.trim();
        if t.starts_with('[') && t.ends_with(']') && !t.contains('=') {
            section = t.trim_matches(['[', ']']).to_string();
        } else if let Some((k, v)) = t.split_once(" = ") {
            array.clear();
            if v == "[" {
                (array, index) = (format!("{section}.{k}"), 0);
            } else if v.parse::<f64>().is_ok() {
                numbers.push((i, format!("{section}.{k}")));
            }
        } else if !array.is_empty() && t.trim_end_matches(',').parse::<f64>().is_ok() {
            numbers.push((i, format!("{array}[{index}]")));
            index += 1;
        }
    }
    (lines, numbers)
}

/// One change to the vehicle file.
#[derive(Debug, Clone)]
enum Perturbation {
    /// Set the `n`-th numeric value to a token or a scaled value.
    Value { n: usize, value: usize, scale: f64 },
    /// Delete the line of the `n`-th numeric value (a key or an array entry).
    Delete(usize),
    /// Duplicate the line of the `n`-th numeric value.
    Duplicate(usize),
}

const VALUES: [&str; 12] = [
    "nan", "inf", "-inf", "1e308", "-1e308", "0.0", "-0.0", "\"text\"", "true", "[]", "SCALE",
    "NEGATE",
];

/// Mostly a scaled value (often still valid), else any of [`VALUES`].
fn value_index() -> impl Strategy<Value = usize> {
    let scale = VALUES.iter().position(|v| *v == "SCALE").unwrap();
    prop_oneof![3 => Just(scale), 2 => 0..VALUES.len()]
}

fn scale() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![1e-3, 0.5, 0.9, 0.99, 1.01, 1.1, 2.0, 1e3])
}

fn perturbation() -> impl Strategy<Value = Perturbation> {
    let n = 0usize..200;
    prop_oneof![
        6 => (n.clone(), value_index(), scale())
            .prop_map(|(n, value, scale)| Perturbation::Value { n, value, scale }),
        1 => n.clone().prop_map(Perturbation::Delete),
        1 => n.prop_map(Perturbation::Duplicate),
    ]
}

fn perturb(lines: &mut Vec<String>, numbers: &[(usize, String)], p: &Perturbation) {
    let pick = |n: usize| &numbers[n % numbers.len()];
    match p {
        Perturbation::Value { n, value, scale } => {
            let (i, _) = pick(*n);
            let line = lines[*i].clone();
            let (head, old) = match line.split_once(" = ") {
                Some((k, v)) => (format!("{k} = "), v.to_string()),
                None => (
                    "    ".to_string(),
                    line.trim().trim_end_matches(',').to_string(),
                ),
            };
            let old: f64 = old.parse().unwrap_or(1.0);
            let new = match VALUES[*value] {
                "SCALE" => format!("{:?}", old * scale),
                "NEGATE" => format!("{:?}", -old - scale),
                v => v.to_string(),
            };
            let comma = if head.trim().is_empty() { "," } else { "" };
            lines[*i] = format!("{head}{new}{comma}");
        }
        Perturbation::Delete(n) => {
            lines.remove(pick(*n).0);
        }
        Perturbation::Duplicate(n) => {
            let (i, _) = pick(*n);
            let l = lines[*i].clone();
            lines.insert(*i, l);
        }
    }
}

/// 120 s of a stop-and-go ride up a 3 % slope.
fn short_mission() -> Mission {
    let t: Vec<f64> = (0..=120).map(f64::from).collect();
    let v: Vec<f64> = t.iter().map(|s| 12.0 * (s * 0.05).sin().abs()).collect();
    let z: Vec<f64> = v
        .iter()
        .scan(100.0, |z, v| {
            *z += 0.03 * v;
            Some(*z)
        })
        .collect();
    let c = Cycle::new("short", t, v, Some(z), None).unwrap();
    Mission::from_cycle(&c, &GradeOptions::default()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn perturbed_vehicle_files_are_loaded_valid_or_refused_naming_the_key(
        perturbations in prop::collection::vec(perturbation(), 1..4),
    ) {
        let (mut lines, numbers) = vehicle_lines();
        prop_assume!(numbers.len() > 70);
        // Perturb from the last line up, so that deleting or inserting a
        // line does not move the lines of later perturbations.
        let mut ps = perturbations;
        ps.sort_by_key(|p| std::cmp::Reverse(match p {
            Perturbation::Value { n, .. } | Perturbation::Delete(n) | Perturbation::Duplicate(n) => {
                numbers[n % numbers.len()].0
            }
        }));
        ps.dedup_by_key(|p| match p {
            Perturbation::Value { n, .. } | Perturbation::Delete(n) | Perturbation::Duplicate(n) => {
                numbers[*n % numbers.len()].0
            }
        });
        for p in &ps {
            perturb(&mut lines, &numbers, p);
        }
        let text = lines.join("\n");
        bounded("vehicle file", || {
            match VehicleParams::from_toml_str(&text, Path::new(VEHICLE), Path::new(".")) {
                Ok(params) => {
                    params.validate().expect("a loaded parameter set validates again");
                    if let Ok(sim) = simulate_base(&params, &short_mission()) {
                        assert!(sim.h2_g.is_finite() && sim.h2_g >= 0.0, "H2 {}", sim.h2_g);
                        assert!(sim.nox_g.is_finite() && sim.nox_g >= 0.0, "NOx {}", sim.nox_g);
                    }
                }
                Err(e) => {
                    let msg = e.to_string();
                    assert!(msg.contains(VEHICLE), "no file in: {msg}");
                    let named = msg.contains("line ")
                        || numbers.iter().any(|(_, k)| msg.contains(&format!("parameter {k}")))
                        || msg.contains("parameter engine.")
                        || msg.contains("parameter driveline.");
                    assert!(named, "no line or key in: {msg}");
                }
            }
        });
    }
}

/// A measured map as CSV lines: header with the torque axis, one row per speed.
fn map_lines() -> impl Strategy<Value = Vec<String>> {
    (2usize..8, 2usize..8, prop::collection::vec(0.0f64..5.0, 64)).prop_map(|(nt, ns, v)| {
        let torques: Vec<String> = (0..nt).map(|j| format!("{}", 20 * j)).collect();
        let mut lines = vec![
            "# unit: g/s".to_string(),
            format!("speed_radps\\torque_nm,{}", torques.join(",")),
        ];
        for i in 0..ns {
            let row: Vec<String> = (0..nt)
                .map(|j| format!("{}", v[(i * nt + j) % 64]))
                .collect();
            lines.push(format!("{},{}", 100 + 50 * i, row.join(",")));
        }
        lines
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn perturbed_maps_are_read_or_refused_with_file_and_line(
        lines in map_lines(),
        mutations in prop::collection::vec(mutation(), 0..4),
        ending in 0u8..3,
        bad_byte in prop::option::weighted(0.1, 0usize..400),
    ) {
        let mut lines = lines;
        for m in &mutations {
            mutate(&mut lines, m);
        }
        let bytes = to_bytes(&lines, ending, bad_byte);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.csv");
        std::fs::write(&path, &bytes).unwrap();
        let result = bounded("map", || Map2d::read_csv(&path, |v| v >= 0.0, "a rate >= 0"));
        match result {
            Ok(map) => {
                let (s, t) = (map.speeds(), map.torques());
                assert!(s.len() >= 2 && t.len() >= 2);
                assert!(s.windows(2).all(|w| w[1] > w[0]) && t.windows(2).all(|w| w[1] > w[0]));
                assert!(map.values().iter().all(|v| v.is_finite() && *v >= 0.0));
                let v = map.eval(s[0], t[0]).unwrap();
                assert!((v - map.values()[0]).abs() <= 1e-12 * (1.0 + v.abs()));
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains("m.csv line "), "no file and line in: {msg}");
            }
        }
    }
}

#[test]
fn the_reported_gap_reproducer_is_refused_allocating_little() {
    let text = "time_s,speed_mps\n0,10\n1,10\n1000000000,10\n";
    let start = alloc_count::reset_peak();
    let err = Cycle::from_reader(CYCLE, text.as_bytes()).unwrap_err();
    let grew = alloc_count::peak().saturating_sub(start);
    assert!(grew < 1 << 20, "allocated {grew} bytes");
    assert!(err.to_string().contains("line 4") && err.to_string().contains("at most 60 s"));
}

/// A coarse grid: the point is that nothing breaks, not the numbers.
fn coarse() -> Settings {
    let mut s = Settings::standard();
    s.dp.soc_step = 0.01;
    s.candidates.engine_torque_steps = 6;
    s.candidates.engine_speed_steps = 4;
    s.candidates.split_steps = 3;
    s.sweep.min_points = 4;
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, ..ProptestConfig::default() })]

    #[test]
    fn valid_perturbed_vehicles_give_physical_fronts_or_clear_errors(
        perturbations in prop::collection::vec(
            (0usize..200, scale()).prop_map(|(n, scale)| Perturbation::Value {
                n,
                value: VALUES.iter().position(|v| *v == "SCALE").unwrap(),
                scale,
            }),
            1..4,
        ),
    ) {
        let (mut lines, numbers) = vehicle_lines();
        for p in &perturbations {
            perturb(&mut lines, &numbers, p);
        }
        let text = lines.join("\n");
        let params = VehicleParams::from_toml_str(&text, Path::new(VEHICLE), Path::new("."));
        prop_assume!(params.is_ok());
        let params = params.unwrap();
        let m = short_mission();
        let Ok(base) = simulate_base(&params, &m) else {
            return Ok(());
        };
        for arch in Arch::HYBRIDS {
            match bounded("front", || evaluate_arch(&params, &m, &base, arch, &coarse())) {
                Ok(r) => {
                    for p in &r.front.points {
                        prop_assert!(p.h2_g.is_finite() && p.h2_g >= 0.0, "{arch}: H2 {}", p.h2_g);
                        prop_assert!(p.nox_g.is_finite() && p.nox_g >= 0.0, "{arch}: NOx {}", p.nox_g);
                    }
                    prop_assert!(r.kpis.dh2.is_finite() && r.kpis.f_x.is_finite());
                }
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(msg.starts_with("short"), "no mission in: {msg}");
                }
            }
        }
    }
}
