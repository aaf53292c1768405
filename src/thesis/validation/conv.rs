//! Stage `conv` (not in the thesis): statistical error against run time for one headline
//! metric per chapter, the systematic change of each metric between the profiles' run
//! settings, and the pipeline's cost per profile.
//!
//! Metrics (d = m = 1):
//! * chapter 2, flow rate Q (2.16) at beta_w = -0.95, W/d = 1413.71 (Kn ~ 0.012, the Knudsen
//!   minimum of Fig. 2.7), e_n = 0.9999;
//! * chapter 2, excess temperature Delta T = (T_max - T_0)/T_0 (2.21) at beta_w = 0,
//!   e_n = 0.99, W/d = 235.61 (Kn ~ 0.11, Fig. 2.14);
//! * chapter 5 stand-in, radial density contrast (nu_max - nu_min)/nu_av of a small sheared
//!   cylinder3d run (the chapter's Delta nu/nu_av at a fraction of the cost).
//!
//! Each metric is run as `replicas` independent runs with many short ("fine") batches. The
//! first k fine batches of a run are a run of k/K of the sampling window, so one run gives the
//! error at several costs: the batch-means standard error (8 coarse batches) against the
//! spread of the replicas' means, both versus collisions per particle and CPU seconds; the
//! fine-batch series gives the integrated autocorrelation time by blocking.

use std::f64::consts::PI;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::analysis::{key, Key, Keyed, RunSet};
use crate::observe::result::RadialBatch;
use crate::observe::stats::{batch_means, mean_std, tau_int};
use crate::pipeline::{Profile, Run};
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::{
    CollisionModel, Ends, Init, ObserveConfig, RunConfig, RunLength, SceneConfig, WallKind,
};
use crate::thesis::ch2::channel::{self, channel_run, channel_run_exact, ChannelCommon};
use crate::thesis::{
    fmt_sig, round_sig, ClaimSpec, Estimate, Needs, Outcome, Scene, Stage, StageOutput, Verdict,
};

/// Coarse batches for the batch-means error at every cost (the profiles' usual count).
const COARSE: usize = 8;
/// Prefixes of the sampling window analysed: 1/8, 1/4, 1/2 and all of it.
const PREFIXES: [usize; 4] = [8, 4, 2, 1];
/// Allowed deviation of the fitted error exponent from -1/2: over a factor 8 in cost the
/// slope of 8-batch errors (each ~25 % uncertain) is itself uncertain by ~0.1 per run.
const SLOPE_TOL: f64 = 0.2;
/// Allowed deviation of external/internal error ratio from 1 (a factor ~1.5 either way).
const RATIO_TOL: f64 = 0.5;
/// Standard errors demanded for the interval tests.
const K_SIGMA: f64 = 2.0;

/// Width of the Q run (Table 2.1 row with Kn ~ 0.012 at beta_w = -0.95).
const Q_WIDTH: f64 = 1413.71;
/// Its particle count at L/d = 500.
const Q_N500: usize = 9000;
/// Width of the Delta T run (Fig. 2.14's W/d = 235.61, N = 1500, Kn ~ 0.11).
const DT_WIDTH: f64 = 235.61;
/// Its particle count at L/d = 500.
const DT_N500: usize = 1500;

/// The `conv` stage.
pub struct Conv;

/// The chapter-5 stand-in: a short sheared cylinder3d.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ch5 {
    /// Inner radius R_i.
    pub r_in: f64,
    /// Outer radius R_o.
    pub r_out: f64,
    /// Axial length L (periodic).
    pub length: f64,
    /// Mean packing fraction (3.2).
    pub nu_av: f64,
    /// Normal restitution.
    pub e_n: f64,
    /// Inner-cylinder angular velocity.
    pub omega_in: f64,
    /// Radial bins.
    pub bins: usize,
}

