//! Cycle → mission: the per-stage kinematics and wheel demand the vehicle
//! models consume, and the features that describe a mission.
//!
//! Discretisation: the cycle is resampled to 1 Hz; stage k spans
//! [t_k, t_k+1] and uses the mean speed v̄_k = (v_k + v_k+1)/2, the
//! acceleration a_k = (v_k+1 − v_k)/Δt and the mean grade of its two
//! samples. With this choice Σ v̄_k·Δt is the trapezoidal distance of the
//! cycle and Σ e_m·m·a_k·v̄_k·Δt is exactly the change of kinetic energy.
//!
//! [`rde`] checks the trip rules of RDE tests on a cycle; [`crate::realism`]
//! gives the kinematic statistics of sets of cycles for comparing them with
//! recorded drives.

pub mod rde;

use crate::components::Road;
use crate::cycle::{count_stops, STANDSTILL_MPS};
use crate::cycle::{Cycle, CycleError, GradeOptions, GradeProfile};
use rde::{RURAL_MAX_KMH, URBAN_MAX_KMH};
use serde::Serialize;

/// Kinematics of one stage.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Stage {
    /// Mean speed v̄, m/s.
    pub speed_mps: f64,
    /// Acceleration a, m/s².
    pub accel_mps2: f64,
    /// Road grade tan Γ (rise over run).
    pub grade: f64,
}

/// A driving mission: 1-s stages plus descriptive features.
#[derive(Clone, Debug)]
pub struct Mission {
    /// Mission identifier (the cycle name).
    pub name: String,
    /// Stage length Δt, s.
    pub dt_s: f64,
    /// The stages.
    pub stages: Vec<Stage>,
    /// Descriptive features.
    pub features: Features,
    /// Metadata carried over from the cycle file.
    pub metadata: Vec<(String, String)>,
}

/// Wheel-side demand of a mission for one vehicle mass (paper eqs. 5–7).
#[derive(Clone, Debug)]
pub struct WheelDemand {
    /// F_req per stage, N.
    pub force_n: Vec<f64>,
    /// T_req = F_req·r_w per stage, Nm.
    pub torque_nm: Vec<f64>,
    /// ω_w = v̄/r_w per stage, rad/s.
    pub speed_radps: Vec<f64>,
}

/// Features of a mission (for tables, statistics and plots).
#[derive(Clone, Debug, Serialize)]
pub struct Features {
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, m.
    pub distance_m: f64,
    /// Distance / duration, km/h.
    pub mean_speed_kmh: f64,
    /// Distance / time moving, km/h.
    pub mean_moving_speed_kmh: f64,
    /// Number of stops (moving → standstill transitions, the final one included).
    pub stops: usize,
    /// Stops per km.
    pub stops_per_km: f64,
    /// Share of samples at standstill.
    pub standstill_share: f64,
    /// Sum of positive altitude increments, m.
    pub elevation_gain_m: f64,
    /// Elevation gain per km, m/km.
    pub elevation_gain_per_km: f64,
    /// Largest |grade| after smoothing, %.
    pub max_grade_pct: f64,
    /// 5th percentile of the grade (distance-weighted), %.
    pub grade_p5_pct: f64,
    /// Median grade (distance-weighted), %.
    pub grade_p50_pct: f64,
    /// 95th percentile of the grade (distance-weighted), %.
    pub grade_p95_pct: f64,
    /// Samples whose grade was clipped as implausible.
    pub grade_clipped: usize,
    /// Steps between altitude samples whose slope was replaced as a recording
    /// artefact (see `cycle::grade`).
    pub altitude_despiked: usize,
    /// Relative positive acceleration RPA = Σ v̄·a⁺·Δt / distance, m/s².
    pub rpa_mps2: f64,
    /// Distance share at v̄ ≤ 60 km/h ([`URBAN_MAX_KMH`]).
    pub urban_share: f64,
    /// Distance share at 60 < v̄ ≤ 90 km/h ([`RURAL_MAX_KMH`]).
    pub rural_share: f64,
    /// Distance share at v̄ > 90 km/h.
    pub motorway_share: f64,
}

