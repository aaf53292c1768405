//! Error estimation and fitting shared by every stage.
//!
//! * Batch means: a derived quantity (Q (2.16), U_slip (2.18), Delta T (2.21), ...) is computed
//!   once per batch and the batch values are averaged; the standard error is the sample
//!   standard deviation of the batch values over sqrt(n). This is the ratio-estimator-safe way
//!   to put an error bar on a nonlinear function of accumulated sums.
//! * Blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the standard error of the
//!   mean of a correlated time series, and the integrated autocorrelation time from it.
//! * Weighted least-squares polynomial fits with coefficient covariance, used for T''(0) (2.22)
//!   from an even fit about the centreline.
//! * Extrema of sampled profiles with parabolic refinement, log-spaced histograms (collision
//!   intervals, (3.33)), and normality tests for Maxwellian velocity distributions.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF, Normal};
use thiserror::Error;

/// Why a statistical routine could not produce an answer.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StatsError {
    #[error("{what}: need at least {need} points, got {got}")]
    TooFewPoints {
        what: &'static str,
        need: usize,
        got: usize,
    },
    #[error("{what}: slices differ in length ({a} vs {b})")]
    LengthMismatch {
        what: &'static str,
        a: usize,
        b: usize,
    },
    #[error("{what}: invalid argument: {why}")]
    Invalid { what: &'static str, why: String },
}

/// A mean with its standard error and the number of independent samples behind it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanErr {
    pub mean: f64,
    pub stderr: f64,
    pub n: usize,
}

impl MeanErr {
    /// Relative standard error |stderr / mean| (infinite for a zero mean).
    pub fn rel_err(&self) -> f64 {
        (self.stderr / self.mean).abs()
    }
}

/// Sample mean and unbiased sample standard deviation (n - 1 denominator; 0 for n < 2).
pub fn mean_std(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, 0.0);
    }
    let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
    (mean, (ss / (n - 1) as f64).sqrt())
}

/// Batch-means estimate from one value per batch: mean, stderr = s / sqrt(n) with s the
/// unbiased sample standard deviation. The batches must be long compared with the
/// correlation time for the stderr to be honest (check with [`blocking`] on a time series).
/// With a single batch the stderr is NaN (unknown), not zero.
pub fn batch_means(values_per_batch: &[f64]) -> MeanErr {
    let n = values_per_batch.len();
    let (mean, std) = mean_std(values_per_batch);
    let stderr = if n < 2 {
        f64::NAN
    } else {
        std / (n as f64).sqrt()
    };
    MeanErr { mean, stderr, n }
}

/// Batch means of a derived quantity: `f` maps one batch (its accumulated sums) to the
/// quantity, and the per-batch values are combined with [`batch_means`].
pub fn mean_err_of<B, F: Fn(&B) -> f64>(batches: &[B], f: F) -> MeanErr {
    let values: Vec<f64> = batches.iter().map(f).collect();
    batch_means(&values)
}

/// Significance of a difference of two independent estimates, (a - b)/sqrt(sa^2 + sb^2).
/// Infinite (signed) when both errors vanish and the means differ; NaN if they are equal.
pub fn diff_significance(a: MeanErr, b: MeanErr) -> f64 {
    (a.mean - b.mean) / (a.stderr.powi(2) + b.stderr.powi(2)).sqrt()
}

/// One level of the blocking transformation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BlockLevel {
    /// Number of original samples per block (2^level).
    pub block_size: usize,
    pub n_blocks: usize,
    /// Estimated standard error of the mean at this level, sqrt(c0 / (n_blocks - 1)), c0 the
    /// (biased) variance of the block means.
    pub stderr: f64,
    /// Standard error of that estimate, stderr / sqrt(2 (n_blocks - 1)).
    pub stderr_err: f64,
    /// Lag-one autocorrelation of the block means about the overall mean, gamma_1 / c0.
    pub lag1: f64,
}

/// A plateau on fewer blocks than this is not accepted: the relative error of its stderr
/// estimate, 1/sqrt(2 (n_blocks - 1)), would exceed 18 %.
pub const MIN_BLOCKS_FOR_PLATEAU: usize = 16;

/// Flyvbjerg-Petersen blocking curve of a time series (J. Chem. Phys. 91, 461 (1989),
/// eqs. (20)-(28)): at each level neighbouring values are averaged pairwise (a trailing odd
/// value is dropped), and the standard error of the mean is re-estimated from the variance
/// c0 of the blocked series as sqrt(c0/(n'-1)). Levels stop when fewer than two blocks remain.
pub fn blocking(series: &[f64]) -> Vec<BlockLevel> {
    let mut levels = Vec::new();
    let n0 = series.len() as f64;
    let mu = series.iter().sum::<f64>() / n0;
    let mut data: Vec<f64> = series.to_vec();
    let mut block_size = 1;
    while data.len() >= 2 {
        let n = data.len();
        let c0 = data.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / n as f64;
        let gamma1 = data
            .windows(2)
            .map(|p| (p[0] - mu) * (p[1] - mu))
            .sum::<f64>()
            / n as f64;
        let stderr = (c0 / (n - 1) as f64).sqrt();
        levels.push(BlockLevel {
            block_size,
            n_blocks: n,
            stderr,
            stderr_err: stderr / (2.0 * (n - 1) as f64).sqrt(),
            lag1: gamma1 / c0,
        });
        data = data.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
        block_size *= 2;
    }
    levels
}

