//! Independent seeds against batch means (rule 6 of the verdict rules: "a family's batch
//! errors are checked against independent seeds, and carry max(1, the measured ratio of seed
//! scatter to batch error)").
//!
//! R replicas of one system differ only in their seed ([`RunConfig::replica`]). Each gives a
//! metric's estimate m_r with the standard error s_r its stage carries, from b_r batches. If
//! the batch errors hold, the seed variance of the replica means, S^2 = sum (m_r - m)^2 /
//! (R - 1), and the mean batch variance of the mean, V = mean s_r^2, estimate the same
//! variance, and
//!
//! F = S^2 / V  ~  F(R - 1, sum (b_r - 1))
//!
//! (Fisher-Snedecor: a ratio of two independent chi-square variables over their degrees of
//! freedom; for equal b, dof (R - 1, R (b - 1))). The true ratio rho = Var(m_r) / E(s_r^2)
//! has the interval [F / q_(1 - a/2), F / q_(a/2)] at level a, q the F quantiles; rho = 1 is
//! consistent when the interval covers it. Where rho > 1 the batch errors are too small: a
//! stage carries them times [`error_inflation`] = sqrt(max(1, rho)).
//!
//! For a state that never becomes steady the replicas are all at the same elapsed time (their
//! transients run to the same maximum), so their ensemble mean is the estimand: the ensemble
//! value at that time, with the seed standard error S / sqrt(R).
//!
//! The replicas' configurations are built here ([`replica`], [`replica_runs`]) from a stage's
//! own configuration, so that every stage asking for replicas of one system (the `seeds` and
//! `conv` stages) plans the same runs, replica 0 being the stage's own cached run.

use anyhow::{bail, Result};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor, Normal};

use super::multiplicity::{alpha_of, Significance};
use super::spec::{Kind, Point, Spec};
use super::{Estimate, Key, Outcome, RunSet, Test};
use crate::scenes::RunConfig;

/// One replica's estimate of a metric: its value, the standard error its stage carries, and
/// the number of batches (or blocks, or jackknife samples) that error is from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ReplicaValue {
    /// The estimate.
    pub value: f64,
    /// Its standard error.
    pub stderr: f64,
    /// Batches the error is from (its degrees of freedom are `batches - 1`).
    pub batches: usize,
}

/// Seed variance of the replica means over their mean batch variance, with its F interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeedRatio {
    /// Replicas used (those with a finite value and error).
    pub replicas: usize,
    /// Ensemble mean over the replicas, with the seed standard error S / sqrt(R).
    pub ensemble: Estimate,
    /// Mean batch standard error of one replica, sqrt(mean s_r^2).
    pub batch_stderr: f64,
    /// F = S^2 / mean s_r^2.
    pub ratio: f64,
    /// Degrees of freedom (R - 1, sum (b_r - 1)).
    pub dof: (f64, f64),
    /// Interval of the true ratio at the level of a two-sided k-sigma test.
    pub interval: (f64, f64),
    /// Two-sided p-value of F under rho = 1.
    pub p: f64,
    /// The k of that level.
    pub k: f64,
}

/// The error of a batch-means standard error once a measured seed ratio is carried:
/// sqrt(max(1, ratio)). A ratio below 1 leaves the error as it is (batch errors are not
/// shrunk by a small replica count's chance low scatter).
pub fn error_inflation(ratio: f64) -> f64 {
    ratio.max(1.0).sqrt()
}

/// [`SeedRatio`] of `values` with the interval at the level of a two-sided `k`-sigma test
/// (alpha = 2 (1 - Phi(k))). Replicas without a finite value, a positive finite error and at
/// least 2 batches are left out; at least 2 must remain.
pub fn seed_ratio(values: &[ReplicaValue], k: f64) -> Result<SeedRatio> {
    let ok: Vec<&ReplicaValue> = values
        .iter()
        .filter(|v| v.value.is_finite() && v.stderr.is_finite() && v.stderr > 0.0 && v.batches >= 2)
        .collect();
    if ok.len() < 2 {
        bail!(
            "seed ratio: {} of {} replicas have a finite value and batch error; at least 2 needed",
            ok.len(),
            values.len()
        );
    }
    let r = ok.len() as f64;
    let means: Vec<f64> = ok.iter().map(|v| v.value).collect();
    let ensemble = Estimate::from_samples(&means);
    let s2 = ensemble.stderr.powi(2) * r;
    let v = ok.iter().map(|v| v.stderr.powi(2)).sum::<f64>() / r;
    let ratio = s2 / v;
    let dof = (
        r - 1.0,
        ok.iter().map(|v| v.batches as f64 - 1.0).sum::<f64>(),
    );
    let f = FisherSnedecor::new(dof.0, dof.1)?;
    let alpha = alpha_of(k);
    let (q_lo, q_hi) = (f.inverse_cdf(alpha / 2.0), f.inverse_cdf(1.0 - alpha / 2.0));
    let tail = f.cdf(ratio);
    Ok(SeedRatio {
        replicas: ok.len(),
        ensemble,
        batch_stderr: v.sqrt(),
        ratio,
        dof,
        interval: (ratio / q_hi, ratio / q_lo),
        p: (2.0 * tail.min(1.0 - tail)).min(1.0),
        k,
    })
}

