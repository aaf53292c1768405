//! Command-line interface. Exit codes: 0 success, 1 a run or stage failed, 2 bad arguments or
//! an impossible configuration (the one-line message names the option or field and its
//! allowed range; nothing is computed or written).

pub mod bench;
mod diff;
mod list;
mod report;
mod run;
mod show;
pub mod sim;
mod slurm;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};

use crate::fsutil;
use crate::pipeline::AnyStage;
use crate::pipeline::{
    self, Executed, Options, Plan, Profile, SourceState, StageReport, UserError,
};
use crate::registry::{self, REGISTRY};

/// Master seed used when `--seed` is not given.
pub const DEFAULT_SEED: u64 = 1;

/// Event-driven simulation of driven granular matter, replicating A. Mahajan (2016) figure by
/// figure with a verdict per published claim.
#[derive(Debug, Parser)]
#[command(name = "grainflow", version, about, long_about = None)]
#[command(
    after_help = "Typical use:\n  grainflow list\n  grainflow run box_eos --profile ci\n  \
grainflow report --profile quick   (runs every stage, writes figures/, REPORT.md and verdicts/quick.ron)\n  \
grainflow show box_eos --json\n  grainflow diff HEAD --profile ci   (verdicts changed since the last commit)"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List every stage: id, title, scene, claims and estimated cost per profile.
    List(list::ListArgs),
    /// Run stages (computing missing runs into the cache) and print their verdicts.
    Run(run::RunArgs),
    /// Run every stage and write figures/, REPORT.md and verdicts/<profile>.ron.
    Report(report::ReportArgs),
    /// List the claims whose verdict flipped or whose number moved since a git ref.
    Diff(diff::DiffArgs),
    /// Show one stage's verdicts, metrics and cost from cached runs (computes nothing).
    Show(show::ShowArgs),
    /// Run a single simulation from a RON run configuration.
    Sim(crate::cli::sim::SimArgs),
    /// Benchmark the engine.
    Bench(crate::cli::bench::BenchArgs),
    /// Write (or submit) a Slurm job array computing stages' runs in shards, and a gather job
    /// writing the report from the cache.
    Slurm(slurm::SlurmArgs),
}

/// Which profile, seed and cache to use.
#[derive(Debug, Args)]
struct ProfileArgs {
    /// Profile: ci (seconds, for tests), quick (minutes), paper (thesis-size runs), or a path
    /// to a profile file ending in .ron.
    #[arg(long, short, default_value = "quick")]
    profile: String,
    /// Master seed; every run's seed derives from it and the run's content hash.
    #[arg(long, short, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// Results folder holding the run cache.
    #[arg(long, default_value = "results")]
    results: PathBuf,
}

/// How to execute.
#[derive(Debug, Args)]
struct ExecArgs {
    /// Worker threads (1 to 256); default: all cores.
    #[arg(long, short, value_parser = clap::value_parser!(u16).range(1..=256))]
    jobs: Option<u16>,
    /// No progress bars or status lines.
    #[arg(long, short)]
    quiet: bool,
    /// Checkpoint each run every this many collisions per particle, in the cache folder, and
    /// resume a run from its newest checkpoint; 0: no checkpoints. Results are the same either
    /// way.
    #[arg(long, value_name = "CPP", default_value_t = 500.0)]
    checkpoint_every: f64,
    /// Keep each computed run's final state beside its run file (about 250-370 bytes
    /// per particle in 3D, 280 in 2D), so that `grainflow run --extend` continues the run instead
    /// of recomputing it. The ci and quick profiles keep them anyway; paper only with this.
    #[arg(long)]
    keep_final_states: bool,
}

