//! The temperature-shape analysis of sec. 2.5 of the thesis, one estimator for every stage
//! that judges it (`fig2_14` to `fig2_19`). Every shape quantity is computed from the run's
//! temperature (and Kn) profile averaged over its batches, and its standard error is the
//! jackknife over batches: the quantity recomputed from the profile with each batch left out
//! (rule 6 of docs/VERDICTS.md). The correlation between neighbouring bins, and between the bins
//! of T_max and of the centreline fit, is so carried in the error rather than assumed away; for
//! the quantities linear in the profile (T_0, T''(0), Kn_0) the jackknife error is the
//! batch-means error of the quantity itself, and for the ratios (Delta T, Fr_0) it avoids the
//! bias that averaging ratios of single noisy batches carries:
//!
//! * T''(0) (2.22): even fit T/(gW) = c_0 + c_1 (y/W)^2 + c_2 (y/W)^4 over the centreline window
//!   |y| <= W/4 ([`FIT_HALF_WINDOW`]), weights 1/sigma^2 of the run's bin batch-means errors
//!   (the same weights in every jackknife sample, so the fit is linear in the profile);
//!   T''(0) = 2 c_1 in units of g/W, T_0 = c_0.
//! * Delta T (2.21) = (T_max - T_0)/T_0, T_max the value of the profile folded about y = 0 and
//!   averaged into at most [`COARSE_HALF_BINS`] coarse bins per half-channel, at the coarse bin
//!   where the all-batch profile is largest (the same bin in every jackknife sample) (coarse bins keep the noise-driven upward bias of a
//!   maximum small). It is negative when the centre is the hottest point, i.e. Delta T = 0 in
//!   the thesis's convention within the errors.
//! * Kn_0 = lambda_0/W: the local Kn(y) averaged over |y| <= W/20 ([`LAMBDA0_HALF_WINDOW`]);
//!   Fr_0 = Kn_0/(2 T_0) (2.25), T_0 in units of gW; Delta T/Fr_0^2 (2.26).
//! * The errors of the quantities that use the fit (all but Kn_0) are scaled by
//!   max(1, sqrt(chi^2/dof)) of the fit to the mean profile, so that a poor fit widens them.
//! * bimodality (a local minimum of T at y = 0, (2.22)) is resolved when T''(0) > 0 beyond
//!   [`K_SIGMA`] standard errors; a resolved T''(0) < 0 is a unimodal (centre-maximum)
//!   profile; otherwise the shape is unresolved.

use anyhow::{Context, Result};
use serde::Serialize;

use super::channel::ChannelStats;
use super::{round_sig, Estimate, Outcome};
use crate::observe::stats::{polyfit_even, MeanErr};
use crate::theory::tij_santos;

/// Standard errors T''(0) must clear for a profile's shape to be resolved.
pub const K_SIGMA: f64 = 2.0;

/// Half-width of the centreline window of the T''(0) fit, in units of W.
pub const FIT_HALF_WINDOW: f64 = 0.25;
/// Half-degree of the even fit: T = c_0 + c_1 y^2 + c_2 y^4.
const FIT_HALF_DEGREE: u32 = 2;
/// Largest number of coarse bins per half-channel for T_max.
const COARSE_HALF_BINS: usize = 10;
/// Half-width of the window over which lambda_0 is averaged, in units of W.
const LAMBDA0_HALF_WINDOW: f64 = 0.05;

/// Shape of one run's temperature profile (sec. 2.5.1); temperatures in units of gW.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Shape {
    /// Kn (2.7), the channel-wide mean.
    pub kn: Estimate,
    /// Centreline temperature T_0 = c_0 of the even fit.
    pub t0: Estimate,
    /// T''(0) = 2 c_1 (2.22), d^2 (T/gW)/d(y/W)^2.
    pub t2: Estimate,
    /// Excess temperature (2.21).
    pub delta_t: Estimate,
    /// |y|/W of T_max (coarse-bin centre).
    pub y_max: f64,
    /// Centreline Knudsen number Kn_0 = lambda_0/W.
    pub kn0: Estimate,
    /// Centreline Froude number Fr_0 = Kn_0/(2 T_0) (2.25).
    pub fr0: Estimate,
    /// Normalised excess temperature Delta T/Fr_0^2 (2.26).
    pub delta_t_fr0: Estimate,
    /// chi^2/dof of the even fit to the mean profile.
    pub fit_chi2_dof: f64,
}

