//! The coarse grid of the library's tests: quick; the invariants they check
//! hold on any grid.

use crate::cycle::{Cycle, GradeOptions};
use crate::mission::Mission;
use crate::ocp::DpSettings;
use crate::pareto::{SweepInput, SweepSettings};
use crate::simulate::simulate_base;
use crate::vehicle::candidates::{CandidateGrid, CandidateSet};
use crate::vehicle::{Arch, VehicleParams};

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

/// One hybrid on one cycle, ready for a front on the coarse grid: the
/// mission, the base vehicle's NOx₀ and the hybrid's candidates.
pub(crate) struct Setup {
    pub(crate) mission: Mission,
    pub(crate) nox_0_g: f64,
    pub(crate) set: CandidateSet,
    pub(crate) dp: DpSettings,
}

impl Setup {
    /// `cycle` with the default grades, its base run and `arch`'s candidates.
    pub(crate) fn new(params: &VehicleParams, cycle: &Cycle, arch: Arch) -> Self {
        let mission = Mission::from_cycle(cycle, &GradeOptions::default()).unwrap();
        let nox_0_g = simulate_base(params, &mission).unwrap().nox_g;
        let set = CandidateSet::build(params, arch, &mission, &candidates());
        Setup {
            mission,
            nox_0_g,
            set,
            dp: dp(),
        }
    }

    /// The sweep's input with `params`' battery.
    pub(crate) fn input<'a>(&'a self, params: &'a VehicleParams) -> SweepInput<'a> {
        SweepInput {
            set: &self.set,
            battery: &params.battery,
            dt: self.mission.dt_s,
            dp: &self.dp,
            nox_0_g: self.nox_0_g,
        }
    }
}
