//! Checkpoint files of one run: `<stem>.ckpt.<k>` for the k-th checkpoint, written atomically
//! (temporary file, then rename), the last two kept so that a damaged newest one falls back
//! to the one before. A file is a format line, a checksum line (BLAKE3 of the body and its
//! length) and a compact RON body; anything that fails those checks is reported and skipped.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::fsutil::write_atomic;

/// First line of every checkpoint file; the number changes whenever the body changes form.
const FORMAT: &str = "grainflow checkpoint 1";

/// Called with k after the k-th checkpoint of a run has been written; returning false stops
/// the run there with [`super::SimError::Interrupted`] (tests stand in for a kill with it).
pub type AfterCheckpoint<'a> = dyn Fn(u64) -> bool + Sync + 'a;

/// Where and how often one run writes checkpoints.
#[derive(Clone, Copy)]
pub struct Checkpoints<'a> {
    /// The run file's path without its extension; checkpoints sit beside it.
    pub stem: &'a Path,
    /// Collisions per particle between checkpoints (at least; each is taken at the first
    /// re-sorting snapshot after that many).
    pub every_cpp: f64,
    pub after: Option<&'a AfterCheckpoint<'a>>,
}

impl Checkpoints<'_> {
    /// File of the k-th checkpoint.
    pub fn path(&self, k: u64) -> PathBuf {
        let name = self
            .stem
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        self.stem.with_file_name(format!("{name}.ckpt.{k}"))
    }

    /// The checkpoints on disk, newest first.
    pub fn existing(&self) -> Vec<(u64, PathBuf)> {
        let Some(dir) = self.stem.parent() else {
            return Vec::new();
        };
        let prefix = format!(
            "{}.ckpt.",
            self.stem.file_name().unwrap_or_default().to_string_lossy()
        );
        let mut found: Vec<(u64, PathBuf)> = fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                let k = name.strip_prefix(&prefix)?.parse().ok()?;
                Some((k, e.path()))
            })
            .collect();
        found.sort_by_key(|f| std::cmp::Reverse(f.0));
        found
    }

    /// Write the k-th checkpoint and remove those older than the (k-1)-th.
    pub fn write<T: Serialize>(&self, k: u64, body: &T) -> Result<()> {
        write_checked(&self.path(k), FORMAT, body)?;
        for (old, p) in self.existing() {
            if old + 1 < k {
                remove(&p)?;
            }
        }
        Ok(())
    }

    /// Remove every checkpoint of the run (once its result is stored).
    pub fn remove_all(&self) -> Result<()> {
        self.existing().iter().try_for_each(|(_, p)| remove(p))
    }
}

/// Remove a checkpoint file; one already gone (another process computing the same run in a
/// shared cache removed it) is no error.
fn remove(path: &Path) -> Result<()> {
    match fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(anyhow::Error::new(e).context(format!("removing {}", path.display())))
        }
        _ => Ok(()),
    }
}

/// Write `body` to `path` atomically as a `format` line, a checksum line (BLAKE3 of the body
/// and its length) and the compact RON body.
pub(super) fn write_checked<T: Serialize>(path: &Path, format: &str, body: &T) -> Result<()> {
    let text =
        ron::ser::to_string(body).with_context(|| format!("serialising {}", path.display()))?;
    let sum = blake3::hash(text.as_bytes()).to_hex();
    let file = format!("{format}\nblake3 {sum} {}\n{text}", text.len());
    write_atomic(path, file.as_bytes())
}

/// Read and check one checkpoint file: its format line, its checksum and length, its body.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T> {
    read_checked(path, FORMAT)
}

/// Read a file written by [`write_checked`] with `format`, checking its format line, its
/// checksum and length, and its body.
pub(super) fn read_checked<T: DeserializeOwned>(path: &Path, format: &str) -> Result<T> {
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.splitn(3, '\n');
    let (first, check, body) = (lines.next(), lines.next(), lines.next());
    if first != Some(format) {
        bail!(
            "{}: not a file of this kind and version (first line {:?}, expected {format:?})",
            path.display(),
            first.unwrap_or_default()
        );
    }
    let (Some(check), Some(body)) = (check, body) else {
        bail!("{}: truncated before its body", path.display());
    };
    let sum = blake3::hash(body.as_bytes()).to_hex();
    if check != format!("blake3 {sum} {}", body.len()) {
        bail!(
            "{}: checksum or length mismatch (truncated or damaged; header {check:?}, body of {} bytes)",
            path.display(),
            body.len()
        );
    }
    ron::from_str(body).with_context(|| format!("{}: unreadable body", path.display()))
}
