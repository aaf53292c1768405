//! The temperature-shape analysis of sec. 2.5 of the thesis, one estimator for every stage
//! that judges it (`fig2_14` to `fig2_19`, `conv`):
//!
//! * T''(0) (2.22): weighted even fit T/(gW) = c_0 + c_1 (y/W)^2 + c_2 (y/W)^4 over the
//!   centreline window |y| <= W/4 ([`FIT_HALF_WINDOW`]), weights 1/sigma^2 of the bin
//!   batch-means errors, coefficient covariance scaled by max(1, chi^2/dof) so that a poor fit
//!   widens the error; T''(0) = 2 c_1 in units of g/W (d^2 (T/gW)/d(y/W)^2), T_0 = c_0.
//! * Delta T (2.21) = (T_max - T_0)/T_0 with T_max the largest value of the profile
//!   symmetrised about y = 0 and averaged into at most [`COARSE_HALF_BINS`] coarse bins per
//!   half-channel (coarse bins keep the noise-driven upward bias of a maximum small). It is
//!   negative when the centre is the hottest point, i.e. Delta T = 0 in the thesis's
//!   convention within the errors.
//! * lambda_0 and Kn_0 = lambda_0/W: the local Kn(y) averaged over |y| <= W/20
//!   ([`LAMBDA0_HALF_WINDOW`]); Fr_0 = Kn_0/(2 T_0) (2.25), T_0 in units of gW.
//! * bimodality (a local minimum of T at y = 0, (2.22)) is resolved when T''(0) > 0 beyond
//!   [`K_SIGMA`] standard errors; a resolved T''(0) < 0 is a unimodal (centre-maximum)
//!   profile; otherwise the shape is unresolved.

use anyhow::{Context, Result};
use serde::Serialize;

use super::channel::ChannelStats;
use super::{round_sig, Estimate, Outcome};
use crate::observe::stats::{polyfit_even, MeanErr};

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
    /// chi^2/dof of the even fit.
    pub fit_chi2_dof: f64,
}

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

/// Value and error rounded for snapshot metrics (3 and 2 significant figures).
pub fn rnd(e: Estimate) -> Estimate {
    Estimate::new(round_sig(e.value, 3), round_sig(e.stderr, 2))
}

fn est(m: MeanErr) -> Estimate {
    Estimate::new(m.mean, m.stderr)
}

/// Mean of bin estimates (errors combined as independent).
fn mean_of(v: &[Estimate]) -> Estimate {
    let n = v.len() as f64;
    let value = v.iter().map(|e| e.value).sum::<f64>() / n;
    let var = v.iter().map(|e| e.stderr * e.stderr).sum::<f64>();
    Estimate::new(value, var.sqrt() / n)
}

/// The profile folded about y = 0: (|y|/W, mean of the two mirror bins), centre outwards.
pub fn symmetrised(y: &[f64], v: &[MeanErr]) -> Vec<(f64, Estimate)> {
    let m = v.len();
    (m / 2..m)
        .map(|i| {
            let j = m - 1 - i;
            let pair = if i == j {
                vec![est(v[i])]
            } else {
                vec![est(v[i]), est(v[j])]
            };
            (y[i].abs(), mean_of(&pair))
        })
        .filter(|(_, e)| e.value.is_finite() && e.stderr.is_finite())
        .collect()
}

