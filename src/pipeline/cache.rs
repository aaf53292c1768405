//! The result cache: one RON file per run under `<results>/runs/`, named by run hash and
//! master seed, holding provenance, the configuration and the result. The run's timings (CPU
//! seconds and collision rates, which no two computations share) sit in a sidecar file beside
//! it (`<name>.timing.ron`), so the run file itself is byte-identical wherever and however the
//! run was computed: any thread count, shard, cluster task or resume. Files are written
//! atomically, so concurrent writers sharing one cache folder never leave a partial file, and
//! two writers storing the same run write the same bytes. A run file that does not parse or
//! whose configuration and recorded source hash do not key it as its name says is reported
//! and treated as missing, so it is recomputed; a missing or unreadable sidecar only leaves
//! the timings unknown (zero).
//!
//! A run continued by k windows (`grainflow run --extend k`) is a file of its own,
//! `<name>.ext<k>.ron`, keyed by (run hash, k); its configuration is the run's own. A run's
//! final state (the state at the end of its last window, from which a continuation starts)
//! sits beside its run file as `<name>[.ext<k>].final`, only the newest of each run kept:
//! 364 bytes per particle for a dense 3D box on neighbour lists, 248 on cells, 284 in a 2D
//! annulus (measured in tests/extend.rs and on box_eos at ci).

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::key::{ConfigHash, RunHash};
use super::provenance::SourceState;
use crate::fsutil::write_atomic;
use crate::observe::result::RunResult;
use crate::scenes::RunConfig;

/// One finished run as stored on disk and handed to stages.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// The cache key: `config`'s hash keyed with `source.source_hash` and the engine version.
    pub hash: RunHash,
    /// Master seed of the invocation that computed it.
    pub master_seed: u64,
    /// Seed passed to the engine, derived from `master_seed` and `config`'s hash.
    pub seed: u64,
    /// Commit, dirty flag, source hash and engine version of the binary that computed it.
    pub source: SourceState,
    /// How long it took (stored in the sidecar file, not in the run file).
    #[serde(skip)]
    pub timing: Timing,
    /// What was simulated.
    pub config: RunConfig,
    /// What came out.
    pub result: RunResult,
    /// Windows sampled after the configured one and merged into `result` (0: none).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub extensions: usize,
}

fn is_zero(k: &usize) -> bool {
    *k == 0
}

/// A run's timings: machine-dependent, so kept apart from its result.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// CPU seconds the engine reported for the whole run.
    pub cpu_seconds: f64,
    /// Pair collisions per CPU second over the sampling window.
    pub collisions_per_second: f64,
}

impl Run {
    /// The run with its timings taken out of the result (the form stored in the run file).
    fn without_timing(&self) -> Run {
        let mut bare = self.clone();
        bare.result.counters.cpu_seconds = 0.0;
        bare.result.counters.collisions_per_second = 0.0;
        bare.timing = Timing::default();
        bare
    }

    /// Put timings back into the run and its result's counters.
    fn with_timing(mut self, timing: Timing) -> Run {
        self.result.counters.cpu_seconds = timing.cpu_seconds;
        self.result.counters.collisions_per_second = timing.collisions_per_second;
        self.timing = timing;
        self
    }
}

/// What looking a run up in the cache found.
pub enum Lookup {
    /// A valid stored run.
    Hit(Box<Run>),
    /// No file.
    Miss,
    /// A file that cannot be trusted; the reason says why.
    Corrupt(String),
}

/// The on-disk cache rooted at a results folder.
#[derive(Clone, Debug)]
pub struct Cache {
    dir: PathBuf,
}

impl Cache {
    /// Cache under `<results>/runs`.
    pub fn new(results_dir: &Path) -> Self {
        Cache {
            dir: results_dir.join("runs"),
        }
    }

    /// The folder holding the run files.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// File for one run at one master seed.
    pub fn path(&self, hash: &RunHash, master_seed: u64) -> PathBuf {
        self.path_extended(hash, master_seed, 0)
    }

