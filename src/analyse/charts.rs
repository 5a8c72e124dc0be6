//! Which figures the analysis draws, from which numbers, into which files
//! (the drawing itself is [`super::figures`]).

use super::features::Feature;
use super::figures::{BoxGroup, CityFronts, FrontCloud, KpiBoxes, KpiVsFeature, ScatterGroup};
use super::fronts::{median_front, read_fronts, NormFront};
use super::regression::{fit, pearson};
use super::stats::{KpiStats, Regression, POOLED};
use super::studies::Study;
use super::AnalyseError;
use crate::report::figure::{write_figure, Figure};
use crate::study::KpiColumn;
use crate::vehicle::Arch;
use std::path::Path;

/// The folder of the figures inside the output folder.
pub const FIGURES: &str = "figures";

/// Every architecture of the studies, in table order.
fn all_archs(studies: &[Study]) -> Vec<Arch> {
    let mut a: Vec<Arch> = studies.iter().flat_map(|s| s.archs.clone()).collect();
    a.sort();
    a.dedup();
    a
}

/// Draws every figure into `<out>/figures/` (after removing the SVG and PNG
/// files an earlier run left there); returns their paths relative to `out`
/// (SVG and PNG of each).
pub fn draw_all(
    out: &Path,
    studies: &[Study],
    stats: &[KpiStats],
    regressions: &[Regression],
    fronts: bool,
) -> Result<Vec<String>, AnalyseError> {
    let dir = out.join(FIGURES);
    std::fs::create_dir_all(&dir).map_err(|cause| AnalyseError::Io {
        path: dir.display().to_string(),
        cause,
    })?;
    remove_old_figures(&dir)?;
    let mut written = Vec::new();
    let archs = all_archs(studies);
    for kpi in KpiColumn::ALL {
        let boxes = kpi_boxes(studies, stats, kpi);
        emit(&dir, &format!("kpi_{}", kpi.column()), &boxes, &mut written)?;
        for &arch in &archs {
            let Some(feature) = top_feature(regressions, studies, arch, kpi) else {
                continue;
            };
            let fig = kpi_vs_feature(studies, arch, kpi, feature);
            let name = format!("{}_vs_{}_{arch}", kpi.column(), feature.key());
            emit(&dir, &name, &fig, &mut written)?;
        }
    }
    if fronts {
        for &arch in &archs {
            let cloud = front_cloud(studies, arch)?;
            emit(&dir, &format!("fronts_{arch}"), &cloud, &mut written)?;
        }
    }
    Ok(written)
}

/// Removes the `*.svg` and `*.png` files of `dir`, so that a figure of an
/// earlier run (another top feature, another architecture) does not stay.
fn remove_old_figures(dir: &Path) -> Result<(), AnalyseError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |cause| AnalyseError::Io { path, cause }
    };
    for e in std::fs::read_dir(dir).map_err(io(dir))?.flatten() {
        let p = e.path();
        let ext = p.extension().and_then(|x| x.to_str());
        if matches!(ext, Some("svg" | "png")) && p.is_file() {
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
    }
    Ok(())
}

/// Writes `<dir>/<name>.svg` and `.png` and records them as `figures/<name>.*`.
fn emit(
    dir: &Path,
    name: &str,
    figure: &impl Figure,
    written: &mut Vec<String>,
) -> Result<(), AnalyseError> {
    write_figure(&dir.join(name), figure)?;
    written.push(format!("{FIGURES}/{name}.svg"));
    written.push(format!("{FIGURES}/{name}.png"));
    Ok(())
}

/// The feature of rank 1 of the pooled regression (of the one city's when
/// there is one city) of `kpi` for `arch`.
pub fn top_feature(
    regressions: &[Regression],
    studies: &[Study],
    arch: Arch,
    kpi: KpiColumn,
) -> Option<Feature> {
    let scope = match studies {
        [one] => one.label.as_str(),
        _ => POOLED,
    };
    regressions
        .iter()
        .find(|r| r.scope == scope && r.arch == arch && r.kpi == kpi)
        .and_then(Regression::top)
}

fn pct(x: f64) -> f64 {
    x * 100.0
}

fn kpi_boxes(studies: &[Study], stats: &[KpiStats], kpi: KpiColumn) -> KpiBoxes {
    let several_archs = all_archs(studies).len() > 1;
    let mut groups = Vec::new();
    for (i, s) in studies.iter().enumerate() {
        for &arch in &s.archs {
            let Some(st) = stats
                .iter()
                .find(|k| k.scope == s.label && k.arch == arch && k.kpi == kpi)
            else {
                continue;
            };
            let m = &st.summary;
            let label = if several_archs {
                format!("{} {arch}", s.label)
            } else {
                s.label.clone()
            };
            groups.push(BoxGroup {
                label,
                color: i,
                values: s.of_arch(arch).map(|(r, _)| pct(kpi.of(&r.kpis))).collect(),
                stats: [m.p5, m.p25, m.p50, m.p75, m.p95, m.mean].map(pct),
            });
        }
    }
    KpiBoxes {
        title: format!("{} per mission", kpi.label()),
        y_label: format!("{} (%)", kpi.label()),
        groups,
    }
}

fn kpi_vs_feature(studies: &[Study], arch: Arch, kpi: KpiColumn, feature: Feature) -> KpiVsFeature {
    let groups = studies
        .iter()
        .enumerate()
        .filter(|(_, s)| s.archs.contains(&arch))
        .map(|(i, s)| {
            let (x, y): (Vec<f64>, Vec<f64>) = s
                .of_arch(arch)
                .map(|(r, f)| (f.get(feature), pct(kpi.of(&r.kpis))))
                .unzip();
            let line = fit(&[&x], &[feature.key()], &y)
                .ok()
                .map(|f| (f.intercept, f.coefs[0].raw));
            ScatterGroup {
                label: s.label.clone(),
                color: super::figures::city_color(i),
                r: pearson(&x, &y),
                points: x.into_iter().zip(y).collect(),
                line,
            }
        })
        .collect();
    KpiVsFeature {
        title: format!(
            "{} ({arch}) against its most important feature",
            kpi.label()
        ),
        x_label: feature.label().into(),
        y_label: format!("{} (%)", kpi.label()),
        groups,
    }
}

fn front_cloud(studies: &[Study], arch: Arch) -> Result<FrontCloud, AnalyseError> {
    let mut cities = Vec::new();
    let mut all: Vec<NormFront> = Vec::new();
    for (i, s) in studies.iter().enumerate() {
        if !s.archs.contains(&arch) {
            continue;
        }
        let rows: Vec<_> = s.of_arch(arch).map(|(r, _)| r).collect();
        let fronts = read_fronts(&s.dir, &rows)?;
        cities.push(CityFronts {
            label: s.label.clone(),
            color: i,
            fronts: fronts.iter().map(NormFront::pareto).collect(),
        });
        all.extend(fronts);
    }
    Ok(FrontCloud {
        title: format!(
            "Normalised fronts of {} missions ({arch}) and their median",
            all.len()
        ),
        median: median_front(&all),
        cities,
    })
}