/// One quantity of a [`Shape`] (e.g. `|s| s.t2`), for stages that test or plot several.
pub type Quantity = fn(&Shape) -> Estimate;

/// Classification of a profile by the sign of T''(0) (2.22).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Modality {
    /// T''(0) > 0 resolved: local minimum at the centre.
    Bimodal,
    /// T''(0) < 0 resolved: maximum at the centre.
    Unimodal,
    /// Neither sign resolved.
    Unresolved,
}

impl Shape {
    /// Sign of T''(0) beyond [`K_SIGMA`].
    pub fn modality(&self) -> Modality {
        match self.t2.sign_test(true, K_SIGMA) {
            Outcome::Reproduced => Modality::Bimodal,
            Outcome::NotReproduced => Modality::Unimodal,
            Outcome::Inconclusive => Modality::Unresolved,
        }
    }
}

/// A run's channel statistics with the shape of its temperature profile.
pub struct Shaped<'a> {
    /// The run's statistics.
    pub s: &'a ChannelStats,
    /// Its shape.
    pub sh: Shape,
}

impl<'a> Shaped<'a> {
    /// [`shape`] of `s`.
    pub fn of(s: &'a ChannelStats) -> Result<Shaped<'a>> {
        Ok(Shaped { s, sh: shape(s)? })
    }
}

impl AsRef<ChannelStats> for Shaped<'_> {
    fn as_ref(&self) -> &ChannelStats {
        self.s
    }
}

/// Value and error rounded for snapshot metrics (3 and 2 significant figures).
pub fn rnd(e: Estimate) -> Estimate {
    Estimate::new(round_sig(e.value, 3), round_sig(e.stderr, 2))
}

/// Mean of the finite values (NaN if none).
fn finite_mean(v: impl IntoIterator<Item = f64>) -> f64 {
    let (s, k) = v
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, k), x| (s + x, k + 1));
    if k == 0 {
        f64::NAN
    } else {
        s / k as f64
    }
}

/// One profile folded about y = 0 and averaged into coarse bins, centre outwards: the mirror
/// bins are averaged, then `group` folded bins per coarse bin (finite values only).
fn coarse_fold(v: &[f64], group: usize) -> Vec<f64> {
    let m = v.len();
    let half: Vec<f64> = (m / 2..m)
        .map(|i| finite_mean([v[i], v[m - 1 - i]]))
        .collect();
    half.chunks(group)
        .map(|c| finite_mean(c.iter().copied()))
        .collect()
}

/// Per bin, the mean over batches of the finite values, leaving out batch `skip`.
fn bin_means(batches: &[Vec<f64>], skip: Option<usize>) -> Vec<f64> {
    let bins = batches.first().map_or(0, Vec::len);
    (0..bins)
        .map(|i| {
            let kept = batches.iter().enumerate().filter(|(b, _)| Some(*b) != skip);
            finite_mean(kept.map(|(_, v)| v[i]))
        })
        .collect()
}

/// Sec. 2.5.1 shape analysis of one run (module documentation).
pub fn shape(s: &ChannelStats) -> Result<Shape> {
    let label = s.label();
    shape_of(
        &s.profiles.y,
        &s.profiles.t,
        &s.t_batches,
        &s.kn_batches,
        s.kn(),
        (s.blocking.scale(), s.blocking.dof()),
    )
    .with_context(|| format!("temperature shape of {label}"))
}