/// The plateau of a blocking curve, chosen by Jonsson's automated test (Phys. Rev. E 98,
/// 043304 (2018), eqs. (21)-(23)): for uncorrelated block means the lag-one autocorrelations
/// r_k satisfy n_k r_k^2 ~ chi^2(1), so M_j = sum_{k >= j} n_k r_k^2 ~ chi^2(levels - j); the
/// plateau is the first level j with M_j below the 99 % quantile. `None` if no level passes
/// or the first that passes has fewer than [`MIN_BLOCKS_FOR_PLATEAU`] blocks (series too
/// short for its correlation time).
pub fn blocking_plateau(levels: &[BlockLevel]) -> Option<BlockLevel> {
    let terms: Vec<f64> = levels
        .iter()
        .map(|l| l.n_blocks as f64 * l.lag1.powi(2))
        .collect();
    let j = (0..levels.len()).find(|&j| {
        let m: f64 = terms[j..].iter().sum();
        let dof = (levels.len() - j) as f64;
        let q99 = ChiSquared::new(dof)
            .expect("positive degrees of freedom")
            .inverse_cdf(0.99);
        m.is_finite() && m < q99
    })?;
    (levels[j].n_blocks >= MIN_BLOCKS_FOR_PLATEAU).then_some(levels[j])
}

/// Mean of a correlated time series with its blocking standard error (plateau value).
pub fn blocked_mean(series: &[f64]) -> Option<MeanErr> {
    let plateau = blocking_plateau(&blocking(series))?;
    let mean = series.iter().sum::<f64>() / series.len() as f64;
    Some(MeanErr {
        mean,
        stderr: plateau.stderr,
        n: series.len(),
    })
}

/// Integrated autocorrelation time of a series sampled every `dt`, from the blocking
/// plateau: with the convention tau_int = dt (1/2 + sum_{k>=1} rho_k), the variance of the
/// mean of n samples is (sigma^2 / n)(2 tau_int / dt), so
/// tau_int = dt n stderr_plateau^2 / (2 sigma^2), sigma^2 the (biased) sample variance.
/// Uncorrelated samples give dt/2. `None` if the blocking curve has no plateau. Blocks of B
/// samples miss correlations longer than B, so the estimate is biased low by O(tau_int/(B dt))
/// (5-7 % for an AR(1) process at the plateau the test selects).
pub fn tau_int(series: &[f64], dt: f64) -> Option<f64> {
    let plateau = blocking_plateau(&blocking(series))?;
    let n = series.len() as f64;
    let mean = series.iter().sum::<f64>() / n;
    let var = series.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    Some(dt * n * plateau.stderr.powi(2) / (2.0 * var))
}

/// Sokal's window constant: the autocorrelation sum stops at the first lag W with
/// W >= c tau(W) (A. D. Sokal, "Monte Carlo methods in statistical mechanics", Cargese
/// lectures 1996, sec. 3; c = 4-6 for exponentially decaying correlations, the larger c the
/// smaller the bias from the cut-off tail, e^-c, and the larger the noise).
const SOKAL_WINDOW: f64 = 6.0;

/// Statistical inefficiency g = 1 + 2 sum_{k>=1} rho_k of a series: the number of
/// consecutive samples worth one independent sample (g = 2 tau_int / dt in the convention of
/// [`tau_int`]; J. D. Chodera, J. Chem. Theory Comput. 12, 1799 (2016), eq. (6)). The sum is
/// cut by Sokal's automatic window ([`SOKAL_WINDOW`]); it runs to lag n/2 at most, and g is at
/// least 1 (1 for a constant series, which has no correlation to measure). NaN for fewer than
/// 4 samples.
pub fn statistical_inefficiency(series: &[f64]) -> f64 {
    let n = series.len();
    if n < 4 {
        return f64::NAN;
    }
    let mean = series.iter().sum::<f64>() / n as f64;
    let dev: Vec<f64> = series.iter().map(|x| x - mean).collect();
    let c0 = dev.iter().map(|d| d * d).sum::<f64>() / n as f64;
    if c0 == 0.0 {
        return 1.0;
    }
    let mut g = 1.0;
    for lag in 1..=n / 2 {
        let c = dev[..n - lag]
            .iter()
            .zip(&dev[lag..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / n as f64;
        g += 2.0 * c / c0;
        // tau(W) = g(W) / 2 in the convention tau = 1/2 + sum rho_k.
        if lag as f64 >= SOKAL_WINDOW * 0.5 * g {
            break;
        }
    }
    g.max(1.0)
}

/// The linear trend of a correlated series over its whole span, with a standard error from
/// block means: [`blocked_trend`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BlockedTrend {
    /// Change of the fitted line from the first sample to the last.
    pub change: f64,
    /// Its standard error.
    pub stderr: f64,
    /// Mean of the series.
    pub mean: f64,
    /// Statistical inefficiency of the series about its fitted line
    /// ([`statistical_inefficiency`]).
    pub inefficiency: f64,
    /// Samples per block, and blocks fitted.
    pub block: usize,
    pub blocks: usize,
}

/// Least-squares line through (x_i, y_i): slope, intercept and the slope's standard error
/// from the residual variance RSS/(n - 2) (NaN for fewer than 3 points).
fn line_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let rss: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let se = if x.len() > 2 {
        (rss / (n - 2.0) / sxx).sqrt()
    } else {
        f64::NAN
    };
    (slope, intercept, se)
}

/// Blocks of this many statistical inefficiencies: neighbouring block means of an AR(1)
/// series with long correlations are then correlated by r = (1 - e^-x)^2 / (2x - 2(1 - e^-x))
/// at x = 2 b / g, 0.16 here (0.33 at one inefficiency), so the standard error from the
/// block means is low by sqrt((1 + r)/(1 - r)) ~ 1.17 at most (1.41 at one inefficiency).
pub const BLOCK_INEFFICIENCIES: f64 = 2.0;

