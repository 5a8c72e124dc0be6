//! The battery of the DPM example (README "Battery") at one SoC: the
//! open-circuit voltage and the two internal resistances interpolated once,
//! then the next SoC of any number of motor powers without a branch.

use super::{
    interp1_linear_extrap, BATTERY_CAPACITY_AS, BATTERY_IMAX_CHG_A, BATTERY_IMAX_DIS_A,
    BATTERY_R_CHG_OHM, BATTERY_R_DIS_OHM, BATTERY_SOC, BATTERY_VOC_V, TS_S,
};

/// V_oc, R_dis and R_chg at one SoC.
#[derive(Clone, Copy, Debug)]
pub(super) struct BatteryAt {
    soc: f64,
    voc: f64,
    r_dis: f64,
    r_chg: f64,
}

impl BatteryAt {
    /// The battery's tables interpolated at `soc` (linearly, extended beyond the ends).
    pub(super) fn new(soc: f64) -> Self {
        BatteryAt {
            soc,
            voc: interp1_linear_extrap(&BATTERY_SOC, &BATTERY_VOC_V, soc),
            r_dis: interp1_linear_extrap(&BATTERY_SOC, &BATTERY_R_DIS_OHM, soc),
            r_chg: interp1_linear_extrap(&BATTERY_SOC, &BATTERY_R_CHG_OHM, soc),
        }
    }

    /// x' = x − I_b·T_s/Q with I_b = c·(V_oc − √(V_oc² − 4 R P_m))/(2R)
    /// (R and c = 1 discharging, P_m > 0; R_chg and c = 0.9 charging); NaN
    /// when V_oc² < 4 R P_m, when |I_b| exceeds the current limit of its
    /// direction, or for a NaN power.
    #[inline(always)]
    pub(super) fn next_or_nan(&self, motor_pwr_w: f64) -> f64 {
        let discharging = motor_pwr_w > 0.0;
        let (r, coulomb, i_max) = if discharging {
            (self.r_dis, 1.0, BATTERY_IMAX_DIS_A)
        } else {
            (self.r_chg, 0.9, BATTERY_IMAX_CHG_A)
        };
        let disc = self.voc * self.voc - 4.0 * r * motor_pwr_w;
        let ib = coulomb * (self.voc - disc.max(0.0).sqrt()) / (2.0 * r);
        if disc >= 0.0 && ib.abs() <= i_max {
            self.soc - ib * TS_S / BATTERY_CAPACITY_AS
        } else {
            f64::NAN
        }
    }
}
