//! The drivetrain state behind a [`Control`]: gear, the engine's share of
//! the wheel torque and the machines' speeds and electric powers, recomputed
//! with the rules of the candidate builder (for trajectories and plots).

use super::{Control, StageDemand};
use crate::components::driveline::output_torque;
use crate::vehicle::architecture::{Arch, Mode};
use crate::vehicle::params::VehicleParams;

/// What the engine path and the machines of a [`Control`] do, recomputed with
/// the rules of the candidate builder (for trajectories).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drivetrain {
    /// Gear of the engine path (1-based; the mixed vehicle's clutch path has
    /// one ratio, gear 1); 0 when the engine is not coupled to the wheels.
    pub gear: usize,
    /// The engine's share of the wheel torque, T_e·γ·η when driving
    /// (T_e·γ/η when dragged), Nm; 0 unless coupled.
    pub engine_wheel_torque_nm: f64,
    /// Motor speed ω_mot = γ_mot·γ_fd·ω_w, rad/s.
    pub motor_speed_radps: f64,
    /// Motor electric power P_mot = T_mot·ω_mot + P_l(ω_mot, T_mot), W
    /// (eq. 15; 0 at standstill, where the motor is off).
    pub motor_power_w: f64,
    /// Generator speed ω_gen = γ_gen·ω_e, rad/s; 0 when it is not driven.
    pub generator_speed_radps: f64,
    /// Generator electric power P_gen = T_gen·ω_gen + P_l(ω_gen, T_gen), W
    /// (eq. 16; negative when generating); 0 when it is not driven.
    pub generator_power_w: f64,
}

impl Control {
    /// The drivetrain of this control of `arch` at vehicle speed `speed_mps`
    /// and wheel speed `wheel_speed_radps`: the generator runs in series
    /// mode and in the mixed vehicle's parallel mode (on the engine shaft);
    /// the machines of a standing vehicle are off. `None` where a measured
    /// loss map does not cover a machine's point.
    pub fn drivetrain(
        &self,
        params: &VehicleParams,
        arch: Arch,
        speed_mps: f64,
        wheel_speed_radps: f64,
    ) -> Option<Drivetrain> {
        let d = &params.driveline;
        let m = &params.machine;
        let s = StageDemand {
            speed_mps,
            t_req: 0.0,
            w_wheel: wheel_speed_radps,
        };
        let electric = |w: f64, t: f64| m.loss(w, t).map(|l| t * w + l);
        let w_m = wheel_speed_radps * d.motor_total_ratio();
        let t_m = f64::from(self.motor_torque_nm);
        let motor_power_w = if s.standing() {
            0.0
        } else {
            electric(w_m, t_m)?
        };
        let (w_e, t_e) = (
            f64::from(self.engine_speed_radps),
            f64::from(self.engine_torque_nm),
        );
        let coupled = self.mode == Mode::Parallel;
        let (gear, path) = match arch {
            Arch::Parallel if coupled => {
                let g = d.gear(speed_mps);
                (
                    g + 1,
                    Some((d.gearbox_total_ratio(g), d.gearbox_total_efficiency())),
                )
            }
            Arch::Mixed if coupled => {
                (1, Some((d.mixed_total_ratio(), d.mixed_total_efficiency())))
            }
            _ => (0, None),
        };
        let generator = self.mode == Mode::Series || (arch == Arch::Mixed && coupled);
        let (w_g, p_g) = if generator {
            let w_g = w_e * d.generator_ratio;
            (w_g, electric(w_g, f64::from(self.generator_torque_nm))?)
        } else {
            (0.0, 0.0)
        };
        Some(Drivetrain {
            gear,
            engine_wheel_torque_nm: path.map_or(0.0, |(r, eta)| output_torque(t_e, r, eta)),
            motor_speed_radps: w_m,
            motor_power_w,
            generator_speed_radps: w_g,
            generator_power_w: p_g,
        })
    }
}
