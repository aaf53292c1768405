//! Rule 5 of the verdict rules, once for every level: a part refuted by any of m points,
//! steps or pairs uses Bonferroni for its outcome (Holm's first step) and Holm for its row
//! labels; a claim is refuted only when a refutation survives Holm over all the refutable
//! tests of all its parts.
//!
//! Every level shares one nominal level: a two-sided k-sigma test has alpha = 2 (1 - Phi(k))
//! (4.55 % at k = 2). A refutation `z` standard errors beyond the line between holding and not
//! has the two-sided p-value 2 (1 - Phi(z)), so that "refuted at k" is "p <= alpha".
//!
//! Tests without a p-value (exact counts, arg-max locations on a grid, count bounds: numbers
//! without an error bar) enter a family as exact refutations, p = 0: they survive any
//! correction, as an exact number cannot be refuted by chance. A test that does not record its
//! significance but is refuted enters the same way ([`Significance::exact`]).

use serde::{Deserialize, Serialize};
use statrs::distribution::{Continuous, ContinuousCDF, Normal, StudentsT};

/// The nominal two-sided level of a k-sigma test: alpha = 2 (1 - Phi(k)).
pub fn alpha_of(k: f64) -> f64 {
    2.0 * (1.0 - Normal::standard().cdf(k))
}

/// Two-sided p-value of a refutation `z` standard errors beyond its line, 2 (1 - Phi(z)),
/// capped at 1 (a value on the claimed side has p = 1).
pub fn p_of(z: f64) -> f64 {
    if z.is_nan() {
        return 1.0;
    }
    (2.0 * (1.0 - Normal::standard().cdf(z))).min(1.0)
}

/// Two-sided p-value of a refutation `z` standard errors beyond its line when the error has
/// `dof` degrees of freedom: 2 (1 - T_dof(z)); [`p_of`] without them.
pub fn p_of_t(z: f64, dof: Option<f64>) -> f64 {
    match dof {
        Some(d) if d.is_finite() && d > 0.0 && !z.is_nan() => {
            let t = StudentsT::new(0.0, 1.0, d).expect("positive degrees of freedom");
            (2.0 * t.sf(z)).min(1.0)
        }
        _ => p_of(z),
    }
}

/// The normal deviate with the same tail probability as a t statistic `z` of `dof` degrees
/// of freedom: Phi^-1(T_dof(z)), so that comparing it with a normal threshold k is the t test
/// at k's level (rule 6); `z` itself without a dof.
pub fn normal_equivalent(z: f64, dof: Option<f64>) -> f64 {
    match dof {
        Some(d) if d.is_finite() && d > 0.0 && z.is_finite() && z != 0.0 => {
            let t = StudentsT::new(0.0, 1.0, d).expect("positive degrees of freedom");
            let tail = t.sf(z.abs());
            z.signum() * (-Normal::standard().inverse_cdf(tail)).max(0.0)
        }
        _ => z,
    }
}

/// Bonferroni-corrected threshold for m simultaneous tests at the family-wise level of one
/// two-sided k-sigma test: alpha = 2 (1 - Phi(k)), k_m = Phi^-1(1 - alpha / (2 m)). For
/// k = 2: 2.00 at m = 1, 2.61 at m = 5, 2.89 at m = 12.
pub fn k_family(k: f64, m: usize) -> f64 {
    if m <= 1 {
        return k;
    }
    Normal::standard().inverse_cdf(1.0 - alpha_of(k) / (2.0 * m as f64))
}

/// The threshold, in standard errors, of a two-sided test at the level of a k-sigma normal
/// test (alpha = 2 (1 - Phi(k))) when the standard error has `dof` degrees of freedom: the
/// Student-t quantile t_{1 - alpha / 2, dof}; k itself without a dof (or an infinite one).
/// Rule 6: batch means have blocks - 1, seeds and jackknife n - 1, differences of two runs the
/// Welch-Satterthwaite dof ([`welch_dof`]). At k = 2: 2.14 with 19 dof, about 2.9 with 4.
pub fn k_t(k: f64, dof: Option<f64>) -> f64 {
    k_family_t(k, 1, dof)
}

/// [`k_family`] with a t quantile of `dof` degrees of freedom ([`k_t`]).
pub fn k_family_t(k: f64, m: usize, dof: Option<f64>) -> f64 {
    match dof {
        Some(d) if d.is_finite() && d > 0.0 => {
            t_upper_quantile(alpha_of(k) / (2.0 * m.max(1) as f64), d)
        }
        _ => k_family(k, m),
    }
}

