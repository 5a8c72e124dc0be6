//! Standstill and stops of a speed trace.

/// Speed below which the vehicle counts as standing, m/s.
pub const STANDSTILL_MPS: f64 = 0.1;

/// Number of transitions from v ≥ [`STANDSTILL_MPS`] to v < [`STANDSTILL_MPS`].
pub fn count_stops(speed_mps: &[f64]) -> usize {
    speed_mps
        .windows(2)
        .filter(|w| w[0] >= STANDSTILL_MPS && w[1] < STANDSTILL_MPS)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_is_a_fall_below_the_standstill_speed() {
        assert_eq!(count_stops(&[0.0, 1.0, 0.05, 0.0, 2.0, 0.0]), 2);
        assert_eq!(count_stops(&[0.0, 0.09, 0.0]), 0);
        assert_eq!(count_stops(&[]), 0);
    }
}
