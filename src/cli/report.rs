//! `grainflow report`: every stage, figures and REPORT.md.

use anyhow::Result;
use clap::Args;

use super::{run_stages, shown, ExecArgs, ProfileArgs};
use crate::fsutil::write_atomic;
use crate::registry::REGISTRY;

/// Arguments of `grainflow report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    #[command(flatten)]
    profile: ProfileArgs,
    #[command(flatten)]
    exec: ExecArgs,
}

/// Run every stage, write `figures/` and `REPORT.md` into `--out`.
pub fn main(args: ReportArgs) -> Result<()> {
    let outcome = run_stages(&REGISTRY, &args.profile, &args.exec)?;
    let stages: Vec<_> = outcome
        .plan
        .stages
        .iter()
        .map(|p| p.stage)
        .zip(outcome.reports.iter())
        .collect();
    let md = crate::report::markdown(
        &outcome.plan.profile.name,
        outcome.plan.master_seed,
        &outcome.source,
        &stages,
    );
    let path = args.exec.out.join("REPORT.md");
    write_atomic(&path, md.as_bytes())?;
    outcome.print_summary();
    if !args.exec.quiet {
        eprintln!("wrote {}", shown(&path));
    }
    outcome.status()
}
