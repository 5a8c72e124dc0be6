//! Ordinary least squares of a KPI on mission features, with standardised
//! coefficients (nalgebra's SVD).
//!
//! With the features and the KPI standardised, z_ij = (x_ij − x̄_j)/s_j and
//! u_i = (y_i − ȳ)/s_y (sample standard deviations), the fit is
//! β = argmin ‖Zβ − u‖² = V·Σ⁻¹·Uᵀ·u for Z = U·Σ·Vᵀ (no intercept: both
//! sides are centred). β_j is the change of the KPI, in standard deviations,
//! per standard deviation of feature j with the others held fixed. Then
//!
//! - R² = 1 − Σ(u − Zβ)²/(n − 1), R²_adj = 1 − (1 − R²)·(n − 1)/(n − p − 1);
//! - SE(β_j) = √(σ̂²·[(ZᵀZ)⁻¹]_jj) with σ̂² = Σ(u − Zβ)²/(n − p − 1) and
//!   (ZᵀZ)⁻¹ = V·Σ⁻²·Vᵀ; t_j = β_j/SE(β_j);
//! - VIF_j = (n − 1)·[(ZᵀZ)⁻¹]_jj = 1/(1 − R²_j), R²_j of feature j on the
//!   others (collinearity: VIF > 10 means β_j is poorly determined);
//! - raw coefficients b_j = β_j·s_y/s_j, intercept ȳ − Σ b_j·x̄_j.

use super::bootstrap::{percentile_interval, resample_indices, BootstrapSettings};
use nalgebra::{DMatrix, DVector, SVD};

/// Singular values below this share of the largest make the design singular.
const RANK_TOL: f64 = 1e-9;

/// Why a regression cannot be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RegressionError {
    /// Fewer missions than features + 2 (no residual degree of freedom).
    #[error("{n} missions for {p} features: a fit needs at least p + 2 = {}", p + 2)]
    TooFew {
        /// Missions.
        n: usize,
        /// Features.
        p: usize,
    },
    /// The KPI or a feature does not vary.
    #[error("{what} is constant over the missions")]
    Constant {
        /// `the KPI` or the feature's name.
        what: String,
    },
    /// The features are linearly dependent.
    #[error("the features {} are linearly dependent", .features.join(", "))]
    Collinear {
        /// The features of the null direction.
        features: Vec<String>,
    },
}

/// One coefficient of a [`Fit`].
#[derive(Clone, Debug, PartialEq)]
pub struct Coef {
    /// Raw coefficient b_j (KPI unit per feature unit).
    pub raw: f64,
    /// Standardised coefficient β_j.
    pub standardised: f64,
    /// Standard error of β_j.
    pub std_error: f64,
    /// t_j = β_j/SE(β_j).
    pub t: f64,
    /// Variance inflation factor.
    pub vif: f64,
}

/// A least-squares fit (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Missions.
    pub n: usize,
    /// R².
    pub r2: f64,
    /// Adjusted R².
    pub adj_r2: f64,
    /// Intercept of the raw fit.
    pub intercept: f64,
    /// One coefficient per feature, in the order given.
    pub coefs: Vec<Coef>,
}

/// Mean and sample standard deviation.
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var.sqrt())
}

/// Whether `v` does not vary (its spread is below 1e-12 of its scale).
pub fn is_constant(v: &[f64]) -> bool {
    let (m, s) = mean_std(v);
    v.len() < 2 || s.is_nan() || s <= 1e-12 * (1.0 + m.abs())
}

/// Pearson's r = Σ(x − x̄)(y − ȳ)/√(Σ(x − x̄)²·Σ(y − ȳ)²); NaN when either
/// does not vary.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        f64::NAN
    }
}

/// The standardised problem: Z, u and the scales to undo it.
struct Standardised {
    z: DMatrix<f64>,
    u: DVector<f64>,
    x_mean_std: Vec<(f64, f64)>,
    y_mean_std: (f64, f64),
}

fn standardise(
    columns: &[&[f64]],
    names: &[&str],
    y: &[f64],
    rows: &[usize],
) -> Result<Standardised, RegressionError> {
    let (n, p) = (rows.len(), columns.len());
    if n < p + 2 {
        return Err(RegressionError::TooFew { n, p });
    }
    let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let ys = pick(y);
    if is_constant(&ys) {
        return Err(RegressionError::Constant {
            what: "the KPI".into(),
        });
    }
    let mut x_mean_std = Vec::with_capacity(p);
    let mut z = DMatrix::zeros(n, p);
    for (j, c) in columns.iter().enumerate() {
        let xs = pick(c);
        if is_constant(&xs) {
            return Err(RegressionError::Constant {
                what: names[j].to_string(),
            });
        }
        let (m, s) = mean_std(&xs);
        for (i, x) in xs.iter().enumerate() {
            z[(i, j)] = (x - m) / s;
        }
        x_mean_std.push((m, s));
    }
    let (ym, ysd) = mean_std(&ys);
    let u = DVector::from_iterator(n, ys.iter().map(|v| (v - ym) / ysd));
    Ok(Standardised {
        z,
        u,
        x_mean_std,
        y_mean_std: (ym, ysd),
    })
}

