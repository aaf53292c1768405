//! Where a result came from: the git commit, dirty flag and source hash this binary was built
//! from (embedded by `build.rs`), and the engine version.

use serde::{Deserialize, Serialize};

use super::key::{engine_version, SOURCE_HASH};

/// Source state of the binary that computed a run or wrote a report.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceState {
    /// `git rev-parse HEAD` at build time, or "unknown" without git or outside a checkout.
    pub git_commit: String,
    /// Tracked files differed from the commit at build time (untracked files are ignored).
    pub git_dirty: bool,
    /// Hash of the sources that decide a run's result ([`SOURCE_HASH`]); empty in run files
    /// written before it was recorded.
    #[serde(default)]
    pub source_hash: String,
    /// Crate version plus `RESULT_FORMAT_VERSION`.
    pub engine_version: String,
}

impl SourceState {
    /// The state this binary was built from.
    pub fn current() -> Self {
        SourceState {
            git_commit: env!("GRAINFLOW_GIT_COMMIT").to_string(),
            git_dirty: env!("GRAINFLOW_GIT_DIRTY") == "true",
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

    /// The first 12 hex digits of the source hash, or "unknown" if none was recorded.
    pub fn short_source_hash(&self) -> &str {
        match self.source_hash.get(..12) {
            Some(short) => short,
            None => "unknown",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The build script embedded a well-formed state: a full commit id ("unknown" when built
    /// outside a checkout) and this build's source hash; a run file written before the
    /// source hash was recorded shows it as unknown.
    #[test]
    fn current_state_is_embedded_at_build_time() {
        let s = SourceState::current();
        let hex = |t: &str, len| t.len() == len && t.chars().all(|c| c.is_ascii_hexdigit());
        assert!(
            s.git_commit == "unknown" || hex(&s.git_commit, 40),
            "{}",
            s.git_commit
        );
        assert!(hex(&s.source_hash, 32) && s.source_hash == SOURCE_HASH);
        assert_eq!(s.short_source_hash(), &SOURCE_HASH[..12]);
        let old = SourceState {
            source_hash: String::new(),
            ..s
        };
        assert_eq!(old.short_source_hash(), "unknown");
    }
}
