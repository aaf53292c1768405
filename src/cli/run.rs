//! `grainflow run <stage>... | all`: compute and judge, writing only the run cache; with
//! `--shard i/n`, compute one shard of the stages' runs and judge nothing.

use anyhow::Result;
use clap::Args;

use super::{options, plan_stages, run_stages, select_stages, ExecArgs, ProfileArgs};
use crate::fsutil;
use crate::pipeline::{self, Shard};

/// Arguments of `grainflow run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Stage ids (see `grainflow list`), or `all`.
    #[arg(required = true, value_name = "STAGE")]
    stages: Vec<String>,
    #[command(flatten)]
    profile: ProfileArgs,
    #[command(flatten)]
    exec: ExecArgs,
    /// Compute only shard i of n of the stages' unique runs (balanced by estimated cost, the
    /// same split in every process), skipping those already cached, and judge nothing: gather
    /// with `grainflow report --no-compute` once every shard has finished. Shards may share
    /// one results folder.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Continue every run of the stages by K windows' worth of batches of its own length,
    /// merged with its own, and judge the stages on the merged runs. Each continuation is
    /// cached (keyed by the run and K) and starts from the newest final state kept of its
    /// run (see --keep-final-states), else from the start; the result is the same bytes
    /// either way.
    #[arg(long, value_name = "K", default_value_t = 0)]
    extend: usize,
}

/// Compute the stages' missing runs, analyse them, print verdicts. Writes no figures: those
/// are written by `grainflow report` only, so the report's figures are always of its profile.
pub fn main(args: RunArgs) -> Result<()> {
    let stages = select_stages(&args.stages)?;
    if let Some(shard) = args.shard {
        return run_shard(&stages, &args, shard);
    }
    let outcome = run_stages(&stages, &args.profile, &args.exec, &[], false, args.extend)?;
    outcome.print_summary();
    outcome.print_cost(args.exec.quiet);
    outcome.status()
}

/// Compute one shard's runs into the cache.
fn run_shard(
    stages: &[&'static dyn crate::pipeline::AnyStage],
    args: &RunArgs,
    shard: Shard,
) -> Result<()> {
    let full = plan_stages(stages, &args.profile)?.extended(args.extend);
    let plan = full.shard(shard);
    let runs = args.profile.results.join("runs");
    fsutil::ensure_writable_dirs(&[(&runs, "--results")])?;
    let executed = pipeline::execute(
        &plan,
        &crate::pipeline::SceneRunner,
        &options(&args.profile, &args.exec),
    )?;
    let (_, est) = plan.estimated_cost();
    println!(
        "shard {shard}: {} of {} unique runs at profile {} (estimated {est:.0} CPU s): {} cached, {} computed, {} failed",
        plan.runs.len(),
        full.runs.len(),
        plan.profile.name,
        executed.runs.len() - executed.computed.len(),
        executed.computed.len(),
        executed.failures.len()
    );
    if !args.exec.quiet {
        eprintln!("{}", executed.tally.summary(executed.wall));
    }
    for (hash, e) in &executed.failures {
        println!("run {} failed: {e}", hash.short());
    }
    anyhow::ensure!(
        executed.failures.is_empty(),
        "{} runs of shard {shard} failed (see above)",
        executed.failures.len()
    );
    Ok(())
}
