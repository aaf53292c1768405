//! The pipeline: plan the runs every requested stage needs (deduplicated by content hash),
//! execute the missing ones in parallel into the result cache, then analyse each stage from
//! the cached results.
//!
//! ```text
//! stages + profile --plan--> Plan (unique runs) --execute(runner)--> Executed --analyse--> StageReport
//! ```
//!
//! The runner is a parameter ([`Runner`]): production passes [`crate::scenes::run`], tests a
//! cheap deterministic fake.

pub mod cache;
mod config;
pub mod error;
mod exec;
pub mod key;
pub mod prefix;
pub mod profile;
pub mod progress;
pub mod provenance;
mod shard;
pub mod source_hash;
mod stage;
pub mod stand_in;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result};
use serde::Serialize;

pub use cache::{Cache, Lookup, Run, Timing};
pub use config::{load_run_config, parse_run_config};
pub use error::{is_user_error, UserError};
pub use exec::{execute, load_cached};
pub use key::{engine_version, ConfigHash, RunHash, SOURCE_HASH};
pub use profile::Profile;
pub use provenance::SourceState;
pub use shard::{partition, shard_costs, Shard};
pub use stage::{AnyStage, ErrorSource, Scene, StageOutput};

use crate::analysis::{ClaimSpec, Key, Keyed, Verdict};
use crate::observe::result::RunResult;
use crate::plot::Figure;
use crate::scenes::{Checkpoints, Continuation, RunConfig, SceneConfig, SimError};

/// Anything that can run one simulation: `scenes::run` in production, a fake in tests.
pub trait Runner: Sync {
    /// Run `cfg` with `seed`, reporting the completed fraction to `progress`.
    fn run(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
    ) -> Result<RunResult, SimError>;

    /// As [`Runner::run`], writing and resuming from `checkpoints`; the result must be the
    /// same. Runners without checkpoint support (the default) just run.
    fn run_checkpointed(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
        _checkpoints: Checkpoints<'_>,
    ) -> Result<RunResult, SimError> {
        self.run(cfg, seed, progress)
    }

    /// As [`Runner::run_checkpointed`] (or [`Runner::run`] without checkpoints), sampling
    /// `continuation.extensions` further windows and keeping or starting from final states
    /// as it says. Runners without continued runs (the default) refuse extensions.
    fn run_continued(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
        checkpoints: Option<Checkpoints<'_>>,
        continuation: Continuation<'_>,
    ) -> Result<RunResult, SimError> {
        if continuation.extensions > 0 {
            return Err(SimError::invalid(
                "extensions",
                continuation.extensions,
                "0 for a runner without continued runs",
            ));
        }
        match checkpoints {
            Some(c) => self.run_checkpointed(cfg, seed, progress, c),
            None => self.run(cfg, seed, progress),
        }
    }
}

impl<F> Runner for F
where
    F: Fn(&RunConfig, u64, &(dyn Fn(f64) + Sync)) -> Result<RunResult, SimError> + Sync,
{
    fn run(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
    ) -> Result<RunResult, SimError> {
        self(cfg, seed, progress)
    }
}

/// The production runner: [`crate::scenes::run`], with checkpoints when the options ask
/// for them.
pub struct SceneRunner;

impl Runner for SceneRunner {
    fn run(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
    ) -> Result<RunResult, SimError> {
        crate::scenes::run(cfg, seed, progress)
    }

    fn run_checkpointed(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
        checkpoints: Checkpoints<'_>,
    ) -> Result<RunResult, SimError> {
        crate::scenes::run_checkpointed(cfg, seed, progress, Some(checkpoints))
    }

    fn run_continued(
        &self,
        cfg: &RunConfig,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
        checkpoints: Option<Checkpoints<'_>>,
        continuation: Continuation<'_>,
    ) -> Result<RunResult, SimError> {
        crate::scenes::run_continued(cfg, seed, progress, checkpoints, continuation)
    }
}

