//! Computing a profile in shards, as a cluster does: `run --shard i/n` processes sharing one
//! cache folder, then `report --no-compute` gathering from the cache alone. The result files
//! must be byte-identical to a local run's (timings live in sidecars), a gather with runs
//! missing must fail naming them, and `grainflow slurm` must list only the shards with runs
//! still missing. With `GRAINFLOW_SLURM_CONF` set (`.ci/run` starts a single-node Slurm and
//! sets it), the same stages go through a real sbatch array and its afterany gather.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{scratch, tree};

/// Stages of the sharded runs: the validation box (7 runs) and the stiff cases (27 small runs
/// of every scene), a few seconds at `ci`.
const STAGES: [&str; 2] = ["box_eos", "stiff"];

fn grainflow(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let out = grainflow(dir, args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn with_stages<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    head.iter()
        .chain(STAGES.iter())
        .chain(tail.iter())
        .copied()
        .collect()
}

/// The run files (not their timing sidecars) of a results folder, by name.
fn run_files(results: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    tree(&results.join("runs"))
        .into_iter()
        .filter(|(name, _)| !name.to_string_lossy().ends_with(".timing.ron"))
        .collect()
}

/// The stages computed in one local process with two threads.
fn local(name: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = scratch(name);
    ok(
        &dir,
        &with_stages(
            &["run"],
            &[
                "--profile",
                "ci",
                "--jobs",
                "2",
                "--quiet",
                "--results",
                "res",
            ],
        ),
    );
    run_files(&dir.join("res"))
}

#[test]
fn shards_share_a_cache_and_gather_byte_identical_results() {
    let dir = scratch("shards");
    let shard = |k: &str| {
        ok(
            &dir,
            &with_stages(
                &["run"],
                &[
                    "--profile",
                    "ci",
                    "--shard",
                    k,
                    "--results",
                    "res",
                    "--quiet",
                ],
            ),
        )
    };
    for k in ["1/4", "2/4", "3/4"] {
        assert!(shard(k).contains(&format!("shard {k}:")));
    }
    // A gather before the last shard has run fails, naming the missing runs, and writes nothing.
    let gather = with_stages(
        &["report"],
        &[
            "--profile",
            "ci",
            "--results",
            "res",
            "--out",
            "out",
            "--no-compute",
            "--quiet",
        ],
    );
    let early = grainflow(&dir, &gather);
    let stderr = String::from_utf8_lossy(&early.stderr);
    assert_eq!(early.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--no-compute") && stderr.contains("are not in"),
        "{stderr}"
    );
    assert!(!dir.join("out/REPORT.md").exists());
    shard("4/4");
    ok(&dir, &gather);
    let md = std::fs::read_to_string(dir.join("out/REPORT.md")).unwrap();
    assert!(md.contains("| S16 | stiff |"), "{md}");
    // Every shard's files together are exactly a local run's files, byte for byte.
    let sharded = run_files(&dir.join("res"));
    let whole = local("shards-local");
    assert!(!whole.is_empty());
    assert_eq!(
        sharded.iter().map(|f| &f.0).collect::<Vec<_>>(),
        whole.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert!(
        sharded == whole,
        "sharded run files differ from a local run's"
    );
}

#[test]
fn slurm_scripts_cover_only_shards_with_missing_runs() {
    let dir = scratch("slurm-scripts");
    let slurm = |extra: &[&str]| {
        let mut args = vec![
            "slurm",
            "box_eos",
            "--profile",
            "ci",
            "--shards",
            "3",
            "--results",
            "res",
            "--dir",
            "sl",
        ];
        args.extend_from_slice(extra);
        ok(&dir, &args)
    };
    slurm(&[]);
    let array = std::fs::read_to_string(dir.join("sl/ci-shards.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=1,2,3\n"), "{array}");
    assert!(
        array.contains("--shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs 1"),
        "{array}"
    );
    let gather = std::fs::read_to_string(dir.join("sl/ci-gather.sbatch")).unwrap();
    assert!(gather.contains(" report box_eos ") && gather.contains("--no-compute"));
    ok(
        &dir,
        &[
            "run",
            "box_eos",
            "--profile",
            "ci",
            "--shard",
            "2/3",
            "--results",
            "res",
            "--quiet",
        ],
    );
    slurm(&["--array-parallel", "2"]);
    let array = std::fs::read_to_string(dir.join("sl/ci-shards.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=1,3%2\n"), "{array}");
    // A time limit below two checkpoint intervals plus the requeue notice is refused.
    let out = grainflow(
        &dir,
        &[
            "slurm",
            "fig2_07",
            "--profile",
            "paper",
            "--time",
            "00:01:00",
            "--dir",
            "sl2",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--time 00:01:00"), "{stderr}");
    assert!(!dir.join("sl2").exists());
    // With checkpoints (the default) a limit shorter than the longest run (5 h estimated) is
    // accepted, and its tasks requeue at their limit; without, it is refused.
    let half_hour = |extra: &[&'static str]| {
        let mut args = vec![
            "slurm",
            "fig2_07",
            "--profile",
            "paper",
            "--time",
            "00:30:00",
            "--dir",
            "sl3",
        ];
        args.extend_from_slice(extra);
        grainflow(&dir, &args)
    };
    let out = half_hour(&["--checkpoint-every", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--checkpoint-every 0"));
    let out = half_hour(&[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let array = std::fs::read_to_string(dir.join("sl3/paper-shards.sbatch")).unwrap();
    for line in [
        "#SBATCH --time=00:30:00\n",
        "#SBATCH --requeue\n",
        "#SBATCH --signal=B:USR1@120\n",
        "--checkpoint-every 500 &\n",
        "scontrol requeue",
    ] {
        assert!(array.contains(line), "{line:?} not in {array}");
    }
}

/// Job ids `grainflow slurm --submit` printed.
fn submitted(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter_map(|l| {
            l.rsplit_once(" job ")
                .filter(|_| l.starts_with("submitted"))
        })
        .map(|(_, id)| id.trim().to_string())
        .collect()
}

#[test]
fn slurm_array_and_gather_match_a_local_run() {
    let Ok(conf) = std::env::var("GRAINFLOW_SLURM_CONF") else {
        eprintln!("GRAINFLOW_SLURM_CONF is not set: no Slurm to submit to (see .ci/slurm.sh)");
        return;
    };
    let dir = scratch("slurm-cluster");
    let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .args(with_stages(
            &["slurm"],
            &[
                "--profile",
                "ci",
                "--shards",
                "4",
                "--results",
                "res",
                "--dir",
                "sl",
                "--out",
                "out",
                "--submit",
            ],
        ))
        .env("SLURM_CONF", &conf)
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ids = submitted(&stdout);
    assert_eq!(ids.len(), 2, "an array and a gather: {stdout}");
    let start = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &ids.join(",")])
            .env("SLURM_CONF", &conf)
            .output()
            .unwrap();
        if q.status.success() && q.stdout.iter().all(u8::is_ascii_whitespace) {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(900),
            "jobs still queued after 15 minutes"
        );
        std::thread::sleep(Duration::from_secs(2));
    }
    assert!(
        dir.join("out/REPORT.md").exists(),
        "the gather wrote no report; logs in {}",
        dir.join("sl/logs").display()
    );
    let cluster = run_files(&dir.join("res"));
    assert!(
        cluster == local("slurm-local"),
        "run files from the Slurm array differ from a local run's"
    );
}
