//! Places that missions start at, pass and end at (`--from`, `--via`, `--to`).
//!
//! A place is `LON,LAT` or `LON,LAT,RADIUS_M`: WGS 84 degrees and a radius in
//! metres. With radius 0 the route uses the car edge nearest to the place; with
//! a radius r > 0 each mission draws one car edge within r. Several places are
//! separated by `;`. Whether a place lies inside the network is checked by the
//! bridge once the network is loaded.

use crate::numfmt::Num;
use std::fmt;
use std::str::FromStr;

/// Largest accepted radius around a place, m (`MAX_RADIUS_M` in `scripts/sumo_places.py`).
pub const MAX_RADIUS_M: f64 = 20_000.0;

/// A WGS 84 position and the radius within which an edge may be drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// Longitude, degrees east, in [-180, 180].
    pub lon: f64,
    /// Latitude, degrees north, in [-90, 90].
    pub lat: f64,
    /// Radius, m, in [0, [`MAX_RADIUS_M`]]; 0 = the nearest edge.
    pub radius_m: f64,
}

/// A place that cannot be parsed or is out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("place `{text}`: {reason}")]
pub struct PlaceError {
    /// The text as given.
    pub text: String,
    /// What is wrong.
    pub reason: String,
}

fn error(text: &str, reason: impl Into<String>) -> PlaceError {
    PlaceError {
        text: text.to_string(),
        reason: reason.into(),
    }
}

impl FromStr for Place {
    type Err = PlaceError;

    fn from_str(text: &str) -> Result<Place, PlaceError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(error(text, "expected LON,LAT or LON,LAT,RADIUS_M"));
        }
        let mut nums = [0.0; 3];
        for (slot, part) in nums.iter_mut().zip(&parts) {
            *slot = part
                .parse::<f64>()
                .map_err(|_| error(text, format!("`{part}` is not a number")))?;
        }
        let [lon, lat, radius_m] = nums;
        if !(lon.is_finite() && lat.is_finite() && radius_m.is_finite()) {
            return Err(error(text, "longitude, latitude and radius must be finite"));
        }
        if !((-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat)) {
            return Err(error(
                text,
                format!(
                    "expected longitude in [-180, 180] and latitude in [-90, 90] \
                     (LON,LAT order, degrees WGS 84), got lon {}, lat {}",
                    Num(lon),
                    Num(lat)
                ),
            ));
        }
        if !(0.0..=MAX_RADIUS_M).contains(&radius_m) {
            return Err(error(
                text,
                format!("radius {} m is outside [0, {MAX_RADIUS_M}]", Num(radius_m)),
            ));
        }
        Ok(Place { lon, lat, radius_m })
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{}", self.lon, self.lat)?;
        if self.radius_m > 0.0 {
            write!(f, ",{}", self.radius_m)?;
        }
        Ok(())
    }
}

/// Parses `;`-separated places (`LON,LAT[,RADIUS_M][;LON,LAT[,RADIUS_M]...]`).
pub fn parse_places(text: &str) -> Result<Vec<Place>, PlaceError> {
    text.split(';')
        .map(|item| {
            if item.trim().is_empty() {
                Err(error(
                    text,
                    "empty place; separate places with ';' as in 'LON,LAT;LON,LAT'",
                ))
            } else {
                item.parse()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn place_with_and_without_radius() {
        let p: Place = "1.7194, 42.5402".parse().unwrap();
        assert_eq!(
            p,
            Place {
                lon: 1.7194,
                lat: 42.5402,
                radius_m: 0.0
            }
        );
        let p: Place = "1.5212,42.5069,1000".parse().unwrap();
        assert!((p.radius_m - 1000.0).abs() < 1e-12);
        assert_eq!(p.to_string(), "1.5212,42.5069,1000");
    }

    #[test]
    fn list_keeps_order() {
        let v = parse_places("1.7194,42.5402;1.7318,42.5445;1.7194,42.5402").unwrap();
        assert_eq!(v.len(), 3);
        assert!((v[1].lon - 1.7318).abs() < 1e-12 && (v[2].lat - 42.5402).abs() < 1e-12);
    }

    #[test]
    fn bad_places_name_the_value() {
        for (text, needle) in [
            ("1.5", "expected LON,LAT"),
            ("1.5,abc", "`abc` is not a number"),
            ("42.5,181", "latitude in [-90, 90]"),
            ("1,42,-5", "radius -5 m"),
            ("1,42,nan", "finite"),
            ("1,42,1,2", "expected LON,LAT"),
        ] {
            let msg = text.parse::<Place>().unwrap_err().to_string();
            assert!(msg.contains(text) && msg.contains(needle), "{text}: {msg}");
        }
        let msg = parse_places("1,42;;2,43").unwrap_err().to_string();
        assert!(
            msg.contains("empty place") && msg.contains("1,42;;2,43"),
            "{msg}"
        );
    }
}