/// The linear trend of a correlated series (equally spaced samples) across its whole span, with
/// its standard error from block means (batch means, as in Flyvbjerg & Petersen, J. Chem.
/// Phys. 91, 461 (1989), with the block length set from the measured correlation time instead
/// of scanned). The statistical inefficiency g is measured on the residuals about the series'
/// own least-squares line, so a drift does not pass for correlation (which would lengthen the
/// blocks and blunt the test); blocks hold [`BLOCK_INEFFICIENCIES`] x g samples, shortened where
/// needed so that at least `min_blocks` fit (the oldest samples left over are dropped). A line
/// fitted to the block means gives the slope and its error (residual variance, blocks - 2
/// degrees of freedom); the change is the slope times the span, n - 1 sample spacings. `None`
/// for fewer than `max(min_blocks, 4)` samples.
pub fn blocked_trend(series: &[f64], min_blocks: usize) -> Option<BlockedTrend> {
    let n = series.len();
    let min_blocks = min_blocks.max(3);
    if n < min_blocks.max(4) {
        return None;
    }
    let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let (slope, intercept, _) = line_fit(&x, series);
    let residuals: Vec<f64> = series
        .iter()
        .enumerate()
        .map(|(i, y)| y - intercept - slope * i as f64)
        .collect();
    let g = statistical_inefficiency(&residuals);
    if !g.is_finite() {
        return None;
    }
    let block = ((BLOCK_INEFFICIENCIES * g).ceil() as usize).clamp(1, n / min_blocks);
    let blocks = n / block;
    let skip = n - blocks * block;
    let (bx, by): (Vec<f64>, Vec<f64>) = series[skip..]
        .chunks_exact(block)
        .enumerate()
        .map(|(j, c)| {
            let centre = skip as f64 + (j * block) as f64 + 0.5 * (block - 1) as f64;
            (centre, c.iter().sum::<f64>() / block as f64)
        })
        .unzip();
    let (block_slope, _, se) = line_fit(&bx, &by);
    let span = (n - 1) as f64;
    Some(BlockedTrend {
        change: block_slope * span,
        stderr: se * span,
        mean: series.iter().sum::<f64>() / n as f64,
        inefficiency: g,
        block,
        blocks,
    })
}

/// A fitted polynomial `sum_k coeffs[k] x^powers[k]` with the covariance of its coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Poly {
    pub powers: Vec<u32>,
    pub coeffs: Vec<f64>,
    /// Coefficient covariance: (X^T W X)^-1 when weights 1/sigma_i^2 were given, scaled by the
    /// residual variance chi2/dof when the fit was unweighted.
    pub cov: DMatrix<f64>,
    /// Weighted sum of squared residuals.
    pub chi2: f64,
    /// Degrees of freedom, points minus coefficients.
    pub dof: usize,
}

impl Poly {
    /// d^order/dx^order of x^p at x, for each monomial: the linear functional whose dot
    /// product with the coefficients gives the derivative.
    fn derivative_functional(&self, x: f64, order: u32) -> DVector<f64> {
        DVector::from_iterator(
            self.powers.len(),
            self.powers.iter().map(|&p| {
                if order > p {
                    0.0
                } else {
                    let falling: f64 = (0..order).map(|j| (p - j) as f64).product();
                    falling * x.powi((p - order) as i32)
                }
            }),
        )
    }

    /// Value at x.
    pub fn eval(&self, x: f64) -> f64 {
        self.deriv(x, 0)
    }

    /// Derivative of the given order at x (order 0 is the value).
    pub fn deriv(&self, x: f64, order: u32) -> f64 {
        self.derivative_functional(x, order)
            .dot(&DVector::from_column_slice(&self.coeffs))
    }

    /// Derivative of the given order at x with its standard error g^T C g propagated from
    /// the coefficient covariance (exact, the derivative being linear in the coefficients).
    pub fn deriv_with_err(&self, x: f64, order: u32) -> MeanErr {
        let g = self.derivative_functional(x, order);
        let value = g.dot(&DVector::from_column_slice(&self.coeffs));
        let var = (g.transpose() * &self.cov * &g)[(0, 0)];
        MeanErr {
            mean: value,
            stderr: var.max(0.0).sqrt(),
            n: self.dof + self.powers.len(),
        }
    }

    /// Standard errors of the coefficients, sqrt of the covariance diagonal.
    pub fn coeff_errors(&self) -> Vec<f64> {
        (0..self.coeffs.len())
            .map(|i| self.cov[(i, i)].max(0.0).sqrt())
            .collect()
    }
}

fn fit_monomials(
    x: &[f64],
    y: &[f64],
    w: Option<&[f64]>,
    powers: Vec<u32>,
) -> Result<Poly, StatsError> {
    const WHAT: &str = "polyfit";
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch {
            what: WHAT,
            a: x.len(),
            b: y.len(),
        });
    }
    if let Some(w) = w {
        if w.len() != x.len() {
            return Err(StatsError::LengthMismatch {
                what: WHAT,
                a: x.len(),
                b: w.len(),
            });
        }
        if let Some(bad) = w.iter().find(|&&wi| !(wi.is_finite() && wi >= 0.0)) {
            return Err(StatsError::Invalid {
                what: WHAT,
                why: format!("weight {bad} is not finite and non-negative"),
            });
        }
    }
    let n = x.len();
    let p = powers.len();
    let need = if w.is_some() { p } else { p + 1 };
    if n < need {
        return Err(StatsError::TooFewPoints {
            what: WHAT,
            need,
            got: n,
        });
    }
    let sqrt_w: Vec<f64> = match w {
        Some(w) => w.iter().map(|wi| wi.sqrt()).collect(),
        None => vec![1.0; n],
    };
    let a = DMatrix::from_fn(n, p, |i, j| sqrt_w[i] * x[i].powi(powers[j] as i32));
    let b = DVector::from_fn(n, |i, _| sqrt_w[i] * y[i]);
    let svd = a.clone().svd(true, true);
    let smax = svd.singular_values.max();
    if svd.singular_values.min() <= smax * 1e-13 {
        return Err(StatsError::Invalid {
            what: WHAT,
            why: "design matrix is rank deficient (too few distinct x)".into(),
        });
    }
    let v_t = svd.v_t.as_ref().expect("SVD computed with V^T");
    let u = svd.u.as_ref().expect("SVD computed with U");
    let inv_s = svd.singular_values.map(|s| 1.0 / s);
    let beta = v_t.transpose() * DMatrix::from_diagonal(&inv_s) * u.transpose() * &b;
    let resid = &a * &beta - &b;
    let chi2 = resid.norm_squared();
    let dof = n - p;
    let mut cov = v_t.transpose() * DMatrix::from_diagonal(&inv_s.map(|s| s * s)) * v_t;
    if w.is_none() {
        cov *= chi2 / dof as f64;
    }
    Ok(Poly {
        powers,
        coeffs: beta.iter().copied().collect(),
        cov,
        chi2,
        dof,
    })
}