/// The Student-t quantile x with upper tail P(T > x) = `tail` at `dof` degrees of freedom
/// (0 < tail < 1/2). Newton's method on the t distribution's survival function from the
/// Cornish-Fisher expansion about the normal quantile (Abramowitz & Stegun 26.7.5), to a
/// relative 1e-12; statrs's own inverse is slow and, at non-integer dof, can fail to converge.
fn t_upper_quantile(tail: f64, dof: f64) -> f64 {
    let z = Normal::standard().inverse_cdf(1.0 - tail);
    if dof > 1e7 {
        return z;
    }
    let t = StudentsT::new(0.0, 1.0, dof).expect("positive degrees of freedom");
    let (z3, z5) = (z.powi(3), z.powi(5));
    let mut x = z + (z3 + z) / (4.0 * dof) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * dof * dof);
    for _ in 0..50 {
        let f = t.pdf(x);
        if !(f > 0.0 && x.is_finite()) {
            break;
        }
        let step = (t.sf(x) - tail) / f;
        x += step;
        if step.abs() <= 1e-12 * x.abs() {
            break;
        }
    }
    x
}

/// Welch-Satterthwaite degrees of freedom of the difference of two estimates with standard
/// errors `sa`, `sb` and dofs `da`, `db`: (sa^2 + sb^2)^2 / (sa^4 / da + sb^4 / db).
pub fn welch_dof(sa: f64, da: f64, sb: f64, db: f64) -> f64 {
    let (va, vb) = (sa * sa, sb * sb);
    (va + vb).powi(2) / (va * va / da + vb * vb / db)
}

/// The significance of a test's refutation: how far its estimate lies against the claim, the
/// p-value of that, the test's own k and the number of tests its refutation was corrected
/// for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Significance {
    /// Distance beyond the line between holding and not, in standard errors (positive: against
    /// the claim; infinite for an exact refutation).
    pub z: f64,
    /// Its two-sided p-value, uncorrected ([`p_of`]).
    pub p: f64,
    /// The uncorrected threshold k of the test (its level is [`alpha_of`]).
    pub k: f64,
    /// Number of tests the refutation is corrected for (1: a single test).
    pub family: usize,
    /// Degrees of freedom of the error behind `z` (rule 6); None: a normal quantile.
    #[serde(default)]
    pub dof: Option<f64>,
}

impl Significance {
    /// A refutation `z` standard errors against the claim, of a k-sigma test corrected for
    /// `family` tests.
    pub fn new(z: f64, k: f64, family: usize) -> Significance {
        Significance {
            z,
            p: p_of(z),
            k,
            family: family.max(1),
            dof: None,
        }
    }

    /// The same refutation with its error's degrees of freedom: a t p-value and threshold.
    pub fn with_dof(self, dof: Option<f64>) -> Significance {
        Significance {
            p: p_of_t(self.z, dof),
            dof,
            ..self
        }
    }

    /// An exact refutation (no error bar): p = 0, survives any correction.
    pub fn exact(k: f64) -> Significance {
        Significance {
            z: f64::INFINITY,
            p: 0.0,
            k,
            family: 1,
            dof: None,
        }
    }

    /// The test's nominal level.
    pub fn alpha(&self) -> f64 {
        alpha_of(self.k)
    }

    /// Bonferroni-adjusted p-value, min(1, p x family).
    pub fn adjusted(&self) -> f64 {
        (self.p * self.family as f64).min(1.0)
    }

    /// The refutation threshold in standard errors after the test's own correction.
    pub fn k_refute(&self) -> f64 {
        k_family_t(self.k, self.family, self.dof)
    }
}