/// [`shape`] from the bin centres y/W, the run's T(y) with batch-means errors (the fit's
/// weights), the per-batch T(y) and Kn(y) profiles, and the channel-wide Kn. Each quantity is
/// computed from the profile averaged over all batches; its error is the jackknife over
/// batches (the quantity recomputed with each batch left out), which for the quantities linear
/// in the profile (T_0, T''(0), Kn_0) is the batch-means error of the quantity itself, and for
/// the ratios (Delta T, Fr_0) avoids the bias a ratio of single noisy batches would carry.
/// Every error carries the run's blocking factor and the degrees of freedom of its level,
/// `blocking` = (scale, dof) (rule 6, [`super::blocking::BatchBlocking`]), the dof at most
/// the jackknife's batches - 1.
fn shape_of(
    y: &[f64],
    t: &[MeanErr],
    t_batches: &[Vec<f64>],
    kn_batches: &[Vec<f64>],
    kn: Estimate,
    blocking: (f64, f64),
) -> Result<Shape> {
    let window: Vec<usize> = (0..y.len())
        .filter(|&i| y[i].abs() <= FIT_HALF_WINDOW && t[i].mean.is_finite() && t[i].stderr > 0.0)
        .collect();
    let fit = |prof: &[f64]| {
        let pts: Vec<usize> = window
            .iter()
            .copied()
            .filter(|&i| prof[i].is_finite())
            .collect();
        let x: Vec<f64> = pts.iter().map(|&i| y[i]).collect();
        let v: Vec<f64> = pts.iter().map(|&i| prof[i]).collect();
        let w: Vec<f64> = pts.iter().map(|&i| t[i].stderr.powi(-2)).collect();
        polyfit_even(&x, &v, Some(&w), FIT_HALF_DEGREE).context("T''(0) fit")
    };
    let group = (y.len() - y.len() / 2).div_ceil(COARSE_HALF_BINS).max(1);
    let t_all = bin_means(t_batches, None);
    let coarse = coarse_fold(&t_all, group);
    let top = (0..coarse.len())
        .filter(|&j| coarse[j].is_finite())
        .max_by(|&a, &b| coarse[a].total_cmp(&coarse[b]))
        .context("empty temperature profile")?;
    let half_y: Vec<f64> = (y.len() / 2..y.len()).map(|i| y[i].abs()).collect();
    let y_max = finite_mean(half_y.chunks(group).nth(top).into_iter().flatten().copied());
    let bin_half = 0.5 / y.len() as f64;
    let central: Vec<usize> = (0..y.len())
        .filter(|&i| y[i].abs() <= LAMBDA0_HALF_WINDOW.max(bin_half))
        .collect();
    // T_0, T''(0), Delta T, Kn_0, Fr_0, Delta T/Fr_0^2 of a (T, Kn) profile.
    let quantities = |tp: &[f64], knp: &[f64]| -> Result<[f64; 6]> {
        let f = fit(tp)?;
        let (t0, t2) = (f.deriv(0.0, 0), f.deriv(0.0, 2));
        let delta_t = coarse_fold(tp, group)[top] / t0 - 1.0;
        let kn0 = finite_mean(central.iter().map(|&i| knp[i]));
        let fr0 = kn0 / (2.0 * t0);
        Ok([t0, t2, delta_t, kn0, fr0, delta_t / (fr0 * fr0)])
    };
    let all = quantities(&t_all, &bin_means(kn_batches, None))?;
    let jack: Vec<[f64; 6]> = (0..t_batches.len())
        .filter_map(|b| {
            quantities(
                &bin_means(t_batches, Some(b)),
                &bin_means(kn_batches, Some(b)),
            )
            .ok()
        })
        .collect();
    let fitted = fit(&t_all)?;
    let chi2_dof = if fitted.dof > 0 {
        fitted.chi2 / fitted.dof as f64
    } else {
        f64::NAN
    };
    let inflate = if chi2_dof.is_finite() {
        chi2_dof.max(1.0).sqrt()
    } else {
        1.0
    };
    let est = |k: usize, inflate: f64| {
        let v: Vec<f64> = jack
            .iter()
            .map(|q| q[k])
            .filter(|x| x.is_finite())
            .collect();
        let m = v.len() as f64;
        let mean = v.iter().sum::<f64>() / m;
        let var = (m - 1.0) / m * v.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        let err = if v.len() >= 2 { var.sqrt() } else { f64::NAN };
        Estimate::new(all[k], err * inflate * blocking.0).with_dof(blocking.1.min(m - 1.0))
    };
    Ok(Shape {
        kn,
        t0: est(0, inflate),
        t2: est(1, inflate),
        delta_t: est(2, inflate),
        y_max,
        kn0: est(3, 1.0),
        fr0: est(4, inflate),
        delta_t_fr0: est(5, inflate),
        fit_chi2_dof: chi2_dof,
    })
}

