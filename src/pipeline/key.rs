//! Run identity. A run's [`ConfigHash`] (its configuration, the crate version and
//! `RESULT_FORMAT_VERSION`) gives its seed together with the master seed, so a run's result
//! never depends on which stage asked for it, in which order, on how many threads, or on
//! edits to the code. Its cache key, [`RunHash`], also covers the [`SOURCE_HASH`] of the code
//! that computes results, so a change to the engine, the scenes or the observables re-keys
//! (and so recomputes) every run, while a change to a stage's analysis, a plot or the report
//! reuses them.

use std::fmt;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::observe::result::RESULT_FORMAT_VERSION;
use crate::scenes::RunConfig;

/// Hash of the sources that decide a run's result, computed by `build.rs` with
/// [`super::source_hash::source_hash`].
pub const SOURCE_HASH: &str = env!("GRAINFLOW_SOURCE_HASH");

/// Engine version string recorded in provenance: crate version and result format version.
pub fn engine_version() -> String {
    format!(
        "grainflow {} (result format {})",
        env!("CARGO_PKG_VERSION"),
        RESULT_FORMAT_VERSION
    )
}

/// Canonical, compact RON of a run configuration: the text that is hashed.
pub fn canonical_ron(cfg: &RunConfig) -> Result<String> {
    ron::ser::to_string(cfg).context("serialising run configuration to RON")
}

/// Hash of a configuration with the crate and result format versions (64 lowercase hex
/// digits): what a run's seed derives from. It is the run hash of earlier versions, so seeds
/// did not change when the source hash joined the cache key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigHash(String);

impl ConfigHash {
    /// blake3 of the engine version, a newline and the canonical RON of `cfg`.
    pub fn of(cfg: &RunConfig) -> Result<Self> {
        let text = canonical_ron(cfg)?;
        let mut h = blake3::Hasher::new();
        h.update(engine_version().as_bytes());
        h.update(b"\n");
        h.update(text.as_bytes());
        Ok(ConfigHash(h.finalize().to_hex().to_string()))
    }

    /// The full hex digest.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Per-run seed: the first 8 bytes (little endian) of blake3(master_seed LE || hash hex).
    pub fn seed(&self, master_seed: u64) -> u64 {
        let mut h = blake3::Hasher::new();
        h.update(&master_seed.to_le_bytes());
        h.update(self.0.as_bytes());
        let bytes = h.finalize();
        let mut first = [0u8; 8];
        first.copy_from_slice(&bytes.as_bytes()[..8]);
        u64::from_le_bytes(first)
    }
}

/// Cache key of one run (64 lowercase hex digits): its configuration hash, the source hash
/// and the engine version.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct RunHash(String);

impl RunHash {
    /// Key of `cfg` computed by this binary's sources ([`SOURCE_HASH`]).
    pub fn of(cfg: &RunConfig) -> Result<Self> {
        Ok(Self::keyed(&ConfigHash::of(cfg)?, SOURCE_HASH))
    }

    /// Key of a configuration computed by the sources with hash `source_hash`: blake3 of the
    /// engine version, the configuration hash and the source hash, one per line.
    pub fn keyed(config: &ConfigHash, source_hash: &str) -> Self {
        let mut h = blake3::Hasher::new();
        for part in [engine_version().as_str(), config.as_str(), source_hash] {
            h.update(part.as_bytes());
            h.update(b"\n");
        }
        RunHash(h.finalize().to_hex().to_string())
    }

    /// The full hex digest.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// The first 12 hex digits, for display.
    pub fn short(&self) -> &str {
        &self.0[..12]
    }
}

impl fmt::Display for RunHash {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