/// Profile block of `conv`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Independent runs per metric.
    pub replicas: usize,
    /// Fine batches per run (every replica the same; the replicas differ by their replica
    /// index, [`RunConfig::replica`], which gives each its own seed).
    pub batches: usize,
    /// Minimum transient, collisions per particle (plateau detection extends it).
    pub transient_cpp: f64,
    /// Longest transient.
    pub max_transient_cpp: f64,
    /// Sampling window.
    pub sample_cpp: f64,
    /// Snapshot spacing.
    pub snapshot_every_cpp: f64,
    /// Chapter-5 stand-in.
    pub ch5: Ch5,
    /// Profiles whose own run settings are also run for the systematic comparison.
    pub systematic: Vec<String>,
    /// This profile's channel settings (from `shared.channel`).
    #[serde(skip)]
    common: Option<ChannelCommon>,
    /// Settings of each profile in `systematic`: its channel block and its `conv` block.
    #[serde(skip)]
    others: Vec<(String, ChannelCommon, Ch5, RunLength)>,
}

/// Which metric.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
enum Metric {
    Q,
    DeltaT,
    Contrast,
}

const METRICS: [Metric; 3] = [Metric::Q, Metric::DeltaT, Metric::Contrast];

impl Metric {
    fn claim(self) -> &'static str {
        match self {
            Metric::Q => "K1",
            Metric::DeltaT => "K2",
            Metric::Contrast => "K3",
        }
    }
    /// The metric's key value.
    fn key(self) -> Key {
        key!(
            metric = match self {
                Metric::Q => "Q",
                Metric::DeltaT => "Delta T",
                Metric::Contrast => "contrast",
            }
        )
    }
    fn name(self) -> &'static str {
        match self {
            Metric::Q => "Q (beta_w = -0.95, W/d = 1413.71)",
            Metric::DeltaT => "Delta T (e_n = 0.99, W/d = 235.61)",
            Metric::Contrast => "cylinder radial density contrast",
        }
    }
}

const CLAIMS: &[ClaimSpec] = &[
    ClaimSpec {
        id: "K1",
        statement: "Q near the Knudsen minimum: batch-means error falls as cost^-1/2 and agrees with the spread of independent seeds",
    },
    ClaimSpec {
        id: "K2",
        statement: "Delta T at e_n = 0.99, Kn ~ 0.1: batch-means error falls as cost^-1/2 and agrees with the spread of independent seeds",
    },
    ClaimSpec {
        id: "K3",
        statement: "chapter-5 stand-in (radial density contrast): batch-means error falls as cost^-1/2 and agrees with the spread of independent seeds",
    },
    ClaimSpec {
        id: "K4",
        statement: "each metric at the cheaper profiles' run settings agrees with the most expensive one run here within 3 combined standard errors",
    },
];

impl Params {
    fn common(&self) -> &ChannelCommon {
        self.common
            .as_ref()
            .expect("conv: with_shared fills the channel settings")
    }

    fn length(&self) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: true,
            max_transient_cpp: self.max_transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: self.batches,
        }
    }

    /// The replica runs of one metric.
    fn replica_runs(&self, m: Metric) -> Vec<RunConfig> {
        (0..self.replicas)
            .map(|r| {
                let len = self.length();
                let cfg = match m {
                    Metric::Q | Metric::DeltaT => {
                        let mut c = self.common().clone();
                        c.transient_cpp = len.transient_cpp;
                        c.detect_plateau = len.detect_plateau;
                        c.max_transient_cpp = len.max_transient_cpp;
                        c.sample_cpp = len.sample_cpp;
                        c.snapshot_every_cpp = len.snapshot_every_cpp;
                        c.batches = len.batches;
                        metric_channel_run(&c, m, true)
                    }
                    Metric::Contrast => cylinder_run(&self.ch5, self.common().tc, len),
                };
                RunConfig { replica: r, ..cfg }
            })
            .collect()
    }

    /// The run of one metric at each systematic profile's own settings.
    fn systematic_runs(&self, m: Metric) -> Vec<RunConfig> {
        self.others
            .iter()
            .map(|(_, common, ch5, len)| match m {
                Metric::Q | Metric::DeltaT => metric_channel_run(common, m, false),
                Metric::Contrast => cylinder_run(ch5, common.tc, len.clone()),
            })
            .collect()
    }
}