/// How to execute a plan.
#[derive(Clone, Debug)]
pub struct Options {
    /// Results folder (the cache lives in `<results_dir>/runs`).
    pub results_dir: PathBuf,
    /// Worker threads (>= 1).
    pub jobs: usize,
    /// Draw progress bars (callers pass false for `--quiet` or a non-terminal stderr).
    pub progress: bool,
    /// Print a progress line at most once a minute (callers pass true when stderr is not a
    /// terminal and not `--quiet`: logs, CI, `nohup`).
    pub log_lines: bool,
    /// Collisions per particle between checkpoints of a long run (`None`: no checkpoints).
    /// Checkpoints never change a result, so this is no part of any run's key.
    pub checkpoint_every_cpp: Option<f64>,
    /// Keep every computed run's final state beside its run file, whatever the profile says
    /// (`--keep-final-states`; the profile's `keep_final_states` keeps them too).
    pub keep_final_states: bool,
}

/// Rough pair-collision count of a run, for cost estimates and scheduling: N x cpp.
pub fn estimated_collisions(cfg: &RunConfig) -> f64 {
    cfg.scene.n() as f64 * (cfg.length.max_transient_cpp + cfg.length.sample_cpp)
}

/// Pair collisions per CPU second assumed for each scene's CPU-time estimates: the whole-run
/// rate (set-up, transient, snapshots and observables included), total collisions over total
/// CPU seconds of each scene's runs in the quick report of 2026-12-24 computed from an empty
/// cache (result format 4, two jobs on two cores; 190 channel2d, 122 annulus2d, 20 cylinder3d,
/// 16 + 4 box runs). channel2d is slowest: small dilute systems, many cell crossings and
/// snapshots per collision; fig2_19 at paper ran at 3.7e5-4.8e5 (README). cylinder3d runs
/// 3.7e5-4.3e5 on the quadrant (N = 93750) and 2.7e5 on the full annulus (N = 375000).
const RATES: [(&str, f64); 5] = [
    ("box 2D", 1.3e6),
    ("box 3D", 6.3e5),
    ("channel2d", 2.4e5),
    ("annulus2d", 1.1e6),
    ("cylinder3d", 3.5e5),
];

/// The assumed rate for a scene, from the table `RATES`.
pub fn assumed_collisions_per_second(scene: &SceneConfig) -> f64 {
    let row = match scene {
        SceneConfig::Box { dim: 2, .. } | SceneConfig::Placed2d { .. } => 0,
        SceneConfig::Box { .. } => 1,
        SceneConfig::Channel2d { .. } => 2,
        SceneConfig::Annulus2d { .. } => 3,
        SceneConfig::Cylinder3d { .. } => 4,
    };
    RATES[row].1
}

/// The assumed rates in words, for tables that quote them.
pub fn assumed_rates() -> String {
    let rates: Vec<String> = RATES.iter().map(|(s, r)| format!("{s} {r:.1e}")).collect();
    format!(
        "per-scene rates measured over the quick profile: {} collisions/s",
        rates.join(", ")
    )
}

/// Estimated CPU seconds of a run: [`estimated_collisions`] at the scene's assumed rate.
pub fn estimated_cpu_seconds(cfg: &RunConfig) -> f64 {
    estimated_collisions(cfg) / assumed_collisions_per_second(&cfg.scene)
}

impl Plan {
    /// Estimated (pair collisions, CPU seconds) of the plan's unique runs.
    pub fn estimated_cost(&self) -> (f64, f64) {
        self.runs.values().fold((0.0, 0.0), |(c, s), r| {
            (
                c + estimated_collisions(&r.config),
                s + estimated_cpu_seconds(&r.config),
            )
        })
    }
}

/// One unique run of a plan.
#[derive(Clone, Debug)]
pub struct PlannedRun {
    /// Cache key.
    pub hash: RunHash,
    /// Engine seed.
    pub seed: u64,
    /// What to simulate.
    pub config: RunConfig,
    /// Stages that asked for it.
    pub stages: Vec<&'static str>,
}

/// One stage of a plan with the keys and hashes of its runs in request order.
#[derive(Clone)]
pub struct PlannedStage {
    /// The stage.
    pub stage: &'static dyn AnyStage,
    /// Its runs' keys, in the order its `runs` returned them.
    pub keys: Vec<Key>,
    /// Their hashes, in the same order.
    pub hashes: Vec<RunHash>,
}

/// Every run the requested stages need, deduplicated.
#[derive(Clone)]
pub struct Plan {
    /// The profile the stages were planned at.
    pub profile: Profile,
    /// Master seed all run seeds derive from.
    pub master_seed: u64,
    /// Requested stages in order.
    pub stages: Vec<PlannedStage>,
    /// Unique runs by hash.
    pub runs: BTreeMap<RunHash, PlannedRun>,
    /// Windows every run samples after its own (`grainflow run --extend K`): the runs looked
    /// up, computed and analysed are the continued ones, keyed by (run hash, extensions).
    pub extensions: usize,
}

