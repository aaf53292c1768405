//! Everything a chapter-2 stage needs about channel runs, in one place: the run builders
//! ([`super::runs`]), the profile analysis ([`crate::analysis::channel`]), the trend tests
//! ([`crate::analysis::trend`]) and the curve series ([`crate::plot::curves`]).

use anyhow::Result;

pub use super::runs::*;
pub use crate::analysis::channel::*;
pub use crate::analysis::trend::*;
use crate::pipeline::Run;
pub use crate::plot::curves::*;

/// [`crate::analysis::channel::analyse`] of a cached run.
pub fn analyse(run: &Run) -> Result<ChannelStats> {
    crate::analysis::channel::analyse(&run.config, &run.result)
}

/// Stats of every run, in order.
pub fn stats_of(runs: &[&Run]) -> Result<Vec<ChannelStats>> {
    runs.iter().map(|r| analyse(r)).collect()
}
