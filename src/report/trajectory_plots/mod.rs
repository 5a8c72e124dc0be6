//! Figures of traced calibrations, each written as SVG and PNG
//! ([`write_figure`]): engine operating points on the efficiency and
//! NOx maps (dot area ∝ time at the point, colour by how the engine is used,
//! as in the paper's highway figure), the parallel-mode torque split against
//! the torque request (the paper's mountain figure), SoC over time, and the
//! EV-mode energy per strategy.

mod charts;
mod maps;

pub use charts::{Bar, EvEnergy, Series, SocFigure, TorqueSplit};
pub use maps::EnginePoints;

use super::figure::write_figure;
use super::plots::PlotError;
use crate::components::Engine;
use crate::trajectory::files::TrajectoryFolder;
use crate::trajectory::{ev_energy_j, TrajectoryInfo, TrajectoryRow};
use crate::vehicle::Arch;
use plotters::style::RGBColor;
use std::path::{Path, PathBuf};

/// Colour of the i-th strategy of a mission (the same in every figure).
fn strategy_color(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(27, 120, 55),
        RGBColor(217, 95, 2),
        RGBColor(117, 112, 179),
        RGBColor(231, 41, 138),
        RGBColor(31, 119, 180),
        RGBColor(166, 118, 29),
    ];
    C[i % C.len()]
}

/// Every figure of one mission's trajectories into `out`, each as SVG and PNG:
/// `<mission>_<arch>_<strategy>_engine`, `<mission>_<arch>_torque_split`
/// (architectures with a parallel mode), `<mission>_soc`, `<mission>_ev_energy`.
/// Returns the written files.
pub fn plot_folder(
    folder: &TrajectoryFolder,
    engine: &Engine,
    out: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let f = Folder::new(folder);
    let mut written = Vec::new();
    for (t, rows) in f.all() {
        let stem = out.join(format!("{}_{}_{}_engine", f.mission(), t.arch, t.strategy));
        written.extend(write_figure(&stem, &f.engine_points(engine, t, rows))?);
    }
    for a in f
        .archs
        .iter()
        .filter(|a| matches!(a, Arch::Parallel | Arch::Mixed))
    {
        let stem = out.join(format!("{}_{a}_torque_split", f.mission()));
        written.extend(write_figure(&stem, &f.torque_split(*a))?);
    }
    let stem = out.join(format!("{}_soc", f.mission()));
    written.extend(write_figure(&stem, &f.soc())?);
    let stem = out.join(format!("{}_ev_energy", f.mission()));
    written.extend(write_figure(&stem, &f.ev_energy())?);
    Ok(written)
}

/// A folder's trajectories with their strategies and architectures in order
/// of first appearance.
struct Folder<'a> {
    f: &'a TrajectoryFolder,
    strategies: Vec<&'a str>,
    archs: Vec<Arch>,
}

impl<'a> Folder<'a> {
    fn new(f: &'a TrajectoryFolder) -> Self {
        let (mut strategies, mut archs) = (Vec::new(), Vec::new());
        for t in &f.manifest.trajectories {
            if !strategies.contains(&t.strategy.as_str()) {
                strategies.push(t.strategy.as_str());
            }
            if !archs.contains(&t.arch) {
                archs.push(t.arch);
            }
        }
        Self {
            f,
            strategies,
            archs,
        }
    }

    fn mission(&self) -> &'a str {
        &self.f.manifest.mission
    }

    /// The strategy's colour index.
    fn index(&self, t: &TrajectoryInfo) -> usize {
        self.strategies
            .iter()
            .position(|s| *s == t.strategy)
            .unwrap_or(0)
    }

    fn label(t: &TrajectoryInfo) -> String {
        format!(
            "{} ({:.1} g H2, {:.1} mg NOx)",
            t.label,
            t.h2_g,
            t.nox_g * 1e3
        )
    }

    fn all(&self) -> impl Iterator<Item = (&'a TrajectoryInfo, &'a [TrajectoryRow])> {
        let f = self.f;
        f.manifest
            .trajectories
            .iter()
            .zip(f.rows.iter().map(Vec::as_slice))
    }

    fn of(&self, a: Arch) -> impl Iterator<Item = (&'a TrajectoryInfo, &'a [TrajectoryRow])> {
        self.all().filter(move |(t, _)| t.arch == a)
    }

    fn engine_points<'e>(
        &self,
        engine: &'e Engine,
        t: &TrajectoryInfo,
        rows: &'a [TrajectoryRow],
    ) -> EnginePoints<'a, 'e> {
        EnginePoints {
            engine,
            title: format!(
                "{} vehicle on {}, {}: engine operating points",
                t.arch,
                self.mission(),
                Self::label(t)
            ),
            rows,
        }
    }

    fn torque_split(&self, a: Arch) -> TorqueSplit<'a> {
        TorqueSplit {
            title: format!(
                "{a} vehicle on {}: torque split in parallel mode",
                self.mission()
            ),
            panels: self.of(a).map(|(t, r)| (Self::label(t), r)).collect(),
        }
    }

    fn soc(&self) -> SocFigure<'a> {
        let panels = self.archs.iter().map(|&a| {
            let lines = self.of(a).map(|(t, rows)| Series {
                label: Self::label(t),
                index: self.index(t),
                rows,
            });
            (a, lines.collect())
        });
        SocFigure {
            title: format!("SoC on {}", self.mission()),
            dt_s: self.f.manifest.dt_s,
            panels: panels.collect(),
        }
    }

    fn ev_energy(&self) -> EvEnergy {
        let dt = self.f.manifest.dt_s;
        let groups = self.archs.iter().map(|&a| {
            let bars = self.of(a).map(|(t, rows)| Bar {
                label: t.label.clone(),
                index: self.index(t),
                energy_j: ev_energy_j(rows, dt),
            });
            (a, bars.collect())
        });
        EvEnergy {
            title: format!("EV-mode electric energy on {}", self.mission()),
            groups: groups.collect(),
        }
    }
}
