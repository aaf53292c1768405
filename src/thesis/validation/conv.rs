//! Stage `conv` (not in the thesis): statistical error against run time on the stages' own
//! systems and estimators (issue 30).
//!
//! * K1: Q (2.16) at the C2.5 width (fig2_07's channel, beta_w = -0.95, W/d = 1413.71),
//!   batch means as fig2_07 takes them;
//! * K2: Delta T (2.21) through `analysis::temperature` on fig2_14's channel (W/d = 235.61,
//!   e_n = 0.99), the jackknife over batches fig2_14 and fig2_15 use;
//! * K3: the debiased vortex strength (rule 6) of chapter 5's L/d_w = 2 elastic quadrant
//!   (fig5_04's run).
//!
//! Each is run as seed replicas built by the owning stage's constructor (replica 0 is that
//! stage's own run; `seeds` runs the same replicas, so they are computed once), and judged on
//! three counts: (a) every replica judged again on the first quarter and half of its window
//! ([`crate::pipeline::prefix::truncate`]), the exponent of its error against collisions
//! fitted ([`crate::pipeline::prefix::exponent`]), the replicas' mean exponent within
//! [`SLOPE_TOL`] of -1/2; (b) the seed scatter against the error the stage carries
//! ([`crate::analysis::seed_ratio`], an F test); (c) the other replicas' mean against the
//! stage's own run. K4: each system run once more with a window `longer.factor` times as long
//! (as many times the batches, so a batch is as long), against the replicas' mean at the
//! stage's window: the systematic change of the number with run length. Finite size is not
//! mixed in: every comparison is on one system.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::replicas::{describe, Metric, Shared, System};
use crate::analysis::agreement::{self, in_band};
use crate::analysis::seed_ratio::{judged, replica_runs, ReplicaValue};
use crate::analysis::{fmt_sig, key, round_sig, Claim, ClaimSpec, Estimate, Key, Keyed, RunSet};
use crate::analysis::{Needs, Test};
use crate::pipeline::prefix::{exponent, truncate};
use crate::pipeline::{ErrorSource, Profile, Run, Scene, StageOutput};
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::RunConfig;
use crate::thesis::{Outcome, Stage, Verdict};

/// Fractions of each replica's sampling window judged (the whole last).
const FRACTIONS: [f64; 3] = [0.25, 0.5, 1.0];
/// Allowed deviation of the mean exponent from -1/2: from 5, 10 and 20 batches one replica's
/// slope is uncertain by about 0.25; over 6 replicas their mean by about 0.1, so a band of
/// 0.2 at 2 sigma can be met by stationary errors and is missed by errors that stay flat.
const SLOPE_TOL: f64 = 0.2;
/// Standard errors for the interval tests (the level of every verdict, rule 5).
const K_SIGMA: f64 = 2.0;
/// Combined standard errors within which two estimates of one number agree (c and K4).
const AGREE: f64 = 3.0;

/// The `conv` stage.
pub struct Conv;

/// One checked system of the profile block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Its claim id (K1-K3).
    pub claim: String,
    /// The stage whose own run is replica 0.
    pub shares: String,
    /// How its configuration is built.
    pub system: System,
    /// The number checked, by the estimator its stage uses.
    pub metric: Metric,
    /// Replicas of this system, if not the block's (1: prefixes of the stage's run only).
    #[serde(default)]
    pub replicas: Option<usize>,
}

/// K4's longer runs.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Longer {
    /// Window (and batch count) multiple.
    pub factor: usize,
    /// The checks whose systems get a longer run.
    pub claims: Vec<String>,
}

/// Profile block of `conv`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Replicas per system, replica 0 included.
    pub replicas: usize,
    /// The systems checked at this profile.
    pub checks: Vec<Check>,
    /// K4's longer runs.
    pub longer: Longer,
    /// Claims only a more expensive profile checks, with the reason.
    #[serde(default)]
    pub elsewhere: Vec<(String, String)>,
    #[serde(skip)]
    shared: Option<Shared>,
}

static CLAIMS: [ClaimSpec; 4] = [
    ClaimSpec {
        id: "K1",
        statement: "Q at the C2.5 width (fig2_07's channel, beta_w = -0.95, W/d = 1413.71), batch means: error falls as cost^-1/2, matches the seed scatter, and the stage's run matches its seed replicas",
    },
    ClaimSpec {
        id: "K2",
        statement: "Delta T on fig2_14's channel (W/d = 235.61, e_n = 0.99) by analysis::temperature: error falls as cost^-1/2, matches the seed scatter, and the stage's run matches its seed replicas",
    },
    ClaimSpec {
        id: "K3",
        statement: "the debiased vortex strength of chapter 5's L/d_w = 2 elastic quadrant (fig5_04): error falls as cost^-1/2, matches the seed scatter, and the stage's run matches its seed replicas",
    },
    ClaimSpec {
        id: "K4",
        statement: "each checked number over a window several times longer agrees with its value over the stage's window within 3 combined standard errors (no systematic change with run length)",
    },
];

