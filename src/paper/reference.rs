//! The paper's published numbers (MODEL.md §9): Table 5 per cycle and the
//! equal-NOx comparisons on WLTC.

use crate::vehicle::Arch;
use serde::Serialize;

/// One cycle of the paper's Table 5 (mixed H2-HEV), as fractions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperTable5 {
    /// ΔH2_add.
    pub dh2_add: f64,
    /// ΔH2.
    pub dh2: f64,
    /// f_x.
    pub f_x: f64,
    /// Whether S▲ was reachable (false: ΔH2_add and ΔH2 use S■, "■").
    pub s_tri_reachable: bool,
}

const fn t5(dh2_add: f64, dh2: f64, f_x: f64, s_tri_reachable: bool) -> PaperTable5 {
    PaperTable5 {
        dh2_add,
        dh2,
        f_x,
        s_tri_reachable,
    }
}

/// The cycles of the study, in report order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PaperCycle {
    /// WLTC class 3b: the trade-off figure and the equal-NOx comparisons.
    Wltc,
    /// Urban: a generated Monaco mission with a large elevation profile.
    Urban,
    /// Real driving: the recorded urban + rural + motorway drive.
    RealDriving,
    /// Mountain: the Alpine pass climb.
    Mountain,
    /// Highway: short acceleration, then 142 km/h.
    Highway,
}

impl PaperCycle {
    /// All cycles, WLTC first, then Table 5's order.
    pub const ALL: [PaperCycle; 5] = [
        PaperCycle::Wltc,
        PaperCycle::Urban,
        PaperCycle::RealDriving,
        PaperCycle::Mountain,
        PaperCycle::Highway,
    ];

    /// Short key used in file names.
    pub fn key(self) -> &'static str {
        match self {
            PaperCycle::Wltc => "wltc",
            PaperCycle::Urban => "urban",
            PaperCycle::RealDriving => "real_driving",
            PaperCycle::Mountain => "mountain",
            PaperCycle::Highway => "highway",
        }
    }

    /// Name in tables (the paper's wording).
    pub fn label(self) -> &'static str {
        match self {
            PaperCycle::Wltc => "WLTC",
            PaperCycle::Urban => "urban cycle",
            PaperCycle::RealDriving => "real driving cycle",
            PaperCycle::Mountain => "mountain cycle",
            PaperCycle::Highway => "highway cycle",
        }
    }

    /// The paper's Table 5 row (mixed H2-HEV); None for WLTC (not in Table 5).
    pub fn paper_table5(self) -> Option<PaperTable5> {
        match self {
            PaperCycle::Wltc => None,
            PaperCycle::Urban => Some(t5(0.022, 0.612, 0.99, true)),
            PaperCycle::RealDriving => Some(t5(0.058, 0.161, 0.966, true)),
            PaperCycle::Mountain => Some(t5(0.059, 0.389, 0.986, true)),
            PaperCycle::Highway => Some(t5(0.185, -0.17, 0.716, false)),
        }
    }
}

/// An equal-NOx comparison on WLTC: H2(S⁻⁻) of `a` against that of `b`
/// (the base vehicle: H2₀), at NOx = NOx₀.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Comparison {
    /// The architecture compared.
    pub a: Arch,
    /// The reference.
    pub b: Arch,
}

/// The paper's three WLTC comparisons with its values, H2_a/H2_b − 1:
/// mixed vs base −16.8 %, series vs parallel −0.8 %, mixed vs parallel −5 %.
pub const PAPER_COMPARISONS: [(Comparison, f64); 3] = [
    (
        Comparison {
            a: Arch::Mixed,
            b: Arch::Base,
        },
        -0.168,
    ),
    (
        Comparison {
            a: Arch::Series,
            b: Arch::Parallel,
        },
        -0.008,
    ),
    (
        Comparison {
            a: Arch::Mixed,
            b: Arch::Parallel,
        },
        -0.05,
    ),
];

// ---------------------------------------------------------------------------
// Running the study
// ---------------------------------------------------------------------------
