//! Modelling conventions: the paper's, or the physically fair default.
//!
//! The paper (Machacek et al.) states two conventions that a fair
//! comparison would not make:
//! - the base vehicle has no battery and nothing says it carries an
//!   auxiliary load, while the hybrids' battery supplies P_aux
//!   (eq. 20: P_b = P_mot + P_gen + P_aux);
//! - the inertial force is F_i = m_tot·a (eq. 6), without rotating parts.
//!
//! [`Convention::Fair`] uses the parameter set as given (defaults: the base
//! vehicle carries the same 500 W through its alternator, e_m = 1.05);
//! [`Convention::Paper`] sets P_aux,base = 0 and e_m = 1.

use super::VehicleParams;
use serde::{Deserialize, Serialize};

/// Which modelling conventions a parameter set follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Convention {
    /// The parameter set as given: every vehicle carries its auxiliaries and
    /// its rotating inertia.
    Fair,
    /// The paper's: the base vehicle carries no auxiliary load and the
    /// inertial force is m·a (e_m = 1).
    Paper,
}

impl Convention {
    /// One line that says what the convention changes.
    pub fn describe(self) -> &'static str {
        match self {
            Convention::Fair => {
                "fair convention: the base vehicle carries the auxiliary load through its \
                 alternator, and rotating parts add to the inertia (the parameter set as given)"
            }
            Convention::Paper => {
                "paper convention: the base vehicle carries no auxiliary load \
                 (driveline.base_aux_power_w = 0) and the inertial force is m·a \
                 (road.equivalent_mass_factor = 1), as in the paper's eqs. 6 and 20"
            }
        }
    }

    /// The parameter set under this convention.
    pub fn apply(self, params: &VehicleParams) -> VehicleParams {
        let mut p = params.clone();
        if self == Convention::Paper {
            p.driveline.base_aux_power_w = 0.0;
            p.road.equivalent_mass_factor = 1.0;
        }
        p
    }
}

impl std::fmt::Display for Convention {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Convention::Fair => "fair",
            Convention::Paper => "paper",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_convention_removes_base_aux_and_rotating_inertia_only() {
        let p = VehicleParams::default();
        let q = Convention::Paper.apply(&p);
        assert!(q.driveline.base_aux_power_w.abs() < 1e-12);
        assert!((q.road.equivalent_mass_factor - 1.0).abs() < 1e-12);
        assert!((q.driveline.aux_power_w - p.driveline.aux_power_w).abs() < 1e-12);
        let fair = Convention::Fair.apply(&p);
        assert_eq!(fair.to_toml_string(), p.to_toml_string());
    }
}