    /// File for one run at one master seed continued by `extensions` windows.
    pub fn path_extended(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> PathBuf {
        with_suffix(&self.stem(hash, master_seed, extensions), ".ron")
    }

    /// `<hash>-seed<m>`, with `.ext<k>` for a run continued by k windows.
    fn stem(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> PathBuf {
        let ext = match extensions {
            0 => String::new(),
            k => format!(".ext{k}"),
        };
        self.dir.join(format!("{hash}-seed{master_seed}{ext}"))
    }

    /// Path stem of the checkpoints of the run for `hash` at `master_seed` continued by
    /// `extensions` windows (they are named `<stem>.ckpt.<k>`).
    pub fn checkpoint_stem(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> PathBuf {
        self.stem(hash, master_seed, extensions)
    }

    /// Final state of the run for `hash` at `master_seed` after `extensions` continuations.
    pub fn final_state_path(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> PathBuf {
        with_suffix(&self.stem(hash, master_seed, extensions), ".final")
    }

    /// The newest final state on disk of the run for `hash` at `master_seed` after at most
    /// `extensions` continuations, with its count.
    pub fn newest_final_state(
        &self,
        hash: &RunHash,
        master_seed: u64,
        extensions: usize,
    ) -> Option<(usize, PathBuf)> {
        (0..=extensions)
            .rev()
            .map(|k| (k, self.final_state_path(hash, master_seed, k)))
            .find(|(_, p)| p.is_file())
    }

    /// Remove the run's final states after fewer than `extensions` continuations (the one
    /// after `extensions` serves every further continuation with less to compute).
    pub fn remove_older_final_states(
        &self,
        hash: &RunHash,
        master_seed: u64,
        extensions: usize,
    ) -> Result<()> {
        for k in 0..extensions {
            let path = self.final_state_path(hash, master_seed, k);
            match fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(
                        anyhow::Error::new(e).context(format!("removing {}", path.display()))
                    )
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Timing sidecar of the run file for `hash` at `master_seed`.
    pub fn timing_path(&self, hash: &RunHash, master_seed: u64) -> PathBuf {
        self.timing_path_extended(hash, master_seed, 0)
    }

    /// Timing sidecar of the run file continued by `extensions` windows.
    fn timing_path_extended(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> PathBuf {
        with_suffix(&self.stem(hash, master_seed, extensions), ".timing.ron")
    }

    /// The timings stored beside a run file, or zeros when there are none to read.
    fn timing(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> Timing {
        fs::read_to_string(self.timing_path_extended(hash, master_seed, extensions))
            .ok()
            .and_then(|t| ron::from_str(&t).ok())
            .unwrap_or_default()
    }

    /// Whether a run file exists (without reading it).
    pub fn contains(&self, hash: &RunHash, master_seed: u64) -> bool {
        self.path(hash, master_seed).is_file()
    }

    /// Look a run up, checking that the file parses and matches its key.
    pub fn lookup(&self, hash: &RunHash, master_seed: u64) -> Lookup {
        self.lookup_extended(hash, master_seed, 0)
    }

    /// Look a run continued by `extensions` windows up, checking that the file parses and
    /// matches its key (run hash and extensions).
    pub fn lookup_extended(&self, hash: &RunHash, master_seed: u64, extensions: usize) -> Lookup {
        let path = self.path_extended(hash, master_seed, extensions);
        let text = match fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Lookup::Miss,
            Err(e) => return Lookup::Corrupt(format!("cannot read: {e}")),
        };
        match parse_checked(&text, hash, master_seed, extensions) {
            Ok(run) => Lookup::Hit(Box::new(run.with_timing(self.timing(
                hash,
                master_seed,
                extensions,
            )))),
            Err(e) => Lookup::Corrupt(format!("{e:#}")),
        }
    }

    /// Store a run atomically (its timings in the sidecar, written first, so a run file never
    /// lacks the sidecar it was computed with) and return it as read back from its serialised
    /// form, so a freshly computed run and a cached one are bit-identical inputs to the stages.
    pub fn store(&self, run: &Run) -> Result<Run> {
        fs::create_dir_all(&self.dir)
            .with_context(|| format!("creating {}", self.dir.display()))?;
        let text = serialise(&run.without_timing())?;
        let back = parse_checked(&text, &run.hash, run.master_seed, run.extensions)
            .context("re-reading a freshly serialised run")?;
        let timing = ron::ser::to_string(&run.timing).context("serialising run timing")?;
        write_atomic(
            &self.timing_path_extended(&run.hash, run.master_seed, run.extensions),
            format!("{timing}\n").as_bytes(),
        )?;
        write_atomic(
            &self.path_extended(&run.hash, run.master_seed, run.extensions),
            text.as_bytes(),
        )?;
        Ok(back.with_timing(run.timing))
    }
}

fn serialise(run: &Run) -> Result<String> {
    let pretty = ron::ser::PrettyConfig::new()
        .depth_limit(2)
        .compact_arrays(true);
    let mut text = ron::ser::to_string_pretty(run, pretty).context("serialising run to RON")?;
    text.push('\n');
    Ok(text)
}

/// `path` with `suffix` appended to its file name.
fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

fn parse_checked(text: &str, hash: &RunHash, master_seed: u64, extensions: usize) -> Result<Run> {
    let run: Run = ron::from_str(text).context("does not parse")?;
    let config = ConfigHash::of(&run.config)?;
    let actual = RunHash::keyed(&config, &run.source.source_hash);
    anyhow::ensure!(
        run.hash == *hash && actual == *hash,
        "hash mismatch: file is for {}, its configuration and source hash key it as {}",
        run.hash.short(),
        actual.short()
    );
    anyhow::ensure!(
        run.master_seed == master_seed && run.seed == config.seed(master_seed),
        "seed mismatch: stored master seed {} / seed {}",
        run.master_seed,
        run.seed
    );
    anyhow::ensure!(
        run.extensions == extensions,
        "extension mismatch: file holds the run continued by {} windows, its name says {extensions}",
        run.extensions
    );
    Ok(run)
}
