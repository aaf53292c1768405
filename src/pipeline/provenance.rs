//! Where a result came from: git commit and dirty flag of the working tree, engine version.

use std::process::Command;

use serde::{Deserialize, Serialize};

use super::key::{engine_version, SOURCE_HASH};

/// Source state at the time a run was computed or a report was written.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceState {
    /// `git rev-parse HEAD`, or "unknown" outside a git checkout.
    pub git_commit: String,
    /// Tracked files differ from the commit (untracked files are ignored).
    pub git_dirty: bool,
    /// Hash of the sources that decide a run's result ([`SOURCE_HASH`]); empty in run files
    /// written before it was recorded.
    #[serde(default)]
    pub source_hash: String,
    /// Crate version plus `RESULT_FORMAT_VERSION`.
    pub engine_version: String,
}

impl SourceState {
    /// Ask git about the current directory's checkout.
    pub fn current() -> Self {
        let git = |args: &[&str]| -> Option<String> {
            let out = Command::new("git").args(args).output().ok()?;
            out.status
                .success()
                .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        };
        let commit = git(&["rev-parse", "HEAD"]);
        let dirty = commit.is_some()
            && git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
        SourceState {
            git_commit: commit.unwrap_or_else(|| "unknown".to_string()),
            git_dirty: dirty,
            source_hash: SOURCE_HASH.to_string(),
            engine_version: engine_version(),
        }
    }

    /// `abc123def456` or `abc123def456 (dirty)`.
    pub fn describe(&self) -> String {
        let short: String = self.git_commit.chars().take(12).collect();
        if self.git_dirty {
            format!("{short} (dirty)")
        } else {
            short
        }
    }
}
