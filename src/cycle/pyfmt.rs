//! Numbers formatted as Python writes them, so that the files of the Rust and
//! the Python command lines agree byte for byte.

/// `value` with `decimals` digits after the point, as Python's `f"{value:.Nf}"`
/// writes it (correctly rounded, ties to even on the exact binary value; `-0.000`
/// for small negatives; `nan`, `inf`).
pub(crate) fn fixed(value: f64, decimals: usize) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else {
        format!("{value:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_matches_python_percent_f() {
        // Values and the strings Python's f"{v:.Nf}" gives for them.
        let cases = [
            (0.5, 0, "0"),
            (1.5, 0, "2"),
            (2.5, 0, "2"),
            (0.125, 2, "0.12"),
            (-0.0, 3, "-0.000"),
            (-0.0004, 3, "-0.000"),
            (2.00005, 4, "2.0000"),
            (12.3456789, 3, "12.346"),
            (f64::NAN, 3, "nan"),
            (f64::INFINITY, 3, "inf"),
        ];
        for (v, n, want) in cases {
            assert_eq!(fixed(v, n), want, "{v} with {n} decimals");
        }
    }
}