/// Assumption text describing [`shape`], shared by the stages that use it.
pub fn shape_assumption() -> String {
    format!(
        "Temperature shape (sec. 2.5): every quantity is computed from the profile averaged over all batches, its \
         error the jackknife over batches (recomputed with each batch left out), so correlations between bins are \
         carried, not assumed away; for T_0, T''(0) and Kn_0 that is the batch-means error of the quantity itself. \
         T''(0) (2.22) from an even fit T/(gW) = c0 + c1 (y/W)^2 + c2 (y/W)^4 over |y| <= {FIT_HALF_WINDOW} W \
         weighted by the run's bin errors, T''(0) = 2 c1 in units of g/W, T_0 = c0; Delta T (2.21) = \
         (T_max - T_0)/T_0 with T_max the profile folded about y = 0 and averaged into at most {COARSE_HALF_BINS} \
         coarse bins per half, read at the coarse bin where the all-batch profile is largest (negative: the centre \
         is the hottest point, Delta T = 0 in the thesis's convention); Kn_0 = mean local Kn(y) over |y| <= \
         {LAMBDA0_HALF_WINDOW} W; Fr_0 = Kn_0/(2 T_0) (2.25). Errors of the quantities using the fit are scaled by \
         max(1, sqrt(chi2/dof)) of the fit to the all-batch profile. A profile is bimodal when T''(0) > {K_SIGMA} \
         sigma, unimodal when T''(0) < -{K_SIGMA} sigma, otherwise unresolved; the Navier-Stokes limit (2.23) has \
         T''(0) = 0 and so reads as unresolved, not unimodal."
    )
}

