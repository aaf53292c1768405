//! Validation stage `seeds` (not in the thesis): independent seeds of the systems whose
//! verdicts lean on batch-means errors, against those errors (issue 29; rule 6 of the verdict
//! rules).
//!
//! Each system is run as `replicas` runs that differ only in their replica index
//! ([`crate::scenes::RunConfig::replica`], so in their seed); replica 0 is the owning stage's
//! own run, built by the same shared constructor, so it is that stage's cache entry and costs
//! nothing here. For every metric the owning stage decides on, the seed variance of the
//! replica means over their mean batch variance of the mean is F-tested against 1
//! ([`crate::analysis::seed_ratio`]); a system's claim is reproduced when every metric's ratio
//! is consistent with 1. A stage can carry max(1, ratio) on its variance
//! ([`crate::analysis::seed_ratio::error_inflation`] on its standard error).

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::replicas::{describe, Metric, Shared, System};
use crate::analysis::relaxation::BLOCKS;
use crate::analysis::seed_ratio::{judged, replica_runs, ReplicaValue, SeedRatio};
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Estimate, Key, Keyed, Needs, RunSet};
use crate::pipeline::{estimated_cpu_seconds, ErrorSource, Profile, Run, Scene, StageOutput};
use crate::scenes::RunConfig;
use crate::thesis::{Outcome, Stage, Verdict};

/// The level of every F interval: that of a two-sided 2-sigma test (4.55 %), the nominal level
/// of every verdict (rule 5).
const K_SIGMA: f64 = 2.0;

/// The `seeds` stage.
pub struct Seeds;

/// One system of the profile block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// Its claim id (one of [`CLAIMS`]).
    pub claim: String,
    /// The stage whose own run is replica 0 (checked by this stage's tests).
    pub shares: String,
    /// How its configuration is built.
    pub system: System,
    /// The metrics its stage decides on.
    pub metrics: Vec<Metric>,
}

/// Profile block of `seeds`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Replicas per system, replica 0 included.
    pub replicas: usize,
    /// The systems run at this profile.
    pub systems: Vec<Entry>,
    /// Claims whose systems only a more expensive profile runs, with the reason and cost, e.g.
    /// `("R8", "paper runs ...")`.
    #[serde(default)]
    pub elsewhere: Vec<(String, String)>,
    #[serde(skip)]
    shared: Option<Shared>,
}

static CLAIMS: [ClaimSpec; 8] = [
    ClaimSpec {
        id: "R1",
        statement: "independent seeds of C2.5's channel (beta_w = -0.95, W/d = 1413.71, e_n = 0.9999): seed variance of Q and U_slip consistent with their batch-means variance",
    },
    ClaimSpec {
        id: "R2",
        statement: "independent seeds of fig2_14's channel (beta_w = 0, W/d = 235.61, e_n = 0.99): seed variance of Delta T and T''(0) consistent with their jackknife variance",
    },
    ClaimSpec {
        id: "R3",
        statement: "independent seeds of the unsteady channel (beta_w = -0.9, W/d = 942.48, e_n = 0.8): seed variance of Q and U_slip consistent with their batch-means variance",
    },
    ClaimSpec {
        id: "R4",
        statement: "independent seeds of the clumping channel of C2.17-C2.19 (W/d = 400, L/d = 294.5, N = 1500, e_n = 0.2): seed variance of Delta T, T_0, Kn_0 and Delta T/Fr_0^2 consistent with their jackknife variance",
    },
    ClaimSpec {
        id: "R5",
        statement: "independent seeds of fig4_01's annulus (nu_av = 0.4, d_w = 75, e_n = 0.6): seed variance of E and of the mean radius consistent with their block and batch variance",
    },
    ClaimSpec {
        id: "R6",
        statement: "independent seeds of fig4_03's annulus (nu_av = 0.05, d_w = 75, e_n = 0.6): seed variance of E and of the mean radius consistent with their block and batch variance",
    },
    ClaimSpec {
        id: "R7",
        statement: "independent seeds of an elastic box of box_eos: seed variance of Z consistent with its batch-means variance",
    },
    ClaimSpec {
        id: "R8",
        statement: "independent seeds of chapter 5's elastic quadrant at L/d_w = 2 (fig5_04): seed variance of E consistent with its block variance",
    },
];

impl Params {
    fn shared(&self) -> &Shared {
        self.shared
            .as_ref()
            .expect("seeds: with_shared fills the shared blocks")
    }

    /// The configuration of replica 0 of `system`: the owning stage's own run.
    pub fn base(&self, system: &System) -> Result<RunConfig> {
        self.shared().base(system)
    }

    /// Every replica of every system, keyed `system = claim, replica = r` (`conv` builds the
    /// same [`replica_runs`] of the same base configurations, so they are computed once).
    pub fn replica_set(&self) -> Result<RunSet> {
        let mut set = RunSet::new();
        for e in &self.systems {
            set.extend(replica_runs(
                &system_key(&e.claim),
                &self.base(&e.system)?,
                self.replicas,
            ));
        }
        Ok(set)
    }
}