/// Plan `stages` at `profile`: read each stage's parameters, build and validate its runs,
/// deduplicate by hash. `known` is every stage id the caller knows of (a profile block for
/// any other id is an error). Fails (as a user error) before anything is computed or written.
pub fn plan(
    stages: &[&'static dyn AnyStage],
    known: &[&str],
    profile: &Profile,
    master_seed: u64,
) -> Result<Plan> {
    profile.check_stage_ids(known.iter().copied().chain(stages.iter().map(|s| s.id())))?;
    let mut planned = Vec::new();
    let mut runs: BTreeMap<RunHash, PlannedRun> = BTreeMap::new();
    for &stage in stages {
        let id = stage.id();
        let set = stage
            .runs_for(profile)
            .with_context(|| format!("stage {id}"))?;
        set.check().map_err(|e| {
            UserError::new(format!("stage {id} at profile {}: {e:#}", profile.name))
        })?;
        let total = set.runs.len();
        let mut hashes = Vec::with_capacity(total);
        let mut keys = Vec::with_capacity(total);
        for (i, (key, cfg)) in set.runs.into_iter().enumerate() {
            cfg.validate().map_err(|e| {
                UserError::new(format!(
                    "stage {id} at profile {}, run {} of {} ({key}): {e}",
                    profile.name,
                    i + 1,
                    total
                ))
            })?;
            let hash = RunHash::of(&cfg)?;
            let seed = ConfigHash::of(&cfg)?.seed(master_seed);
            let entry = runs.entry(hash.clone()).or_insert_with(|| PlannedRun {
                hash: hash.clone(),
                seed,
                config: cfg,
                stages: Vec::new(),
            });
            if !entry.stages.contains(&id) {
                entry.stages.push(id);
            }
            hashes.push(hash);
            keys.push(key);
        }
        planned.push(PlannedStage {
            stage,
            keys,
            hashes,
        });
    }
    Ok(Plan {
        profile: profile.clone(),
        master_seed,
        stages: planned,
        runs,
        extensions: 0,
    })
}

impl Plan {
    /// The same plan with every run continued by `extensions` windows of its own length and
    /// batch count, merged with its own: stages analyse the merged runs unchanged.
    pub fn extended(mut self, extensions: usize) -> Plan {
        self.extensions = extensions;
        self
    }
}

/// What execution produced.
#[derive(Debug, Default)]
pub struct Executed {
    /// Finished runs (cached or computed) by hash.
    pub runs: BTreeMap<RunHash, Arc<Run>>,
    /// Runs that failed, with the engine's message.
    pub failures: BTreeMap<RunHash, SimError>,
    /// Hashes computed in this invocation (cache misses and corrupt files).
    pub computed: Vec<RunHash>,
    /// Cache files found corrupt (reported on stderr and recomputed).
    pub corrupt: Vec<RunHash>,
    /// Runs, collisions and CPU time of what was computed, and how many runs were cached.
    pub tally: progress::Tally,
    /// Wall time of the execution.
    pub wall: std::time::Duration,
}

/// Cost of a stage's runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cost {
    /// Profile name.
    pub profile: String,
    /// Runs (unique within the stage).
    pub runs: usize,
    /// Pair collisions summed over runs.
    pub collisions: u64,
    /// Engine CPU seconds summed over runs.
    pub cpu_seconds: f64,
}

/// Provenance of one run used by a stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunProvenance {
    /// Cache key.
    pub hash: RunHash,
    /// Engine seed.
    pub seed: u64,
    /// Commit and dirty flag when computed.
    pub computed_at: String,
    /// Pair collisions of the run.
    pub collisions: u64,
    /// Engine CPU seconds of the run.
    pub cpu_seconds: f64,
}

/// Where a stage's numbers came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Provenance {
    /// Source state when the report was made.
    pub source: SourceState,
    /// Profile name.
    pub profile: String,
    /// Master seed.
    pub master_seed: u64,
    /// Every run, in request order.
    pub runs: Vec<RunProvenance>,
}

