//! End to end with the real engine at the `ci` profile, computing every stage once through
//! the binary: `report` from scratch (REPORT.md with captions, figures, the verdict file), a
//! cache-hit rerun that changes no byte, `--jobs 1` versus `--jobs 2` (and `run` writing no
//! figures), and `show --json`. (The per-stage snapshots are in stage_snapshots.rs.)

mod common;

use std::path::Path;
use std::process::{Command, Output};

use grainflow::registry::REGISTRY;
use grainflow::report::verdicts::VerdictFile;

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

#[test]
fn report_rerun_jobs_and_show() {
    let a = scratch("e2e-a");
    grainflow(&a, &["report", "--profile", "ci", "--jobs", "2"]);
    let md = std::fs::read_to_string(a.join("REPORT.md")).unwrap();
    assert!(
        md.contains("| V1 | box_eos |") && md.contains("| V2 | box_eos |"),
        "{md}"
    );
    assert!(md.contains("![box_eos](figures/box_eos.svg)"));
    // A reviewer reads REPORT.md as text too: no line runs past 400 characters, and every
    // summary link lands on an explicit anchor, which works on any Markdown host.
    let long: Vec<&str> = md.lines().filter(|l| l.chars().count() > 400).collect();
    assert!(long.is_empty(), "lines over 400 characters: {long:?}");
    for link in md.split("](#").skip(1) {
        let target = &link[..link.find(')').unwrap()];
        assert!(
            md.contains(&format!("<a id=\"{target}\"></a>")),
            "no anchor for #{target}"
        );
    }
    assert!(md.contains("](#stage-box_eos)"), "{md}");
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
    // Run files and the final states kept beside them (ci keeps them) are byte-identical
    // (their timings live in the sidecars beside them).
    let all_b = tree(&b.join("results/runs"));
    let ends = |name: &std::path::Path, tail: &str| name.to_string_lossy().ends_with(tail);
    let runs_b: Vec<_> = all_b
        .iter()
        .filter(|(name, _)| !ends(name, ".timing.ron"))
        .collect();
    let finals = runs_b
        .iter()
        .filter(|(name, _)| ends(name, ".final"))
        .count();
    assert_eq!(finals, 7, "one final state per run");
    assert_eq!(runs_b.len(), 14);
    assert_eq!(all_b.len(), 21, "one timing sidecar per run file");
    for (name, bytes) in runs_b {
        let in_a = std::fs::read(a.join("results/runs").join(name)).unwrap();
        assert!(*bytes == in_a, "{name:?} differs between --jobs 1 and 2");
    }
    // `run` writes no figures (only `report` does, for the report's profile).
    assert!(!b.join("figures").exists(), "run wrote figures");

    // show --json from the cache.
    let out = grainflow(&a, &["show", "box_eos", "--profile", "ci", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["id"], "box_eos");
    assert_eq!(v["profile"], "ci");
    assert_eq!(v["cost"]["runs"].as_u64(), Some(7));
    assert!(
        v["verdicts"][0]["parts"]
            .as_array()
            .is_some_and(|p| !p.is_empty()),
        "box_eos judges its claims from parts: {}",
        v["verdicts"][0]
    );
    for verdict in v["verdicts"].as_array().unwrap() {
        for key in ["claim", "verdict", "measured", "error", "thesis"] {
            assert!(verdict.get(key).is_some(), "{key} in {verdict}");
        }
    }
}