/// β = V·Σ⁻¹·Uᵀ·u and diag(V·Σ⁻²·Vᵀ), or the features of the null direction.
fn solve(st: &Standardised, names: &[&str]) -> Result<(DVector<f64>, Vec<f64>), RegressionError> {
    let svd = SVD::new(st.z.clone(), true, true);
    let u = svd.u.as_ref().expect("SVD::new(.., true, ..) computes U");
    let vt = svd
        .v_t
        .as_ref()
        .expect("SVD::new(.., .., true) computes Vᵀ");
    let sv = &svd.singular_values;
    let smax = sv.max();
    if let Some((k, _)) = sv.iter().enumerate().find(|(_, s)| **s <= RANK_TOL * smax) {
        let null = vt.row(k);
        let features = (0..names.len())
            .filter(|&j| null[j].abs() > 0.1)
            .map(|j| names[j].to_string())
            .collect();
        return Err(RegressionError::Collinear { features });
    }
    let uty = u.transpose() * &st.u;
    let scaled = DVector::from_iterator(sv.len(), uty.iter().zip(sv.iter()).map(|(a, s)| a / s));
    let beta = vt.transpose() * scaled;
    let p = names.len();
    let inv_diag = (0..p)
        .map(|j| (0..sv.len()).map(|k| (vt[(k, j)] / sv[k]).powi(2)).sum())
        .collect();
    Ok((beta, inv_diag))
}

/// Least squares of `y` on the feature `columns` (named `names`) over all
/// rows (see the module documentation).
pub fn fit(columns: &[&[f64]], names: &[&str], y: &[f64]) -> Result<Fit, RegressionError> {
    let rows: Vec<usize> = (0..y.len()).collect();
    let st = standardise(columns, names, y, &rows)?;
    let (beta, inv_diag) = solve(&st, names)?;
    let (n, p) = (rows.len(), columns.len());
    let resid = &st.u - &st.z * &beta;
    let ssr = resid.norm_squared();
    let r2 = 1.0 - ssr / (n - 1) as f64;
    let dof = (n - p - 1) as f64;
    let sigma2 = ssr / dof;
    let (ym, ysd) = st.y_mean_std;
    let mut intercept = ym;
    let coefs = (0..p)
        .map(|j| {
            let (xm, xsd) = st.x_mean_std[j];
            let raw = beta[j] * ysd / xsd;
            intercept -= raw * xm;
            let se = (sigma2 * inv_diag[j]).sqrt();
            Coef {
                raw,
                standardised: beta[j],
                std_error: se,
                t: beta[j] / se,
                vif: (n - 1) as f64 * inv_diag[j],
            }
        })
        .collect();
    Ok(Fit {
        n,
        r2,
        adj_r2: 1.0 - (1.0 - r2) * (n - 1) as f64 / dof,
        intercept,
        coefs,
    })
}