impl Mission {
    /// Builds the mission of a cycle (resampled to 1 Hz; grade from altitude
    /// smoothed as `grade` says).
    pub fn from_cycle(cycle: &Cycle, grade: &GradeOptions) -> Result<Self, CycleError> {
        let c = cycle.resample_1hz()?;
        let profile = c.grade_profile(grade);
        let v = &c.speed_mps;
        let stages: Vec<Stage> = (0..v.len() - 1)
            .map(|k| Stage {
                speed_mps: 0.5 * (v[k] + v[k + 1]),
                accel_mps2: v[k + 1] - v[k],
                grade: 0.5 * (profile.grade[k] + profile.grade[k + 1]),
            })
            .collect();
        let features = Features::compute(&c, &stages, &profile);
        Ok(Self {
            name: c.name.clone(),
            dt_s: 1.0,
            stages,
            features,
            metadata: c.metadata.clone(),
        })
    }

    /// Number of stages.
    pub fn len(&self) -> usize {
        self.stages.len()
    }

    /// Whether the mission has no stage.
    pub fn is_empty(&self) -> bool {
        self.stages.is_empty()
    }

    /// Wheel demand for a vehicle of `mass_kg` (eqs. 5–7).
    pub fn wheel_demand(&self, road: &Road, mass_kg: f64) -> WheelDemand {
        let force_n: Vec<f64> = self
            .stages
            .iter()
            .map(|s| road.traction_force(mass_kg, s.speed_mps, s.accel_mps2, s.grade))
            .collect();
        WheelDemand {
            torque_nm: force_n.iter().map(|f| f * road.wheel_radius_m).collect(),
            speed_radps: self
                .stages
                .iter()
                .map(|s| s.speed_mps / road.wheel_radius_m)
                .collect(),
            force_n,
        }
    }
}

impl Features {
    fn compute(c: &Cycle, stages: &[Stage], profile: &GradeProfile) -> Self {
        let v = &c.speed_mps;
        let grade = &profile.grade;
        let duration_s = c.duration_s();
        let distance_m: f64 = stages.iter().map(|s| s.speed_mps).sum();
        let km = (distance_m / 1000.0).max(1e-9);
        let moving_s = stages
            .iter()
            .filter(|s| s.speed_mps >= STANDSTILL_MPS)
            .count() as f64;
        let stops = count_stops(v);
        let elevation_gain_m = elevation_gain(profile.altitude_m.as_deref(), stages);
        let share = |lo: f64, hi: f64| {
            stages
                .iter()
                .filter(|s| s.speed_mps * 3.6 > lo && s.speed_mps * 3.6 <= hi)
                // fold from +0.0: an empty f64 sum is −0.0
                .fold(0.0, |acc, s| acc + s.speed_mps)
                / distance_m.max(1e-9)
        };
        let weighted: Vec<(f64, f64)> = stages
            .iter()
            .map(|s| (s.grade * 100.0, s.speed_mps))
            .collect();
        Self {
            duration_s,
            distance_m,
            mean_speed_kmh: distance_m / duration_s.max(1e-9) * 3.6,
            mean_moving_speed_kmh: distance_m / moving_s.max(1.0) * 3.6,
            stops,
            stops_per_km: stops as f64 / km,
            standstill_share: v.iter().filter(|&&x| x < STANDSTILL_MPS).count() as f64
                / v.len() as f64,
            elevation_gain_m,
            elevation_gain_per_km: elevation_gain_m / km,
            max_grade_pct: grade.iter().fold(0.0_f64, |m, g| m.max(g.abs())) * 100.0,
            grade_p5_pct: weighted_percentile(&weighted, 0.05),
            grade_p50_pct: weighted_percentile(&weighted, 0.50),
            grade_p95_pct: weighted_percentile(&weighted, 0.95),
            grade_clipped: profile.clipped,
            altitude_despiked: profile.despiked,
            rpa_mps2: stages
                .iter()
                .map(|s| s.speed_mps * s.accel_mps2.max(0.0))
                .sum::<f64>()
                / distance_m.max(1e-9),
            urban_share: share(-1.0, URBAN_MAX_KMH),
            rural_share: share(URBAN_MAX_KMH, RURAL_MAX_KMH),
            motorway_share: share(RURAL_MAX_KMH, f64::INFINITY),
        }
    }
}