impl Params {
    fn shared(&self) -> &Shared {
        self.shared
            .as_ref()
            .expect("conv: with_shared fills the shared blocks")
    }

    fn replicas_of(&self, c: &Check) -> usize {
        c.replicas.unwrap_or(self.replicas)
    }

    /// K4's run of a check's system: the base run with a window and batch count
    /// `longer.factor` times its own.
    fn longer_run(&self, c: &Check) -> Result<RunConfig> {
        let mut cfg = self.shared().base(&c.system)?;
        let f = self.longer.factor;
        cfg.length.sample_cpp *= f as f64;
        cfg.length.batches *= f;
        Ok(cfg)
    }
}

fn check_key(claim: &str) -> Key {
    key!(system = claim.to_string())
}

fn longer_key(claim: &str) -> Key {
    key!(longer = claim.to_string())
}

/// One replica's number at each of [`FRACTIONS`] of its window, with the sampling collisions
/// (N x cpp) there, and the exponent fitted to its errors.
struct Prefixed {
    at: Vec<(f64, ReplicaValue)>,
    exponent: Option<Estimate>,
}

fn prefixed(m: Metric, run: &Run) -> Result<Prefixed> {
    let n = run.result.counters.n as f64;
    let window = run.config.length.sample_cpp * (1 + run.extensions) as f64;
    let mut at = Vec::new();
    for &f in &FRACTIONS {
        let r = if f < 1.0 {
            truncate(run, f)
        } else {
            run.clone()
        };
        at.push((n * f * window, m.of(&r)?));
    }
    let points: Vec<(f64, f64, usize)> =
        at.iter().map(|(c, v)| (*c, v.stderr, v.batches)).collect();
    Ok(Prefixed {
        exponent: exponent(&points),
        at,
    })
}

/// One check's result.
#[derive(Serialize)]
struct CheckResult {
    claim: String,
    metric: Metric,
    n: usize,
    replicas: usize,
    /// The stage's own run (replica 0).
    own: Estimate,
    /// Mean exponent of the replicas' errors against collisions.
    exponent: Option<Estimate>,
    /// Seed variance over the mean squared error carried, with its interval.
    ratio: Option<(f64, (f64, f64))>,
    /// Mean relative error at each fraction of the window.
    relative_error: Vec<(f64, f64)>,
}

/// (a): the replicas' mean exponent against -1/2.
fn exponent_test(exps: &[Estimate]) -> (Test, Option<Estimate>) {
    let crit = format!(
        "The exponent of the error against collisions, fitted per replica over 1/4, 1/2 and all of its window and averaged over the replicas, lies within {SLOPE_TOL} of -1/2 with its {K_SIGMA}-sigma interval (wholly outside: not reproduced)."
    );
    let mean = match exps {
        [] => None,
        [one] => Some(*one),
        many => Some(Estimate::from_samples(
            &many.iter().map(|e| e.value).collect::<Vec<_>>(),
        )),
    };
    let Some(e) = mean else {
        return (
            Test::new(Outcome::Inconclusive, crit)
                .needs(Needs::Other("prefixes with errors to fit".into())),
            None,
        );
    };
    let test = in_band(
        crit,
        "mean exponent of the error against collisions",
        e,
        -0.5,
        SLOPE_TOL,
        K_SIGMA,
    )
    .threshold(format!(
        "-0.5 +- {SLOPE_TOL} with its {K_SIGMA}-sigma interval"
    ));
    (test, Some(e))
}

/// (c) and K4: two estimates of one number agree within [`AGREE`] combined standard errors.
fn agreement(what: &str, a: Estimate, b: Estimate) -> Test {
    agreement::agreement(what, a, b, AGREE)
}

impl Stage for Conv {
    type Params = Params;