/// The labelled theory assumption of the stages comparing with Tij & Santos (2004).
pub fn tij_santos_assumption() -> String {
    format!(
        "Theory curve: RECONSTRUCTION of the Tij & Santos (2004) BGK-type kinetic model (src/theory/tij_santos.rs; their paper's \
         full text was not available), not the paper's own curve. In the thesis's normalisation (2.25)-(2.26) with their \
         lambda_0 = v_0/nu_0, Delta T/Fr_0^2 = A_2^2/(2 beta^2 A_4) (the thesis's A_2'^2/(4 A_4') with v_0^2 = 2 T_0). \
         Compared with d = 2 (disks, the simulated system) and converted to our measured lambda_0 by \
         (lambda_TS/lambda_Maxwell)^2 = 4/pi ({:.3} at e_n = 1); its minimum lies at e_n = {} (d = 2) and {} (d = 3, \
         hard spheres, the trend the thesis quotes). The theory assumes Fr_0 << 1 and Kn_0 << 1.",
        tij_santos::ratio_on_maxwell_lambda(1.0, 2),
        tij_santos::minimum_e(2),
        tij_santos::minimum_e(3)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::stats::batch_means;

    /// Rule 6: when every bin of a batch moves together (perfectly correlated bins), Delta T is
    /// the same in every jackknife sample and its error vanishes, while T_0 carries the common
    /// fluctuation with its batch-means error; combining the bins as independent would get both
    /// wrong.
    #[test]
    fn shape_errors_come_from_batches_not_from_independent_bins() {
        let bins = 40;
        let y: Vec<f64> = (0..bins)
            .map(|i| (i as f64 + 0.5) / bins as f64 - 0.5)
            .collect();
        let eps: Vec<f64> = (0..10)
            .map(|b| if b % 2 == 0 { 0.01 } else { -0.01 })
            .collect();
        let t_batches: Vec<Vec<f64>> = eps
            .iter()
            .map(|e| y.iter().map(|y| (1.0 + e) * (1.0 + y * y)).collect())
            .collect();
        let t: Vec<MeanErr> = (0..bins)
            .map(|i| batch_means(&t_batches.iter().map(|b| b[i]).collect::<Vec<_>>()))
            .collect();
        let kn_batches = vec![vec![0.1; bins]; 10];
        let s = shape_of(
            &y,
            &t,
            &t_batches,
            &kn_batches,
            Estimate::new(0.1, 0.0),
            (1.0, 19.0),
        )
        .unwrap();
        assert!((s.t0.value - 1.0).abs() < 1e-9 && (s.t2.value - 2.0).abs() < 1e-9);
        let common = batch_means(&eps).stderr;
        assert!((s.t0.stderr - common).abs() < 1e-9, "{}", s.t0.stderr);
        // T_max: the outermost coarse bin (two folded bins, y = 0.4625 and 0.4875).
        let expect = (0.4625f64.powi(2) + 0.4875f64.powi(2)) / 2.0;
        assert!(
            (s.delta_t.value - expect).abs() < 1e-9,
            "{}",
            s.delta_t.value
        );
        assert!(s.delta_t.stderr < 1e-12, "{}", s.delta_t.stderr);
        assert!((s.y_max - 0.475).abs() < 1e-12);
        assert!((s.kn0.value - 0.1).abs() < 1e-12 && s.kn0.stderr < 1e-12);
        assert!((s.fr0.value - 0.05).abs() < 1e-3);
        // A noisy centre (T_0 of single batches 0.5 or 1.5, walls fixed): Delta T is that of
        // the all-batch profile T = 1 + 4 y^2, not the batch mean of the ratios (which is biased
        // upwards by 1/T_0 of the cold batches).
        let t_batches: Vec<Vec<f64>> = (0..10)
            .map(|b| {
                let c = if b % 2 == 0 { 0.5 } else { 1.5 };
                y.iter().map(|y| c + (2.0 - c) * 4.0 * y * y).collect()
            })
            .collect();
        let t: Vec<MeanErr> = (0..bins)
            .map(|i| batch_means(&t_batches.iter().map(|b| b[i]).collect::<Vec<_>>()))
            .collect();
        let s = shape_of(
            &y,
            &t,
            &t_batches,
            &kn_batches,
            Estimate::new(0.1, 0.0),
            (1.0, 19.0),
        )
        .unwrap();
        let expect = 4.0 * (0.4625f64.powi(2) + 0.4875f64.powi(2)) / 2.0;
        assert!(
            (s.delta_t.value - expect).abs() < 1e-9,
            "{}",
            s.delta_t.value
        );
        assert!((s.t0.value - 1.0).abs() < 1e-9);
    }

    #[test]
    fn folding_averages_mirror_bins_centre_outwards() {
        let f = coarse_fold(&[1.0, 2.0, 4.0, 3.0], 1);
        assert_eq!(f, vec![3.0, 2.0]);
        // An odd count keeps the centre bin alone; an empty mirror bin is skipped.
        assert_eq!(coarse_fold(&[1.0, 5.0, f64::NAN], 1), vec![5.0, 1.0]);
        assert_eq!(
            coarse_fold(&[1.0, 2.0, 4.0, 3.0, 5.0, 7.0], 2),
            vec![3.5, 4.0]
        );
    }
}