/// The chapter-2 run of a metric. `exact` keeps the particle count of the profile's length
/// but is built with [`channel_run_exact`]; otherwise [`channel_run`] (shared with the
/// chapter-2 stages' cache entries).
fn metric_channel_run(c: &ChannelCommon, m: Metric, exact: bool) -> RunConfig {
    let (w, n500, beta, e) = if m == Metric::Q {
        (Q_WIDTH, Q_N500, -0.95, 0.9999)
    } else {
        (DT_WIDTH, DT_N500, 0.0, 0.99)
    };
    if exact {
        channel_run_exact(c, c.length, w, c.scaled_n(n500, c.length), beta, e)
    } else {
        channel_run(c, w, n500, beta, e)
    }
}

/// The chapter-5 stand-in run.
fn cylinder_run(c: &Ch5, tc: f64, length: RunLength) -> RunConfig {
    let n = (c.nu_av * 6.0 * (c.r_out * c.r_out - c.r_in * c.r_in) * c.length).round() as usize;
    RunConfig {
        scene: SceneConfig::Cylinder3d {
            n,
            r_in: c.r_in,
            r_out: c.r_out,
            length: c.length,
            omega_in: c.omega_in,
            t_wall: 1.0,
            ends: Ends::Periodic,
            quadrant: false,
            omega_out: 0.0,
            inner: WallKind::Thermal,
            outer: WallKind::Thermal,
        },
        model: CollisionModel {
            e_n: c.e_n,
            tc,
            dr_tol: None,
            init: Init::Random,
        },
        length,
        observe: ObserveConfig {
            series: true,
            radial_bins: Some(c.bins),
            ..Default::default()
        },
        replica: 0,
    }
}

/// Excess temperature (2.21) from a temperature profile: (T_max - T_0)/T_0, T_0 at the
/// centreline (middle bin or mean of the two middle bins).
fn excess_temperature(t: &[f64]) -> f64 {
    let m = t.len();
    let t0 = if m % 2 == 1 {
        t[m / 2]
    } else {
        0.5 * (t[m / 2 - 1] + t[m / 2])
    };
    let tmax = t
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::MIN, f64::max);
    (tmax - t0) / t0
}

/// (nu_max - nu_min)/nu_av over the radial bins of one batch.
fn contrast(b: &RadialBatch, r_in: f64, r_out: f64, length: f64, nu_av: f64) -> f64 {
    let bins = b.count.len();
    let snaps = b.snapshots.max(1) as f64;
    let dr = (r_out - r_in) / bins as f64;
    let nu: Vec<f64> = (0..bins)
        .map(|i| {
            let (r1, r2) = (r_in + i as f64 * dr, r_in + (i + 1) as f64 * dr);
            PI / 6.0 * b.count[i] / snaps / (PI * (r2 * r2 - r1 * r1) * length)
        })
        .collect();
    // The first and last bins are part-empty (centres stay d/2 from the walls): excluded.
    let inner = &nu[1..bins - 1];
    let max = inner.iter().copied().fold(f64::MIN, f64::max);
    let min = inner.iter().copied().fold(f64::MAX, f64::min);
    (max - min) / nu_av
}