    fn id(&self) -> &'static str {
        "conv"
    }

    /// Its numbers are seed-to-batch ratios and replica means, not batch means of one window.
    fn errors_from(&self) -> ErrorSource {
        ErrorSource::Seeds
    }

    fn title(&self) -> &'static str {
        "Statistical error against run time on the stages' own systems and estimators"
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
        if p.longer.factor < 2 {
            bail!("conv: longer.factor >= 2 needed (a window longer than the stage's)");
        }
        let mut set = RunSet::new();
        for c in &p.checks {
            if !CLAIMS[..3].iter().any(|s| s.id == c.claim) {
                bail!("conv: unknown check {} (allowed: K1, K2, K3)", c.claim);
            }
            if p.replicas_of(c) == 0 {
                bail!("conv: check {} needs at least 1 replica", c.claim);
            }
            let base = p.shared().base(&c.system)?;
            set.extend(replica_runs(&check_key(&c.claim), &base, p.replicas_of(c)));
        }
        for claim in &p.longer.claims {
            let c = p
                .checks
                .iter()
                .find(|c| &c.claim == claim)
                .with_context(|| format!("conv: longer run of {claim}, which is not checked"))?;
            set.push(longer_key(claim), p.longer_run(c)?);
        }
        Ok(set)
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut results = Vec::new();
        let mut out_verdicts = Vec::new();
        let mut panel = Panel::new(
            "(a) relative error against the sampling window",
            "sampling collisions (N x cpp)",
            "standard error / |value|",
        )
        .log_x()
        .log_y();
        let mut k4 = Claim::new(&CLAIMS[3]);
        let mut k4_details = Vec::new();
        for spec in &CLAIMS[..3] {
            let Some(c) = p.checks.iter().find(|c| c.claim == spec.id) else {
                let why = p
                    .elsewhere
                    .iter()
                    .find(|(id, _)| id == spec.id)
                    .map_or("not run at this profile".to_string(), |(_, w)| w.clone());
                let mut v = Verdict::new(
                    spec.id,
                    Outcome::Inconclusive,
                    "mean exponent of the error against collisions",
                    Estimate::new(f64::NAN, f64::NAN),
                )
                .thesis("not a thesis claim: errors that hold")
                .criterion("not run at this profile")
                .detail(why.clone());
                v.needs = Some(Needs::Other(why));
                out_verdicts.push(v);
                continue;
            };
            let count = p.replicas_of(c);
            let reps: Vec<&Run> = (0..count)
                .map(|r| runs.one(&check_key(&c.claim).with("replica", r as f64)))
                .collect::<Result<_>>()?;
            let per: Vec<Prefixed> = reps
                .iter()
                .map(|r| prefixed(c.metric, r))
                .collect::<Result<_>>()
                .with_context(|| format!("conv {}: {}", c.claim, c.metric.name()))?;
            let exps: Vec<Estimate> = per.iter().filter_map(|x| x.exponent).collect();
            let (slope, mean_exp) = exponent_test(&exps);
            let whole: Vec<ReplicaValue> = per
                .iter()
                .map(|x| x.at.last().expect("three fractions").1)
                .collect();
            let own = Estimate::new(whole[0].value, whole[0].stderr);
            let (scatter, ratio) = if count >= 2 {
                let (r, test) = judged(&whole, K_SIGMA, c.metric.name())
                    .with_context(|| format!("conv {}: seed ratio", c.claim))?;
                (test, Some((r.ratio, r.interval)))
            } else {
                (
                    Test::new(
                        Outcome::Inconclusive,
                        "Seed scatter against the error carried: one replica at this profile.",
                    )
                    .needs(Needs::Other(
                        "seed replicas (the paper profile runs them)".into(),
                    )),
                    None,
                )
            };
            let others =
                Estimate::from_samples(&whole[1..].iter().map(|v| v.value).collect::<Vec<_>>());
            let matches_own = if count >= 3 {
                agreement(
                    &format!(
                        "{} of the stage's run and the mean of replicas 1-{}",
                        c.metric.name(),
                        count - 1
                    ),
                    own,
                    others,
                )
            } else {
                Test::new(
                    Outcome::Inconclusive,
                    "The stage's run against its seed replicas: fewer than 3 replicas at this profile.",
                )
                .needs(Needs::Other("seed replicas (the paper profile runs them)".into()))
            };
            let name = c.metric.name();
            let v = Claim::new(spec)
                .part(format!("{name}: error falls as cost^-1/2"), slope)
                .part(format!("{name}: batch errors match the seed scatter"), scatter)
                .part(format!("{name}: the stage's run matches its replicas"), matches_own)
                .verdict()
                .thesis("not a thesis claim: errors that hold")
                .detail(format!(
                    "{}, {count} replicas (replica 0 is {}'s own run): {name} = {own} there; replicas' exponents {}",
                    describe(&reps[0].config),
                    c.shares,
                    exps.iter().map(|e| fmt_sig(e.value, 2)).collect::<Vec<_>>().join(", ")
                ));
            out_verdicts.push(v);
            let scale = own.value.abs();
            let relative: Vec<(f64, f64)> = (0..FRACTIONS.len())
                .map(|i| {
                    let x = per.iter().map(|r| r.at[i].0).sum::<f64>() / per.len() as f64;
                    let e = per.iter().map(|r| r.at[i].1.stderr).sum::<f64>() / per.len() as f64;
                    (x, e / scale)
                })
                .collect();
            panel = panel.with(Series::new(
                format!("{} {name}", c.claim),
                Style::LinePoints,
                relative.iter().map(|&(x, y)| (x, y, None)),
            ));
            if let Some(&(x1, y1)) = relative.last() {
                let (x0, _) = relative[0];
                panel = panel.with(Series::line("", [(x0, y1 * (x1 / x0).sqrt()), (x1, y1)]));
            }
            if p.longer.claims.contains(&c.claim) {
                let long = runs.one(&longer_key(&c.claim))?;
                let lv = c.metric.of(long)?;
                let at_stage =
                    Estimate::from_samples(&whole.iter().map(|v| v.value).collect::<Vec<_>>());
                let at_stage = if count >= 2 { at_stage } else { own };
                let long_e = Estimate::new(lv.value, lv.stderr);
                k4 = k4.part(
                    format!(
                        "{} {name}: {}x window against the stage's",
                        c.claim, p.longer.factor
                    ),
                    agreement(
                        &format!(
                            "{name} over {}x the window and the replicas' mean",
                            p.longer.factor
                        ),
                        long_e,
                        at_stage,
                    ),
                );
                k4_details.push(format!(
                    "{} {name}: {long_e} over {} cpp against {at_stage} over {} cpp",
                    c.claim, long.config.length.sample_cpp, reps[0].config.length.sample_cpp
                ));
            }
            results.push(CheckResult {
                claim: c.claim.clone(),
                metric: c.metric,
                n: reps[0].config.scene.n(),
                replicas: count,
                own: Estimate::new(round_sig(own.value, 3), round_sig(own.stderr, 2)),
                exponent: mean_exp
                    .map(|e| Estimate::new(round_sig(e.value, 2), round_sig(e.stderr, 1))),
                ratio: ratio
                    .map(|(r, (a, b))| (round_sig(r, 2), (round_sig(a, 2), round_sig(b, 2)))),
                relative_error: relative
                    .iter()
                    .map(|&(x, y)| (round_sig(x, 3), round_sig(y, 2)))
                    .collect(),
            });
        }
        let k4v = k4
            .verdict()
            .thesis("not a thesis claim: what a longer run changes")
            .detail(if k4_details.is_empty() {
                "no longer run at this profile".to_string()
            } else {
                k4_details.join("; ")
            });
        let mut out = StageOutput::new(&results)?;
        for v in out_verdicts {
            out = out.verdict(v);
        }
        Ok(out
            .verdict(k4v)
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "Each replica is judged again on the first {} of its sampling window (every batched observable cut to its first batches, pipeline::prefix::truncate); the exponent is the weighted least-squares slope of ln(error) against ln(collisions), each ln(error) from b batches of variance 1/(2(b - 1)); the unlabelled lines are cost^-1/2 through each check's whole-window error.",
                FRACTIONS[..FRACTIONS.len() - 1].iter().map(|f| format!("1/{}", (1.0 / f).round())).collect::<Vec<_>>().join(" and ")
            ))
            .assume("Replicas differ only in their replica index, so in their seed; replica 0 is the owning stage's own run and replicas 1.. are the `seeds` stage's own (the same constructor and replica index, so one cache entry each).")
            .assume(format!(
                "K4 runs each listed system once more with a window and batch count {} times the stage's (the same batch length), from its own transient and seed.",
                p.longer.factor
            )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (a) passes on errors that fall as cost^-1/2 and fails on errors that stay flat: the
    /// test can fail.
    #[test]
    fn exponent_test_tells_stationary_from_flat_errors() {
        let stationary: Vec<Estimate> = [-0.52, -0.45, -0.55, -0.5, -0.48, -0.51]
            .iter()
            .map(|&v| Estimate::new(v, 0.25))
            .collect();
        assert_eq!(exponent_test(&stationary).0.outcome, Outcome::Reproduced);
        let flat: Vec<Estimate> = [0.02, -0.05, 0.04, 0.0, -0.03, 0.01]
            .iter()
            .map(|&v| Estimate::new(v, 0.25))
            .collect();
        assert_eq!(exponent_test(&flat).0.outcome, Outcome::NotReproduced);
    }

    /// Two estimates 2 combined errors apart agree; 4 apart do not.
    #[test]
    fn agreement_within_three_combined_errors() {
        let a = Estimate::new(1.0, 0.1);
        assert_eq!(
            agreement("x", a, Estimate::new(1.0 + 2.0 * 0.1 * 2f64.sqrt(), 0.1)).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            agreement("x", a, Estimate::new(1.0 + 4.0 * 0.1 * 2f64.sqrt(), 0.1)).outcome,
            Outcome::NotReproduced
        );
    }
}
