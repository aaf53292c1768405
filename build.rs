//! Build script: embeds what the binary is built from.
//!
//! - `GRAINFLOW_SOURCE_HASH`: the hash of the sources that decide a run's result (see
//!   `src/pipeline/source_hash.rs`, shared with the library), part of every cache key.
//! - `GRAINFLOW_GIT_COMMIT`, `GRAINFLOW_GIT_DIRTY`: the checkout's commit and whether tracked
//!   files differed from it; "unknown" and false without git or outside a checkout.
//!
//! The script reruns when anything under `src/`, `Cargo.toml` or `Cargo.lock` changes (so the
//! dirty flag follows edits to the crate) and when HEAD, the branch it points to, the packed
//! refs or the index change (commits, checkouts, staging).

#[path = "src/pipeline/source_hash.rs"]
mod source_hash;

use std::env;
use std::error::Error;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() -> Result<(), Box<dyn Error>> {
    let root = PathBuf::from(env::var("CARGO_MANIFEST_DIR")?);
    for path in ["build.rs", "Cargo.toml", "src"] {
        watch(path);
    }
    for rel in source_hash::HASHED_PATHS {
        if !root.join(rel).exists() {
            return Err(format!("{rel} is listed in HASHED_PATHS but does not exist").into());
        }
        watch(rel);
    }
    let hash = source_hash::source_hash(&root)?;
    println!("cargo:rustc-env=GRAINFLOW_SOURCE_HASH={hash}");

    let commit = git(&root, &["rev-parse", "HEAD"]);
    let dirty = commit.is_some()
        && git(
            &root,
            &[
                "--no-optional-locks",
                "status",
                "--porcelain",
                "--untracked-files=no",
            ],
        )
        .is_some_and(|s| !s.is_empty());
    if commit.is_some() {
        for file in git_state_files(&root) {
            watch(file.display());
        }
    }
    let commit = commit.unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=GRAINFLOW_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=GRAINFLOW_GIT_DIRTY={dirty}");
    Ok(())
}

fn watch(path: impl Display) {
    println!("cargo:rerun-if-changed={path}");
}

/// Trimmed stdout of a successful `git` call in `root`; `None` if git is missing or fails.
/// (`--no-optional-locks` keeps `git status` from rewriting the index it is watched by.)
fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(root)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The existing files whose change means a new commit, checkout or staged change: HEAD, the
/// index, the packed refs and the branch HEAD points to (its folder while the branch is only
/// packed). Located with `git rev-parse --git-path`, since in a worktree `.git` is a file.
fn git_state_files(root: &Path) -> Vec<PathBuf> {
    let mut names = vec!["HEAD".to_string(), "index".into(), "packed-refs".into()];
    names.extend(git(root, &["symbolic-ref", "-q", "HEAD"]));
    let mut files = Vec::new();
    for name in &names {
        let Some(path) = git(root, &["rev-parse", "--git-path", name]) else {
            continue;
        };
        let path = root.join(path);
        if path.exists() {
            files.push(path);
        } else if let Some(dir) = path
            .parent()
            .filter(|d| d.is_dir() && name.starts_with("refs/"))
        {
            files.push(dir.to_path_buf());
        }
    }
    files
}