/// Weighted least-squares fit of y = sum_{k=0}^{degree} c_k x^k, solved by SVD of the
/// weighted design matrix. `w` are weights 1/sigma_i^2; with them the covariance is the
/// absolute (X^T W X)^-1, without them (unit weights) it is scaled by chi2/dof.
pub fn polyfit(x: &[f64], y: &[f64], w: Option<&[f64]>, degree: u32) -> Result<Poly, StatsError> {
    fit_monomials(x, y, w, (0..=degree).collect())
}

/// Even polynomial fit y = sum_{k=0}^{half_degree} c_k x^{2k} for profiles symmetric about
/// x = 0 (T(y) about the channel centreline). T''(0) (2.22) is `deriv(0.0, 2)` = 2 c_1.
pub fn polyfit_even(
    x: &[f64],
    y: &[f64],
    w: Option<&[f64]>,
    half_degree: u32,
) -> Result<Poly, StatsError> {
    fit_monomials(x, y, w, (0..=half_degree).map(|k| 2 * k).collect())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExtremumKind {
    Max,
    Min,
}

/// An interior local extremum of a sampled profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extremum {
    pub kind: ExtremumKind,
    /// Index of the extreme sample.
    pub index: usize,
    /// Position and value of the vertex of the parabola through the sample and its two
    /// neighbours (exact for non-uniform spacing).
    pub pos: f64,
    pub value: f64,
}

/// Vertex of the parabola through three points (x0,y0), (x1,y1), (x2,y2); the middle point
/// if they are collinear.
fn parabola_vertex(x: [f64; 3], y: [f64; 3]) -> (f64, f64) {
    let d01 = (y[1] - y[0]) / (x[1] - x[0]);
    let d12 = (y[2] - y[1]) / (x[2] - x[1]);
    let curv = (d12 - d01) / (x[2] - x[0]);
    if curv == 0.0 || !curv.is_finite() {
        return (x[1], y[1]);
    }
    // y = y1 + s (x - x1) + curv (x - x1)^2 with s the derivative at x1.
    let slope = d01 + curv * (x[1] - x[0]);
    let xv = x[1] - slope / (2.0 * curv);
    (xv, y[1] - slope * slope / (4.0 * curv))
}

/// Interior local maxima and minima of v(y), in order of position. A sample is a maximum if
/// it exceeds its left neighbour and is not below its right one (so a flat top of two equal
/// samples counts once); minima likewise. Each is refined by a three-point parabola.
pub fn local_extrema(y: &[f64], v: &[f64]) -> Vec<Extremum> {
    assert_eq!(y.len(), v.len(), "local_extrema: y and v differ in length");
    (1..v.len().saturating_sub(1))
        .filter_map(|i| {
            let kind = if v[i] > v[i - 1] && v[i] >= v[i + 1] {
                ExtremumKind::Max
            } else if v[i] < v[i - 1] && v[i] <= v[i + 1] {
                ExtremumKind::Min
            } else {
                return None;
            };
            let (pos, value) =
                parabola_vertex([y[i - 1], y[i], y[i + 1]], [v[i - 1], v[i], v[i + 1]]);
            Some(Extremum {
                kind,
                index: i,
                pos,
                value,
            })
        })
        .collect()
}

/// Histogram with log-spaced bins: bin k covers [10^(log10_min + k/per_decade),
/// 10^(log10_min + (k+1)/per_decade)), the layout of
/// [`IntervalHistogram`](crate::observe::result::IntervalHistogram).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogHistogram {
    pub log10_min: f64,
    pub per_decade: usize,
    pub counts: Vec<u64>,
    /// Samples below the first edge (including non-positive ones) and at or above the last.
    pub underflow: u64,
    pub overflow: u64,
}

/// Bin index of x for log-spaced bins starting at 10^log10_min, or `None` if x is below the
/// first edge or not positive.
pub fn log_bin_index(x: f64, log10_min: f64, per_decade: usize) -> Option<usize> {
    if x.is_nan() || x <= 0.0 {
        return None;
    }
    let k = ((x.log10() - log10_min) * per_decade as f64).floor();
    (k >= 0.0).then_some(k as usize)
}

impl LogHistogram {
    /// Empty histogram covering `decades` decades from 10^log10_min.
    pub fn new(log10_min: f64, per_decade: usize, decades: usize) -> Self {
        assert!(per_decade > 0, "LogHistogram: per_decade must be positive");
        LogHistogram {
            log10_min,
            per_decade,
            counts: vec![0; per_decade * decades],
            underflow: 0,
            overflow: 0,
        }
    }

    pub fn add(&mut self, x: f64) {
        match log_bin_index(x, self.log10_min, self.per_decade) {
            None => self.underflow += 1,
            Some(k) if k >= self.counts.len() => self.overflow += 1,
            Some(k) => self.counts[k] += 1,
        }
    }

    /// Bin edges, one more than the bins.
    pub fn edges(&self) -> Vec<f64> {
        (0..=self.counts.len())
            .map(|k| 10f64.powf(self.log10_min + k as f64 / self.per_decade as f64))
            .collect()
    }

    /// Geometric bin centres.
    pub fn centers(&self) -> Vec<f64> {
        self.edges()
            .windows(2)
            .map(|e| (e[0] * e[1]).sqrt())
            .collect()
    }

