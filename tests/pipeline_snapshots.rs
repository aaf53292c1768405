//! End to end with the real engine at the `ci` profile, computing every stage once:
//! `report` from scratch (REPORT.md with captions, figures, the verdict file), one insta
//! snapshot per stage under `expected/` (qualitative metrics and verdicts, from the cache that
//! run filled), a cache-hit rerun, `--jobs 1` versus `--jobs 2` (and `run` writing no figures),
//! and `show --json`. `make bless` updates the snapshots.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use grainflow::pipeline::{self, Profile, Run, SourceState};
use grainflow::report::verdicts::VerdictFile;
use grainflow::stages::REGISTRY;
use serde_json::json;

use common::{scratch, tree};

fn grainflow(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A cached run with timing (the only non-deterministic numbers) zeroed.
fn physics(bytes: &[u8]) -> Run {
    let mut run: Run = ron::from_str(std::str::from_utf8(bytes).unwrap()).unwrap();
    run.cpu_seconds = 0.0;
    run.result.counters.cpu_seconds = 0.0;
    run.result.counters.collisions_per_second = 0.0;
    run
}

/// Unreferenced snapshots are errors (cargo-insta's `unreferenced: reject`, enforced here for
/// plain `cargo test` too).
fn reject_unreferenced(expected: &Path) {
    let Ok(entries) = std::fs::read_dir(expected) else {
        return;
    };
    for e in entries {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if let Some(id) = name.strip_suffix(".snap") {
            assert!(
                REGISTRY.iter().any(|s| s.id() == id),
                "expected/{name} belongs to no registered stage; delete it"
            );
        }
    }
}

fn check_snapshots(results: &Path) {
    let expected = Path::new(env!("CARGO_MANIFEST_DIR")).join("expected");
    reject_unreferenced(&expected);
    let profile = Profile::resolve("ci").unwrap();
    let plan = pipeline::plan(REGISTRY, &profile, grainflow::cli::DEFAULT_SEED).unwrap();
    let done = pipeline::load_cached(&plan, results);
    assert_eq!(done.runs.len(), plan.runs.len(), "report cached every run");
    let source = SourceState::current();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(&expected);
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    settings.bind(|| {
        for planned in &plan.stages {
            let r = pipeline::analyse(&plan, &done, planned, &source).unwrap();
            let verdicts: Vec<_> = r
                .verdicts
                .iter()
                .map(|v| json!({"claim": v.claim, "verdict": v.verdict}))
                .collect();
            let snap = json!({"verdicts": verdicts, "metrics": r.metrics});
            insta::assert_snapshot!(r.id, serde_json::to_string_pretty(&snap).unwrap());
        }
    });
}

#[test]
fn report_snapshots_rerun_jobs_and_show() {
    let a = scratch("e2e-a");
    grainflow(&a, &["report", "--profile", "ci", "--jobs", "2"]);
    let md = std::fs::read_to_string(a.join("REPORT.md")).unwrap();
    assert!(
        md.contains("| V1 | box_eos |") && md.contains("| V2 | box_eos |"),
        "{md}"
    );
    assert!(md.contains("![box_eos](figures/box_eos.svg)"));
    assert!(md.contains("## Cost") && md.contains("| `ci` (this report) |"));
    for f in ["figures/box_eos.svg", "figures/box_eos.png"] {
        assert!(a.join(f).metadata().unwrap().len() > 1000, "{f}");
    }
    // Under a replicated figure, the thesis's caption, wrapped into short lines.
    assert!(
        md.contains("*Thesis Fig. 2.7:* (a) Effect of wall-roughness"),
        "{md}"
    );
    let caption = md
        .lines()
        .skip_while(|l| !l.starts_with("*Thesis Fig. 2.7:*"));
    assert!(caption.take_while(|l| !l.is_empty()).all(|l| l.len() < 400));

    // Beside REPORT.md, the verdict file: every claim of the summary table, as in the report.
    let text = std::fs::read_to_string(a.join("verdicts/ci.ron")).unwrap();
    let file = VerdictFile::parse(&text).unwrap();
    assert_eq!(file.profile, "ci");
    let claims: usize = REGISTRY.iter().map(|s| s.claims().len()).sum();
    assert_eq!(file.claims.len(), claims);
    let v1 = file.claims.iter().find(|c| c.claim == "V1").unwrap();
    assert!(
        md.contains(&format!("| V1 | box_eos | {} |", v1.verdict)),
        "{md}"
    );

    check_snapshots(&a.join("results"));

    // Rerun: every run is a cache hit and the output is byte-identical.
    let before = tree(&a);
    let start = std::time::Instant::now();
    let second = grainflow(&a, &["report", "--profile", "ci"]);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(stderr.contains(" 0 computed"), "{stderr}");
    assert!(start.elapsed().as_secs() < 60);
    assert!(tree(&a) == before, "rerun changed outputs");

    // box_eos with --jobs 1 in a fresh folder: the same physics.
    let b = scratch("e2e-b");
    grainflow(
        &b,
        &[
            "run",
            "box_eos",
            "--profile",
            "ci",
            "--jobs",
            "1",
            "--quiet",
        ],
    );
    let runs_b = tree(&b.join("results/runs"));
    assert_eq!(runs_b.len(), 7);
    for (name, bytes) in &runs_b {
        let in_a = std::fs::read(a.join("results/runs").join(name)).unwrap();
        assert!(
            physics(bytes) == physics(&in_a),
            "{name:?} differs between --jobs 1 and 2"
        );
    }
    // `run` writes no figures (only `report` does, for the report's profile).
    assert!(!b.join("figures").exists(), "run wrote figures");

    // show --json from the cache.
    let out = grainflow(&a, &["show", "box_eos", "--profile", "ci", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["id"], "box_eos");
    assert_eq!(v["profile"], "ci");
    assert!(v["metrics"].is_object() && v["cost"]["runs"].as_u64() == Some(7));
    for verdict in v["verdicts"].as_array().unwrap() {
        for key in ["claim", "verdict", "measured", "error", "thesis"] {
            assert!(verdict.get(key).is_some(), "{key} in {verdict}");
        }
    }
}
