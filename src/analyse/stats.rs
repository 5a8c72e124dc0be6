//! The statistics of the analysis: per study (city), architecture and KPI
//! the distribution with a bootstrap interval of the mean and the missions
//! a given interval needs; and the regressions of each KPI on the mission
//! features, per city and pooled over the cities.

use super::bootstrap::{mean_interval, needed_missions, BootstrapSettings};
use super::features::{Feature, MissionFeatures};
use super::regression::{bootstrap_standardised, fit, is_constant, pearson};
use super::studies::Study;
use crate::report::tables::{summarize, Summary};
use crate::study::{KpiColumn, StudyRow};
use crate::vehicle::Arch;
use rayon::prelude::*;
use serde::Serialize;

/// The scope of the rows over every city.
pub const POOLED: &str = "pooled";

/// The distribution of one KPI in one (scope, arch) group; fractions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KpiStats {
    /// City/study label, or [`POOLED`].
    pub scope: String,
    /// Architecture.
    pub arch: Arch,
    /// KPI.
    pub kpi: KpiColumn,
    /// n, mean, std and percentiles.
    #[serde(flatten)]
    pub summary: Summary,
    /// Bootstrap interval of the mean, lower end.
    pub mean_ci_lo: f64,
    /// Bootstrap interval of the mean, upper end.
    pub mean_ci_hi: f64,
    /// Share of missions with S▲ reachable.
    pub s_tri_reachable_share: f64,
    /// Missions for an interval of the asked half-width (None for n < 2).
    pub needed_missions: Option<u64>,
}

/// The rows of one (scope, arch) group and their features.
pub struct Group<'a> {
    /// City label or [`POOLED`].
    pub scope: String,
    /// Architecture.
    pub arch: Arch,
    /// Rows.
    pub rows: Vec<&'a StudyRow>,
    /// Their features.
    pub features: Vec<&'a MissionFeatures>,
}

/// The rows of `arch` in the studies `of`, as the group `scope`.
fn group<'a>(scope: &str, arch: Arch, of: &[&'a Study]) -> Group<'a> {
    let (rows, features) = of.iter().flat_map(|s| s.of_arch(arch)).unzip();
    Group {
        scope: scope.into(),
        arch,
        rows,
        features,
    }
}

/// The groups: each city × architecture, then, when there are several
/// cities, [`POOLED`] × architecture.
pub fn groups(studies: &[Study]) -> Vec<Group<'_>> {
    let mut out: Vec<Group> = studies
        .iter()
        .flat_map(|s| s.archs.iter().map(move |a| group(&s.label, *a, &[s])))
        .collect();
    if studies.len() > 1 {
        let mut archs: Vec<Arch> = studies.iter().flat_map(|s| s.archs.clone()).collect();
        archs.sort();
        archs.dedup();
        let all: Vec<&Study> = studies.iter().collect();
        out.extend(archs.into_iter().map(|a| group(POOLED, a, &all)));
    }
    out
}

/// The KPI statistics of every group; `half_width` is the interval
/// half-width (a fraction) the needed mission count is computed for.
pub fn kpi_stats(groups: &[Group], s: &BootstrapSettings, half_width: f64) -> Vec<KpiStats> {
    let jobs: Vec<(&Group, KpiColumn)> = groups
        .iter()
        .flat_map(|g| KpiColumn::ALL.into_iter().map(move |k| (g, k)))
        .collect();
    jobs.par_iter()
        .map(|(g, kpi)| {
            let values: Vec<f64> = g.rows.iter().map(|r| kpi.of(&r.kpis)).collect();
            let summary = summarize(&values);
            let name = format!("mean/{}/{}/{}", g.scope, g.arch, kpi.column());
            let (lo, hi) = mean_interval(&values, &name, s);
            let reach = g.rows.iter().filter(|r| r.kpis.s_tri_reachable).count();
            KpiStats {
                scope: g.scope.clone(),
                arch: g.arch,
                kpi: *kpi,
                summary,
                mean_ci_lo: lo,
                mean_ci_hi: hi,
                s_tri_reachable_share: reach as f64 / g.rows.len().max(1) as f64,
                needed_missions: needed_missions(summary.std, half_width),
            }
        })
        .collect()
}