    /// Total samples, in range or not.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.underflow + self.overflow
    }

    /// Probability density per unit x, count_k / (total * width_k), normalised over all
    /// samples (so out-of-range samples lower it rather than being silently dropped).
    pub fn density(&self) -> Vec<f64> {
        let total = self.total() as f64;
        self.edges()
            .windows(2)
            .zip(&self.counts)
            .map(|(e, &c)| c as f64 / (total * (e[1] - e[0])))
            .collect()
    }
}

/// Result of a goodness-of-fit test: the statistic and its p-value (probability of a
/// statistic at least this large if the hypothesis holds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestResult {
    pub statistic: f64,
    pub p_value: f64,
    /// Degrees of freedom (chi-square) or sample size (Kolmogorov-Smirnov).
    pub dof: usize,
}

/// Kolmogorov survival function Q(lambda) = P(sqrt(n) D > lambda) as n -> infinity,
/// 2 sum_{j>=1} (-1)^{j-1} exp(-2 j^2 lambda^2); for lambda < 1 the equivalent Jacobi form
/// 1 - sqrt(2 pi)/lambda sum_{j>=1} exp(-(2j-1)^2 pi^2 / (8 lambda^2)) converges faster.
pub fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda <= 0.0 {
        return 1.0;
    }
    let q = if lambda < 1.0 {
        let s: f64 = (1..=6)
            .map(|j| {
                let m = (2 * j - 1) as f64;
                (-m * m * std::f64::consts::PI.powi(2) / (8.0 * lambda * lambda)).exp()
            })
            .sum();
        1.0 - (2.0 * std::f64::consts::PI).sqrt() / lambda * s
    } else {
        2.0 * (1..=100)
            .map(|j| {
                let sign = if j % 2 == 1 { 1.0 } else { -1.0 };
                sign * (-2.0 * (j * j) as f64 * lambda * lambda).exp()
            })
            .sum::<f64>()
    };
    q.clamp(0.0, 1.0)
}

/// One-sample Kolmogorov-Smirnov test of `samples` against N(mean, sigma) (a Maxwellian
/// velocity component at temperature sigma^2 m^-1). The statistic is D = sup |F_n - F|; the
/// p-value uses the asymptotic Kolmogorov distribution with Stephens' finite-n correction
/// lambda = (sqrt(n) + 0.12 + 0.11/sqrt(n)) D (Numerical Recipes, 3rd ed., sec. 14.3.3).
/// If mean or sigma were estimated from the same samples the p-value is conservative
/// (too large): use the Lilliefors table or [`chi_square_normal`] with `fitted_params`.
pub fn ks_normal(samples: &[f64], mean: f64, sigma: f64) -> Result<TestResult, StatsError> {
    const WHAT: &str = "ks_normal";
    if samples.is_empty() {
        return Err(StatsError::TooFewPoints {
            what: WHAT,
            need: 1,
            got: 0,
        });
    }
    let normal = Normal::new(mean, sigma).map_err(|e| StatsError::Invalid {
        what: WHAT,
        why: e.to_string(),
    })?;
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let d = sorted
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = normal.cdf(x);
            (f - i as f64 / n).max((i + 1) as f64 / n - f)
        })
        .fold(0.0, f64::max);
    let sqrt_n = n.sqrt();
    Ok(TestResult {
        statistic: d,
        p_value: kolmogorov_sf((sqrt_n + 0.12 + 0.11 / sqrt_n) * d),
        dof: sorted.len(),
    })
}

/// Pearson chi-square test of `samples` against N(mean, sigma) with `bins` equiprobable
/// bins (edges at the normal quantiles k/bins), so every expected count is n/bins; the
/// p-value is the ChiSquared(bins - 1 - fitted_params) survival function, fitted_params being
/// how many of (mean, sigma) were estimated from these samples. Expected counts below 5 make
/// the chi-square approximation unreliable, so n >= 5 bins is required.
pub fn chi_square_normal(
    samples: &[f64],
    mean: f64,
    sigma: f64,
    bins: usize,
    fitted_params: usize,
) -> Result<TestResult, StatsError> {
    const WHAT: &str = "chi_square_normal";
    if bins < fitted_params + 2 {
        return Err(StatsError::Invalid {
            what: WHAT,
            why: format!("{bins} bins leave no degree of freedom after {fitted_params} fits"),
        });
    }
    if samples.len() < 5 * bins {
        return Err(StatsError::TooFewPoints {
            what: WHAT,
            need: 5 * bins,
            got: samples.len(),
        });
    }
    let normal = Normal::new(mean, sigma).map_err(|e| StatsError::Invalid {
        what: WHAT,
        why: e.to_string(),
    })?;
    let mut counts = vec![0usize; bins];
    for &x in samples {
        let k = ((normal.cdf(x) * bins as f64).floor() as usize).min(bins - 1);
        counts[k] += 1;
    }
    let expected = samples.len() as f64 / bins as f64;
    let chi2: f64 = counts
        .iter()
        .map(|&c| (c as f64 - expected).powi(2) / expected)
        .sum();
    let dof = bins - 1 - fitted_params;
    let dist = ChiSquared::new(dof as f64).map_err(|e| StatsError::Invalid {
        what: WHAT,
        why: e.to_string(),
    })?;
    Ok(TestResult {
        statistic: chi2,
        p_value: dist.sf(chi2),
        dof,
    })
}

