//! `h2hev plot ...`.

use super::table::merged_rows;
use super::{load_mission, load_params, settings_from};
use crate::cli::PlotCommand;
use anyhow::{Context, Result};
use h2hev::analyse::figures::{KpiVsFeature, ScatterGroup};
use h2hev::analyse::regression::{fit, pearson};
use h2hev::evaluate::{candidates, evaluate_arch};
use h2hev::report::engine_map::{engine_points, EngineMap, PointSet};
use h2hev::report::figure::write_figure;
use h2hev::report::histogram::Histogram;
use h2hev::report::plots::{arch_color, FrontSeries};
use h2hev::report::tradeoff::Tradeoff;
use h2hev::simulate::simulate_base;
use h2hev::study::{front_file_name, read_rows, StudyDir, StudyRow};
use h2hev::vehicle::Arch;
use h2hev::vehicle::Convention;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub fn run(c: PlotCommand) -> Result<ExitCode> {
    match c {
        PlotCommand::Front { dir, mission, out } => {
            let rows = read_rows(&StudyDir(dir.clone()).missions()).unwrap_or_default();
            let [svg, png] = plot_mission(&dir, &mission, &rows, &out)?;
            eprintln!("wrote {} and {}", svg.display(), png.display());
        }
        PlotCommand::Study { dirs, out, fronts } => plot_study(&dirs, &out, fronts)?,
        PlotCommand::Trajectories {
            dir,
            out,
            vehicle,
            convention,
        } => super::trajectory::plot(&dir, &out, vehicle, convention)?,
        PlotCommand::Engine {
            file,
            input,
            arch,
            out,
            model,
            grid,
        } => {
            anyhow::ensure!(
                arch != Arch::Base,
                "--arch base: the base vehicle has no optimal calibrations; choose mixed, series or parallel"
            );
            let params = load_params(&model, Convention::Fair)?;
            let settings = settings_from(&model, &grid)?;
            let mission = load_mission(&file, &input, &settings)?;
            let base = simulate_base(&params, &mission)?;
            let r = evaluate_arch(&params, &mission, &base, arch, &settings)?;
            let set = candidates(&params, &mission, arch, &settings.candidates)?;
            let f = &r.front;
            let star = &f.points[f.star];
            let (tri, tri_label) = match f.triangle {
                Some(i) => (&f.points[i], "S▲"),
                None if f.triangle_reachable => {
                    // The nearest solved point to the interpolated S▲.
                    let i = (0..f.points.len())
                        .min_by(|&a, &b| {
                            let d = |k: usize| (f.points[k].nox_g - f.triangle_nox_g).abs();
                            d(a).total_cmp(&d(b))
                        })
                        .unwrap_or(f.square);
                    (&f.points[i], "S▲ (nearest solved)")
                }
                None => (&f.points[f.square], "S■ (S▲ unreachable)"),
            };
            let sets = [
                PointSet {
                    label: format!("S★: {:.1} g H2, {:.1} mg NOx", star.h2_g, star.nox_g * 1e3),
                    points: engine_points(&set, &star.choices),
                    triangles: false,
                },
                PointSet {
                    label: format!(
                        "{tri_label}: {:.1} g H2, {:.1} mg NOx",
                        tri.h2_g,
                        tri.nox_g * 1e3
                    ),
                    points: engine_points(&set, &tri.choices),
                    triangles: true,
                },
            ];
            if let Some(d) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            }
            let title = format!(
                "{} vehicle on {}: engine operating points on the NOx map",
                arch, mission.name
            );
            let map = EngineMap {
                engine: &params.engine,
                title,
                sets: sets.into(),
            };
            let [svg, png] = write_figure(&out, &map)?;
            eprintln!("wrote {} and {}", svg.display(), png.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The fronts of one mission (every architecture with a front file).
fn mission_series(dir: &Path, mission: &str, rows: &[StudyRow]) -> Result<Vec<FrontSeries>> {
    let fd = StudyDir(dir.to_path_buf()).fronts_or_self();
    let mut out = Vec::new();
    for arch in Arch::HYBRIDS {
        let p = fd.join(front_file_name(mission, arch));
        if !p.exists() {
            continue;
        }
        let text =
            std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        let tri = rows
            .iter()
            .find(|r| r.key.mission_id == mission && r.key.arch == arch && r.kpis.s_tri_reachable)
            .map(|r| {
                (
                    r.kpis.nox_tri_g / r.kpis.nox_0_g,
                    r.kpis.h2_tri_g / r.kpis.h2_0_g,
                )
            });
        out.push(FrontSeries::from_csv(
            arch,
            &p.display().to_string(),
            &text,
            tri,
        )?);
    }
    anyhow::ensure!(
        !out.is_empty(),
        "no front of mission `{mission}` in {} (expected files {mission}_<arch>.csv)",
        fd.display()
    );
    Ok(out)
}

/// The trade-off figure of one mission as `out` with the extensions .svg and .png.
fn plot_mission(dir: &Path, mission: &str, rows: &[StudyRow], out: &Path) -> Result<[PathBuf; 2]> {
    let series = mission_series(dir, mission, rows)?;
    if let Some(d) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    let fig = Tradeoff::new(format!("H2–NOx trade-off on {mission}"), series)?;
    Ok(write_figure(out, &fig)?)
}

fn by_arch<T>(rows: &[StudyRow], f: impl Fn(&StudyRow) -> T) -> Vec<(Arch, Vec<T>)> {
    Arch::HYBRIDS
        .iter()
        .map(|&a| {
            (
                a,
                rows.iter()
                    .filter(|r| r.key.arch == a)
                    .map(&f)
                    .collect::<Vec<T>>(),
            )
        })
        .filter(|(_, v)| !v.is_empty())
        .collect()
}

/// A plotted quantity: file name part, axis label, value of a row.
type Column = (&'static str, &'static str, fn(&StudyRow) -> f64);

fn plot_study(dirs: &[PathBuf], out: &Path, fronts: bool) -> Result<()> {
    let rows = merged_rows(dirs)?;
    anyhow::ensure!(
        !rows.is_empty(),
        "no result rows in the given study folders"
    );
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let n = {
        let mut m: Vec<&str> = rows.iter().map(|r| r.key.mission_id.as_str()).collect();
        m.dedup();
        m.len()
    };
    let bins = ((n as f64).sqrt().ceil() as usize).clamp(5, 40);
    let kpis: [Column; 4] = [
        ("dh2_add", "ΔH2_add = 1 − H2(S★)/H2(S▲) (%)", |r| {
            r.kpis.dh2_add
        }),
        ("dh2", "ΔH2 = 1 − H2(S▲)/H2₀ (%)", |r| r.kpis.dh2),
        ("f_x", "f_x = 1 − NOx(S■)/NOx₀ (%)", |r| r.kpis.f_x),
        (
            "equal_nox_h2_saving",
            "H2 saving at NOx = NOx₀, 1 − H2(S⁻⁻)/H2₀ (%)",
            |r| r.kpis.equal_nox_h2_saving,
        ),
    ];
    let mut written = Vec::new();
    for (name, label, f) in kpis {
        let short = label.split(" = ").next().unwrap_or(label);
        let fig = Histogram::new(
            format!("{short} over {n} missions"),
            label,
            &by_arch(&rows, |r| f(r) * 100.0),
            bins,
        )?;
        written.extend(write_figure(&out.join(format!("hist_{name}")), &fig)?);
    }
    let features: [Column; 3] = [
        ("mean_speed", "mean speed (km/h)", |r| {
            r.features.mean_speed_kmh
        }),
        ("stops_per_km", "stops per km (1/km)", |r| {
            r.features.stops_per_km
        }),
        ("elevation_gain", "elevation gain per km (m/km)", |r| {
            r.features.elevation_gain_per_km
        }),
    ];
    for (name, label, f) in features {
        let fig = KpiVsFeature {
            title: format!("ΔH2 against {}", label.split(" (").next().unwrap_or(label)),
            x_label: label.into(),
            y_label: "ΔH2 = 1 − H2(S▲)/H2₀ (%)".into(),
            groups: by_arch(&rows, |r| (f(r), r.kpis.dh2 * 100.0))
                .into_iter()
                .map(|(arch, points)| trend(arch, points))
                .collect(),
        };
        written.extend(write_figure(&out.join(format!("dh2_vs_{name}")), &fig)?);
    }
    if fronts {
        for d in dirs {
            let d = if d.is_dir() {
                d.clone()
            } else {
                d.parent().map(Path::to_path_buf).unwrap_or_default()
            };
            let ids: Vec<String> = {
                let mut v: Vec<String> = rows.iter().map(|r| r.key.mission_id.clone()).collect();
                v.dedup();
                v
            };
            for id in ids {
                if Arch::HYBRIDS.iter().any(|&a| {
                    StudyDir(d.clone())
                        .fronts_or_self()
                        .join(front_file_name(&id, a))
                        .exists()
                }) {
                    let p = out.join("fronts").join(format!("{id}_tradeoff"));
                    written.extend(plot_mission(&d, &id, &rows, &p)?);
                }
            }
        }
    }
    eprintln!(
        "wrote {} figure files (SVG and PNG) into {}",
        written.len(),
        out.display()
    );
    Ok(())
}

/// The points of one architecture with their least-squares line and Pearson's r.
fn trend(arch: Arch, points: Vec<(f64, f64)>) -> ScatterGroup {
    let (x, y): (Vec<f64>, Vec<f64>) = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .unzip();
    let line = fit(&[&x], &["x"], &y)
        .ok()
        .map(|f| (f.intercept, f.coefs[0].raw));
    ScatterGroup {
        label: arch.name().into(),
        color: arch_color(arch),
        r: pearson(&x, &y),
        points: x.into_iter().zip(y).collect(),
        line,
    }
}