fn system_key(claim: &str) -> Key {
    key!(system = claim.to_string())
}

/// One metric's result.
#[derive(Serialize)]
struct MetricResult {
    metric: Metric,
    ensemble: Estimate,
    batch_stderr: f64,
    ratio: f64,
    interval: (f64, f64),
    dof: (f64, f64),
    p: f64,
}

/// One system's result.
#[derive(Serialize)]
struct SystemResult {
    claim: String,
    shares: String,
    n: usize,
    replicas: usize,
    /// Replicas whose E(t) plateau test passed (and whose window was not cut short).
    steady: usize,
    /// Transient of the replicas, collisions per particle (min, max).
    transient_cpp: (f64, f64),
    sample_cpp: f64,
    metrics: Vec<MetricResult>,
}

fn rounded(r: &SeedRatio, m: Metric) -> MetricResult {
    let e = r.ensemble;
    MetricResult {
        metric: m,
        ensemble: Estimate::new(
            crate::analysis::round_sig(e.value, 3),
            crate::analysis::round_sig(e.stderr, 2),
        ),
        batch_stderr: crate::analysis::round_sig(r.batch_stderr, 2),
        ratio: crate::analysis::round_sig(r.ratio, 2),
        interval: (
            crate::analysis::round_sig(r.interval.0, 2),
            crate::analysis::round_sig(r.interval.1, 2),
        ),
        dof: r.dof,
        p: crate::analysis::round_sig(r.p, 2),
    }
}

impl Stage for Seeds {
    type Params = Params;

