//! `grainflow show <stage>`: a stage's analysis from cached runs only.

use anyhow::Result;
use clap::Args;

use super::select_stages;
use crate::analysis::Estimate;
use crate::pipeline::{self, Profile, SourceState};
use crate::registry;

/// Arguments of `grainflow show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// Stage id (see `grainflow list`).
    stage: String,
    #[command(flatten)]
    profile: super::ProfileArgs,
    /// Print JSON: id, profile, verdicts, metrics, cost, provenance.
    #[arg(long)]
    json: bool,
    /// Show the runs continued by K windows (computed by `grainflow run --extend K` or
    /// `grainflow report --extend K`).
    #[arg(long, value_name = "K", default_value_t = 0)]
    extend: usize,
}

/// Analyse the stage from the cache and print it.
pub fn main(args: ShowArgs) -> Result<()> {
    let stages = select_stages(std::slice::from_ref(&args.stage))?;
    let profile = Profile::resolve(&args.profile.profile)?;
    let plan = pipeline::plan(&stages[..1], &registry::ids(), &profile, args.profile.seed)?
        .extended(args.extend);
    let done = pipeline::load_cached(&plan, &args.profile.results);
    let r = pipeline::analyse(&plan, &done, &plan.stages[0], &SourceState::current())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!(
        "{}: {} (scene {}, profile {})",
        r.id, r.title, r.scene, r.profile
    );
    for (c, v) in r.claims.iter().zip(&r.verdicts) {
        println!("  {} {}: {}", c.id, v.verdict, c.statement);
        println!(
            "     {}: {}",
            v.quantity,
            Estimate::new(v.measured, v.error)
        );
        if !v.criterion.is_empty() {
            println!("     criterion: {}", v.criterion);
        }
        if !v.detail.is_empty() {
            println!("     {}", v.detail);
        }
    }
    println!("metrics: {}", serde_json::to_string(&r.metrics)?);
    println!(
        "cost: {} runs, {} collisions, {:.2} CPU s",
        r.cost.runs, r.cost.collisions, r.cost.cpu_seconds
    );
    Ok(())
}