/// Element-wise `a += b` of per-bin sums.
fn add(a: &mut [f64], b: &[f64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}

/// Number of fine batches of a run.
fn fine_batches(m: Metric, run: &Run) -> usize {
    match m {
        Metric::Q | Metric::DeltaT => run.result.channel.as_ref().map_or(0, |c| c.batches.len()),
        Metric::Contrast => run.result.radial.as_ref().map_or(0, |r| r.batches.len()),
    }
}

/// The metric of each group of consecutive fine batches: the sums of a group are merged
/// first, so a nonlinear metric (a maximum, a ratio) is computed from a group's full
/// statistics, as batch means require.
fn group_values(m: Metric, run: &Run, groups: &[std::ops::Range<usize>]) -> Result<Vec<f64>> {
    match m {
        Metric::Q | Metric::DeltaT => {
            let sums = run
                .result
                .channel
                .as_ref()
                .context("channel run without bin sums")?;
            let mut one = run.clone();
            groups
                .iter()
                .map(|g| {
                    let mut merged = sums.batches[g.start].clone();
                    for b in &sums.batches[g.start + 1..g.end] {
                        merged.snapshots += b.snapshots;
                        merged.wall_hits += b.wall_hits;
                        for (x, y) in [
                            (&mut merged.count, &b.count),
                            (&mut merged.cx, &b.cx),
                            (&mut merged.cy, &b.cy),
                            (&mut merged.cxx, &b.cxx),
                            (&mut merged.cyy, &b.cyy),
                            (&mut merged.cxy, &b.cxy),
                            (&mut merged.flights, &b.flights),
                            (&mut merged.flight_len, &b.flight_len),
                            (&mut merged.flight_time, &b.flight_time),
                        ] {
                            add(x, y);
                        }
                    }
                    if let Some(c) = one.result.channel.as_mut() {
                        c.batches = vec![merged];
                    }
                    let s = channel::analyse(&one)?;
                    Ok(if m == Metric::Q {
                        s.q.mean
                    } else {
                        let t: Vec<f64> = s.profiles.t.iter().map(|x| x.mean).collect();
                        excess_temperature(&t)
                    })
                })
                .collect()
        }
        Metric::Contrast => {
            let SceneConfig::Cylinder3d { length, .. } = run.config.scene else {
                bail!("not a cylinder3d run");
            };
            let sums = run
                .result
                .radial
                .as_ref()
                .context("cylinder run without radial sums")?;
            let nu_av = run.config.scene.nu_av();
            Ok(groups
                .iter()
                .map(|g| {
                    let mut merged = sums.batches[g.start].clone();
                    for b in &sums.batches[g.start + 1..g.end] {
                        merged.snapshots += b.snapshots;
                        add(&mut merged.count, &b.count);
                    }
                    contrast(&merged, sums.r_in, sums.r_out, length, nu_av)
                })
                .collect())
        }
    }
}

/// Mean and 8-batch standard error of the first `k` fine batches (8 groups of k/8, the rest
/// of k dropped).
fn prefix_estimate(m: Metric, run: &Run, k: usize) -> Result<Estimate> {
    let size = (k / COARSE).max(1);
    let groups: Vec<_> = (0..COARSE.min(k))
        .map(|i| i * size..(i + 1) * size)
        .collect();
    let b = batch_means(&group_values(m, run, &groups)?);
    Ok(Estimate::new(b.mean, b.stderr))
}

/// The metric of every fine batch on its own.
fn batch_values(m: Metric, run: &Run) -> Result<Vec<f64>> {
    let groups: Vec<_> = (0..fine_batches(m, run)).map(|i| i..i + 1).collect();
    group_values(m, run, &groups)
}

/// Least-squares slope of log y against log x.
fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// One point of the error-versus-cost curve of a metric.
#[derive(Serialize)]
struct CostPoint {
    /// Sampling collisions per particle.
    cpp: f64,
    /// Replica-mean batch-means standard error, relative to |mean|.
    rel_err_batch: f64,
    /// Spread of the replicas' means (standard deviation), relative to |mean|.
    rel_err_seeds: f64,
}

/// The metric at one profile's settings.
#[derive(Serialize)]
struct SystematicPoint {
    profile: String,
    n: usize,
    sample_cpp: f64,
    value: Estimate,
    plateau_reached: bool,
}

#[derive(Serialize)]
struct MetricResult {
    metric: Metric,
    n: usize,
    mean: Estimate,
    curve: Vec<CostPoint>,
    /// Fitted exponent of error against cost, mean over replicas with its standard error.
    exponent: Estimate,
    /// Seed spread over mean batch-means error at full length.
    seed_ratio: f64,
    /// Integrated autocorrelation time (collisions per particle) from blocking the fine
    /// batch means, replica mean; `None` if no replica's blocking curve had a plateau.
    tau_int_cpp: Option<f64>,
    /// Sampling cpp that would give a relative error of 1 % by error ~ cost^-1/2.
    cpp_for_1pct: f64,
    systematic: Vec<SystematicPoint>,
    /// Replicas whose E(t) plateau test passed before sampling.
    replicas_at_plateau: usize,
    verdict: Outcome,
}

#[derive(Serialize)]
struct Metrics {
    metrics: Vec<MetricResult>,
}

impl Stage for Conv {
    type Params = Params;

    fn id(&self) -> &'static str {
        "conv"
    }

    fn title(&self) -> &'static str {
        "Statistical error against run time, systematic error between profiles, and cost"
    }

    fn scene(&self) -> Scene {
        Scene::Channel2d
    }

    fn claims(&self) -> &'static [ClaimSpec] {
        CLAIMS
    }

    fn with_shared(&self, mut p: Params, profile: &Profile) -> Result<Params> {
        p.common = Some(profile.shared("channel")?);
        p.others = Vec::new();
        for name in &p.systematic {
            let other = if *name == profile.name {
                profile.clone()
            } else {
                Profile::resolve(name)?
            };
            let own: Params = other.params("conv")?;
            let common: ChannelCommon = other.shared("channel")?;
            // The profile's own chapter-2 run length, applied to the stand-in too.
            let len = common.run_length();
            p.others.push((name.clone(), common, own.ch5, len));
        }
        Ok(p)
    }

    fn runs(&self, p: &Params) -> Result<RunSet> {
        if p.replicas < 2 || p.batches < 8 * COARSE {
            bail!("conv: replicas >= 2 and batches >= {} needed", 8 * COARSE);
        }
        let mut set = RunSet::new();
        for m in METRICS {
            for (r, cfg) in p.replica_runs(m).into_iter().enumerate() {
                set.push(m.key().with("replica", r as f64), cfg);
            }
            for ((name, ..), cfg) in p.others.iter().zip(p.systematic_runs(m)) {
                set.push(m.key().with("profile", name.as_str()), cfg);
            }
        }
        Ok(set)
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut results = Vec::new();
        let mut cpu_curves = Vec::new();
        for m in METRICS {
            let reps: Vec<&Run> = (0..p.replicas)
                .map(|r| runs.one(&m.key().with("replica", r as f64)))
                .collect::<Result<_>>()?;
            let sys: Vec<&Run> = p
                .others
                .iter()
                .map(|(name, ..)| runs.one(&m.key().with("profile", name.as_str())))
                .collect::<Result<_>>()?;
            let values: Vec<Vec<f64>> = reps
                .iter()
                .map(|r| batch_values(m, r))
                .collect::<Result<_>>()?;
            let full: Vec<Estimate> = reps
                .iter()
                .map(|r| prefix_estimate(m, r, fine_batches(m, r)))
                .collect::<Result<_>>()?;
            let mean = Estimate::from_samples(&full.iter().map(|e| e.value).collect::<Vec<_>>());
            let scale = mean.value.abs();
            let mut curve = Vec::new();
            let mut cpu = Vec::new();
            let mut slopes = Vec::new();
            let mut per_rep_err: Vec<Vec<f64>> = vec![Vec::new(); values.len()];
            let mut cpps = Vec::new();
            for div in PREFIXES {
                let ests: Vec<Estimate> = reps
                    .iter()
                    .map(|r| prefix_estimate(m, r, (fine_batches(m, r) / div).max(COARSE)))
                    .collect::<Result<_>>()?;
                for (e, store) in ests.iter().zip(per_rep_err.iter_mut()) {
                    store.push(e.stderr);
                }
                let batch_err = ests.iter().map(|e| e.stderr).sum::<f64>() / ests.len() as f64;
                let (_, spread) = mean_std(&ests.iter().map(|e| e.value).collect::<Vec<_>>());
                let cpp = p.sample_cpp / div as f64;
                cpps.push(cpp);
                // CPU seconds of the sampled part: collisions over the measured sampling rate.
                let secs = reps
                    .iter()
                    .map(|r| {
                        let c = &r.result.counters;
                        c.n as f64 * cpp / c.collisions_per_second.max(1.0)
                    })
                    .sum::<f64>()
                    / reps.len() as f64;
                cpu.push((secs, batch_err / scale));
                curve.push(CostPoint {
                    cpp,
                    rel_err_batch: round_sig(batch_err / scale, 2),
                    rel_err_seeds: round_sig(spread / scale, 2),
                });
            }
            for errs in &per_rep_err {
                slopes.push(log_slope(&cpps, errs));
            }
            let exponent = Estimate::from_samples(&slopes);
            let last = curve.last().expect("four prefixes");
            let seed_ratio = last.rel_err_seeds / last.rel_err_batch;
            // Relative error of a standard deviation from R samples, 1/sqrt(2 (R - 1)).
            let ratio_err = seed_ratio / (2.0 * (p.replicas as f64 - 1.0)).sqrt();
            let dt = p.sample_cpp / p.batches as f64;
            let taus: Vec<f64> = values.iter().filter_map(|v| tau_int(v, dt)).collect();
            let tau = (!taus.is_empty()).then(|| taus.iter().sum::<f64>() / taus.len() as f64);
            let slope_v = exponent.match_test(-0.5, SLOPE_TOL, K_SIGMA);
            let ratio_v = Estimate::new(seed_ratio, ratio_err).match_test(1.0, RATIO_TOL, 1.0);
            let verdict = Outcome::all_of([slope_v, ratio_v]);
            let rel_full = last.rel_err_batch;
            let systematic = p
                .others
                .iter()
                .zip(sys)
                .map(|((name, ..), r)| {
                    let b = batch_means(&batch_values(m, r)?);
                    Ok(SystematicPoint {
                        profile: name.clone(),
                        n: r.config.scene.n(),
                        sample_cpp: r.config.length.sample_cpp,
                        value: Estimate::new(round_sig(b.mean, 3), round_sig(b.stderr, 2)),
                        plateau_reached: r.result.transient.plateau_reached,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            cpu_curves.push(cpu);
            results.push(MetricResult {
                metric: m,
                n: reps[0].config.scene.n(),
                mean: Estimate::new(round_sig(mean.value, 3), round_sig(mean.stderr, 2)),
                exponent: Estimate::new(
                    round_sig(exponent.value, 2),
                    round_sig(exponent.stderr, 1),
                ),
                seed_ratio: round_sig(seed_ratio, 2),
                tau_int_cpp: tau.map(|t| round_sig(t, 2)),
                cpp_for_1pct: round_sig(p.sample_cpp * (rel_full / 0.01).powi(2), 2),
                curve,
                systematic,
                replicas_at_plateau: reps
                    .iter()
                    .filter(|r| r.result.transient.plateau_reached)
                    .count(),
                verdict,
            });
        }

        let mut out = StageOutput::new(&Metrics {
            metrics: Vec::new(),
        })?;
        for r in &results {
            let last = r.curve.last().expect("four prefixes");
            // The steady-state gate (rule 3): an error-versus-cost exponent measured on runs
            // that never reached the E(t) plateau measures the transient, not the estimator.
            let steady = r.replicas_at_plateau == p.replicas;
            let mut verdict = Verdict::new(
                r.metric.claim(),
                if steady {
                    r.verdict
                } else {
                    Outcome::Inconclusive
                },
                "fitted exponent of batch-means error against cost",
                r.exponent,
            );
            if !steady {
                verdict.needs = Some(Needs::Other(format!(
                    "longer transients (not steady: {} of {} replicas never reached the E(t) plateau)",
                    p.replicas - r.replicas_at_plateau,
                    p.replicas
                )));
            }
            out = out.verdict(
                verdict
                .thesis("not a thesis claim: error ~ cost^-1/2 for a converged, correctly batched run")
                .criterion(format!(
                    "every replica at the E(t) plateau (else inconclusive: not steady); exponent within {SLOPE_TOL} of -0.5 with its {K_SIGMA}-sigma interval, and seed spread / batch-means error within {RATIO_TOL} of 1 (1 sigma of a {}-sample spread)",
                    p.replicas
                ))
                .detail(format!(
                    "{} = {} (N = {}, {} of {} replicas at the E(t) plateau); relative error {} at {} cpp (seeds: {}); seed/batch ratio {}; tau_int = {} cpp; {} cpp for 1 % error",
                    r.metric.name(),
                    r.mean,
                    r.n,
                    r.replicas_at_plateau,
                    p.replicas,
                    fmt_sig(last.rel_err_batch, 2),
                    last.cpp,
                    fmt_sig(last.rel_err_seeds, 2),
                    r.seed_ratio,
                    r.tau_int_cpp.map_or("n/a (no blocking plateau)".to_string(), |t| fmt_sig(t, 2)),
                    fmt_sig(r.cpp_for_1pct, 2),
                )),
            );
        }

        // K4: every cheaper profile against the most expensive one run here.
        let mut parts = Vec::new();
        let mut details = Vec::new();
        let mut worst = Estimate::new(0.0, 0.0);
        for r in &results {
            let Some(reference) = r.systematic.last() else {
                continue;
            };
            for s in &r.systematic[..r.systematic.len() - 1] {
                let d = s.value.minus(reference.value);
                let sig = d.value.abs() / d.stderr;
                parts.push(if !sig.is_finite() {
                    Outcome::Inconclusive
                } else if sig <= 3.0 {
                    Outcome::Reproduced
                } else {
                    Outcome::NotReproduced
                });
                if sig > worst.value || !worst.value.is_finite() {
                    worst = Estimate::new(sig, 0.0);
                }
            }
            details.push(format!(
                "{}: {}",
                r.metric.name(),
                r.systematic
                    .iter()
                    .map(|s| format!(
                        "{} (N = {}, {} cpp{}) {}",
                        s.profile,
                        s.n,
                        s.sample_cpp,
                        if s.plateau_reached {
                            ""
                        } else {
                            ", no plateau"
                        },
                        s.value
                    ))
                    .collect::<Vec<_>>()
                    .join(" | ")
            ));
        }
        let not_run: Vec<&str> = ["ci", "quick", "paper"]
            .into_iter()
            .filter(|n| !p.systematic.iter().any(|s| s == n))
            .collect();
        out = out.verdict(
            Verdict::new(
                "K4",
                Outcome::all_of(parts),
                "largest |difference| between profiles, combined standard errors",
                worst,
            )
            .thesis("not a thesis claim: what each profile's settings buy")
            .criterion("each cheaper profile's value within 3 combined standard errors of the most expensive run here (inconclusive with one profile)")
            .detail(format!(
                "{}; not run at this profile: {}",
                details.join("; "),
                if not_run.is_empty() { "none".to_string() } else { not_run.join(", ") }
            )),
        );

        let colours = |m: Metric| m.name().to_string();
        let mut err_cpp = Panel::new(
            "(a) relative error vs sampling length",
            "collisions per particle",
            "relative standard error",
        )
        .log_x()
        .log_y();
        let mut err_cpu = Panel::new(
            "(b) relative error vs CPU time (one run)",
            "CPU seconds",
            "relative standard error",
        )
        .log_x()
        .log_y();
        for (r, cpu) in results.iter().zip(&cpu_curves) {
            err_cpp = err_cpp
                .with(Series::new(
                    format!("{} batch means", colours(r.metric)),
                    Style::LinePoints,
                    r.curve.iter().map(|c| (c.cpp, c.rel_err_batch, None)),
                ))
                .with(Series::points(
                    format!("{} seed spread", colours(r.metric)),
                    r.curve.iter().map(|c| (c.cpp, c.rel_err_seeds, None)),
                ));
            err_cpu = err_cpu.with(Series::new(
                colours(r.metric),
                Style::LinePoints,
                cpu.iter().map(|&(s, e)| (s, e, None)),
            ));
        }
        // Reference t^-1/2 through the first Q point.
        if let Some(first) = results.first().and_then(|r| r.curve.first()) {
            let (x0, y0) = (first.cpp, first.rel_err_batch);
            err_cpp = err_cpp.with(Series::line(
                "t^-1/2",
                [(x0, y0), (p.sample_cpp, y0 * (x0 / p.sample_cpp).sqrt())],
            ));
        }
        if let Some(&(x0, y0)) = cpu_curves.first().and_then(|c| c.first()) {
            let x1 = cpu_curves[0].last().map_or(x0, |c| c.0);
            err_cpu = err_cpu.with(Series::line(
                "t^-1/2",
                [(x0, y0), (x1, y0 * (x0 / x1).sqrt())],
            ));
        }
        let mut sys = Panel::new(
            "(c) metric at each profile's settings / most expensive run here",
            "N x sample cpp",
            "value / reference",
        )
        .log_x();
        for r in &results {
            if let Some(reference) = r.systematic.last() {
                sys = sys.with(Series::new(
                    r.metric.name(),
                    Style::LinePoints,
                    r.systematic.iter().map(|s| {
                        let v = s.value.ratio(Estimate::new(reference.value.value, 0.0));
                        (s.n as f64 * s.sample_cpp, v.value, Some(v.stderr))
                    }),
                ));
            }
        }
        out.metrics = serde_json::to_value(Metrics { metrics: results })?;
        Ok(out
            .figure(Figure::new(vec![err_cpp, err_cpu, sys]))
            .assume(format!(
                "Error versus cost comes from prefixes (1/8, 1/4, 1/2, all) of each run's sampling window, each split into {COARSE} batches; \
                 the replicas differ only in their replica index (0..{}), which gives them distinct content hashes and so independent seeds; each runs {} fine batches.",
                p.replicas - 1,
                p.batches
            ))
            .assume("tau_int is from Flyvbjerg-Petersen blocking of the fine batch means (stats::tau_int), in collisions per particle; it is biased low when a fine batch is not much shorter than tau_int.")
            .assume(format!(
                "Chapter-5 stand-in: cylinder3d R_i = {}, R_o = {}, L = {} (periodic), nu_av = {}, e_n = {}, omega_i = {}, T_w = 1, {} radial bins; \
                 contrast (nu_max - nu_min)/nu_av per batch.",
                p.ch5.r_in, p.ch5.r_out, p.ch5.length, p.ch5.nu_av, p.ch5.e_n, p.ch5.omega_in, p.ch5.bins
            ))
            .assume("Systematic runs use each profile's shared channel run settings (the same cache entries as the chapter-2 stages); the stand-in uses that profile's conv.ch5 geometry with the same run length.")
            .assume("Cost to bring other stages' inconclusive claims to a verdict: not computed; a stage sees only its own runs, so the other stages' verdicts and errors are not available here. \
                     By error ~ cost^-1/2, a claim decided at margin m (distance of the estimate to its decision threshold) with error s needs its runs lengthened by (k s / m)^2.")
            .assume("CPU-second figures are measured (machine-dependent) and kept out of the metrics; collision counts are planned N x cpp."))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Delta T (2.21) of a bimodal profile is (T_max - T_0)/T_0, zero for a unimodal one.
    #[test]
    fn excess_temperature_of_profiles() {
        assert!((excess_temperature(&[1.0, 1.2, 1.0, 1.2, 1.0]) - 0.2).abs() < 1e-12);
        assert_eq!(excess_temperature(&[0.5, 1.0, 1.0, 0.5]), 0.0);
    }

    /// The slope of an exact power law is its exponent (to round-off).
    #[test]
    fn log_slope_of_power_law() {
        let x = [1.0, 2.0, 4.0, 8.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| 3.0 * v.powf(-0.5)).collect();
        assert!((log_slope(&x, &y) + 0.5).abs() < 1e-12);
    }
}