/// Positive elevation gain: Σ max(0, z_k+1 − z_k) of the despiked altitude,
/// or Σ max(0, Γ_k·v̄_k·Δt) when the cycle gives grade only.
fn elevation_gain(altitude_m: Option<&[f64]>, stages: &[Stage]) -> f64 {
    match altitude_m {
        Some(z) => z.windows(2).map(|w| (w[1] - w[0]).max(0.0)).sum(),
        None => stages
            .iter()
            .map(|s| (s.grade * s.speed_mps).max(0.0))
            .sum(),
    }
}

/// Percentile of values weighted by non-negative weights (lowest value whose
/// cumulative weight reaches `q` of the total); 0 when all weights vanish.
fn weighted_percentile(values: &[(f64, f64)], q: f64) -> f64 {
    let mut v: Vec<(f64, f64)> = values.iter().copied().filter(|(_, w)| *w > 0.0).collect();
    let total: f64 = v.iter().map(|(_, w)| w).sum();
    if total <= 0.0 {
        return 0.0;
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut acc = 0.0;
    for (x, w) in &v {
        acc += w;
        if acc >= q * total {
            return *x;
        }
    }
    v.last().map(|p| p.0).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cycle(speeds: &[f64], alt: Option<Vec<f64>>) -> Cycle {
        let t: Vec<f64> = (0..speeds.len()).map(|i| i as f64).collect();
        Cycle::new("t", t, speeds.to_vec(), alt, None).unwrap()
    }

    #[test]
    fn distance_is_trapezoidal_and_kinetic_energy_closes() {
        let c = cycle(&[0.0, 1.0, 3.0, 4.0, 2.0, 0.0], None);
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        assert!((m.features.distance_m - c.distance_m()).abs() < 1e-9);
        // Σ a·v̄·Δt = ½(v_N² − v_0²)
        let ke: f64 = m.stages.iter().map(|s| s.accel_mps2 * s.speed_mps).sum();
        assert!(ke.abs() < 1e-12);
    }

    #[test]
    fn stops_and_standstill_share() {
        let c = cycle(&[0.0, 2.0, 2.0, 0.0, 0.0, 3.0, 0.0], None);
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        assert_eq!(m.features.stops, 2);
        assert!((m.features.standstill_share - 4.0 / 7.0).abs() < 1e-12);
    }

    #[test]
    fn wheel_torque_matches_road_load() {
        let c = cycle(&[10.0; 5], None);
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        let road = Road::default();
        let d = m.wheel_demand(&road, 1000.0);
        let f = 0.0143 * 1000.0 * 9.81 + 0.5 * 1.2 * 1.165 * 100.0;
        assert!((d.force_n[0] - f).abs() < 1e-9);
        assert!((d.torque_nm[0] - f * 0.2866).abs() < 1e-9);
        assert!((d.speed_radps[0] - 10.0 / 0.2866).abs() < 1e-12);
    }

    #[test]
    fn elevation_gain_sums_positive_steps() {
        let c = cycle(&[5.0; 5], Some(vec![0.0, 1.0, 0.5, 2.0, 2.0]));
        let m = Mission::from_cycle(&c, &GradeOptions::default()).unwrap();
        assert!((m.features.elevation_gain_m - 2.5).abs() < 1e-12);
    }

    #[test]
    fn weighted_percentile_of_two_values() {
        let v = [(1.0, 1.0), (5.0, 3.0)];
        assert!((weighted_percentile(&v, 0.2) - 1.0).abs() < 1e-12);
        assert!((weighted_percentile(&v, 0.5) - 5.0).abs() < 1e-12);
    }
}