impl SeedRatio {
    /// Whether the interval covers 1 (the batch errors hold).
    pub fn consistent(&self) -> bool {
        self.interval.0 <= 1.0 && 1.0 <= self.interval.1
    }

    /// The ratio as an estimate: its standard error is the large-sample one of a ratio of two
    /// variances with these dof, F sqrt(2 / d1 + 2 / d2) (for display; the test uses the F
    /// quantiles).
    pub fn estimate(&self) -> Estimate {
        let rel = (2.0 / self.dof.0 + 2.0 / self.dof.1).sqrt();
        Estimate::new(self.ratio, self.ratio * rel)
    }

    /// The test "the ratio is consistent with 1": reproduced when the interval covers 1, not
    /// reproduced when it excludes it, with the significance of that refutation (the p-value
    /// as a normal z) so that it enters its claim's Holm family (rule 5).
    pub fn test(&self, what: &str) -> Test {
        let outcome = if self.consistent() {
            Outcome::Reproduced
        } else {
            Outcome::NotReproduced
        };
        let z = Normal::standard().inverse_cdf(1.0 - self.p / 2.0);
        let (lo, hi) = self.interval;
        Test::new(
            outcome,
            format!(
                "{what}: seed variance of {} replica means over their mean batch variance of the mean, F = S^2 / mean s_r^2 ~ F({}, {}) when the batch errors hold; consistent with 1 when 1 lies in the ratio's interval at the level of a two-sided {}-sigma test, [F / q_hi, F / q_lo] (F quantiles, statrs).",
                self.replicas,
                self.dof.0,
                self.dof.1,
                self.k
            ),
        )
        .deciding(format!("{what}: seed / batch variance ratio"), self.estimate())
        .threshold(format!(
            "1 inside [{}, {}]",
            super::fmt_sig(lo, 2),
            super::fmt_sig(hi, 2)
        ))
        .significance(Significance::new(z.max(-1e3), self.k, 1))
    }
}

/// Rule 6's check of a family's batch errors against its seeds (R1-R7's "batch errors hold",
/// K1-K3's "batch errors match the seed scatter"): [`seed_ratio`] of `values` and its
/// [`SeedRatio::test`], recording the replicas (value and error as a point each, batch
/// counts in [`Kind::SeedRatio`]) so that [`Spec::replay`] runs both again.
pub fn judged(values: &[ReplicaValue], k: f64, what: &str) -> Result<(SeedRatio, Test)> {
    let ratio = seed_ratio(values, k)?;
    let spec = Spec {
        kind: Kind::SeedRatio {
            batches: values.iter().map(|v| v.batches).collect(),
        },
        k,
        curves: vec![values
            .iter()
            .enumerate()
            .map(|(i, v)| Point {
                x: i as f64,
                y: Estimate::new(v.value, v.stderr),
                at: format!("replica {i}"),
            })
            .collect()],
        negated: false,
        outcome: None,
    };
    Ok((ratio, ratio.test(what).recorded(spec, true)))
}

/// [`judged`] again on the replicas a spec records (inconclusive, saying why, where too few
/// of them have a finite value and error).
pub(crate) fn replay(spec: &Spec, batches: &[usize]) -> Test {
    let values: Vec<ReplicaValue> = spec
        .curves
        .first()
        .into_iter()
        .flatten()
        .zip(batches)
        .map(|(p, &batches)| ReplicaValue {
            value: p.y.value,
            stderr: p.y.stderr,
            batches,
        })
        .collect();
    match judged(&values, spec.k, "replayed") {
        Ok((_, t)) => t,
        Err(e) => Test::new(Outcome::Inconclusive, format!("replayed: {e:#}")),
    }
}

/// Replica `r` of `base`: the same system with its own seed (replica 0 is `base`).
pub fn replica(base: &RunConfig, r: usize) -> RunConfig {
    RunConfig {
        replica: r,
        ..base.clone()
    }
}

