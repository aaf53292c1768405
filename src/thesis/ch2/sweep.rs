//! A helper the chapter-2 stages share: profiles rescaled by a constant ([`relative`]).

use crate::observe::stats::MeanErr;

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
