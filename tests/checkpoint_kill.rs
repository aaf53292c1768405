//! Checkpointed runs in a real process (issue 21): `grainflow run` is killed with SIGKILL a
//! seeded number of new checkpoint files after it starts, rerun, killed again, and so on until
//! it finishes by itself. Its run files must be byte-identical to an uninterrupted run's
//! without checkpoints, and no checkpoint may be left in the cache once the results are
//! stored.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{scratch, tree};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The validation box at `ci`: 7 runs of a few seconds in all.
const STAGE: &str = "box_eos";

fn command(dir: &Path, checkpoint_every: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_grainflow"));
    c.args([
        "run",
        STAGE,
        "--profile",
        "ci",
        "--results",
        "res",
        "--jobs",
        "1",
        "--quiet",
        "--checkpoint-every",
        checkpoint_every,
    ])
    .current_dir(dir)
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    c
}

/// The result files (no timing sidecars, no temporary files a kill left behind), by name.
fn run_files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    tree(&dir.join("res/runs"))
        .into_iter()
        .filter(|(name, _)| {
            let name = name.to_string_lossy();
            name.ends_with(".ron") && !name.ends_with(".timing.ron") && !name.contains(".tmp-")
        })
        .collect()
}

/// Names of the checkpoint files in the cache now.
fn checkpoints(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir.join("res/runs"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".ckpt.") && !n.starts_with(".tmp-"))
        .collect()
}

#[test]
fn killed_runs_resume_to_identical_result_files() {
    let plain = scratch("kill-plain");
    let status = command(&plain, "0").status().expect("the binary runs");
    assert!(status.success());
    let reference = run_files(&plain);
    assert!(!reference.is_empty());

    let dir = scratch("kill-resumed");
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut kills = 0;
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        assert!(
            Instant::now() < deadline,
            "no completion after {kills} kills"
        );
        let wait_for = rng.random_range(1..=3);
        let mut seen: Vec<String> = checkpoints(&dir);
        let mut fresh = 0;
        let mut child = command(&dir, "1").spawn().expect("the binary runs");
        let finished = loop {
            if let Some(status) = child.try_wait().expect("waiting") {
                assert!(status.success(), "grainflow run failed: {status}");
                break true;
            }
            for name in checkpoints(&dir) {
                if !seen.contains(&name) {
                    seen.push(name);
                    fresh += 1;
                }
            }
            if fresh >= wait_for {
                child.kill().expect("SIGKILL");
                child.wait().expect("reaped");
                kills += 1;
                break false;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        if finished {
            break;
        }
    }
    assert!(kills >= 3, "killed only {kills} times");
    assert_eq!(
        run_files(&dir),
        reference,
        "resumed result files differ from an uninterrupted run's"
    );
    assert_eq!(checkpoints(&dir), Vec::<String>::new(), "checkpoints left");
}
