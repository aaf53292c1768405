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

fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}
