//! `grainflow list`: the stage catalogue with cost estimates per profile.

use anyhow::Result;
use clap::Args;
use serde::Serialize;

use crate::pipeline::{self, profile::BUILTIN, Profile};
use crate::registry::{self, REGISTRY};

/// Arguments of `grainflow list`.
#[derive(Debug, Args)]
pub struct ListArgs {
    /// Print a JSON array of {id, title, scene, claims, cost}.
    #[arg(long)]
    json: bool,
    /// Print one built-in profile's cost as a Markdown table, one row per stage, in
    /// CPU-hours with the longest single run (the README's paper table is this output).
    #[arg(long, value_name = "PROFILE", conflicts_with = "json")]
    markdown: Option<String>,
    /// Only these stages (ids), e.g. `grainflow list seeds`.
    #[arg(value_name = "STAGE", conflicts_with = "markdown")]
    stages: Vec<String>,
    /// Only this built-in profile's cost.
    #[arg(long, value_name = "PROFILE", conflicts_with = "markdown")]
    profile: Option<String>,
}

#[derive(Serialize)]
struct Estimate {
    profile: &'static str,
    runs: usize,
    collisions: f64,
    cpu_seconds: f64,
    /// Estimated CPU seconds of the stage's longest single run: the least wall time any
    /// number of cores (or cluster tasks) can take.
    longest_run_cpu_seconds: f64,
    /// Runs no other stage plans at this profile: what the stage adds to the profile's cost.
    added_runs: usize,
    /// Their estimated CPU seconds.
    added_cpu_seconds: f64,
}

#[derive(Serialize)]
struct Entry {
    id: &'static str,
    title: &'static str,
    scene: String,
    claims: Vec<&'static str>,
    cost: Vec<Estimate>,
}

/// Print every stage with its claims and estimated cost at each built-in profile.
pub fn main(args: ListArgs) -> Result<()> {
    let unknown = |what: &str, allowed: Vec<&str>| {
        crate::pipeline::UserError::new(format!("{what}; allowed: {}", allowed.join(", ")))
    };
    if let Some(id) = args.stages.iter().find(|id| registry::find(id).is_none()) {
        return Err(unknown(&format!("unknown stage {id}"), registry::ids()).into());
    }
    if let Some(p) = args.profile.as_deref() {
        if !BUILTIN.iter().any(|(n, _)| *n == p) {
            let names = BUILTIN.iter().map(|(n, _)| *n).collect();
            return Err(unknown(&format!("--profile {p}: unknown profile"), names).into());
        }
    }
    let profiles = BUILTIN
        .iter()
        .filter(|(name, _)| args.profile.as_deref().is_none_or(|p| p == *name))
        .map(|(name, _)| {
            let profile = Profile::resolve(name)?;
            let whole = pipeline::plan(&REGISTRY, &registry::ids(), &profile, 0)?;
            Ok((*name, profile, whole))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut entries = Vec::new();
    let chosen = REGISTRY
        .iter()
        .filter(|s| args.stages.is_empty() || args.stages.iter().any(|id| id == s.id()));
    for stage in chosen {
        let mut cost = Vec::new();
        for (name, profile, whole) in &profiles {
            let plan = pipeline::plan(&[*stage], &registry::ids(), profile, 0)?;
            let alone: Vec<_> = plan
                .runs
                .keys()
                .filter_map(|h| whole.runs.get(h))
                .filter(|r| r.stages == [stage.id()])
                .collect();
            let (collisions, cpu_seconds) = plan.estimated_cost();
            let longest = plan
                .runs
                .values()
                .map(|r| pipeline::estimated_cpu_seconds(&r.config))
                .fold(0.0, f64::max);
            cost.push(Estimate {
                profile: name,
                runs: plan.runs.len(),
                collisions,
                cpu_seconds,
                longest_run_cpu_seconds: longest,
                added_runs: alone.len(),
                added_cpu_seconds: alone
                    .iter()
                    .map(|r| pipeline::estimated_cpu_seconds(&r.config))
                    .sum(),
            });
        }
        entries.push(Entry {
            id: stage.id(),
            title: stage.title(),
            scene: stage.scene().to_string(),
            claims: stage.claims().iter().map(|c| c.id).collect(),
            cost,
        });
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&entries)?);
        return Ok(());
    }
    if let Some(p) = &args.markdown {
        print!("{}", markdown_table(&entries, p)?);
        return Ok(());
    }
    for e in &entries {
        println!("{:<10} {:<11} {}", e.id, e.scene, e.title);
        println!("{:<10} claims: {}", "", e.claims.join(", "));
        let costs: Vec<String> = e
            .cost
            .iter()
            .map(|c| {
                format!(
                    "{} {} runs ~{:.1e} coll ~{} (longest run ~{}; {} runs ~{} no other stage plans)",
                    c.profile,
                    c.runs,
                    c.collisions,
                    human_seconds(c.cpu_seconds),
                    human_seconds(c.longest_run_cpu_seconds),
                    c.added_runs,
                    human_seconds(c.added_cpu_seconds)
                )
            })
            .collect();
        println!("{:<10} cost: {}", "", costs.join("; "));
    }
    println!(
        "(cost: estimated pair collisions (N x cpp) and CPU time at {}; the longest run bounds the wall time of any sharding)",
        pipeline::assumed_rates()
    );
    Ok(())
}

/// The cost of every stage at `profile` as a Markdown table, with a total row (the total
/// counts a run shared by stages once per stage, so it bounds the profile's cost from above).
fn markdown_table(entries: &[Entry], profile: &str) -> Result<String> {
    if !BUILTIN.iter().any(|(n, _)| *n == profile) {
        let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
        return Err(crate::pipeline::UserError::new(format!(
            "--markdown {profile}: unknown profile; allowed: {}",
            names.join(", ")
        ))
        .into());
    }
    let mut md = String::from(
        "| stage | runs | collisions | CPU-hours | longest run, CPU-hours |\n|---|---|---|---|---|\n",
    );
    let mut total = (0usize, 0.0, 0.0, 0.0f64);
    for e in entries {
        let c = e
            .cost
            .iter()
            .find(|c| c.profile == profile)
            .expect("every entry has every built-in profile");
        md += &format!(
            "| {} | {} | {:.1e} | {:.2} | {:.2} |\n",
            e.id,
            c.runs,
            c.collisions,
            c.cpu_seconds / 3600.0,
            c.longest_run_cpu_seconds / 3600.0
        );
        total = (
            total.0 + c.runs,
            total.1 + c.collisions,
            total.2 + c.cpu_seconds,
            total.3.max(c.longest_run_cpu_seconds),
        );
    }
    md += &format!(
        "| all (runs shared by stages counted per stage) | {} | {:.1e} | {:.1} | {:.2} |\n",
        total.0,
        total.1,
        total.2 / 3600.0,
        total.3 / 3600.0
    );
    Ok(md)
}

fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}
