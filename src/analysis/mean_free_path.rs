//! The one mean-free-path estimator of chapters 2 and 4 (rule 6 of the verdict rules): the
//! Enskog local mean free path of hard disks,
//!
//! lambda(nu) = 1 / (2 sqrt(2) n d chi(nu)),  n = 4 nu / (pi d^2),
//!
//! with Henderson's contact value chi(nu) = (1 - 7 nu/16) / (1 - nu)^2
//! ([`crate::theory::eos::henderson_g`]), averaged over bins as the thesis's (2.7) averages
//! lambda(y) over the channel width. It follows from kinetic theory, not from the thesis's
//! tables: the Enskog collision frequency of disks is 2 d n chi sqrt(pi T / m) (cross-section
//! 2d, mean relative speed sqrt(pi T / m)), and the mean speed sqrt(pi T / (2 m)) over it is
//! lambda above, independent of T. The thesis does not say how its lambda was obtained, so
//! every Kn compared with its tables is reported, not judged, on this definition.
//!
//! Weighting: in the channel, the unweighted mean over the equal-width bins across W, as (2.7)
//! writes <lambda(y)>_y. In the annulus, the same unweighted mean over the equal-width radial
//! bins across the gap d_w (a line average over r, the annulus's wall-normal coordinate in
//! place of y), not an area-weighted one. Bins holding no particle (lambda infinite) are left
//! out of the mean.

use crate::theory::enskog::{mean_free_path, number_density};
use crate::theory::eos::henderson_g;

/// Henderson's contact value of hard disks at area fraction `nu`, chi = (1 - 7 nu/16)/(1 - nu)^2.
pub fn chi(nu: f64) -> f64 {
    henderson_g(nu)
}

/// The Enskog mean free path of hard disks at area fraction `nu`, in particle diameters:
/// 1 / (2 sqrt(2) n d chi(nu)) with n = 4 nu / (pi d^2) and d = 1
/// ([`crate::theory::enskog::mean_free_path`] at Henderson's chi). Infinite at nu = 0.
pub fn enskog_lambda(nu: f64) -> f64 {
    mean_free_path(number_density(nu, 2), 2, chi(nu))
}

/// Kn (2.7) of one profile: the unweighted mean over bins of the local Enskog lambda
/// ([`enskog_lambda`] of each bin's area fraction), over the length `scale` (W in the channel,
/// d_w in the annulus). Empty bins (nu = 0) and non-finite values are left out; NaN when no bin
/// holds a particle.
pub fn enskog_kn(nu_bins: &[f64], scale: f64) -> f64 {
    let (s, k) = nu_bins
        .iter()
        .filter(|nu| nu.is_finite() && **nu > 0.0)
        .fold((0.0, 0usize), |(s, k), &nu| (s + enskog_lambda(nu), k + 1));
    if k == 0 {
        f64::NAN
    } else {
        s / k as f64 / scale
    }
}

/// The local Kn(y) = lambda(y) / `scale` of each bin (NaN in an empty bin).
pub fn enskog_kn_profile(nu_bins: &[f64], scale: f64) -> Vec<f64> {
    nu_bins
        .iter()
        .map(|&nu| {
            if nu.is_finite() && nu > 0.0 {
                enskog_lambda(nu) / scale
            } else {
                f64::NAN
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Henderson's chi at known area fractions: 1 at nu = 0 (dilute limit), and
    /// (1 - 7/32)/(1/4) = 25/8 at nu = 1/2; the second virial term dchi/dnu = 2 - 7/16 = 25/16
    /// at nu = 0, which gives the disk virial coefficient 25/8 of Z = 1 + 2 nu chi.
    #[test]
    fn henderson_chi_at_known_area_fractions() {
        assert_eq!(chi(0.0), 1.0);
        assert!((chi(0.5) - 25.0 / 8.0).abs() < 1e-12);
        let h = 1e-6;
        assert!(((chi(h) - chi(0.0)) / h - 25.0 / 16.0).abs() < 1e-4);
    }

    /// A uniform gas: every bin at nu gives Kn = lambda(nu) / W in closed form; at nu_av = 0.01
    /// (Table 2.1's density) lambda = pi / (8 sqrt(2) 0.01 chi(0.01)) = 27.34 d, chi(0.01) =
    /// 1.01584; the Boltzmann limit is pi / (8 sqrt 2 nu).
    #[test]
    fn uniform_gas_gives_the_closed_form() {
        let nu = 0.01;
        let closed = PI / (8.0 * 2f64.sqrt() * nu) / ((1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2));
        assert!((enskog_lambda(nu) - closed).abs() < 1e-12);
        assert!((closed - 27.335).abs() < 0.001, "{closed}");
        let kn = enskog_kn(&[nu; 15], 62.83);
        assert!((kn - closed / 62.83).abs() < 1e-12, "{kn}");
        assert!((enskog_lambda(1e-9) * 1e-9 - PI / (8.0 * 2f64.sqrt())).abs() < 1e-6);
    }

    /// (2.7) averages lambda, not nu: a profile half at 0.005 and half at 0.015 gives the mean
    /// of the two lambdas (about 1.5 times lambda at their mean nu = 0.01), and an empty bin is
    /// left out rather than making Kn infinite.
    #[test]
    fn the_bin_average_is_of_lambda_and_skips_empty_bins() {
        let kn = enskog_kn(&[0.005, 0.015, 0.0], 1.0);
        let want = 0.5 * (enskog_lambda(0.005) + enskog_lambda(0.015));
        assert!((kn - want).abs() < 1e-9, "{kn} vs {want}");
        assert!(kn > 1.3 * enskog_lambda(0.01));
        assert!(enskog_kn(&[0.0, f64::NAN], 1.0).is_nan());
        let p = enskog_kn_profile(&[0.01, 0.0], 2.0);
        assert!((p[0] - enskog_lambda(0.01) / 2.0).abs() < 1e-12 && p[1].is_nan());
    }
}