/// A stage's complete, analysed outcome.
#[derive(Clone, Debug, Serialize)]
pub struct StageReport {
    /// Stage id.
    pub id: &'static str,
    /// Title.
    pub title: &'static str,
    /// Scene.
    pub scene: Scene,
    /// Profile name.
    pub profile: String,
    /// Claims with the thesis's statements.
    pub claims: &'static [ClaimSpec],
    /// One per claim, in claim order.
    pub verdicts: Vec<Verdict>,
    /// The stage's metrics.
    pub metrics: serde_json::Value,
    /// Choices where the thesis is silent.
    pub assumptions: Vec<String>,
    /// Collisions and CPU time.
    pub cost: Cost,
    /// Commits, seeds, hashes.
    pub provenance: Provenance,
    /// Every deciding number's standard error at prefixes of the runs' sampling windows.
    pub error_cost: prefix::ErrorCost,
    /// E's correlation time in collisions per particle of each unique run whose transient
    /// had a plateau check: half the check's block length (blocks of twice the statistical
    /// inefficiency g of E, `observe::stats::blocked_trend`) times the snapshot spacing.
    pub correlation_cpp: Vec<f64>,
    /// Figure to render (not part of the JSON).
    #[serde(skip)]
    pub figure: Option<Figure>,
}

/// Analyse one planned stage from the executed runs.
pub fn analyse(
    plan: &Plan,
    done: &Executed,
    planned: &PlannedStage,
    source: &SourceState,
) -> Result<StageReport> {
    let stage = planned.stage;
    let id = stage.id();
    let mut runs = Vec::with_capacity(planned.hashes.len());
    for h in &planned.hashes {
        match done.runs.get(h) {
            Some(r) => runs.push(r.as_ref()),
            None => match done.failures.get(h) {
                Some(e) => anyhow::bail!("stage {id}: run {} failed: {e}", h.short()),
                None => anyhow::bail!(
                    "stage {id}: run {} is not computed at profile {}; run `grainflow run {id} --profile {}` first",
                    h.short(),
                    plan.profile.name,
                    plan.profile.name
                ),
            },
        }
    }
    let keyed = Keyed::from_pairs(planned.keys.iter().zip(runs.iter().copied()).collect());
    let out = stage
        .analyse_for(&plan.profile, &keyed)
        .with_context(|| format!("analysing stage {id}"))?;
    let mut verdicts = Vec::with_capacity(stage.claims().len());
    for claim in stage.claims() {
        let mut matching = out.verdicts.iter().filter(|v| v.claim == claim.id);
        match (matching.next(), matching.next()) {
            (Some(v), None) => verdicts.push(v.clone()),
            _ => anyhow::bail!("stage {id} must judge claim {} exactly once", claim.id),
        }
    }
    if let Some(v) = out
        .verdicts
        .iter()
        .find(|v| !stage.claims().iter().any(|c| c.id == v.claim))
    {
        anyhow::bail!("stage {id} judged claim {} it does not declare", v.claim);
    }
    let error_cost = prefix::error_cost(stage, &plan.profile, &planned.keys, &runs, &verdicts);
    let mut unique: Vec<&Run> = runs.clone();
    unique.sort_by(|a, b| a.hash.cmp(&b.hash));
    unique.dedup_by(|a, b| a.hash == b.hash);
    let correlation_cpp = unique
        .iter()
        .filter_map(|r| {
            r.result
                .transient
                .plateau
                .map(|p| 0.5 * p.block as f64 * r.config.length.snapshot_every_cpp)
        })
        .collect();
    let cost = Cost {
        profile: plan.profile.name.clone(),
        runs: unique.len(),
        collisions: unique.iter().map(|r| r.result.counters.collisions).sum(),
        cpu_seconds: unique.iter().map(|r| r.timing.cpu_seconds).sum(),
    };
    let provenance = Provenance {
        source: source.clone(),
        profile: plan.profile.name.clone(),
        master_seed: plan.master_seed,
        runs: runs
            .iter()
            .map(|r| RunProvenance {
                hash: r.hash.clone(),
                seed: r.seed,
                computed_at: r.source.describe(),
                collisions: r.result.counters.collisions,
                cpu_seconds: r.timing.cpu_seconds,
            })
            .collect(),
    };
    Ok(StageReport {
        id,
        title: stage.title(),
        scene: stage.scene(),
        profile: plan.profile.name.clone(),
        claims: stage.claims(),
        verdicts,
        metrics: out.metrics,
        assumptions: out.assumptions,
        cost,
        provenance,
        error_cost,
        correlation_cpp,
        figure: out.figure,
    })
}