/// Percentile-bootstrap intervals of the standardised coefficients (pairs
/// bootstrap: missions resampled with replacement, the fit repeated with
/// the resample's own scales), and the resamples that could be fitted (a
/// resample with fewer than p + 2 distinct missions, in which a feature is
/// constant or whose design is singular, is skipped).
pub fn bootstrap_standardised(
    columns: &[&[f64]],
    names: &[&str],
    y: &[f64],
    group: &str,
    s: &BootstrapSettings,
) -> (Vec<(f64, f64)>, usize) {
    let p = columns.len();
    let mut rng = s.rng(group);
    let mut rows = Vec::with_capacity(y.len());
    let mut distinct = Vec::with_capacity(y.len());
    let mut draws: Vec<Vec<f64>> = vec![Vec::with_capacity(s.resamples); p];
    for _ in 0..s.resamples {
        resample_indices(&mut rng, y.len(), &mut rows);
        distinct.clone_from(&rows);
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() < p + 2 {
            continue;
        }
        let Ok(st) = standardise(columns, names, y, &rows) else {
            continue;
        };
        if let Ok((beta, _)) = solve(&st, names) {
            for (d, b) in draws.iter_mut().zip(beta.iter()) {
                d.push(*b);
            }
        }
    }
    let used = draws.first().map_or(0, Vec::len);
    let intervals = draws
        .iter_mut()
        .map(|d| {
            if d.is_empty() {
                (f64::NAN, f64::NAN)
            } else {
                percentile_interval(d, s)
            }
        })
        .collect();
    (intervals, used)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three features that are not collinear (polynomial and periodic in i).
    fn design(n: usize) -> Vec<Vec<f64>> {
        let x1 = (0..n).map(|i| i as f64 * 0.1).collect();
        let x2 = (0..n).map(|i| ((i * 7) % 13) as f64).collect();
        let x3 = (0..n).map(|i| (i as f64 * 0.37).sin() * 4.0).collect();
        vec![x1, x2, x3]
    }

    #[test]
    fn recovers_known_coefficients_exactly() {
        let x = design(50);
        let y: Vec<f64> = (0..50)
            .map(|i| 2.0 + 3.0 * x[0][i] - 0.5 * x[1][i] + 0.25 * x[2][i])
            .collect();
        let cols: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let f = fit(&cols, &["a", "b", "c"], &y).unwrap();
        for (c, want) in f.coefs.iter().zip([3.0, -0.5, 0.25]) {
            assert!((c.raw - want).abs() < 1e-9, "{} vs {want}", c.raw);
        }
        assert!((f.intercept - 2.0).abs() < 1e-9, "{}", f.intercept);
        assert!((f.r2 - 1.0).abs() < 1e-12);
        // β_j = b_j·s_j/s_y
        let (_, sy) = mean_std(&y);
        let (_, s1) = mean_std(&x[0]);
        assert!((f.coefs[0].standardised - 3.0 * s1 / sy).abs() < 1e-9);
    }

    #[test]
    fn noisy_fit_matches_the_textbook_formulas() {
        // y = 1 + 2·x1 + e with e ⟂ x1 by construction: b = 2, and for one
        // feature SE(β) = √((1 − R²)/(n − 2)), VIF = 1, β = r.
        let n = 40;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let e: Vec<f64> = (0..n)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let (xm, _) = mean_std(&x);
        let ex = e.iter().zip(&x).map(|(a, b)| a * (b - xm)).sum::<f64>()
            / x.iter().map(|b| (b - xm).powi(2)).sum::<f64>();
        let e: Vec<f64> = e.iter().zip(&x).map(|(a, b)| a - ex * (b - xm)).collect();
        let y: Vec<f64> = x.iter().zip(&e).map(|(a, b)| 1.0 + 2.0 * a + b).collect();
        let f = fit(&[&x], &["x"], &y).unwrap();
        let c = &f.coefs[0];
        assert!((c.raw - 2.0).abs() < 1e-9);
        assert!((c.vif - 1.0).abs() < 1e-9);
        assert!((c.standardised - pearson(&x, &y)).abs() < 1e-12);
        let se = ((1.0 - f.r2) / (n - 2) as f64).sqrt();
        assert!((c.std_error - se).abs() < 1e-12);
        assert!((f.r2 - pearson(&x, &y).powi(2)).abs() < 1e-12);
    }

    #[test]
    fn singular_designs_are_refused_with_the_features_named() {
        let x = design(30);
        let twice: Vec<f64> = x[0].iter().map(|v| 2.0 * v + 1.0).collect();
        let y: Vec<f64> = (0..30).map(|i| x[1][i] + x[2][i] * 0.1).collect();
        let cols: Vec<&[f64]> = vec![&x[0], &x[1], &twice];
        let e = fit(&cols, &["a", "b", "a2"], &y).unwrap_err();
        assert_eq!(
            e,
            RegressionError::Collinear {
                features: vec!["a".into(), "a2".into()]
            }
        );
        let flat = vec![5.0; 30];
        let e = fit(&[&x[0], &flat], &["a", "flat"], &y).unwrap_err();
        assert_eq!(e.to_string(), "flat is constant over the missions");
        let e = fit(&[&x[0][..3], &x[1][..3]], &["a", "b"], &y[..3]).unwrap_err();
        assert_eq!(e, RegressionError::TooFew { n: 3, p: 2 });
    }

    #[test]
    fn bootstrap_intervals_hold_a_strong_effect_and_straddle_a_null_one() {
        let n = 120;
        let x = design(n);
        let noise: Vec<f64> = (0..n)
            .map(|i| ((i * 31) % 17) as f64 / 17.0 - 0.5)
            .collect();
        let y: Vec<f64> = (0..n).map(|i| 0.5 * x[0][i] + noise[i]).collect();
        let cols: Vec<&[f64]> = vec![&x[0], &x[1]];
        let s = BootstrapSettings {
            resamples: 500,
            seed: 1,
            confidence: 0.95,
        };
        let (ci, used) = bootstrap_standardised(&cols, &["a", "b"], &y, "g", &s);
        assert_eq!(used, 500);
        assert!(ci[0].0 > 0.9, "{:?}", ci[0]);
        assert!(ci[1].0 < 0.0 && ci[1].1 > 0.0, "{:?}", ci[1]);
        let again = bootstrap_standardised(&cols, &["a", "b"], &y, "g", &s);
        assert_eq!(again, (ci, used));
    }
}
