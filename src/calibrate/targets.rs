//! The KPIs a calibration can aim at, named `<cycle>.<arch>.<metric>` or
//! `<cycle>.<a>_vs_<b>_pct`, and their values on the paper's cycles.
//!
//! - `<cycle>.<arch>.dh2_add_pct`: ΔH2_add = 1 − H2(S★)/H2(S▲), %;
//! - `<cycle>.<arch>.dh2_pct`: ΔH2 = 1 − H2(S▲)/H2₀, %;
//! - `<cycle>.<arch>.f_x_pct`: f_x = 1 − NOx(S■)/NOx₀, %;
//! - `<cycle>.<arch>.s_tri_reachable`: 1 when NOx = 0.1·NOx₀ is on the front, else 0;
//! - `<cycle>.<a>_vs_<b>_pct`: H2_a(S⁻⁻)/H2_b(S⁻⁻) − 1 at NOx = NOx₀, % (b may be `base`).
//!
//! Cycles: `wltc`, `urban`, `real_driving`, `mountain`, `highway`.

use crate::paper::{compare, Comparison, CycleRun, PaperCycle};
use crate::vehicle::Arch;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A per-front metric.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// ΔH2_add, %.
    Dh2AddPct,
    /// ΔH2, %.
    Dh2Pct,
    /// f_x, %.
    FxPct,
    /// 1 when S▲ is reachable, else 0.
    STriReachable,
}

impl Metric {
    const NAMES: [(&'static str, Metric); 4] = [
        ("dh2_add_pct", Metric::Dh2AddPct),
        ("dh2_pct", Metric::Dh2Pct),
        ("f_x_pct", Metric::FxPct),
        ("s_tri_reachable", Metric::STriReachable),
    ];

    fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, m)| *m == self)
            .map_or("", |n| n.0)
    }
}

/// A KPI of the paper's study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kpi {
    /// A metric of one hybrid's front on one cycle.
    Front {
        /// The cycle.
        cycle: PaperCycle,
        /// The hybrid.
        arch: Arch,
        /// The metric.
        metric: Metric,
    },
    /// An equal-NOx comparison on one cycle.
    EqualNox {
        /// The cycle.
        cycle: PaperCycle,
        /// The comparison.
        cmp: Comparison,
    },
}

impl Kpi {
    /// The cycle the KPI is computed on.
    pub fn cycle(self) -> PaperCycle {
        match self {
            Kpi::Front { cycle, .. } | Kpi::EqualNox { cycle, .. } => cycle,
        }
    }

    /// The KPI's value from the runs of its cycle (None when its cycle was
    /// not run; NaN when the front does not give it).
    pub fn value(self, runs: &[CycleRun]) -> Option<f64> {
        let run = runs.iter().find(|r| r.which == self.cycle())?;
        Some(match self {
            Kpi::Front { arch, metric, .. } => match run.arch(arch) {
                None => f64::NAN,
                Some(r) => match metric {
                    Metric::Dh2AddPct => 100.0 * r.kpis.dh2_add,
                    Metric::Dh2Pct => 100.0 * r.kpis.dh2,
                    Metric::FxPct => 100.0 * r.kpis.f_x,
                    Metric::STriReachable => f64::from(u8::from(r.kpis.s_tri_reachable)),
                },
            },
            Kpi::EqualNox { cmp, .. } => compare(run, cmp).map_or(f64::NAN, |v| 100.0 * v),
        })
    }
}

fn cycle_from_key(key: &str) -> Option<PaperCycle> {
    PaperCycle::ALL.into_iter().find(|c| c.key() == key)
}

fn arch_from(name: &str) -> Option<Arch> {
    name.parse::<Arch>().ok()
}

impl FromStr for Kpi {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "unknown KPI `{s}`; expected `<cycle>.<arch>.<metric>` (metric: dh2_add_pct, \
                 dh2_pct, f_x_pct, s_tri_reachable) or `<cycle>.<a>_vs_<b>_pct`, with cycle \
                 one of wltc, urban, real_driving, mountain, highway"
            )
        };
        let (cycle, rest) = s.split_once('.').ok_or_else(bad)?;
        let cycle = cycle_from_key(cycle).ok_or_else(bad)?;
        if let Some((arch, metric)) = rest.split_once('.') {
            let arch = arch_from(arch)
                .filter(|a| *a != Arch::Base)
                .ok_or_else(bad)?;
            let metric = Metric::NAMES
                .iter()
                .find(|(n, _)| *n == metric)
                .ok_or_else(bad)?
                .1;
            return Ok(Kpi::Front {
                cycle,
                arch,
                metric,
            });
        }
        let pair = rest.strip_suffix("_pct").ok_or_else(bad)?;
        let (a, b) = pair.split_once("_vs_").ok_or_else(bad)?;
        let (a, b) = (arch_from(a).ok_or_else(bad)?, arch_from(b).ok_or_else(bad)?);
        Ok(Kpi::EqualNox {
            cycle,
            cmp: Comparison { a, b },
        })
    }
}

impl fmt::Display for Kpi {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Kpi::Front {
                cycle,
                arch,
                metric,
            } => write!(f, "{}.{}.{}", cycle.key(), arch, metric.name()),
            Kpi::EqualNox { cycle, cmp } => {
                write!(f, "{}.{}_vs_{}_pct", cycle.key(), cmp.a, cmp.b)
            }
        }
    }
}

impl Serialize for Kpi {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Kpi {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for s in [
            "mountain.mixed.dh2_pct",
            "highway.series.s_tri_reachable",
            "wltc.mixed_vs_base_pct",
            "wltc.series_vs_parallel_pct",
        ] {
            let k: Kpi = s.parse().unwrap();
            assert_eq!(k.to_string(), s);
        }
    }

    #[test]
    fn unknown_names_are_refused_with_the_grammar() {
        for s in [
            "mountain",
            "moon.mixed.dh2_pct",
            "wltc.mixed.dh2",
            "wltc.base.f_x_pct",
        ] {
            let e = s.parse::<Kpi>().unwrap_err();
            assert!(e.contains(s) && e.contains("<cycle>"), "{e}");
        }
    }
}
