//! Errors of an H2-HEV solve, in the battery's terms: where the SoC
//! trajectory fails and why (the vehicle's terms are added by
//! [`crate::evaluate`], which knows the mission and the components).

use crate::dp::{self, Infeasibility, InfeasibleCause};
use crate::numfmt::Approx;
use std::fmt;

/// Errors of an H2-HEV solve.
#[derive(Debug, thiserror::Error)]
pub enum OcpError {
    /// The DP core failed.
    #[error(transparent)]
    Dp(#[from] dp::DpError),
    /// No control sequence from SoC_target ends in the final window.
    #[error("{0}")]
    Infeasible(Box<Infeasible>),
    /// The forward re-simulation on the true model ended too far from the
    /// target SoC.
    #[error(
        "no charge-sustaining control found for λ_N = {}: the forward pass on the true model \
         {} and ends at SoC {}, more than {} from the target {}; a smaller --soc-step may help",
        Approx(*.weight),
        left_at(*.left_at_s),
        Approx(*.final_soc),
        Approx(super::FINAL_SOC_TOLERANCE),
        Approx(*.soc_target)
    )]
    NotSustained {
        /// The NOx weight.
        weight: f64,
        /// Time at which the forward pass left the DP's feasible set, s
        /// (None when it only missed the final window).
        left_at_s: Option<f64>,
        /// SoC at the end of the forward pass.
        final_soc: f64,
        /// The target SoC.
        soc_target: f64,
    },
}

fn left_at(t: Option<f64>) -> String {
    match t {
        Some(t) => format!("leaves the feasible SoC set at t = {} s", Approx(t)),
        None => "stays in the feasible SoC set".into(),
    }
}

/// Where the SoC trajectory of an infeasible solve fails, with what the
/// battery terms of the message need.
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasible {
    /// The NOx weight λ_N.
    pub weight: f64,
    /// The initial (and target) SoC.
    pub soc_target: f64,
    /// The SoC grid [SoC_min, SoC_max].
    pub soc_bounds: (f64, f64),
    /// The SoC grid step.
    pub soc_step: f64,
    /// Stage length, s.
    pub dt_s: f64,
    /// Where the DP found the problem infeasible.
    pub located: Infeasibility,
}

impl Infeasible {
    /// Start time of the stage the DP names, s.
    pub fn time_s(&self) -> f64 {
        self.located.stage as f64 * self.dt_s
    }
}

impl fmt::Display for Infeasible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = Approx(self.time_s());
        let (lo, hi) = self.located.reachable;
        let reach = if (hi - lo).abs() < 1e-12 {
            format!("SoC {}", Approx(lo))
        } else {
            format!("SoC {} to {}", Approx(lo), Approx(hi))
        };
        let (soc_min, soc_max) = (Approx(self.soc_bounds.0), Approx(self.soc_bounds.1));
        let start = Approx(self.soc_target);
        write!(
            f,
            "no charge-sustaining control exists for λ_N = {}: ",
            Approx(self.weight)
        )?;
        match &self.located.cause {
            InfeasibleCause::NoCandidate => {
                write!(f, "at t = {t} s no control is admissible")
            }
            InfeasibleCause::NoTransition => write!(
                f,
                "at t = {t} s the battery's current limits refuse every control at {reach} \
                 (battery.current_min_a, battery.current_max_a)"
            ),
            InfeasibleCause::BelowGrid { .. } => write!(
                f,
                "starting at SoC {start}, the battery falls below SoC_min = {soc_min} at \
                 t = {t} s even with the most charging control"
            ),
            InfeasibleCause::AboveGrid { .. } => write!(
                f,
                "starting at SoC {start}, the battery rises above SoC_max = {soc_max} at \
                 t = {t} s even with the least charging control"
            ),
            InfeasibleCause::MissesFinalSet { lo: a, .. } if hi < *a => write!(
                f,
                "starting at SoC {start}, the highest SoC the battery can end the mission \
                 with is {}, below the target {}",
                Approx(hi),
                Approx(*a)
            ),
            InfeasibleCause::MissesFinalSet { hi: b, .. } => write!(
                f,
                "starting at SoC {start}, the lowest SoC the battery can end the mission \
                 with is {}, above the target window's end {}",
                Approx(lo),
                Approx(*b)
            ),
            InfeasibleCause::EmptyFinalSet | InfeasibleCause::Grid => write!(
                f,
                "the SoC grid step {} is too coarse to follow the mission (the reachable \
                 SoCs do meet the target); use a smaller --soc-step",
                Approx(self.soc_step)
            ),
        }
    }
}
