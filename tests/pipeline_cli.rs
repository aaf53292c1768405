//! Bad input to the binary: a one-line error naming the option or field and its allowed
//! range, exit code 2, no panic, nothing written.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{scratch, tree};

/// Run the binary in `dir`; `run` gets `--results res` appended, `report` also `--out out`.
fn grainflow(dir: &Path, args: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_grainflow"));
    cmd.args(args).current_dir(dir);
    if matches!(args.first(), Some(&"run") | Some(&"report")) {
        cmd.args(["--results", "res"]);
    }
    if args.first() == Some(&"report") {
        cmd.args(["--out", "out"]);
    }
    cmd.output().expect("the binary runs")
}

/// Assert exit code 2 with one stderr line containing every `needle`, and an untouched folder.
fn rejected(name: &str, args: &[&str], needles: &[&str]) {
    rejected_in(&scratch(name), args, needles);
}

fn rejected_in(dir: &Path, args: &[&str], needles: &[&str]) {
    let before = tree(dir);
    let out = grainflow(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        lines.len() == 1 || lines.iter().any(|l| l.contains("--help")),
        "one-line error for {args:?}: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: expected `{n}` in: {stderr}");
    }
    assert!(tree(dir) == before, "{args:?} wrote files");
    assert!(
        !dir.join("res").exists() && !dir.join("out").exists(),
        "{args:?} created folders"
    );
}

/// The ci profile with one textual substitution, written into `dir`.
fn profile_with(dir: &Path, from: &str, to: &str) -> String {
    let ci = grainflow::pipeline::profile::BUILTIN[0].1;
    assert!(ci.contains(from), "ci profile lacks `{from}`");
    std::fs::write(dir.join("bad.ron"), ci.replacen(from, to, 1)).unwrap();
    "bad.ron".to_string()
}

#[test]
fn unknown_stage() {
    rejected(
        "stage",
        &["run", "fig9_99", "--profile", "ci"],
        &["unknown stage `fig9_99`", "box_eos"],
    );
    rejected("show-stage", &["show", "nope"], &["unknown stage `nope`"]);
}

#[test]
fn unknown_profile() {
    rejected(
        "profile",
        &["run", "all", "--profile", "fast"],
        &["--profile fast", "ci, quick, paper"],
    );
    rejected(
        "profile-file",
        &["report", "--profile", "missing.ron"],
        &["--profile missing.ron"],
    );
}

#[test]
fn bad_options() {
    rejected(
        "jobs",
        &["run", "all", "--jobs", "0"],
        &["--jobs", "1..=256"],
    );
    rejected("seed", &["run", "all", "--seed", "abc"], &["--seed"]);
    rejected("nostage", &["run"], &["STAGE"]);
}

#[test]
fn profile_typo_is_named() {
    let dir = scratch("typo");
    // The shared chapter-2 block is the first to write `sample_cpp` on a line of its own.
    let p = profile_with(&dir, "\n            sample_cpp", "\n            sampel_cpp");
    rejected_in(
        &dir,
        &["run", "all", "--profile", &p],
        &["sampel_cpp", "shared `channel`"],
    );
    let p = profile_with(&dir, "\"box_eos\"", "\"box_eo\"");
    rejected_in(
        &dir,
        &["run", "all", "--profile", &p],
        &["unknown stage `box_eo`"],
    );
}

#[test]
fn missing_field_in_profile_is_named() {
    let dir = scratch("missing");
    let p = profile_with(&dir, "batches: 10,", "");
    rejected_in(&dir, &["run", "all", "--profile", &p], &["batches"]);
}

#[test]
fn out_of_range_run_fields_are_named() {
    let dir = scratch("range");
    for (from, to, needles) in [
        ("n: 400", "n: 0", ["n = 0", "1 to 5e7"]),
        ("0.4]", "0.95]", ["nu = 0.95", "(0, 0.9)"]),
        ("batches: 10", "batches: 1", ["batches = 1", "2 to 1000"]),
        (
            "snapshot_every_cpp: 10.0",
            "snapshot_every_cpp: -1.0",
            ["snapshot_every_cpp", "(0, sample_cpp]"],
        ),
        (
            "sample_cpp: 1000.0",
            "sample_cpp: -1000.0",
            ["sample_cpp = -1000", "> 0"],
        ),
    ] {
        let p = profile_with(&dir, from, to);
        rejected_in(&dir, &["report", "--profile", &p], &needles);
    }
}

#[test]
fn unwritable_output_folder() {
    let dir = scratch("unwritable");
    std::fs::write(dir.join("file"), b"not a folder").unwrap();
    let before = tree(&dir);
    let cases: [&[&str]; 3] = [
        &["run", "box_eos", "--profile", "ci", "--results", "file/res"],
        &["report", "--profile", "ci", "--out", "file/sub"],
        &["report", "--profile", "ci", "--results", "file/res"],
    ];
    for args in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains("not writable") && stderr.contains("file/"),
            "{stderr}"
        );
        assert!(tree(&dir) == before, "nothing written");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no folders created"
        );
    }
}

#[test]
fn list_json_has_every_stage() {
    let out = grainflow(&scratch("list"), &["list", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), grainflow::registry::REGISTRY.len());
    for e in arr {
        for key in ["id", "title", "scene", "claims", "cost"] {
            assert!(e.get(key).is_some(), "missing {key} in {e}");
        }
    }
    let text = grainflow(&scratch("list-text"), &["list"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("box_eos"));
}

/// The README's table of the paper profile's cost per stage is what `grainflow list
/// --markdown paper` prints today, so it cannot go stale when a profile or rate changes.
#[test]
fn readme_paper_cost_table_is_current() {
    let out = grainflow(&scratch("list-md"), &["list", "--markdown", "paper"]);
    assert!(out.status.success());
    let table = String::from_utf8(out.stdout).unwrap();
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let (start, end) = (
        "<!-- grainflow list --markdown paper -->\n",
        "<!-- end of grainflow list --markdown paper -->",
    );
    let from = readme.find(start).expect("README has the paper cost table") + start.len();
    let to = from + readme[from..].find(end).expect("the table's end marker");
    assert_eq!(
        readme[from..to].trim(),
        table.trim(),
        "README's paper cost table is stale: paste `grainflow list --markdown paper` there"
    );
    let bad = grainflow(&scratch("list-md-bad"), &["list", "--markdown", "papr"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("allowed: ci, quick, paper"));
}

#[test]
fn help_describes_subcommands() {
    let out = grainflow(&scratch("help"), &["--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for sub in ["list", "run", "report", "diff", "show", "sim", "bench"] {
        assert!(text.contains(sub), "{sub} in --help: {text}");
    }
    let out = grainflow(&scratch("help-run"), &["run", "--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("--profile") && text.contains("--jobs") && text.contains("--quiet"));
}
