//! `grainflow run <stage>... | all`: compute and judge, writing only the run cache.

use anyhow::Result;
use clap::Args;

use super::{run_stages, select_stages, ExecArgs, ProfileArgs};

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
}

/// Compute the stages' missing runs, analyse them, print verdicts. Writes no figures: those
/// are written by `grainflow report` only, so the report's figures are always of its profile.
pub fn main(args: RunArgs) -> Result<()> {
    let stages = select_stages(&args.stages)?;
    let outcome = run_stages(&stages, &args.profile, &args.exec, &[])?;
    outcome.print_summary();
    outcome.status()
}
