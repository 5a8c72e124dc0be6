use super::*;

const FIXTURE: &str = "\
mission_id,network,seed,duration_s,distance_m,elevation_gain_m,stops
a-short-steep,monaco,1,600,5000,400,3
b-flat,monaco,1,1200,12000,120,4
c-steep,monaco,1,1500,15000,450,5
d-long-steeper,monaco,1,2400,20000,900,6
e-tie,monaco,1,900,10000,300,2
f-edge-steepest,monaco,1,1800,10000,310,7
";

#[test]
fn urban_rule_picks_the_median_climb_of_15_to_30_min() {
    let e = parse_index("fixture", FIXTURE).unwrap();
    assert_eq!(e.len(), 6);
    // a is too short, d too long; of b (10), c (30), e (30), f (31 m/km) the
    // lower median is c (c and e tie on 30 m/km: c sorts first).
    assert_eq!(select_urban(&e).unwrap().mission_id, "c-steep");
    let without_c: Vec<IndexEntry> = e
        .iter()
        .filter(|x| x.mission_id != "c-steep")
        .cloned()
        .collect();
    // b (10), e (30), f (31): the median is e.
    assert_eq!(select_urban(&without_c).unwrap().mission_id, "e-tie");
}

#[test]
fn urban_rule_picks_none_without_admissible_durations() {
    let e = parse_index("fixture", FIXTURE).unwrap();
    let short: Vec<IndexEntry> = e.into_iter().filter(|x| x.duration_s < 900.0).collect();
    assert!(select_urban(&short).is_none());
}

#[test]
fn index_errors_name_the_column() {
    let err = parse_index("x.csv", "mission_id,duration_s\na,1\n").unwrap_err();
    assert!(err.to_string().contains("distance_m"), "{err}");
}

/// The index of the 50 generated missions the committed urban cycle was picked from.
const MONACO_50: &str = include_str!("../../tests/fixtures/monaco_s1_m50_index.csv");

#[test]
fn urban_rule_picks_the_committed_mission_from_the_generated_index() {
    let e = parse_index("monaco_s1_m50_index.csv", MONACO_50).unwrap();
    assert_eq!(e.len(), 50);
    let pick = select_urban(&e).unwrap();
    assert_eq!(pick.mission_id, "monaco-s1-m00042");
    assert!(
        (pick.gain_per_km() - 25.28).abs() < 0.01,
        "{}",
        pick.gain_per_km()
    );
}

#[test]
fn committed_urban_cycle_is_the_documented_mission() {
    let c = urban_cycle().unwrap();
    assert_eq!(c.name, "urban_monaco");
    assert_eq!(c.metadata_value("network"), Some("monaco"));
    assert_eq!(c.metadata_value("seed"), Some("1"));
    assert_eq!(c.metadata_value("vehicle"), Some("m00042"));
    let d = c.duration_s();
    assert!(
        (URBAN_MIN_DURATION_S..=URBAN_MAX_DURATION_S).contains(&d),
        "{d}"
    );
}
