//! `grainflow slurm`: the `paper` profile (or any other) on a Slurm cluster. It writes an
//! sbatch job array with one task per shard that still has runs missing from the cache
//! (`grainflow run --shard i/n`), and a gather job (`grainflow report --no-compute`) that
//! depends on the array with `afterany`, so that a failed shard makes the gather fail, naming
//! the missing runs, instead of leaving it pending. With `--submit` it submits both with
//! `sbatch`. Rerunning after a failure submits only the shards with runs still missing.
//!
//! Requests come from the cost estimates: the time limit is the longest submitted shard's
//! estimated CPU time with a margin; memory from the largest run's particle count.
//!
//! Tasks checkpoint their runs (`--checkpoint-every`, in collisions per particle) and are
//! submitted with `--requeue`: Slurm signals the batch shell [`SIGNAL_LEAD_SECONDS`] before
//! the time limit, the script requeues its task, and the task starts again later, resuming
//! each unfinished run from its newest checkpoint (a preempted task is requeued by Slurm
//! itself). So `--time` may be shorter than the longest run: it need only leave room for two
//! checkpoint intervals of the slowest run. With `--checkpoint-every 0` a task cut off by its
//! limit loses its unfinished run, and `--time` must exceed twice the longest run's estimate.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result};
use clap::Args;

use super::{plan_stages, select_stages, ProfileArgs};
use crate::fsutil::write_atomic;
use crate::pipeline::{estimated_cpu_seconds, partition, shard_costs, Cache, UserError};

/// Margin on the estimated CPU time of a shard for its time request: the estimates come
/// from assumed rates per scene (`grainflow list`), good to a factor of about 2.
const TIME_MARGIN: f64 = 2.0;
/// Added to every time request, for start-up, planning and storing results.
const TIME_SLACK_SECONDS: f64 = 600.0;
/// Memory request: a base for the process, plus this many bytes per particle of the largest
/// run (the engine holds about 300 B per particle, the `stiff` stage's S16; observables and
/// allocator slack take the rest).
const MEMORY_BASE_MIB: f64 = 512.0;
const MEMORY_PER_PARTICLE: f64 = 2048.0;
/// How long before its time limit Slurm signals a task's batch shell to requeue it.
const SIGNAL_LEAD_SECONDS: u32 = 120;

/// Arguments of `grainflow slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Stage ids (see `grainflow list`), or `all`.
    #[arg(required = true, value_name = "STAGE")]
    stages: Vec<String>,
    #[command(flatten)]
    profile: ProfileArgs,
    /// Number of shards the runs are split into (balanced by estimated cost); default: one
    /// per run, at most 256.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=10000))]
    shards: Option<u16>,
    /// At most this many array tasks at once (sbatch `--array=...%K`).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u16).range(1..=10000))]
    array_parallel: Option<u16>,
    /// Time limit per array task, HH:MM:SS; default: from the cost estimates. With
    /// checkpoints it must leave room for two checkpoint intervals of the slowest run (tasks
    /// requeue at their limit and resume); without, it must exceed twice the longest run's
    /// estimate.
    #[arg(long, value_name = "HH:MM:SS")]
    time: Option<String>,
    /// Checkpoint every this many collisions per particle (0: no checkpoints, no requeue).
    #[arg(long, value_name = "CPP", default_value_t = 500.0)]
    checkpoint_every: f64,
    /// Slurm partition.
    #[arg(long, value_name = "NAME")]
    partition: Option<String>,
    /// Folder for the job scripts and task logs.
    #[arg(long, default_value = "slurm")]
    dir: PathBuf,
    /// Where the gather job writes figures/, REPORT.md and verdicts/.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Submit with sbatch (the array, then the gather depending on it) instead of only
    /// writing the scripts.
    #[arg(long)]
    submit: bool,
}

/// HH:MM:SS (hours may exceed 24) to seconds.
fn parse_time(s: &str) -> Result<f64, UserError> {
    let bad = || {
        UserError::new(format!(
            "invalid --time `{s}`: allowed HH:MM:SS, e.g. 12:00:00"
        ))
    };
    let parts: Vec<u64> = s
        .split(':')
        .map(|p| p.parse().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match parts.as_slice() {
        [h, m, sec] if *m < 60 && *sec < 60 && h + m + sec > 0 => {
            Ok((h * 3600 + m * 60 + sec) as f64)
        }
        _ => Err(bad()),
    }
}

/// Seconds as HH:MM:SS, rounded up to the minute.
fn hms(seconds: f64) -> String {
    let minutes = (seconds / 60.0).ceil().max(1.0) as u64;
    format!("{:02}:{:02}:00", minutes / 60, minutes % 60)
}

/// An absolute form of `path` (relative to the current folder), for job scripts that may
/// start elsewhere.
fn absolute(path: &Path) -> Result<PathBuf> {
    Ok(if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .context("reading the current folder")?
            .join(path)
    })
}

