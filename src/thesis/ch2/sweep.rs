//! Helpers the chapter-2 stages share: rescaled profiles ([`relative`]) and the temperature
//! shapes of ordered sweeps ([`sweep_shapes`], for the stages still on the legacy ordered
//! layer; it goes when its last user moves onto the keyed layer).

use super::channel::{self, ChannelStats};
use crate::analysis::temperature::{shape, Shape};
use crate::observe::stats::MeanErr;
use crate::pipeline::Run;
use anyhow::Result;

/// A profile divided by a constant (e.g. nu(y)/nu_av), errors alike.
pub fn relative(v: &[MeanErr], by: f64) -> Vec<MeanErr> {
    v.iter()
        .map(|m| MeanErr {
            mean: m.mean / by,
            stderr: m.stderr / by,
            n: m.n,
        })
        .collect()
}

/// One e_n curve of the sweep: e_n and the (statistics, shape) of each width, as run.
pub type Curve = (f64, Vec<(ChannelStats, Shape)>);

/// Shapes of the sweep grouped by e_n (in profile order), each in the run order of widths.
pub fn sweep_shapes(e_n: &[f64], widths: usize, runs: &[&Run]) -> Result<Vec<Curve>> {
    e_n.iter()
        .zip(runs.chunks(widths))
        .map(|(&e, chunk)| {
            let rows = chunk
                .iter()
                .map(|r| {
                    let s = channel::analyse(r)?;
                    let sh = shape(&s)?;
                    Ok((s, sh))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((e, rows))
        })
        .collect()
}
