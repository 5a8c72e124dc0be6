//! The battery of the DPM example (README "Battery") at one SoC: the
//! open-circuit voltage and the two internal resistances interpolated once,
//! then the next SoC of any number of motor powers without a branch.

use super::{
    interp1_linear_extrap, BATTERY_CAPACITY_AS, BATTERY_IMAX_CHG_A, BATTERY_IMAX_DIS_A,
    BATTERY_R_CHG_OHM, BATTERY_R_DIS_OHM, BATTERY_SOC, BATTERY_VOC_V, TS_S,
};

/// T_s/Q: the SoC a current of 1 A moves in one stage (a product in the hot
/// loop instead of a quotient).
const SOC_PER_COULOMB_STEP: f64 = TS_S / BATTERY_CAPACITY_AS;

/// V_oc, R_dis and R_chg at one SoC, with V_oc², 4R and c/(2R) of each direction.
#[derive(Clone, Copy, Debug)]
pub(super) struct BatteryAt {
    soc: f64,
    voc: f64,
    voc_sq: f64,
    dis: Direction,
    chg: Direction,
}

/// The constants of one current direction: 4R and c/(2R) (coulombic efficiency c).
#[derive(Clone, Copy, Debug)]
struct Direction {
    four_r: f64,
    c_over_two_r: f64,
    i_max: f64,
}

impl Direction {
    fn new(r: f64, coulomb: f64, i_max: f64) -> Self {
        Direction {
            four_r: 4.0 * r,
            c_over_two_r: coulomb / (2.0 * r),
            i_max,
        }
    }
}

impl BatteryAt {
    /// The battery's tables interpolated at `soc` (linearly, extended beyond the ends).
    pub(super) fn new(soc: f64) -> Self {
        let voc = interp1_linear_extrap(&BATTERY_SOC, &BATTERY_VOC_V, soc);
        let r_dis = interp1_linear_extrap(&BATTERY_SOC, &BATTERY_R_DIS_OHM, soc);
        let r_chg = interp1_linear_extrap(&BATTERY_SOC, &BATTERY_R_CHG_OHM, soc);
        BatteryAt {
            soc,
            voc,
            voc_sq: voc * voc,
            dis: Direction::new(r_dis, 1.0, BATTERY_IMAX_DIS_A),
            chg: Direction::new(r_chg, 0.9, BATTERY_IMAX_CHG_A),
        }
    }

    /// x' = x − I_b·T_s/Q with I_b = c·(V_oc − √(V_oc² − 4 R P_m))/(2R)
    /// (R and c = 1 discharging, P_m > 0; R_chg and c = 0.9 charging); NaN
    /// when V_oc² < 4 R P_m, when |I_b| exceeds the current limit of its
    /// direction, or for a NaN power. The division by 2R is a product with
    /// c/(2R), computed once per SoC (so I_b may differ from the quotient in
    /// the last bit).
    #[inline(always)]
    pub(super) fn next_or_nan(&self, motor_pwr_w: f64) -> f64 {
        let d = if motor_pwr_w > 0.0 {
            self.dis
        } else {
            self.chg
        };
        let disc = self.voc_sq - d.four_r * motor_pwr_w;
        let ib = (self.voc - disc.max(0.0).sqrt()) * d.c_over_two_r;
        if disc >= 0.0 && ib.abs() <= d.i_max {
            self.soc - ib * SOC_PER_COULOMB_STEP
        } else {
            f64::NAN
        }
    }
}