/// One feature's term of a regression.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Term {
    /// Feature.
    pub feature: Feature,
    /// Rank by |t| (1: the largest), the order of [`Term::r2_drop`].
    pub rank: usize,
    /// Standardised coefficient β.
    pub beta: f64,
    /// Bootstrap interval of β, lower end.
    pub beta_ci_lo: f64,
    /// Bootstrap interval of β, upper end.
    pub beta_ci_hi: f64,
    /// Standard error of β (OLS).
    pub std_error: f64,
    /// t = β/SE.
    pub t: f64,
    /// The R² lost when the feature is dropped, t²·(1 − R²)/(n − p − 1):
    /// what it explains that no other feature does.
    pub r2_drop: f64,
    /// Raw coefficient (KPI fraction per feature unit).
    pub raw: f64,
    /// Variance inflation factor.
    pub vif: f64,
    /// Pearson r of the KPI with this feature alone.
    pub r: f64,
    /// Whether the bootstrap interval of β excludes 0.
    pub matters: bool,
}

/// The regression of one KPI in one group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Regression {
    /// City label or [`POOLED`].
    pub scope: String,
    /// Architecture.
    pub arch: Arch,
    /// KPI.
    pub kpi: KpiColumn,
    /// Missions.
    pub n: usize,
    /// R² (None when not fitted).
    pub r2: Option<f64>,
    /// Adjusted R².
    pub adj_r2: Option<f64>,
    /// Intercept of the raw fit.
    pub intercept: Option<f64>,
    /// Bootstrap resamples that could be fitted.
    pub resamples_used: usize,
    /// Terms by rank.
    pub terms: Vec<Term>,
    /// Features left out because they do not vary in this group.
    pub constant_features: Vec<Feature>,
    /// Why the regression was not fitted.
    pub not_fitted: Option<String>,
}

impl Regression {
    /// The feature of rank 1, if fitted.
    pub fn top(&self) -> Option<Feature> {
        self.terms.first().map(|t| t.feature)
    }
}

fn regress(g: &Group, kpi: KpiColumn, s: &BootstrapSettings) -> Regression {
    let y: Vec<f64> = g.rows.iter().map(|r| kpi.of(&r.kpis)).collect();
    let all: Vec<(Feature, Vec<f64>)> = Feature::ALL
        .iter()
        .map(|f| (*f, g.features.iter().map(|m| m.get(*f)).collect()))
        .collect();
    let (used, constant): (Vec<_>, Vec<_>) = all.iter().partition(|(_, v)| !is_constant(v));
    let cols: Vec<&[f64]> = used.iter().map(|(_, v)| v.as_slice()).collect();
    let names: Vec<&str> = used.iter().map(|(f, _)| f.key()).collect();
    let mut out = Regression {
        scope: g.scope.clone(),
        arch: g.arch,
        kpi,
        n: y.len(),
        r2: None,
        adj_r2: None,
        intercept: None,
        resamples_used: 0,
        terms: Vec::new(),
        constant_features: constant.iter().map(|(f, _)| *f).collect(),
        not_fitted: None,
    };
    let f = match fit(&cols, &names, &y) {
        Ok(f) => f,
        Err(e) => {
            out.not_fitted = Some(e.to_string());
            return out;
        }
    };
    let name = format!("beta/{}/{}/{}", g.scope, g.arch, kpi.column());
    let dof = (y.len() - cols.len() - 1) as f64;
    let (ci, n_used) = bootstrap_standardised(&cols, &names, &y, &name, s);
    let mut terms: Vec<Term> = used
        .iter()
        .zip(f.coefs.iter().zip(&ci))
        .map(|((feature, x), (c, &(lo, hi)))| Term {
            feature: *feature,
            rank: 0,
            beta: c.standardised,
            beta_ci_lo: lo,
            beta_ci_hi: hi,
            std_error: c.std_error,
            t: c.t,
            r2_drop: c.t * c.t * (1.0 - f.r2) / dof,
            raw: c.raw,
            vif: c.vif,
            r: pearson(x, &y),
            matters: lo > 0.0 || hi < 0.0,
        })
        .collect();
    terms.sort_by(|a, b| b.t.abs().total_cmp(&a.t.abs()));
    for (i, t) in terms.iter_mut().enumerate() {
        t.rank = i + 1;
    }
    out.r2 = Some(f.r2);
    out.adj_r2 = Some(f.adj_r2);
    out.intercept = Some(f.intercept);
    out.resamples_used = n_used;
    out.terms = terms;
    out
}

/// The regressions of every KPI in every group.
pub fn regressions(groups: &[Group], s: &BootstrapSettings) -> Vec<Regression> {
    let jobs: Vec<(&Group, KpiColumn)> = groups
        .iter()
        .flat_map(|g| KpiColumn::ALL.into_iter().map(move |k| (g, k)))
        .collect();
    jobs.par_iter().map(|(g, k)| regress(g, *k, s)).collect()
}
