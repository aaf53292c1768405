//! `grainflow diff <ref>` in a scratch git repository: a verdict file is committed, then
//! changed in the working copy. A flipped verdict is listed and exits 1; an unchanged file or
//! a number moved within its errors lists nothing and exits 0; a number moved by 10 combined
//! standard errors is listed and exits 0; a file missing at the ref exits 2.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use grainflow::report::verdicts::{ClaimRecord, Judgement, VerdictFile};

use common::scratch;

fn git(dir: &Path, args: &[&str]) {
    let out = Command::new("git")
        .args(["-c", "user.name=test", "-c", "user.email=test@example.org"])
        .args(["-c", "commit.gpgsign=false"])
        .args(args)
        .current_dir(dir)
        .output()
        .expect("git runs");
    assert!(
        out.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn diff(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out: Output = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .arg("diff")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn claim(id: &str, verdict: Judgement, value: f64, stderr: f64) -> ClaimRecord {
    ClaimRecord {
        stage: "fig2_07".into(),
        claim: id.into(),
        verdict,
        quantity: "Q".into(),
        value,
        stderr,
        parts: Vec::new(),
    }
}

fn file(claims: Vec<ClaimRecord>) -> VerdictFile {
    VerdictFile {
        profile: "ci".into(),
        master_seed: 1,
        commit: "0".repeat(40),
        dirty: false,
        engine_version: "test".into(),
        claims,
    }
}

fn write(dir: &Path, f: &VerdictFile) {
    grainflow::report::verdicts::write(f, dir).unwrap();
}

/// Three claims, each with value 1 and standard error 0.1.
fn committed() -> VerdictFile {
    file(vec![
        claim("C2.5", Judgement::NotReproduced, 1.0, 0.1),
        claim("C2.6", Judgement::Reproduced, 1.0, 0.1),
        claim("C2.7", Judgement::Inconclusive, 1.0, 0.1),
    ])
}

/// A repository with `committed()` at HEAD.
fn repo(name: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    git(&dir, &["init", "-q"]);
    write(&dir, &committed());
    git(&dir, &["add", "verdicts/ci.ron"]);
    git(&dir, &["commit", "-q", "-m", "verdicts"]);
    dir
}

#[test]
fn unchanged_file_exits_0_and_lists_nothing() {
    let dir = repo("diff-same");
    let (code, out, err) = diff(&dir, &["HEAD"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(
        out.contains("**0 verdicts flipped, 0 numbers moved"),
        "{out}"
    );
    assert!(!out.contains("| C2."), "{out}");
}

#[test]
fn flipped_verdict_exits_1_and_is_listed() {
    let dir = repo("diff-flip");
    let mut f = committed();
    f.claims[0].verdict = Judgement::Reproduced;
    write(&dir, &f);
    let (code, out, err) = diff(&dir, &["HEAD", "--profile", "ci"]);
    assert_eq!(code, Some(1), "{out}{err}");
    assert!(
        out.contains("| C2.5 | fig2_07 | verdict not reproduced → reproduced |"),
        "{out}"
    );
    assert!(err.contains("1 verdicts flipped against `HEAD`"), "{err}");
}

#[test]
fn numbers_are_listed_only_beyond_their_errors() {
    let dir = repo("diff-moves");
    // Within errors: 1 sigma of one side, 0.7 combined.
    let mut f = committed();
    f.claims[1].value = 1.1;
    write(&dir, &f);
    let (code, out, err) = diff(&dir, &["HEAD"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(!out.contains("| C2.6 |"), "{out}");

    // 10 combined standard errors: listed, but no verdict flipped, so exit 0.
    f.claims[1].value = 1.0 + 10.0 * 0.1 * 2f64.sqrt();
    write(&dir, &f);
    let (code, out, err) = diff(&dir, &["HEAD"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("| C2.6 | fig2_07 | number moved |"), "{out}");
    assert!(out.contains("| 10 se (Holm p"), "{out}");

    // A larger k no longer lists a 10-sigma move.
    let (code, out, _) = diff(&dir, &["HEAD", "--k", "12"]);
    assert_eq!(code, Some(0));
    assert!(!out.contains("| C2.6 |"), "{out}");
}

#[test]
fn missing_file_or_ref_exits_2() {
    let dir = repo("diff-missing");
    let (code, _, err) = diff(&dir, &["HEAD", "--profile", "quick"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("verdicts/quick.ron at `HEAD`: not found"),
        "{err}"
    );
    let (code, _, err) = diff(&dir, &["no-such-ref"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("at `no-such-ref`: not found"), "{err}");
    let (code, _, err) = diff(&dir, &["HEAD", "--k", "-1"]);
    assert_eq!(code, Some(2), "{err}");
    std::fs::remove_file(dir.join("verdicts/ci.ron")).unwrap();
    let (code, _, err) = diff(&dir, &["HEAD"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("verdicts/ci.ron: cannot read"), "{err}");
}
