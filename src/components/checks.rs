//! Range checks of parameters with their unit and physical reason, and the
//! exact-length reading of fixed-size coefficient arrays.

use serde::{de::Error as _, Deserialize, Deserializer};

use super::ParamError;
use crate::numfmt::Num;

/// The accepted values of one parameter: lo ≤ x ≤ hi (lo < x ≤ hi when
/// `open_lo`), in `unit`, for the reason `why` (stated in the message).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limit {
    lo: f64,
    hi: f64,
    open_lo: bool,
    unit: &'static str,
    why: &'static str,
}

impl Limit {
    /// lo ≤ x ≤ hi.
    pub(crate) const fn closed(lo: f64, hi: f64, unit: &'static str, why: &'static str) -> Self {
        Self {
            lo,
            hi,
            open_lo: false,
            unit,
            why,
        }
    }

    /// lo < x ≤ hi.
    pub(crate) const fn above(lo: f64, hi: f64, unit: &'static str, why: &'static str) -> Self {
        Self {
            lo,
            hi,
            open_lo: true,
            unit,
            why,
        }
    }

    /// Whether `x` is finite and inside the limits.
    fn holds(&self, x: f64) -> bool {
        let lo_ok = if self.open_lo {
            x > self.lo
        } else {
            x >= self.lo
        };
        x.is_finite() && lo_ok && x <= self.hi
    }

    /// The accepted range for a message, e.g. `a finite number in (0, 5000] Nm (…)`.
    pub(crate) fn expected(&self) -> String {
        let open = if self.open_lo { '(' } else { '[' };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let why = if self.why.is_empty() {
            String::new()
        } else {
            format!(" ({})", self.why)
        };
        format!(
            "a finite number in {open}{}, {}]{unit}{why}",
            Num(self.lo),
            Num(self.hi)
        )
    }

    /// Checks one value of key `key`.
    pub(crate) fn check(&self, key: &str, value: f64) -> Result<(), ParamError> {
        if self.holds(value) {
            return Ok(());
        }
        Err(ParamError {
            key: key.to_string(),
            value: Num(value).to_string(),
            expected: self.expected(),
        })
    }

    /// Checks every entry of a vector; the key of a bad one is `key[i]`.
    pub(crate) fn check_all(&self, key: &str, values: &[f64]) -> Result<(), ParamError> {
        for (i, &v) in values.iter().enumerate() {
            self.check(&format!("{key}[{i}]"), v)?;
        }
        Ok(())
    }
}

/// Checks that `values` has between `min` and `max` entries, `what` saying why.
pub(crate) fn check_len(
    key: &str,
    values: &[f64],
    (min, max): (usize, usize),
    what: &str,
) -> Result<(), ParamError> {
    if (min..=max).contains(&values.len()) {
        return Ok(());
    }
    let count = if min == max {
        format!("exactly {min}")
    } else {
        format!("{min} to {max}")
    };
    Err(ParamError {
        key: key.to_string(),
        value: format!("{} values", values.len()),
        expected: format!("{count} values ({what})"),
    })
}

/// Checks that `values` strictly increase (`rising`) or strictly decrease.
pub(crate) fn check_monotone(
    key: &str,
    values: &[f64],
    rising: bool,
    why: &str,
) -> Result<(), ParamError> {
    let bad = values
        .windows(2)
        .position(|w| if rising { w[1] <= w[0] } else { w[1] >= w[0] });
    let Some(i) = bad else {
        return Ok(());
    };
    let order = if rising { "increasing" } else { "decreasing" };
    Err(ParamError {
        key: format!("{key}[{}]", i + 1),
        value: Num(values[i + 1]).to_string(),
        expected: format!(
            "a value {} than the previous entry {} (strictly {order}: {why})",
            if rising { "greater" } else { "smaller" },
            Num(values[i])
        ),
    })
}

/// Reads exactly `N` numbers. Serde's fixed-size arrays drop extra TOML
/// entries without a word; here an array of another length is an error
/// (reported by the TOML parser with the key's line).
pub(crate) fn exact_array<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<[f64; N], D::Error> {
    let values = Vec::<f64>::deserialize(d)?;
    let found = values.len();
    values
        .try_into()
        .map_err(|_| D::Error::invalid_length(found, &format!("an array of {N} numbers").as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_name_key_value_unit_and_reason() {
        let l = Limit::above(0.0, 5000.0, "Nm", "full load is a positive torque");
        assert!(l.check("k", 1.0).is_ok());
        let e = l.check("k", 0.0).unwrap_err().to_string();
        assert_eq!(
            e,
            "parameter k = 0 is invalid: expected a finite number in (0, 5000] Nm \
             (full load is a positive torque)"
        );
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308] {
            assert!(l.check("k", bad).is_err(), "{bad}");
        }
        let e = l.check_all("v", &[1.0, -2.0]).unwrap_err();
        assert_eq!((e.key.as_str(), e.value.as_str()), ("v[1]", "-2"));
    }

    #[test]
    fn lengths_and_order_are_checked() {
        assert!(check_len("v", &[1.0; 3], (2, 4), "x").is_ok());
        let e = check_len("v", &[1.0; 8], (7, 7), "seven coefficients").unwrap_err();
        assert!(e.to_string().contains("8 values") && e.to_string().contains("exactly 7 values"));
        assert!(check_monotone("v", &[1.0, 2.0], true, "").is_ok());
        let e = check_monotone("v", &[3.0, 2.0, 2.0], false, "taller gears").unwrap_err();
        assert_eq!(e.key, "v[2]");
    }
}
