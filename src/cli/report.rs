//! `grainflow report`: every stage; figures, REPORT.md and the verdict file.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use super::{diff, run_stages, select_stages, shown, ExecArgs, ProfileArgs};
use crate::fsutil::write_atomic;
use crate::registry::REGISTRY;
use crate::report::verdicts::{self, VerdictFile};

/// Arguments of `grainflow report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Stage ids to report (default: every stage).
    #[arg(value_name = "STAGE")]
    stages: Vec<String>,
    #[command(flatten)]
    profile: ProfileArgs,
    #[command(flatten)]
    exec: ExecArgs,
    /// Output folder for figures/, REPORT.md and verdicts/.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Start REPORT.md with the claims changed since this git ref (its committed
    /// verdicts/<profile>.ron), as `grainflow diff` lists them.
    #[arg(long, value_name = "REF")]
    against: Option<String>,
    /// With --against: the k of "moved by more than k combined standard errors".
    #[arg(long, default_value_t = diff::DEFAULT_K, value_parser = diff::parse_k)]
    k: f64,
    /// Compute nothing: write the report from the cache alone, failing (and naming them) if
    /// any of the stages' runs are missing, as the gather job after sharded runs does.
    #[arg(long)]
    no_compute: bool,
    /// Continue every run by K windows' worth of batches of its own length, merged with its
    /// own, and report on the merged runs (as `grainflow run --extend`; each continuation is
    /// cached, keyed by the run and K). REPORT.md's header names K.
    #[arg(long, value_name = "K", default_value_t = 0)]
    extend: usize,
}

/// Run every stage (or the ones named), write `figures/`, `REPORT.md` and
/// `verdicts/<profile>.ron` into `--out`.
pub fn main(args: ReportArgs) -> Result<()> {
    let base = match &args.against {
        Some(r) => Some(diff::committed(r, &args.profile.profile)?),
        None => None,
    };
    let (figures, verdict_dir) = (args.out.join("figures"), args.out.join("verdicts"));
    let outputs = [
        (figures.as_path(), "--out"),
        (verdict_dir.as_path(), "--out"),
    ];
    let stages = if args.stages.is_empty() {
        REGISTRY.to_vec()
    } else {
        select_stages(&args.stages)?
    };
    let mut outcome = run_stages(
        &stages,
        &args.profile,
        &args.exec,
        &outputs,
        args.no_compute,
        args.extend,
    )?;
    for report in &mut outcome.reports {
        if let Ok(r) = report {
            if let Err(e) = crate::report::write_figures(r, &args.out) {
                *report = Err(e);
            }
        }
    }
    let stages: Vec<_> = outcome
        .plan
        .stages
        .iter()
        .map(|p| p.stage)
        .zip(outcome.reports.iter())
        .collect();
    crate::report::write_error_cost_figures(&stages, &args.out)?;
    let (profile, seed) = (&outcome.plan.profile.name, outcome.plan.master_seed);
    let file = VerdictFile::new(profile, seed, &outcome.source, &stages);
    let changes = base
        .as_ref()
        .map(|(name, b)| crate::report::diff::compare(b, &file, name, args.k));
    let specs =
        crate::report::reach::SpecFile::new(profile, &outcome.source, &stages).with_paper_grid(
            crate::report::reach::paper_grid(&outcome.plan, &outcome.executed, &outcome.source),
        );
    let mut md = crate::report::markdown_with(
        profile,
        seed,
        &outcome.source,
        &stages,
        changes.as_ref(),
        Some(&specs),
    );
    if args.extend > 0 {
        let note = format!(
            "\n\nEvery run is continued by {k} windows of its own length and batch count (`--extend {k}`): every number below is the merged run's, {} times the profile's window.\n",
            args.extend + 1,
            k = args.extend
        );
        if let Some(i) = md.find('\n') {
            md.insert_str(i, &note);
        }
    }
    let path = args.out.join("REPORT.md");
    write_atomic(&path, md.as_bytes())?;
    let verdict_path = verdicts::write(&file, &args.out)?;
    specs.write(&args.out)?;
    outcome.print_summary();
    outcome.print_cost(args.exec.quiet);
    if !args.exec.quiet {
        eprintln!("wrote {} and {}", shown(&path), shown(&verdict_path));
    }
    outcome.status()
}
