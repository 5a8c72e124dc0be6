//! KPIs of a front against the base vehicle (MODEL.md §8, paper Table 5).
//!
//! - ΔH2_add = 1 − H2(S★)/H2(S▲): the extra H2 that 90 % less NOx costs;
//! - ΔH2 = 1 − H2(S▲)/H2₀: the H2 saving at 90 % less NOx than base;
//! - f_x = 1 − NOx(S■)/NOx₀: the largest NOx reduction;
//! - equal-NOx saving 1 − H2(S⁻⁻)/H2₀ with NOx(S⁻⁻) = NOx₀.
//!
//! Where S▲ is unreachable, S■ stands in for it ("■").

use crate::pareto::{interpolate_at_nox, Front};
use serde::{Deserialize, Serialize};

/// KPIs of one front, all as fractions.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Kpis {
    /// Base H2 H2₀, g.
    pub h2_0_g: f64,
    /// Base NOx NOx₀, g.
    pub nox_0_g: f64,
    /// H2 at S★, g.
    pub h2_star_g: f64,
    /// NOx at S★, g.
    pub nox_star_g: f64,
    /// NOx at S■ (least NOx on the front), g.
    pub nox_min_g: f64,
    /// H2 at S■, g.
    pub h2_square_g: f64,
    /// H2 at S▲ (or S■ when unreachable), g.
    pub h2_tri_g: f64,
    /// NOx at S▲ (or S■ when unreachable), g.
    pub nox_tri_g: f64,
    /// ΔH2_add.
    pub dh2_add: f64,
    /// ΔH2.
    pub dh2: f64,
    /// f_x.
    pub f_x: f64,
    /// Whether NOx = 0.1·NOx₀ is reachable (else ΔH2_add and ΔH2 use S■).
    pub s_tri_reachable: bool,
    /// H2 at S⁻⁻ (NOx = NOx₀), g.
    pub h2_equal_nox_g: f64,
    /// 1 − H2(S⁻⁻)/H2₀.
    pub equal_nox_h2_saving: f64,
}

impl Kpis {
    /// KPIs of `front` against the base values.
    pub fn new(front: &Front, h2_0_g: f64, nox_0_g: f64) -> Self {
        let star = &front.points[front.star];
        let sq = &front.points[front.square];
        let (h2_tri, nox_tri) = (front.triangle_h2_g, front.triangle_nox_g);
        let (h2_eq, _) = interpolate_at_nox(&front.points, nox_0_g);
        Self {
            h2_0_g,
            nox_0_g,
            h2_star_g: star.h2_g,
            nox_star_g: star.nox_g,
            nox_min_g: sq.nox_g,
            h2_square_g: sq.h2_g,
            h2_tri_g: h2_tri,
            nox_tri_g: nox_tri,
            dh2_add: 1.0 - star.h2_g / h2_tri,
            dh2: 1.0 - h2_tri / h2_0_g,
            f_x: 1.0 - sq.nox_g / nox_0_g,
            s_tri_reachable: front.triangle_reachable,
            h2_equal_nox_g: h2_eq,
            equal_nox_h2_saving: 1.0 - h2_eq / h2_0_g,
        }
    }
}