    fn id(&self) -> &'static str {
        "seeds"
    }

    /// Its numbers are ratios of seed variance to batch variance, not batch means of one window.
    fn errors_from(&self) -> ErrorSource {
        ErrorSource::Seeds
    }

    fn title(&self) -> &'static str {
        "Independent seeds against batch-means errors (engine check)"
    }

    fn scene(&self) -> Scene {
        Scene::Channel2d
    }

    fn claims(&self) -> &'static [ClaimSpec] {
        &CLAIMS
    }

    fn with_shared(&self, mut p: Params, profile: &Profile) -> Result<Params> {
        p.shared = Some(Shared::of(profile)?);
        Ok(p)
    }

    fn runs(&self, p: &Params) -> Result<RunSet> {
        if p.replicas < 2 {
            bail!("seeds: replicas >= 2 needed (a seed variance)");
        }
        for e in &p.systems {
            if !CLAIMS.iter().any(|c| c.id == e.claim) {
                bail!("seeds: unknown claim {}", e.claim);
            }
            if e.metrics.is_empty() {
                bail!("seeds: system {} has no metrics", e.claim);
            }
        }
        p.replica_set()
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut results = Vec::new();
        let mut verdicts = Vec::new();
        for spec in &CLAIMS {
            let Some(e) = p.systems.iter().find(|e| e.claim == spec.id) else {
                let why = p
                    .elsewhere
                    .iter()
                    .find(|(c, _)| c == spec.id)
                    .map_or("not run at this profile".to_string(), |(_, w)| w.clone());
                let mut v = Verdict::new(
                    spec.id,
                    Outcome::Inconclusive,
                    "seed / batch variance ratio",
                    Estimate::new(f64::NAN, f64::NAN),
                )
                .thesis("not a thesis claim: batch errors that hold")
                .criterion("not run at this profile")
                .detail(why.clone());
                v.needs = Some(Needs::Other(why));
                verdicts.push(v);
                continue;
            };
            let reps: Vec<&Run> = (0..p.replicas)
                .map(|r| runs.one(&system_key(&e.claim).with("replica", r as f64)))
                .collect::<Result<_>>()?;
            let steady = reps
                .iter()
                .filter(|r| r.result.transient.plateau_reached)
                .count();
            let cpp: Vec<f64> = reps.iter().map(|r| r.result.transient.cpp).collect();
            let transient = (
                cpp.iter().copied().fold(f64::INFINITY, f64::min),
                cpp.iter().copied().fold(0.0, f64::max),
            );
            let sample_cpp = reps[0].config.length.sample_cpp;
            let mut claim = Claim::new(spec);
            let mut metrics = Vec::new();
            for &m in &e.metrics {
                let values: Vec<ReplicaValue> =
                    reps.iter().map(|r| m.of(r)).collect::<Result<_>>()?;
                let (ratio, test) = judged(&values, K_SIGMA, m.name())
                    .with_context(|| format!("seeds {}: {}", e.claim, m.name()))?;
                claim = claim.part(format!("{} batch errors hold", m.name()), test);
                metrics.push(rounded(&ratio, m));
            }
            let estimand = if steady == reps.len() {
                format!(
                    "every replica steady (E(t) plateau after {}-{} collisions per particle)",
                    fmt_sig(transient.0, 3),
                    fmt_sig(transient.1, 3)
                )
            } else {
                format!(
                    "not steady ({} of {} replicas without an E(t) plateau or with a window cut short): the estimand is the ensemble value at the stated elapsed time, the window from {}-{} to {} collisions per particle more from the start, with the seed standard error",
                    reps.len() - steady,
                    reps.len(),
                    fmt_sig(transient.0, 3),
                    fmt_sig(transient.1, 3),
                    sample_cpp
                )
            };
            let per_metric: Vec<String> = metrics
                .iter()
                .map(|r| {
                    format!(
                        "{}: ensemble {} (seed s.e.), batch s.e. {}, ratio {} in [{}, {}] (dof {}, {})",
                        r.metric.name(),
                        r.ensemble,
                        fmt_sig(r.batch_stderr, 2),
                        fmt_sig(r.ratio, 2),
                        fmt_sig(r.interval.0, 2),
                        fmt_sig(r.interval.1, 2),
                        r.dof.0,
                        r.dof.1
                    )
                })
                .collect();
            let v = claim
                .verdict()
                .thesis("not a thesis claim: batch errors that hold")
                .detail(format!(
                    "{}, {} replicas (replica 0 is {}'s own run); {}; {}",
                    describe(&reps[0].config),
                    reps.len(),
                    e.shares,
                    estimand,
                    per_metric.join("; ")
                ));
            verdicts.push(v);
            results.push(SystemResult {
                claim: e.claim.clone(),
                shares: e.shares.clone(),
                n: reps[0].config.scene.n(),
                replicas: reps.len(),
                steady,
                transient_cpp: transient,
                sample_cpp,
                metrics,
            });
        }
        let added: f64 = p
            .systems
            .iter()
            .map(|e| {
                p.base(&e.system)
                    .map(|c| estimated_cpu_seconds(&c) * (p.replicas - 1) as f64)
            })
            .sum::<Result<f64>>()?;
        let mut out = StageOutput::new(&results)?;
        for v in verdicts {
            out = out.verdict(v);
        }
        Ok(out
            .assume(format!(
                "Replicas differ only in their replica index, so in their seed; replica 0 is the owning stage's own run (the same shared constructor, so the same cache entry). Replicas 1-{} cost at most {} CPU s at the assumed rates (less where the owning stage runs some of them itself: fig4_03 runs its own seeds of the e_n = 0.6 annulus; `grainflow list seeds` gives the runs no other stage plans).",
                p.replicas - 1,
                fmt_sig(added, 2)
            ))
            .assume(format!(
                "Ratio F = S^2 / mean s_r^2 of the seed variance of the replica means over their mean squared standard error, each s_r the error its stage carries (batch means, jackknife over batches, or {BLOCKS} block means of E); F ~ F(R - 1, sum (b_r - 1)) when the errors hold. Interval of the true ratio at the level of a two-sided {K_SIGMA}-sigma test; a system's claim is reproduced when every metric's interval covers 1, refuted when a refutation survives Holm over its metrics. Stages can carry sqrt(max(1, ratio)) on their errors (analysis::seed_ratio::error_inflation)."
            ))
            .assume("With 6 replicas the test resolves only ratios above about 2-3 (its power is about 80 % at a ratio of 6): a ratio consistent with 1 bounds the error inflation by the interval's upper end, it does not show the errors exact.")
            .assume("Where a state never becomes steady (the e_n = 0.8 and e_n = 0.2 channels at quick), every replica runs its transient to the same maximum, so the replicas sample one elapsed time: the estimand is the ensemble value at that time, and the seed standard error is its error."))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::key::RunHash;
    use crate::registry;

    /// Replica 0 of every system is a run its owning stage plans itself (byte-identical
    /// configuration, so one cache entry), at every built-in profile; replicas 1.. are new runs.
    #[test]
    fn replica_zero_is_the_owning_stage_own_run_at_every_profile() {
        for name in ["ci", "quick", "paper"] {
            let profile = Profile::resolve(name).unwrap();
            let p = Seeds
                .with_shared(profile.params("seeds").unwrap(), &profile)
                .unwrap();
            assert!(p.replicas >= 2, "{name}");
            for e in &p.systems {
                let owner = registry::find(&e.shares)
                    .unwrap_or_else(|| panic!("{name} {}: no stage {}", e.claim, e.shares));
                let theirs: Vec<RunHash> = owner
                    .runs_for(&profile)
                    .unwrap()
                    .runs
                    .iter()
                    .map(|(_, c)| RunHash::of(c).unwrap())
                    .collect();
                let base = p.base(&e.system).unwrap();
                assert!(
                    theirs.contains(&RunHash::of(&base).unwrap()),
                    "{name} {}: replica 0 is not a run of {}",
                    e.claim,
                    e.shares
                );
                let one = crate::analysis::seed_ratio::replica(&base, 1);
                assert_ne!(RunHash::of(&one).unwrap(), RunHash::of(&base).unwrap());
            }
        }
    }
}
