//! The units and the plausibility limits of cycle columns, shared by the
//! validation and its error messages.

/// Highest accepted speed in km/h.
pub const MAX_SPEED_KMH: f64 = 250.0;
/// Highest accepted |acceleration| between consecutive samples in m/s².
pub const MAX_ACCEL_MPS2: f64 = 6.0;
/// Smallest number of samples of a cycle.
pub const MIN_SAMPLES: usize = 2;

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