/// Parse the command line, run it, print a one-line error and pick the exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let result = match cli.command {
        Command::List(a) => list::main(a),
        Command::Run(a) => run::main(a),
        Command::Report(a) => report::main(a),
        Command::Diff(a) => diff::main(a),
        Command::Show(a) => show::main(a),
        Command::Sim(a) => sim::main(a),
        Command::Bench(a) => bench::main(a),
        Command::Slurm(a) => slurm::main(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if pipeline::is_user_error(&e) {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// Resolve stage names (`all` = every stage), rejecting unknown ones.
fn select_stages(names: &[String]) -> Result<Vec<&'static dyn AnyStage>> {
    if names.iter().any(|n| n == "all") {
        return Ok(REGISTRY.to_vec());
    }
    let mut out: Vec<&'static dyn AnyStage> = Vec::new();
    for name in names {
        let stage = registry::find(name).ok_or_else(|| {
            let ids: Vec<&str> = REGISTRY.iter().map(|s| s.id()).collect();
            UserError::new(format!(
                "unknown stage `{name}`; allowed: all, {} (see `grainflow list`)",
                ids.join(", ")
            ))
        })?;
        if !out.iter().any(|s| s.id() == stage.id()) {
            out.push(stage);
        }
    }
    Ok(out)
}

/// Everything `run` and `report` share: plan, check folders, execute, analyse.
struct Outcome {
    plan: Plan,
    executed: Executed,
    source: SourceState,
    reports: Vec<Result<StageReport>>,
}

/// Plan `stages` at the profile and seed of `p`.
fn plan_stages(stages: &[&'static dyn AnyStage], p: &ProfileArgs) -> Result<Plan> {
    let profile = Profile::resolve(&p.profile)?;
    pipeline::plan(stages, &registry::ids(), &profile, p.seed)
}

/// Execution options from the command line: `--jobs` (default all cores); unless `--quiet`,
/// progress bars when stderr is a terminal, else a progress line at most once a minute.
fn options(p: &ProfileArgs, x: &ExecArgs) -> Options {
    let jobs = x.jobs.map(usize::from).unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    Options {
        results_dir: p.results.clone(),
        jobs,
        progress: !x.quiet && std::io::stderr().is_terminal(),
        log_lines: !x.quiet && !std::io::stderr().is_terminal(),
        checkpoint_every_cpp: (x.checkpoint_every > 0.0).then_some(x.checkpoint_every),
        keep_final_states: x.keep_final_states,
    }
}

/// The cached runs of `plan`, or an error naming every run that is not in the cache (a
/// gather that must not compute).
fn cached_only(plan: &Plan, results: &Path) -> Result<Executed> {
    let executed = pipeline::load_cached(plan, results);
    let missing: Vec<String> = plan
        .runs
        .values()
        .filter(|r| !executed.runs.contains_key(&r.hash))
        .map(|r| format!("{} ({})", r.hash.short(), r.stages.join(", ")))
        .collect();
    anyhow::ensure!(
        missing.is_empty(),
        "--no-compute: {} of {} runs at profile {} are not in {}: {}; compute them first (`grainflow run ... --shard i/n` or without --no-compute)",
        missing.len(),
        plan.runs.len(),
        plan.profile.name,
        results.join("runs").display(),
        missing.join(", ")
    );
    Ok(executed)
}

/// `outputs`: folders that must be writable before anything is computed, with the option
/// that chose each. With `no_compute`, nothing is simulated: every run must be cached. Every
/// run is continued by `extensions` windows ([`Plan::extended`]).
fn run_stages(
    stages: &[&'static dyn AnyStage],
    p: &ProfileArgs,
    x: &ExecArgs,
    outputs: &[(&Path, &str)],
    no_compute: bool,
    extensions: usize,
) -> Result<Outcome> {
    let plan = plan_stages(stages, p)?.extended(extensions);
    let profile = &plan.profile;
    let runs = p.results.join("runs");
    let mut dirs = outputs.to_vec();
    dirs.push((&runs, "--results"));
    fsutil::ensure_writable_dirs(&dirs)?;
    let executed = if no_compute {
        cached_only(&plan, &p.results)?
    } else {
        pipeline::execute(&plan, &pipeline::SceneRunner, &options(p, x))?
    };
    if !x.quiet {
        eprintln!(
            "{} unique runs at profile {}: {} cached, {} computed, {} failed",
            plan.runs.len(),
            profile.name,
            executed.runs.len() - executed.computed.len(),
            executed.computed.len(),
            executed.failures.len()
        );
    }
    let source = SourceState::current();
    let mut reports = Vec::with_capacity(plan.stages.len());
    for planned in &plan.stages {
        reports.push(pipeline::analyse(&plan, &executed, planned, &source));
    }
    Ok(Outcome {
        plan,
        executed,
        source,
        reports,
    })
}

impl Outcome {
    /// One line per stage on stdout: its verdicts, or why it failed.
    fn print_summary(&self) {
        for (planned, report) in self.plan.stages.iter().zip(&self.reports) {
            match report {
                Ok(r) => {
                    let v: Vec<String> = r
                        .verdicts
                        .iter()
                        .map(|v| format!("{} {}", v.claim, v.verdict))
                        .collect();
                    println!("{:<10} {}", r.id, v.join(", "));
                }
                Err(e) => println!("{:<10} failed: {e:#}", planned.stage.id()),
            }
        }
    }

    /// The execution's summary on stderr (runs computed and cached, collisions, CPU and
    /// wall time), unless `--quiet`.
    fn print_cost(&self, quiet: bool) {
        if !quiet {
            eprintln!("{}", self.executed.tally.summary(self.executed.wall));
        }
    }

    /// Error if any run or stage failed (exit 2 when a run's configuration was impossible).
    fn status(&self) -> Result<()> {
        if let Some(e) = self.executed.failures.values().find(|e| {
            matches!(
                e,
                crate::scenes::SimError::Invalid { .. } | crate::scenes::SimError::Packing { .. }
            )
        }) {
            return Err(e.clone().into());
        }
        let failed = self.reports.iter().filter(|r| r.is_err()).count();
        anyhow::ensure!(
            failed == 0 && self.executed.failures.is_empty(),
            "{} runs and {failed} stages failed (see above)",
            self.executed.failures.len()
        );
        Ok(())
    }
}

/// `path` shown relative to nothing in particular, for messages.
fn shown(path: &Path) -> String {
    path.display().to_string()
}
