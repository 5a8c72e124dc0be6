//! The units and the plausibility limits of cycle columns, shared by the
//! validation and its error messages.

/// Highest accepted speed in km/h.
pub const MAX_SPEED_KMH: f64 = 250.0;
/// Highest accepted |acceleration| between consecutive samples in m/s².
pub const MAX_ACCEL_MPS2: f64 = 6.0;
/// Smallest number of samples of a cycle.
pub const MIN_SAMPLES: usize = 2;
/// Largest number of samples of a cycle (10 Hz over a day is 864 000).
pub const MAX_SAMPLES: usize = 1_000_000;
/// Largest step t_i − t_{i−1} between consecutive samples, s. Shorter gaps
/// are bridged by linear interpolation of every column onto the 1 Hz grid
/// (the acceleration limit holds for the gap's mean); longer ones are
/// refused, since nobody knows how the vehicle drove through them.
pub const MAX_TIME_STEP_S: f64 = 60.0;
/// Longest mission t_last − t_first, s (24 h).
pub const MAX_DURATION_S: f64 = 86_400.0;
/// Largest |time| of a sample, s (about 317 years: Unix times in seconds
/// fit, and steps of a millisecond are still resolved in `f64`).
pub const MAX_ABS_TIME_S: f64 = 1e10;
/// Accepted altitudes, m: the lowest road (Dead Sea shore, −430 m) and the
/// highest (about 5 800 m) lie well inside.
pub const ALTITUDE_RANGE_M: (f64, f64) = (-1000.0, 9000.0);
/// Largest |grade| in percent (a 45° slope; the steepest streets are about 35 %).
pub const MAX_ABS_GRADE_PCT: f64 = 100.0;
/// Least distance a cycle must cover, m: without distance, fuel per km and
/// savings against the base vehicle are undefined.
pub const MIN_DISTANCE_M: f64 = 1.0;
/// Largest cycle file, bytes (64 MiB: a million samples of four columns).
pub const MAX_FILE_BYTES: u64 = 64 << 20;
/// Largest number of columns of a cycle file.
pub const MAX_COLUMNS: usize = 1024;
/// Largest number of `# key: value` metadata lines of a cycle file.
pub const MAX_METADATA: usize = 10_000;
/// Largest |slope| in degrees, the angle of [`MAX_ABS_GRADE_PCT`] (atan 1 = 45°).
pub const MAX_ABS_SLOPE_DEG: f64 = 45.0;

/// Unit of a speed column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedUnit {
    /// `speed_mps`.
    MetresPerSecond,
    /// `speed_kmh`.
    KilometresPerHour,
}

impl SpeedUnit {
    /// Column name carrying this unit.
    pub fn column(self) -> &'static str {
        match self {
            SpeedUnit::MetresPerSecond => "speed_mps",
            SpeedUnit::KilometresPerHour => "speed_kmh",
        }
    }

    /// Unit symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            SpeedUnit::MetresPerSecond => "m/s",
            SpeedUnit::KilometresPerHour => "km/h",
        }
    }

    /// Factor f with v [m/s] = f · v [unit].
    pub fn to_mps(self) -> f64 {
        match self {
            SpeedUnit::MetresPerSecond => 1.0,
            SpeedUnit::KilometresPerHour => 1.0 / 3.6,
        }
    }

    pub(super) fn expected_range(self) -> String {
        match self {
            SpeedUnit::MetresPerSecond => format!(
                "a speed in [0, {:.3}] m/s (0 to {MAX_SPEED_KMH} km/h)",
                MAX_SPEED_KMH / 3.6
            ),
            SpeedUnit::KilometresPerHour => format!("a speed in [0, {MAX_SPEED_KMH}] km/h"),
        }
    }
}

/// Which road profile a cycle carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// `altitude_m`: altitude in m.
    AltitudeM,
    /// `grade_pct`: grade in percent.
    GradePct,
}

impl ProfileKind {
    /// Column name.
    pub fn column(self) -> &'static str {
        match self {
            ProfileKind::AltitudeM => "altitude_m",
            ProfileKind::GradePct => "grade_pct",
        }
    }
}

/// Unit of a road profile column as a file writes it. A cycle keeps the
/// altitude in m and the grade (rise over run) in percent ([`ProfileKind`]);
/// [`ProfileUnit::to_stored`] converts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileUnit {
    /// Altitude in m.
    Metres,
    /// Grade in percent, 100 · rise / run.
    Percent,
    /// Grade as a fraction, rise / run (FASTSim's convention).
    Fraction,
    /// Slope angle θ in degrees (SUMO's convention); grade = tan θ.
    Degrees,
}

impl ProfileUnit {
    /// The profile the cycle keeps.
    pub fn kind(self) -> ProfileKind {
        match self {
            ProfileUnit::Metres => ProfileKind::AltitudeM,
            _ => ProfileKind::GradePct,
        }
    }

    /// The value in the unit of [`ProfileUnit::kind`]: metres and percent as
    /// they are, 100 · g for a fraction g, 100 · tan θ for a slope θ in degrees.
    pub fn to_stored(self, x: f64) -> f64 {
        match self {
            ProfileUnit::Metres | ProfileUnit::Percent => x,
            ProfileUnit::Fraction => 100.0 * x,
            ProfileUnit::Degrees => 100.0 * x.to_radians().tan(),
        }
    }

    /// Accepted range in this unit.
    pub(super) fn range(self) -> (f64, f64) {
        match self {
            ProfileUnit::Metres => ALTITUDE_RANGE_M,
            ProfileUnit::Percent => (-MAX_ABS_GRADE_PCT, MAX_ABS_GRADE_PCT),
            ProfileUnit::Fraction => (-MAX_ABS_GRADE_PCT / 100.0, MAX_ABS_GRADE_PCT / 100.0),
            ProfileUnit::Degrees => (-MAX_ABS_SLOPE_DEG, MAX_ABS_SLOPE_DEG),
        }
    }

    /// What a value of this unit must be, for error messages.
    pub(super) fn expected(self) -> String {
        let (lo, hi) = self.range();
        match self {
            ProfileUnit::Metres => {
                format!("an altitude in [{lo}, {hi}] m (roads lie between -430 m and about 5800 m)")
            }
            ProfileUnit::Percent => {
                format!("a grade in [{lo}, {hi}] % (the steepest streets are about 35 %)")
            }
            ProfileUnit::Fraction => format!(
                "a grade in [{lo}, {hi}] as a fraction rise/run (the steepest streets are \
                 about 0.35)"
            ),
            ProfileUnit::Degrees => format!(
                "a slope in [{lo}, {hi}] degrees (the steepest streets are about 19 degrees)"
            ),
        }
    }
}
