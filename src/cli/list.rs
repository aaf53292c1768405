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
    let profiles = BUILTIN
        .iter()
        .map(|(name, _)| Ok((*name, Profile::resolve(name)?)))
        .collect::<Result<Vec<_>>>()?;
    let mut entries = Vec::new();
    for stage in REGISTRY.iter() {
        let mut cost = Vec::new();
        for (name, profile) in &profiles {
            let plan = pipeline::plan(&[*stage], &registry::ids(), profile, 0)?;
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
                    "{} {} runs ~{:.1e} coll ~{} (longest run ~{})",
                    c.profile,
                    c.runs,
                    c.collisions,
                    human_seconds(c.cpu_seconds),
                    human_seconds(c.longest_run_cpu_seconds)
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