/// Quote a word for a POSIX shell.
fn sh(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./:=,+%".contains(c))
    {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// Write the job scripts (and submit them with `--submit`).
pub fn main(args: SlurmArgs) -> Result<()> {
    let stages = select_stages(&args.stages)?;
    let limit = args.time.as_deref().map(parse_time).transpose()?;
    let plan = plan_stages(&stages, &args.profile)?;
    let count = args
        .shards
        .map_or(plan.runs.len().clamp(1, 256), usize::from);
    let shards = partition(&plan, count);
    let cache = Cache::new(&args.profile.results);
    let seed = plan.master_seed;
    let missing: Vec<usize> = (0..shards.len())
        .filter(|&k| shards[k].iter().any(|r| !cache.contains(&r.hash, seed)))
        .collect();
    let costs = shard_costs(&shards);
    let longest_run = missing.iter().map(|&k| costs[k].1).fold(0.0, f64::max);
    let longest_shard = missing.iter().map(|&k| costs[k].0).fold(0.0, f64::max);
    let checkpoints = args.checkpoint_every > 0.0;
    // Estimated CPU time between two checkpoints of the run where it is longest.
    let longest_interval = missing
        .iter()
        .flat_map(|&k| shards[k].iter())
        .map(|r| {
            let cpp = r.config.length.max_transient_cpp + r.config.length.sample_cpp;
            estimated_cpu_seconds(&r.config) * (args.checkpoint_every / cpp.max(1e-9)).min(1.0)
        })
        .fold(0.0, f64::max);
    let needed = longest_interval * TIME_MARGIN + f64::from(SIGNAL_LEAD_SECONDS);
    let time = match limit {
        Some(t) if checkpoints && t < needed => {
            return Err(UserError::new(format!(
                "--time {} is shorter than two checkpoint intervals of the slowest run plus the {SIGNAL_LEAD_SECONDS} s requeue notice ({}): a task would requeue before its next checkpoint; raise --time or lower --checkpoint-every",
                args.time.as_deref().unwrap_or_default(),
                hms(needed)
            ))
            .into())
        }
        Some(t) if !checkpoints && t < longest_run * TIME_MARGIN => {
            return Err(UserError::new(format!(
                "--time {} is shorter than twice the longest run's estimate ({}): with --checkpoint-every 0 runs do not checkpoint, so a task stopped at its limit loses its run; raise --time, turn checkpoints on, or leave --time out to use the estimate",
                args.time.as_deref().unwrap_or_default(),
                hms(longest_run)
            ))
            .into())
        }
        Some(t) => t,
        None => longest_shard * TIME_MARGIN + TIME_SLACK_SECONDS,
    };
    let max_n = missing
        .iter()
        .flat_map(|&k| shards[k].iter())
        .map(|r| r.config.scene.n())
        .max()
        .unwrap_or(0);
    let memory = (MEMORY_BASE_MIB + MEMORY_PER_PARTICLE * max_n as f64 / 1048576.0).ceil();

    let bin = std::env::current_exe().context("locating the grainflow binary")?;
    let results = absolute(&args.profile.results)?;
    let dir = absolute(&args.dir)?;
    let out = absolute(&args.out)?;
    let cwd = std::env::current_dir().context("reading the current folder")?;
    let logs = dir.join("logs");
    crate::fsutil::ensure_writable_dirs(&[(&logs, "--dir"), (&results, "--results")])?;
    let profile = &plan.profile.name;
    let profile_arg = &args.profile.profile;
    let ids: Vec<String> = stages.iter().map(|s| sh(s.id())).collect();
    let tag = profile.replace(|c: char| !c.is_ascii_alphanumeric(), "_");
    let common = |name: &str, script: &mut String| {
        let _ = writeln!(script, "#!/bin/bash");
        let _ = writeln!(script, "#SBATCH --job-name=grainflow-{tag}-{name}");
        let _ = writeln!(script, "#SBATCH --chdir={}", sh(&cwd.to_string_lossy()));
        if let Some(p) = &args.partition {
            let _ = writeln!(script, "#SBATCH --partition={}", sh(p));
        }
    };
    let run_args = format!(
        "--profile {} --seed {seed} --results {}",
        sh(profile_arg),
        sh(&results.to_string_lossy())
    );

    let mut array = String::new();
    common("shards", &mut array);
    let list: Vec<String> = missing.iter().map(|k| (k + 1).to_string()).collect();
    let throttle = args
        .array_parallel
        .map_or(String::new(), |k| format!("%{k}"));
    let _ = writeln!(array, "#SBATCH --array={}{throttle}", list.join(","));
    let _ = writeln!(array, "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1");
    let _ = writeln!(
        array,
        "#SBATCH --mem={memory:.0}M\n#SBATCH --time={}",
        hms(time)
    );
    let _ = writeln!(
        array,
        "#SBATCH --output={}",
        sh(&logs.join("shard-%A_%a.out").to_string_lossy())
    );
    if checkpoints {
        let _ = writeln!(
            array,
            "#SBATCH --requeue\n#SBATCH --signal=B:USR1@{SIGNAL_LEAD_SECONDS}"
        );
    }
    let _ = writeln!(
        array,
        "# {} runs in {} shards; this array computes the {} shards with runs missing from the cache.",
        plan.runs.len(),
        shards.len(),
        missing.len()
    );
    let command = format!(
        "{} run {} {run_args} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --jobs 1 --quiet --checkpoint-every {}",
        sh(&bin.to_string_lossy()),
        ids.join(" "),
        shards.len(),
        args.checkpoint_every.max(0.0)
    );
    if checkpoints {
        let _ = writeln!(array, "set -euo pipefail");
        let _ = writeln!(
            array,
            "# Near the time limit: stop the run and requeue this task; it resumes from the checkpoints."
        );
        let _ = writeln!(
            array,
            "trap 'kill -TERM \"$pid\" 2>/dev/null || true; scontrol requeue \"${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\"; exit 0' USR1"
        );
        let _ = writeln!(array, "{command} &\npid=$!\nwait \"$pid\"");
    } else {
        let _ = writeln!(array, "set -euo pipefail");
        let _ = writeln!(array, "exec {command}");
    }

    let mut gather = String::new();
    common("gather", &mut gather);
    let _ = writeln!(gather, "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1");
    let _ = writeln!(
        gather,
        "#SBATCH --mem={memory:.0}M\n#SBATCH --time=01:00:00"
    );
    let _ = writeln!(
        gather,
        "#SBATCH --output={}",
        sh(&logs.join("gather-%j.out").to_string_lossy())
    );
    let _ = writeln!(gather, "set -euo pipefail");
    let _ = writeln!(
        gather,
        "exec {} report {} {run_args} --no-compute --quiet --out {}",
        sh(&bin.to_string_lossy()),
        ids.join(" "),
        sh(&out.to_string_lossy())
    );

    let array_path = dir.join(format!("{tag}-shards.sbatch"));
    let gather_path = dir.join(format!("{tag}-gather.sbatch"));
    if missing.is_empty() {
        let _ = std::fs::remove_file(&array_path);
    } else {
        write_atomic(&array_path, array.as_bytes())?;
    }
    write_atomic(&gather_path, gather.as_bytes())?;
    println!(
        "{} runs in {} shards, {} with runs missing; per task: time {}, memory {memory:.0} MiB (longest run estimated {})",
        plan.runs.len(),
        shards.len(),
        missing.len(),
        hms(time),
        hms(longest_run)
    );
    if missing.is_empty() {
        println!("every run is cached; wrote {} only", gather_path.display());
    } else {
        println!(
            "wrote {} and {}",
            array_path.display(),
            gather_path.display()
        );
    }
    if !args.submit {
        println!(
            "submit: id=$(sbatch --parsable {}) && sbatch --dependency=afterany:$id {}",
            array_path.display(),
            gather_path.display()
        );
        return Ok(());
    }
    let dependency = if missing.is_empty() {
        None
    } else {
        let id = sbatch(&[array_path.to_string_lossy().as_ref()])?;
        println!("submitted array job {id}");
        Some(id)
    };
    let dep = dependency.map(|id| format!("--dependency=afterany:{id}"));
    let mut gather_args: Vec<&str> = dep.iter().map(String::as_str).collect();
    let gp = gather_path.to_string_lossy();
    gather_args.push(&gp);
    let id = sbatch(&gather_args)?;
    println!("submitted gather job {id}");
    Ok(())
}

/// `sbatch --parsable args...`: the job id.
fn sbatch(args: &[&str]) -> Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .context("running sbatch (is Slurm installed and on PATH?)")?;
    anyhow::ensure!(
        out.status.success(),
        "sbatch {} failed: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr).trim()
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    anyhow::ensure!(!id.is_empty(), "sbatch printed no job id");
    Ok(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// HH:MM:SS parses to seconds (hours past 24 allowed); malformed limits are user errors.
    #[test]
    fn time_limits() {
        assert_eq!(parse_time("01:30:00").unwrap(), 5400.0);
        assert_eq!(parse_time("48:00:05").unwrap(), 172805.0);
        for bad in ["1:60:00", "00:00:00", "12h", "1:2"] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
        assert_eq!(hms(5399.0), "01:30:00");
        assert_eq!(hms(1.0), "00:01:00");
    }

    /// Words with shell metacharacters are single-quoted; plain paths are left alone.
    #[test]
    fn shell_quoting() {
        assert_eq!(sh("/a/b-c_1.ron"), "/a/b-c_1.ron");
        assert_eq!(sh("a b"), "'a b'");
        assert_eq!(sh("it's"), r"'it'\''s'");
    }
}
