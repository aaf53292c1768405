//! What a log shows: with standard error piped (CI, `nohup`, a file), `run` and `report` print
//! a progress line when they start computing (then at most once a minute) and a summary at the
//! end, beside "wrote ... REPORT.md".

mod common;

use common::{grainflow_ok, scratch};

/// stderr of the binary run in `dir` with stdout and stderr piped (not terminals).
fn stderr_of(dir: &std::path::Path, args: &[&str]) -> String {
    String::from_utf8_lossy(&grainflow_ok(dir, args).stderr).into_owned()
}

/// `box_eos` at ci has 7 runs: the first progress line names all 7 as left, and the summary
/// counts 7 computed and none cached; a second call computes nothing and says 7 cached (no
/// progress line, as nothing runs).
#[test]
fn piped_run_prints_progress_and_a_summary() {
    let dir = scratch("progress-run");
    let args = ["run", "box_eos", "--profile", "ci", "--results", "res"];
    let first = stderr_of(&dir, &args);
    assert!(
        first.contains("progress: runs 0 done, 7 left (0 cached)"),
        "{first}"
    );
    assert!(first.contains("ETA"), "{first}");
    assert!(
        first.contains("summary: 7 runs computed (0 failed), 0 cached"),
        "{first}"
    );
    let second = stderr_of(&dir, &args);
    assert!(!second.contains("progress:"), "{second}");
    assert!(
        second.contains("summary: 0 runs computed (0 failed), 7 cached"),
        "{second}"
    );
}

/// `report` puts the summary right before the line naming REPORT.md; `--quiet` prints neither.
#[test]
fn piped_report_ends_with_the_summary_beside_wrote() {
    let dir = scratch("progress-report");
    let args = [
        "report",
        "box_eos",
        "--profile",
        "ci",
        "--results",
        "res",
        "--out",
        "out",
    ];
    let err = stderr_of(&dir, &args);
    let lines: Vec<&str> = err.lines().collect();
    let wrote = lines
        .iter()
        .position(|l| l.starts_with("wrote ") && l.contains("REPORT.md"))
        .unwrap_or_else(|| panic!("no wrote line: {err}"));
    assert!(
        lines[wrote - 1].starts_with("summary: 7 runs computed"),
        "{err}"
    );
    let mut quiet = args.to_vec();
    quiet.push("--quiet");
    let q = stderr_of(&dir, &quiet);
    assert!(!q.contains("summary:") && !q.contains("progress:"), "{q}");
}
