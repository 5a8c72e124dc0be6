//! The coarse grid of the library's tests: quick; the invariants they check
//! hold on any grid.

use crate::ocp::DpSettings;
use crate::pareto::SweepSettings;
use crate::vehicle::candidates::CandidateGrid;

/// Control candidates: 8 engine torques, 5 generator-set speeds, 3 splits.
pub(crate) fn candidates() -> CandidateGrid {
    CandidateGrid {
        engine_torque_steps: 8,
        engine_speed_steps: 5,
        split_steps: 3,
        ..CandidateGrid::default()
    }
}

/// SoC step 0.005.
pub(crate) fn dp() -> DpSettings {
    DpSettings {
        soc_step: 0.005,
        ..DpSettings::default()
    }
}

/// At least 5 points per front.
pub(crate) fn sweep() -> SweepSettings {
    SweepSettings {
        min_points: 5,
        ..SweepSettings::default()
    }
}
