//! Final states and continued runs (issue 29). At the end of its sampling window a run
//! re-sorts its particles ([`crate::engine::Sim::resort_now`], after the last batch, so the
//! result is unchanged) and can keep what a checkpoint holds (engine, probe, driver state) in
//! a final-state file beside its run file. A continued run starts from such a file and samples
//! further windows of the same length and batch count, re-sorting at each window's end as
//! well, so a run continued window by window ends bit for bit where one run through all its
//! windows at once ends.
//!
//! A final state is written atomically (temporary file, then rename) in the checkpoint file
//! layout: a format line, a checksum line (BLAKE3 of the body and its length), a compact RON
//! body. Its timings are zeroed, so the file is byte-identical however the run was computed.

use std::path::Path;

use anyhow::Result;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::checkpoint::{read_checked, write_checked};

/// First line of every final-state file; the number changes whenever the body changes form.
const FORMAT: &str = "grainflow final state 1";

/// How far a run goes and where its final states come from and go.
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuation<'a> {
    /// Windows sampled after the first (0: the run as configured).
    pub extensions: usize,
    /// Final state to start from: that of the same run after fewer (or as many) windows.
    /// Missing, damaged or unfitting, the run fails with [`super::SimError::FinalState`].
    pub start: Option<&'a Path>,
    /// Where to keep this run's final state (`None`: nowhere).
    pub keep: Option<&'a Path>,
}

/// Write a final state.
pub(super) fn write<T: Serialize>(path: &Path, body: &T) -> Result<()> {
    write_checked(path, FORMAT, body)
}

/// Read and check a final state.
pub(super) fn read<T: DeserializeOwned>(path: &Path) -> Result<T> {
    read_checked(path, FORMAT)
}