/// Holm's step-down procedure over `m` tests of which `candidates` (index, adjusted p-value,
/// nominal level) are the refuted ones (the others count in m and are never rejected). Sorted
/// by p, the j-th smallest (from 0) is rejected while p_(j) <= alpha / (m - j); the first that
/// is not stops it. Returns the indices that survive.
pub fn holm(m: usize, candidates: &[(usize, f64, f64)]) -> Vec<usize> {
    let mut sorted: Vec<&(usize, f64, f64)> = candidates.iter().collect();
    sorted.sort_by(|a, b| a.1.total_cmp(&b.1));
    let m = m.max(candidates.len());
    let mut kept = Vec::new();
    for (j, &&(i, p, alpha)) in sorted.iter().enumerate() {
        if p <= alpha / (m - j) as f64 {
            kept.push(i);
        } else {
            break;
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The level of a 2-sigma test is 4.55 %, and a refutation exactly at k has p = alpha.
    #[test]
    fn levels_and_p_values_agree_with_k() {
        assert!((alpha_of(2.0) - 0.0455).abs() < 1e-4);
        assert!((p_of(2.0) - alpha_of(2.0)).abs() < 1e-12);
        assert_eq!(p_of(-1.0), 1.0);
        assert!((k_family(2.0, 12) - 2.895).abs() < 1e-3);
        let s = Significance::new(2.73, 2.0, 12);
        assert!(
            s.adjusted() > s.alpha(),
            "2.73 sigma among 12 does not survive"
        );
        assert!(Significance::new(2.95, 2.0, 12).adjusted() < s.alpha());
    }

    /// Rule 6: the t quantile at the 2-sigma level is wider with few batches (19 dof: 2.14;
    /// 4 dof: about 2.9), tends to k with many, and Welch's dof of two equal errors of 9 dof each
    /// is 18.
    #[test]
    fn t_quantiles_keep_the_level_of_k_sigma() {
        assert!(
            (k_t(2.0, Some(19.0)) - 2.140).abs() < 0.005,
            "{}",
            k_t(2.0, Some(19.0))
        );
        assert!(
            (k_t(2.0, Some(4.0)) - 2.87).abs() < 0.05,
            "{}",
            k_t(2.0, Some(4.0))
        );
        assert!((k_t(2.0, Some(1e6)) - 2.0).abs() < 1e-3);
        assert_eq!(k_t(2.0, None), 2.0);
        assert!(k_family_t(2.0, 80, Some(19.0)) > k_family(2.0, 80) + 0.3);
        assert!((welch_dof(1.0, 9.0, 1.0, 9.0) - 18.0).abs() < 1e-12);
    }

    /// The t quantile inverts the t survival function to 1e-9 in the tail, at the fractional
    /// degrees of freedom Welch's formula gives and at the tails of families of up to 80 bins
    /// (statrs's own inverse is slow there); the 80-bin family threshold at k = 2 is 4.13 at
    /// 19 dof and 5.19 at 9 (issue 29's figures, to 0.01).
    #[test]
    fn t_quantiles_invert_the_tail_at_fractional_dof() {
        for dof in [1.5, 4.0, 7.3, 24.4, 76.0, 1e5] {
            let t = StudentsT::new(0.0, 1.0, dof).unwrap();
            for tail in [0.2, 0.0228, 1e-3, 1.4e-4, 1e-6] {
                let x = t_upper_quantile(tail, dof);
                assert!(
                    ((t.sf(x) - tail) / tail).abs() < 1e-9,
                    "dof {dof}, tail {tail}: x {x}, sf {}",
                    t.sf(x)
                );
            }
        }
        // The normal deviate of a t statistic's tail: the 2-sigma t quantile at 19 dof maps
        // back to 2 (to 1e-9), either sign, and without a dof z is unchanged.
        let t19 = k_t(2.0, Some(19.0));
        assert!((normal_equivalent(t19, Some(19.0)) - 2.0).abs() < 1e-9);
        assert!((normal_equivalent(-t19, Some(19.0)) + 2.0).abs() < 1e-9);
        assert_eq!(normal_equivalent(2.5, None), 2.5);
        assert!((k_family_t(2.0, 80, Some(19.0)) - 4.13).abs() < 0.01);
        assert!((k_family_t(2.0, 80, Some(9.0)) - 5.19).abs() < 0.01);
    }

    /// Holm: with m = 3 at alpha = 0.05, p = 0.01 survives (<= 0.0167), then 0.03 is compared
    /// with 0.025 and stops the procedure, so 0.04 does not survive either.
    #[test]
    fn holm_steps_down_and_stops_at_the_first_failure() {
        let c = [(0, 0.03, 0.05), (1, 0.01, 0.05), (2, 0.04, 0.05)];
        assert_eq!(holm(3, &c), vec![1]);
        assert_eq!(holm(3, &[(0, 0.01, 0.05), (1, 0.02, 0.05)]), vec![0, 1]);
        assert_eq!(holm(22, &[(0, 0.01, 0.0455)]), Vec::<usize>::new());
        assert_eq!(
            holm(22, &[(0, 0.0, 0.0455)]),
            vec![0],
            "exact refutations survive"
        );
    }
}