/// Sec. 2.5.1 shape analysis of one run (module documentation).
pub fn shape(s: &ChannelStats) -> Result<Shape> {
    let pr = &s.profiles;
    let (mut x, mut t, mut w) = (Vec::new(), Vec::new(), Vec::new());
    for (&y, m) in pr.y.iter().zip(&pr.t) {
        if y.abs() <= FIT_HALF_WINDOW && m.mean.is_finite() && m.stderr > 0.0 {
            x.push(y);
            t.push(m.mean);
            w.push(1.0 / (m.stderr * m.stderr));
        }
    }
    let fit = polyfit_even(&x, &t, Some(&w), FIT_HALF_DEGREE)
        .with_context(|| format!("T''(0) fit of {}", s.label()))?;
    let chi2_dof = if fit.dof > 0 {
        fit.chi2 / fit.dof as f64
    } else {
        f64::NAN
    };
    let inflate = if chi2_dof.is_finite() {
        chi2_dof.max(1.0).sqrt()
    } else {
        1.0
    };
    let c0 = fit.deriv_with_err(0.0, 0);
    let c2 = fit.deriv_with_err(0.0, 2);
    let t0 = Estimate::new(c0.mean, c0.stderr * inflate);
    let t2 = Estimate::new(c2.mean, c2.stderr * inflate);

    let half = symmetrised(&pr.y, &pr.t);
    let group = half.len().div_ceil(COARSE_HALF_BINS).max(1);
    let coarse: Vec<(f64, Estimate)> = half
        .chunks(group)
        .map(|c| {
            let ys = c.iter().map(|p| p.0).sum::<f64>() / c.len() as f64;
            let vs: Vec<Estimate> = c.iter().map(|p| p.1).collect();
            (ys, mean_of(&vs))
        })
        .collect();
    let (y_max, t_max) = coarse
        .iter()
        .copied()
        .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
        .context("empty temperature profile")?;
    let delta_t = t_max.ratio(t0).minus(Estimate::new(1.0, 0.0));

    let kn_prof = s.kn_profile();
    let bin_half = 0.5 / pr.y.len() as f64;
    let central: Vec<Estimate> =
        pr.y.iter()
            .zip(kn_prof)
            .filter(|(y, m)| y.abs() <= LAMBDA0_HALF_WINDOW.max(bin_half) && m.mean.is_finite())
            .map(|(_, m)| est(*m))
            .collect();
    let kn0 = mean_of(&central);
    let fr0 = kn0.ratio(t0).scale(0.5);
    Ok(Shape {
        kn: s.kn(),
        t0,
        t2,
        delta_t,
        y_max,
        kn0,
        fr0,
        fit_chi2_dof: chi2_dof,
    })
}

/// Assumption text describing [`shape`], shared by the stages that use it.
pub fn shape_assumption() -> String {
    format!(
        "T''(0) (2.22): weighted even fit T/(gW) = c0 + c1 (y/W)^2 + c2 (y/W)^4 over |y| <= {FIT_HALF_WINDOW} W \
         (covariance scaled by max(1, chi2/dof)); T''(0) = 2 c1 in units of g/W, T_0 = c0. Delta T (2.21) = \
         (T_max - T_0)/T_0 with T_max the largest value of the profile folded about y = 0 and averaged into at \
         most {COARSE_HALF_BINS} coarse bins per half (negative: the centre is the hottest point, Delta T = 0 in \
         the thesis's convention). A profile is bimodal when T''(0) > {K_SIGMA} sigma, unimodal when \
         T''(0) < -{K_SIGMA} sigma, otherwise unresolved; the Navier-Stokes limit (2.23) has T''(0) = 0 and so \
         reads as unresolved, not unimodal. lambda_0 = W x mean local Kn(y) over |y| <= {LAMBDA0_HALF_WINDOW} W \
         (flight-length lambda of the shared channel analysis); Fr_0 = Kn_0/(2 T_0) (2.25)."
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(mean: f64, stderr: f64) -> MeanErr {
        MeanErr {
            mean,
            stderr,
            n: 10,
        }
    }

    #[test]
    fn folding_averages_mirror_bins_centre_outwards() {
        // Four bins at y = -0.375 .. 0.375: the fold pairs (1, 2) then (0, 3), errors of a mean
        // of two independent values (sqrt(2) e / 2).
        let y = [-0.375, -0.125, 0.125, 0.375];
        let v = [m(1.0, 0.2), m(2.0, 0.2), m(4.0, 0.2), m(3.0, 0.2)];
        let f = symmetrised(&y, &v);
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].0, 0.125);
        assert!((f[0].1.value - 3.0).abs() < 1e-12 && (f[1].1.value - 2.0).abs() < 1e-12);
        assert!((f[0].1.stderr - 0.2 / 2f64.sqrt()).abs() < 1e-12);
        // An odd count keeps the centre bin alone.
        let f = symmetrised(
            &[-0.25, 0.0, 0.25],
            &[m(1.0, 0.1), m(5.0, 0.1), m(3.0, 0.1)],
        );
        assert_eq!((f[0].0, f[0].1.value), (0.0, 5.0));
        assert!((f[1].1.value - 2.0).abs() < 1e-12);
    }
}
