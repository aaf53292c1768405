//! The cost parts of `REPORT.md`: the pipeline-level "Cost" section (runs, collisions and CPU
//! seconds of the whole pipeline, measured at the report's profile and estimated at every
//! built-in profile, and the estimated cost of deciding the error-limited inconclusive
//! claims) and, per stage, the cost each inconclusive claim would need.
//!
//! Deciding costs follow from the measured error scaling: a batch-means standard error falls
//! as cost^(-1/2) (the `conv` stage measures the exponent), so a claim whose deciding
//! estimate has error e and is decided at error e_d needs its stage's cost times (e / e_d)^2
//! ([`Needs::cost_multiplier`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::error_cost::Stationarity;
use super::{cell, StageResult};
use crate::analysis::{fmt_sig, Needs, Outcome, Verdict};
use crate::pipeline::profile::BUILTIN;
use crate::pipeline::AnyStage;
use crate::pipeline::{self, Profile, StageReport};

/// Runs, pair collisions and CPU seconds (runs: None where they are not a count of runs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Total {
    runs: Option<usize>,
    collisions: f64,
    cpu_seconds: f64,
}

/// Measured cost of every unique run of the analysed stages (a run shared by several stages
/// counted once).
fn measured(stages: &[StageResult<'_>]) -> Total {
    let mut unique = BTreeMap::new();
    for (_, result) in stages {
        if let Ok(r) = result {
            for run in &r.provenance.runs {
                unique.insert(&run.hash, (run.collisions, run.cpu_seconds));
            }
        }
    }
    Total {
        runs: Some(unique.len()),
        collisions: unique.values().map(|v| v.0 as f64).sum(),
        cpu_seconds: unique.values().map(|v| v.1).sum(),
    }
}

/// Estimated cost of the stages' unique runs at a built-in profile, as `grainflow list`
/// estimates it (N x cpp collisions at [`pipeline::assumed_collisions_per_second`]).
fn estimated(stages: &[StageResult<'_>], profile: &str) -> anyhow::Result<Total> {
    let list: Vec<&'static dyn AnyStage> = stages.iter().map(|(s, _)| *s).collect();
    let plan = pipeline::plan(
        &list,
        &crate::registry::ids(),
        &Profile::resolve(profile)?,
        0,
    )?;
    let (collisions, cpu_seconds) = plan.estimated_cost();
    Ok(Total {
        runs: Some(plan.runs.len()),
        collisions,
        cpu_seconds,
    })
}

/// What an inconclusive verdict needs, in words, and its cost multiplier if error-limited
/// and its deciding numbers' errors fall as cost^-1/2 (`stationary`).
fn needs_text(v: &Verdict, stationary: bool) -> (String, Option<f64>) {
    match &v.needs {
        Some(Needs::Error { .. }) if !stationary => (
            "unknown: errors not stationary (see its error against run time)".to_string(),
            None,
        ),
        Some(n @ Needs::Error { .. }) => (String::new(), n.cost_multiplier()),
        Some(Needs::Other(what)) => (format!("not error-limited: needs {what}"), None),
        None => (
            format!(
                "no cost estimate: no single estimate decides it (a test over several points or parts; {})",
                v.lean.as_deref().unwrap_or("see its parts")
            ),
            None,
        ),
    }
}

/// The cost of deciding one stage's error-limited inconclusive claims, each at its stage's
/// cost times its multiplier, summed.
fn to_decide(r: &StageReport, flags: &Stationarity) -> (usize, Total) {
    let mut n = 0;
    let mut t = Total::default();
    for v in r
        .verdicts
        .iter()
        .filter(|v| v.verdict == Outcome::Inconclusive)
    {
        if let (_, Some(m)) = needs_text(v, !flags.claim(r.id, &v.claim)) {
            n += 1;
            t.collisions += r.cost.collisions as f64 * m;
            t.cpu_seconds += r.cost.cpu_seconds * m;
        }
    }
    (n, t)
}

fn row(md: &mut String, label: &str, t: Total, source: &str) {
    let _ = writeln!(
        md,
        "| {label} | {} | {} | {} | {source} |",
        t.runs.map_or(String::new(), |n| n.to_string()),
        fmt_sig(t.collisions, 3),
        fmt_sig(t.cpu_seconds, 3)
    );
}

/// The "Cost" section after the summary table.
pub(super) fn pipeline_section(
    md: &mut String,
    profile: &str,
    stages: &[StageResult<'_>],
    flags: &Stationarity,
) {
    let _ = writeln!(md, "\n## Cost\n");
    let _ = writeln!(md, "| profile | runs | collisions | CPU s | source |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    row(
        md,
        &format!("`{profile}` (this report)"),
        measured(stages),
        "measured (unique runs; a run shared by stages counted once)",
    );
    for (name, _) in BUILTIN {
        match estimated(stages, name) {
            Ok(t) => row(
                md,
                &format!("`{name}`"),
                t,
                &format!(
                    "estimated as `grainflow list` (N x cpp collisions at {})",
                    pipeline::assumed_rates()
                ),
            ),
            Err(e) => {
                let _ = writeln!(
                    md,
                    "| `{name}` | | | | no estimate: {} |",
                    cell(&format!("{e:#}"))
                );
            }
        }
    }
    let (mut n, mut total) = (0, Total::default());
    let (mut other, mut unknown, mut drifting) = (0, 0, 0);
    for (_, result) in stages {
        let Ok(r) = result else { continue };
        let (k, t) = to_decide(r, flags);
        n += k;
        total.collisions += t.collisions;
        total.cpu_seconds += t.cpu_seconds;
        for v in r
            .verdicts
            .iter()
            .filter(|v| v.verdict == Outcome::Inconclusive)
        {
            match v.needs {
                Some(Needs::Other(_)) => other += 1,
                None => unknown += 1,
                Some(Needs::Error { .. }) if flags.claim(r.id, &v.claim) => drifting += 1,
                Some(Needs::Error { .. }) => {}
            }
        }
    }
    row(
        md,
        &format!("`{profile}`, to decide {n} error-limited inconclusive claims"),
        total,
        "estimated: each claim's stage cost x (error / decisive error)^2, summed over claims \
         (an upper bound where stages share runs)",
    );
    let _ = writeln!(
        md,
        "\nAn error-limited claim needs its stage's cost times (error / decisive error)^2 if \
         standard errors fall as cost^(-1/2). {} Of the other inconclusive claims, {other} are \
         not error-limited, for {unknown} the deciding estimate is unknown, and {drifting} are \
         error-limited with a number whose errors are flagged not stationary (below), so their \
         cost is unknown (per stage below).",
        scaling_tested(stages)
    );
}

/// Claims of the `conv` stage that test the cost^(-1/2) scaling of batch-means errors.
const SCALING_CLAIMS: [&str; 3] = ["K1", "K2", "K3"];

/// What this report's `conv` stage says of the cost^(-1/2) scaling the estimates assume.
fn scaling_tested(stages: &[StageResult<'_>]) -> String {
    let verdicts: Vec<String> = stages
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .flat_map(|r| &r.verdicts)
        .filter(|v| SCALING_CLAIMS.contains(&v.claim.as_str()))
        .map(|v| format!("{} {}", v.claim, v.verdict))
        .collect();
    if verdicts.is_empty() {
        return "That scaling is not tested in this report (the `conv` stage was not run), so \
                these costs are indicative only."
            .to_string();
    }
    let all = verdicts.len() == SCALING_CLAIMS.len()
        && verdicts
            .iter()
            .all(|v| v.ends_with(" reproduced") && !v.ends_with("not reproduced"));
    format!(
        "The `conv` stage tests that scaling on three metrics ({}): {}",
        verdicts.join(", "),
        if all {
            "it holds on all three."
        } else {
            "where it is not reproduced, these costs are indicative only."
        }
    )
}

/// Per stage: the cost each inconclusive claim would need (nothing when none is).
pub(super) fn stage_section(md: &mut String, r: &StageReport, flags: &Stationarity) {
    let open: Vec<&Verdict> = r
        .verdicts
        .iter()
        .filter(|v| v.verdict == Outcome::Inconclusive)
        .collect();
    if open.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "\n**To decide** (this stage's cost x (error / decisive error)^2; standard error ~ cost^(-1/2))\n"
    );
    let _ = writeln!(
        md,
        "| claim | error now | decisive error | cost x | collisions | CPU s |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for v in open {
        match (&v.needs, needs_text(v, !flags.claim(r.id, &v.claim))) {
            (
                Some(Needs::Error {
                    error,
                    decisive_error,
                }),
                (_, Some(m)),
            ) => {
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {} | {} | {} |",
                    v.claim,
                    fmt_sig(*error, 2),
                    fmt_sig(*decisive_error, 2),
                    fmt_sig(m, 3),
                    fmt_sig(r.cost.collisions as f64 * m, 3),
                    fmt_sig(r.cost.cpu_seconds * m, 3)
                );
            }
            (_, (text, _)) => {
                let _ = writeln!(md, "| {} | {} | | | | |", v.claim, cell(&text));
            }
        }
    }
}
