//! Numbers in messages: as written when they are short, in scientific
//! notation when they are huge or tiny (so `1e308` does not print as 309
//! digits); computed numbers rounded to six significant digits.

use std::fmt;

/// Serialises an `f64` as itself when finite and as a missing value
/// otherwise: an empty CSV cell, `null` in JSON (for
/// `#[serde(serialize_with = "crate::numfmt::finite")]`).
pub fn finite<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// [`finite`] for an optional value; `None` is missing too.
pub fn finite_opt<S: serde::Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(v) => finite(v, s),
        None => s.serialize_none(),
    }
}

/// Magnitudes from this one up print in scientific notation.
const SCIENTIFIC_FROM: f64 = 1e6;
/// Non-zero magnitudes below this one print in scientific notation.
const SCIENTIFIC_BELOW: f64 = 1e-4;

/// `f64` shown for a user: the shortest decimal that reads back as the same
/// value when 10⁻⁴ ≤ |x| < 10⁶ (or x = 0), else the shortest scientific form
/// (`1e308`, `-2.5e-7`); `NaN`, `inf` and `-inf` for the non-finite values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x.is_finite() && a != 0.0 && !(SCIENTIFIC_BELOW..SCIENTIFIC_FROM).contains(&a) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// A computed `f64` shown for a user: rounded to [`SIGNIFICANT`] significant
/// digits, then shown as [`Num`] (`360.5305409891968` → `360.531`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approx(pub f64);

/// Significant digits of [`Approx`].
pub const SIGNIFICANT: usize = 6;

impl fmt::Display for Approx {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let rounded = if x.is_finite() {
            format!("{x:.*e}", SIGNIFICANT - 1).parse().unwrap_or(x)
        } else {
            x
        };
        Num(rounded).fmt(f)
    }
}

/// A computed physical quantity shown for a user: rounded to
/// [`SHORT_SIGNIFICANT`] significant digits, then shown as [`Num`]
/// (`43.2173` kW → `43.2`, `0.0051234` kWh → `0.00512`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

/// Significant digits of [`Short`].
pub const SHORT_SIGNIFICANT: usize = 3;

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let rounded = if x.is_finite() {
            format!("{x:.*e}", SHORT_SIGNIFICANT - 1)
                .parse()
                .unwrap_or(x)
        } else {
            x
        };
        Num(rounded).fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computed_numbers_keep_six_significant_digits() {
        let cases = [
            (360.5305409891968, "360.531"),
            (999_999_999.0, "1e9"),
            (0.1 + 0.2, "0.3"),
            (1.0 / 3.0 * 1e-7, "3.33333e-8"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
        ];
        for (x, want) in cases {
            assert_eq!(Approx(x).to_string(), want, "{x:?}");
        }
    }

    #[test]
    fn quantities_keep_three_significant_digits() {
        let cases = [
            (43.2173, "43.2"),
            (0.0051234, "0.00512"),
            (177_028.0, "177000"),
            (-10.64, "-10.6"),
            (1e308, "1e308"),
            (0.0, "0"),
        ];
        for (x, want) in cases {
            assert_eq!(Short(x).to_string(), want, "{x:?}");
        }
    }

    #[test]
    fn short_numbers_are_kept_and_extremes_go_scientific() {
        let cases = [
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (123_456.5, "123456.5"),
            (120e6, "1.2e8"),
            (0.0003, "0.0003"),
            (2.5e-7, "2.5e-7"),
            (0.0, "0"),
            (-3.0, "-3"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, want) in cases {
            assert_eq!(Num(x).to_string(), want, "{x:?}");
        }
    }
}