/// Replicas 0..count of `base`, keyed `key` with `replica = r`. Replica 0 is `base` itself,
/// so it is the cache entry of the stage that built `base`.
pub fn replica_runs(key: &Key, base: &RunConfig, count: usize) -> RunSet {
    let mut set = RunSet::new();
    for r in 0..count {
        set.push(key.clone().with("replica", r as f64), replica(base, r));
    }
    set
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// A standard normal variate (Box-Muller).
    fn normal(rng: &mut ChaCha8Rng) -> f64 {
        let (u, v): (f64, f64) = (rng.random(), rng.random());
        (-2.0 * (1.0 - u).ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }

    /// R replicas of b iid unit-variance batch values each, every replica mean shifted by an
    /// extra normal offset of variance (rho - 1) / b, so the true seed / batch ratio is rho.
    fn replicas(rng: &mut ChaCha8Rng, r: usize, b: usize, rho: f64) -> Vec<ReplicaValue> {
        (0..r)
            .map(|_| {
                let offset = normal(rng) * ((rho - 1.0) / b as f64).sqrt();
                let x: Vec<f64> = (0..b).map(|_| normal(rng) + offset).collect();
                let e = Estimate::from_samples(&x);
                ReplicaValue {
                    value: e.value,
                    stderr: e.stderr,
                    batches: b,
                }
            })
            .collect()
    }

    /// Share of `trials` sets of replicas at true ratio rho whose interval excludes 1.
    fn rejection_rate(rho: f64, trials: usize) -> f64 {
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        let rejected = (0..trials)
            .filter(|_| {
                !seed_ratio(&replicas(&mut rng, 6, 20, rho), 2.0)
                    .unwrap()
                    .consistent()
            })
            .count();
        rejected as f64 / trials as f64
    }

    /// The F test's rejection probability at true ratio rho: P(F > q_hi / rho) + P(F < q_lo /
    /// rho), F ~ F(5, 114) (6 replicas of 20 batches), two-sided 2-sigma level.
    fn power(rho: f64) -> f64 {
        let f = FisherSnedecor::new(5.0, 114.0).unwrap();
        let a = alpha_of(2.0);
        let (lo, hi) = (f.inverse_cdf(a / 2.0), f.inverse_cdf(1.0 - a / 2.0));
        1.0 - f.cdf(hi / rho) + f.cdf(lo / rho)
    }

    /// With iid batches (rho = 1) the interval covers 1 in 1 - alpha = 95.4 % of 4000 trials;
    /// with the replica means' scatter inflated to rho = 6 it excludes 1 as often as the F
    /// distribution says (about 80 %, the power the issue quotes for 6 seeds near rho = 2.3 at
    /// a one-sided level). Tolerance: 4 binomial standard errors of a rate over 4000 trials,
    /// sqrt(p (1 - p) / 4000) <= 0.008, so 0.032: a wrong dof or quantile moves the rate by
    /// more (a normal instead of an F quantile, or dof R b instead of R (b - 1), shift it by
    /// 0.01-0.05 at rho = 1 and more at rho = 6).
    #[test]
    fn f_interval_covers_one_for_iid_replicas_and_excludes_it_for_inflated_scatter() {
        let trials = 4000;
        let tol = 4.0 * (0.25f64 / trials as f64).sqrt();
        let iid = rejection_rate(1.0, trials);
        assert!(
            (iid - alpha_of(2.0)).abs() < tol,
            "iid rejection rate {iid}"
        );
        let inflated = rejection_rate(6.0, trials);
        assert!(
            (inflated - power(6.0)).abs() < tol && inflated > 0.5,
            "rho = 6 rejection rate {inflated}, F power {}",
            power(6.0)
        );
    }

    /// One set of replicas: the ratio is S^2 / mean s^2 by hand, and the interval brackets it.
    #[test]
    fn ratio_of_hand_computed_replicas() {
        let v = |value| ReplicaValue {
            value,
            stderr: 1.0,
            batches: 10,
        };
        let s = seed_ratio(&[v(1.0), v(3.0), v(2.0)], 2.0).unwrap();
        assert!((s.ratio - 1.0).abs() < 1e-12, "S^2 = 1, mean s^2 = 1");
        assert_eq!(s.dof, (2.0, 27.0));
        assert!(s.interval.0 < 1.0 && s.interval.1 > 1.0 && s.consistent());
        assert!((s.ensemble.value - 2.0).abs() < 1e-12);
        assert!(
            seed_ratio(&[v(1.0)], 2.0).is_err(),
            "one replica has no scatter"
        );
    }

    /// The inflation of an error is sqrt(max(1, ratio)): a ratio below 1 does not shrink it.
    #[test]
    fn error_inflation_never_shrinks() {
        assert_eq!(error_inflation(0.3), 1.0);
        assert_eq!(error_inflation(4.0), 2.0);
    }
}
