//! The drivers of a run: SUMO car-following model and vType parameters of
//! every vehicle (see `scripts/sumo_driver.py`).
//!
//! [`Driver::default`] changes nothing: the run uses SUMO's default passenger
//! type (Krauss, σ = 0.5, τ = 1 s, a = 2.6 m/s², b = 4.5 m/s²) and its files are
//! byte for byte those of a run without driver options. Any value given
//! redefines SUMO's default vehicle type with it; routes and the demand are
//! drawn as before, and every cycle file carries a `# driver:` line.

/// SUMO car-following model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarFollowing {
    /// Krauss (SUMO's default): safe speed with random dawdling σ.
    Krauss,
    /// Extended Intelligent Driver Model (no σ; its own driver-error terms).
    Eidm,
}

impl CarFollowing {
    /// The name the bridge takes (`krauss`, `eidm`).
    pub fn as_str(self) -> &'static str {
        match self {
            CarFollowing::Krauss => "krauss",
            CarFollowing::Eidm => "eidm",
        }
    }
}

/// Car-following model and vType parameters; `None` = SUMO's default.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Driver {
    /// Car-following model.
    pub model: Option<CarFollowing>,
    /// Driver imperfection σ of Krauss, in [0, 1].
    pub sigma: Option<f64>,
    /// Desired time headway τ in s, in (0, 10].
    pub tau: Option<f64>,
    /// Maximum acceleration in m/s², in (0, 10].
    pub accel: Option<f64>,
    /// Comfortable deceleration in m/s², in (0, 9] (9 m/s² is SUMO's
    /// emergency deceleration of passenger cars).
    pub decel: Option<f64>,
}

/// A driver value out of range, or a combination SUMO would ignore.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriverError {
    /// A parameter outside its admissible range.
    #[error("--{name} {value}: must be a number in {range}")]
    OutOfRange {
        /// The option name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The admissible range, as text.
        range: &'static str,
    },
    /// σ given with EIDM, which does not use it.
    #[error(
        "--sigma is Krauss's driver imperfection; EIDM does not use it \
         (leave --sigma out with --car-following eidm)"
    )]
    SigmaWithEidm,
}

impl Driver {
    /// Checks the ranges (see the fields).
    pub fn validated(self) -> Result<Driver, DriverError> {
        let checks: [(&'static str, Option<f64>, bool, f64, &'static str); 4] = [
            ("sigma", self.sigma, true, 1.0, "[0, 1]"),
            ("tau", self.tau, false, 10.0, "(0, 10] s"),
            ("accel", self.accel, false, 10.0, "(0, 10] m/s²"),
            ("decel", self.decel, false, 9.0, "(0, 9] m/s²"),
        ];
        for (name, value, zero_ok, hi, range) in checks {
            let Some(v) = value else { continue };
            let low_ok = if zero_ok { v >= 0.0 } else { v > 0.0 };
            if !(v.is_finite() && low_ok && v <= hi) {
                return Err(DriverError::OutOfRange {
                    name,
                    value: v,
                    range,
                });
            }
        }
        if self.model == Some(CarFollowing::Eidm) && self.sigma.is_some() {
            return Err(DriverError::SigmaWithEidm);
        }
        Ok(self)
    }

    /// Whether nothing is changed (SUMO's default vehicle type).
    pub fn is_default(&self) -> bool {
        *self == Driver::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_the_eidm_sigma_rule() {
        let ok = Driver {
            model: Some(CarFollowing::Krauss),
            sigma: Some(0.0),
            tau: Some(1.0),
            accel: Some(10.0),
            decel: Some(9.0),
        };
        assert_eq!(ok.validated(), Ok(ok));
        let bad = |d: Driver| d.validated().unwrap_err().to_string();
        let msg = bad(Driver {
            tau: Some(0.0),
            ..Driver::default()
        });
        assert!(
            msg.contains("--tau 0") && msg.contains("(0, 10] s"),
            "{msg}"
        );
        let msg = bad(Driver {
            sigma: Some(1.5),
            ..Driver::default()
        });
        assert!(
            msg.contains("--sigma 1.5") && msg.contains("[0, 1]"),
            "{msg}"
        );
        let msg = bad(Driver {
            decel: Some(f64::NAN),
            ..Driver::default()
        });
        assert!(msg.contains("--decel NaN"), "{msg}");
        let msg = bad(Driver {
            model: Some(CarFollowing::Eidm),
            sigma: Some(0.2),
            ..Driver::default()
        });
        assert!(msg.contains("EIDM does not use it"), "{msg}");
        assert!(Driver::default().is_default() && !ok.is_default());
    }
}