/// Seeded synthetic series for the tests of this module and of the driver's plateau test.
#[cfg(test)]
pub(crate) mod synthetic {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Standard normal deviates by Box-Muller, seeded so every test is deterministic.
    pub fn gaussians(seed: u64, n: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random();
                (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            })
            .collect()
    }

    /// AR(1) process x_t = phi x_{t-1} + sqrt(1 - phi^2) eta_t with unit stationary variance.
    pub fn ar1(seed: u64, n: usize, phi: f64) -> Vec<f64> {
        let noise = gaussians(seed, n);
        let mut x = noise[0];
        noise
            .iter()
            .map(|eta| {
                x = phi * x + (1.0 - phi * phi).sqrt() * eta;
                x
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::synthetic::{ar1, gaussians};
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn batch_means_matches_hand_computation() {
        // Values 1..4: mean 2.5, sample variance 5/3, stderr sqrt(5/3)/2. Pure arithmetic.
        let m = batch_means(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m.n, 4);
        assert!((m.mean - 2.5).abs() < 1e-15);
        assert!((m.stderr - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert!(batch_means(&[7.0]).stderr.is_nan());
    }

    #[test]
    fn mean_err_of_takes_the_ratio_per_batch() {
        // A ratio estimator (here flow/mass per batch) is formed per batch, then averaged:
        // batches (2/1, 6/2) give mean 2.5, not the pooled ratio 8/3.
        let batches = [(2.0, 1.0), (6.0, 2.0)];
        let m = mean_err_of(&batches, |(num, den)| num / den);
        assert!((m.mean - 2.5).abs() < 1e-15);
        assert!((m.stderr - 0.5).abs() < 1e-15);
    }

    #[test]
    fn diff_significance_combines_errors_in_quadrature() {
        // (3 +- 0.3) - (2 +- 0.4) = 1 +- 0.5: two standard errors.
        let a = MeanErr {
            mean: 3.0,
            stderr: 0.3,
            n: 10,
        };
        let b = MeanErr {
            mean: 2.0,
            stderr: 0.4,
            n: 10,
        };
        assert!((diff_significance(a, b) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn blocking_of_white_noise_gives_tau_half_dt() {
        // Uncorrelated unit-variance samples: the naive error 1/sqrt(n) is already right and
        // tau_int = dt/2. Over 40 seeds the estimate at n = 2^16 spread over 0.50-0.55 dt
        // (a plateau found late rests on fewer blocks), so we allow 10 %.
        let n = 1 << 16;
        let x = gaussians(1, n);
        let levels = blocking(&x);
        assert_eq!((levels[0].block_size, levels[0].n_blocks), (1, n));
        assert!((levels[0].stderr * (n as f64).sqrt() - 1.0).abs() < 0.02);
        let tau = tau_int(&x, 0.1).expect("white noise has a plateau");
        assert!((tau / 0.05 - 1.0).abs() < 0.10, "tau = {tau}");
    }

    #[test]
    fn blocking_recovers_the_ar1_autocorrelation_time() {
        // AR(1) with phi = 0.9 has rho_k = phi^k, so tau_int/dt = 1/2 + phi/(1 - phi) = 9.5.
        // Blocks of B samples see only part of the correlation: the expected blocked estimate
        // is tau_B = [(1 + phi)/(1 - phi) - 2 phi (1 - phi^B)/(B (1 - phi)^2)]/2, a bias
        // O(tau/B) that is 5-7 % at the plateau the test picks (B ~ 128-256). Check the
        // estimate against tau_B within 8 % (about 4 standard deviations of the scatter seen
        // over 40 seeds at n = 2^20), and against the true tau within 15 %.
        let phi: f64 = 0.9;
        let x = ar1(2, 1 << 20, phi);
        let plateau = blocking_plateau(&blocking(&x)).expect("long series has a plateau");
        let tau = tau_int(&x, 1.0).unwrap();
        let b = plateau.block_size as f64;
        let tau_b = 0.5
            * ((1.0 + phi) / (1.0 - phi)
                - 2.0 * phi * (1.0 - phi.powf(b)) / (b * (1.0 - phi).powi(2)));
        let exact = 0.5 + phi / (1.0 - phi);
        assert!(
            (tau / tau_b - 1.0).abs() < 0.08,
            "tau = {tau}, tau_B = {tau_b}, B = {b}"
        );
        assert!(
            (tau / exact - 1.0).abs() < 0.15,
            "tau = {tau}, exact {exact}"
        );
        let m = blocked_mean(&x).unwrap();
        // The true mean 0 must be inside 4 blocking standard errors.
        assert!(m.mean.abs() < 4.0 * m.stderr, "{m:?}");
    }

    #[test]
    fn blocking_flags_a_drifting_series() {
        // A steady drift (an E(t) still relaxing, say) is correlated at every block size: the
        // lag-one test passes only once a handful of blocks remain, fewer than the 16 needed
        // for a trustworthy error, so no plateau (and no error bar) is reported.
        let ramp: Vec<f64> = (0..1024).map(|i| i as f64).collect();
        assert!(blocking_plateau(&blocking(&ramp)).is_none());
        assert!(tau_int(&ramp, 1.0).is_none());
        assert!(blocked_mean(&ramp).is_none());
    }

    #[test]
    fn statistical_inefficiency_of_ar1_and_white_noise() {
        // AR(1) with rho_k = phi^k has g = (1 + phi)/(1 - phi): 9 at phi = 0.8. Sokal's window
        // at c = 6 cuts the tail at lag ~27, where phi^27 ~ 2e-3, so the bias is negligible
        // against the estimate's scatter, ~ g sqrt(2 (2W + 1)/n) = 7 % at n = 2^14; allow 20 %.
        // White noise has g = 1 (the window closes at lag 3; allow 20 % for the noise of the
        // first lags' sum).
        let g = statistical_inefficiency(&ar1(3, 1 << 14, 0.8));
        assert!((g / 9.0 - 1.0).abs() < 0.2, "g = {g}");
        let w = statistical_inefficiency(&gaussians(4, 1 << 14));
        assert!((w - 1.0).abs() < 0.2, "g = {w}");
        assert_eq!(statistical_inefficiency(&[2.0; 10]), 1.0);
        assert!(statistical_inefficiency(&[1.0, 2.0]).is_nan());
    }

    #[test]
    fn blocked_trend_recovers_a_planted_line() {
        // A line of change 0.5 across the span plus AR(1) noise (phi = 0.8, unit variance) over
        // 4000 samples: the error of the change is about sqrt(12 g / n) = 0.16; the estimate
        // must fall within 4 of its own standard errors of 0.5, and that error within a factor
        // 2 of 0.16 (the block means' correlation and the fit's few degrees of freedom).
        let n = 4000;
        let y: Vec<f64> = ar1(5, n, 0.8)
            .iter()
            .enumerate()
            .map(|(i, x)| 10.0 + 0.5 * i as f64 / (n - 1) as f64 + x)
            .collect();
        let t = blocked_trend(&y, 8).expect("long series");
        assert!((t.change - 0.5).abs() < 4.0 * t.stderr, "{t:?}");
        assert!((0.08..0.32).contains(&t.stderr), "{t:?}");
        assert_eq!(t.block, (2.0 * t.inefficiency).ceil() as usize);
        assert!(blocked_trend(&y[..3], 8).is_none());
        // An exact line has no noise: its change is resolved with zero error.
        let ramp: Vec<f64> = (0..64).map(|i| i as f64).collect();
        let r = blocked_trend(&ramp, 8).unwrap();
        assert!((r.change - 63.0).abs() < 1e-9 && r.stderr < 1e-9, "{r:?}");
    }

    #[test]
    fn polyfit_recovers_an_exact_cubic() {
        // Noise-free data: least squares must reproduce the generating coefficients to
        // round-off (condition number of a degree-3 Vandermonde on [-1, 2] is ~1e2).
        let x: Vec<f64> = (0..20).map(|i| -1.0 + 0.15 * i as f64).collect();
        let c = [0.5, -1.25, 2.0, 0.75];
        let y: Vec<f64> = x
            .iter()
            .map(|&t| c[0] + c[1] * t + c[2] * t * t + c[3] * t * t * t)
            .collect();
        let p = polyfit(&x, &y, None, 3).unwrap();
        for (fit, exact) in p.coeffs.iter().zip(c) {
            assert!((fit - exact).abs() < 1e-10, "{fit} vs {exact}");
        }
        assert!(p.chi2 < 1e-20);
        // d/dx at x = 1: c1 + 2 c2 + 3 c3; d^3/dx^3 = 6 c3 everywhere.
        assert!((p.deriv(1.0, 1) - (c[1] + 2.0 * c[2] + 3.0 * c[3])).abs() < 1e-9);
        assert!((p.deriv(-0.3, 3) - 6.0 * c[3]).abs() < 1e-9);
        assert_eq!(p.deriv(0.2, 4), 0.0);
    }

    #[test]
    fn weighted_line_fit_covariance_is_the_textbook_one() {
        // For y = a + b x with weights 1/sigma^2, var(b) = sigma^2 / sum (x - xbar)^2 and
        // var(a) = sigma^2 sum x^2 / (n sum (x - xbar)^2): exact identities.
        let x: Vec<f64> = (0..11).map(|i| i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| 1.0 + 2.0 * t + 0.1 * (t * 7.0).sin())
            .collect();
        let sigma: f64 = 0.2;
        let w = vec![1.0 / (sigma * sigma); x.len()];
        let p = polyfit(&x, &y, Some(&w), 1).unwrap();
        let n = x.len() as f64;
        let xbar = x.iter().sum::<f64>() / n;
        let sxx: f64 = x.iter().map(|t| (t - xbar).powi(2)).sum();
        let sx2: f64 = x.iter().map(|t| t * t).sum();
        let var_b = sigma * sigma / sxx;
        let var_a = sigma * sigma * sx2 / (n * sxx);
        assert!((p.cov[(1, 1)] / var_b - 1.0).abs() < 1e-10);
        assert!((p.cov[(0, 0)] / var_a - 1.0).abs() < 1e-10);
        let e = p.deriv_with_err(3.0, 1);
        assert!((e.stderr - var_b.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn unweighted_fit_scales_covariance_by_residual_variance() {
        // With unit weights the covariance is (X^T X)^-1 chi2/dof; doubling the residuals
        // (scaling the non-polynomial part of y by 2) must double every coefficient error.
        let x: Vec<f64> = (0..30).map(|i| i as f64 / 29.0).collect();
        let wiggle: Vec<f64> = x.iter().map(|t| (40.0 * t).sin()).collect();
        let y1: Vec<f64> = x.iter().zip(&wiggle).map(|(t, s)| t + 0.01 * s).collect();
        let y2: Vec<f64> = x.iter().zip(&wiggle).map(|(t, s)| t + 0.02 * s).collect();
        let e1 = polyfit(&x, &y1, None, 2).unwrap().coeff_errors();
        let e2 = polyfit(&x, &y2, None, 2).unwrap().coeff_errors();
        for (a, b) in e1.iter().zip(&e2) {
            assert!((b / a - 2.0).abs() < 1e-9);
        }
    }

    #[test]
    fn even_fit_gives_t_second_derivative_at_centre() {
        // T(y) = 1 + 0.3 y^2 - 0.2 y^4 sampled symmetrically: T''(0) = 0.6 exactly (2.22).
        let y: Vec<f64> = (0..41).map(|i| -1.0 + 0.05 * i as f64).collect();
        let t: Vec<f64> = y
            .iter()
            .map(|s| 1.0 + 0.3 * s * s - 0.2 * s.powi(4))
            .collect();
        let p = polyfit_even(&y, &t, None, 2).unwrap();
        assert_eq!(p.powers, vec![0, 2, 4]);
        assert!((p.deriv(0.0, 2) - 0.6).abs() < 1e-10);
        assert!((p.eval(0.5) - (1.0 + 0.3 * 0.25 - 0.2 * 0.0625)).abs() < 1e-12);
    }

    #[test]
    fn polyfit_rejects_bad_input() {
        assert!(matches!(
            polyfit(&[0.0, 1.0], &[1.0], None, 1),
            Err(StatsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            polyfit(&[0.0, 1.0], &[1.0, 2.0], None, 2),
            Err(StatsError::TooFewPoints { .. })
        ));
        assert!(matches!(
            polyfit(&[1.0, 1.0, 1.0, 1.0], &[1.0, 2.0, 3.0, 4.0], None, 1),
            Err(StatsError::Invalid { .. })
        ));
    }

    #[test]
    fn extrema_of_a_bimodal_profile() {
        // T/T0 = 1 + a y^2 - b y^4 has a minimum at 0 and maxima at +-sqrt(a/(2b)) with
        // value 1 + a^2/(4b) (the Delta T of (2.21)). Grid spacing h = 0.05 with the maxima
        // off-grid; the three-point parabola's vertex error is O(h^2) in position, so we
        // allow 0.1 h there, and O(h^4)-small 1e-5 in the value.
        let (a, b) = (0.5, 0.25);
        let h = 0.05;
        let y: Vec<f64> = (0..61).map(|i| -1.5 + h * i as f64).collect();
        let t: Vec<f64> = y.iter().map(|s| 1.0 + a * s * s - b * s.powi(4)).collect();
        let ext = local_extrema(&y, &t);
        assert_eq!(ext.len(), 3);
        let kinds: Vec<ExtremumKind> = ext.iter().map(|e| e.kind).collect();
        assert_eq!(
            kinds,
            [ExtremumKind::Max, ExtremumKind::Min, ExtremumKind::Max]
        );
        let ymax = (a / (2.0 * b)).sqrt();
        assert!((ext[0].pos + ymax).abs() < 0.1 * h);
        assert!((ext[2].pos - ymax).abs() < 0.1 * h);
        assert!(ext[1].pos.abs() < 1e-12);
        assert!((ext[2].value - (1.0 + a * a / (4.0 * b))).abs() < 1e-5);
    }

    #[test]
    fn flat_top_counts_once_and_monotone_has_none() {
        let y = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(local_extrema(&y, &[0.0, 1.0, 1.0, 0.0, -1.0]).len(), 1);
        assert!(local_extrema(&y, &[0.0, 1.0, 2.0, 3.0, 4.0]).is_empty());
    }

    #[test]
    fn log_histogram_bins_and_density() {
        // Two bins per decade from 1e-3: 0.002 lies in [1e-3, 10^-2.5), 0.5 in [10^-0.5, 1).
        let mut h = LogHistogram::new(-3.0, 2, 3);
        for x in [0.002, 0.5, 0.5, 5.0, -1.0, 1e-4] {
            h.add(x);
        }
        assert_eq!(h.counts, vec![1, 0, 0, 0, 0, 2]);
        assert_eq!((h.underflow, h.overflow, h.total()), (2, 1, 6));
        let e = h.edges();
        assert_eq!(e.len(), 7);
        assert!((e[0] - 1e-3).abs() < 1e-18 && (e[6] - 1.0).abs() < 1e-12);
        // The density integrates to the in-range fraction 3/6.
        let integral: f64 = h
            .density()
            .iter()
            .zip(e.windows(2))
            .map(|(d, w)| d * (w[1] - w[0]))
            .sum();
        assert!((integral - 0.5).abs() < 1e-12);
        assert!((h.centers()[0] - 10f64.powf(-2.75)).abs() < 1e-15);
    }

    #[test]
    fn kolmogorov_distribution_matches_tabulated_quantiles() {
        // Standard critical values of sqrt(n) D: 1.2238 (10 %), 1.3581 (5 %), 1.6276 (1 %);
        // tabulated to 4 digits, hence the 1e-3 tolerance. The two series forms must agree
        // where they switch (lambda = 1) to well below that.
        assert!((kolmogorov_sf(1.2238) - 0.10).abs() < 1e-3);
        assert!((kolmogorov_sf(1.3581) - 0.05).abs() < 1e-3);
        assert!((kolmogorov_sf(1.6276) - 0.01).abs() < 1e-3);
        let below = kolmogorov_sf(1.0 - 1e-12);
        let above = kolmogorov_sf(1.0);
        assert!((below - above).abs() < 1e-9, "{below} vs {above}");
        assert_eq!(kolmogorov_sf(0.0), 1.0);
    }

    #[test]
    fn ks_accepts_gaussian_and_rejects_wrong_width() {
        // A Maxwellian velocity component (sigma = sqrt(T/m) = 1.5) passes; the same samples
        // tested against a 10 % wrong width fail with n = 2e4 (expected D ~ 0.04 >> 1/sqrt(n)).
        // Fixed seed: the 1 % acceptance threshold is a deterministic check, not a flaky one.
        let v: Vec<f64> = gaussians(4, 20_000).iter().map(|g| 1.5 * g).collect();
        let ok = ks_normal(&v, 0.0, 1.5).unwrap();
        assert!(ok.p_value > 0.01, "{ok:?}");
        let bad = ks_normal(&v, 0.0, 1.65).unwrap();
        assert!(bad.p_value < 1e-6, "{bad:?}");
    }

    #[test]
    fn chi_square_accepts_gaussian_and_rejects_uniform() {
        // Equiprobable bins under N(0, 1): Gaussian samples give chi2 ~ dof; uniform samples
        // of the same variance (on [-sqrt3, sqrt3]) have no tails and fail decisively.
        let g = gaussians(5, 20_000);
        let ok = chi_square_normal(&g, 0.0, 1.0, 20, 0).unwrap();
        assert_eq!(ok.dof, 19);
        assert!(ok.p_value > 0.01, "{ok:?}");
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let u: Vec<f64> = (0..20_000)
            .map(|_| 3f64.sqrt() * (2.0 * rng.random::<f64>() - 1.0))
            .collect();
        let bad = chi_square_normal(&u, 0.0, 1.0, 20, 0).unwrap();
        assert!(bad.p_value < 1e-10, "{bad:?}");
        assert!(chi_square_normal(&g[..50], 0.0, 1.0, 20, 0).is_err());
    }
}
