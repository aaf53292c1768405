//! How long a record takes to settle on its final plateau: the x after which every block mean
//! stays within a band about y_inf, the mean of the record's tail. Used on E(t) (2.15) against
//! collisions per particle, where it measures how long a channel's flow takes to develop from
//! rest. A band, not an exponential fit: the wide channels' E(t) overshoots its plateau by
//! 10-30 % before it settles, which no single e-folding describes.
//!
//! Also the one estimator of a window's mean for every steady-state test (E(t) in chapters 2,
//! 4 and 5, r_cm in chapter 4): the mean with the standard error of its [`BLOCKS`] block
//! means.

use anyhow::{Context, Result};

use super::Estimate;
use crate::observe::result::RunResult;

/// Blocks a window is cut into for the error of its mean. The record is correlated from
/// snapshot to snapshot, its blocks much less; a drift inside the window widens the spread of
/// the block means, so the error grows with it instead of vanishing, as a blocking plateau
/// does on a drifting record.
pub const BLOCKS: usize = 5;

/// Mean of a window `v` of a correlated record with the standard error of its [`BLOCKS`]
/// block means (a trailing remainder shorter than a block is left out of the error).
pub fn window_mean(v: &[f64]) -> Estimate {
    let b = (v.len() / BLOCKS).max(1);
    let means: Vec<f64> = v
        .chunks(b)
        .filter(|c| c.len() == b)
        .map(|c| c.iter().sum::<f64>() / b as f64)
        .collect();
    Estimate::from_samples(&means)
}

/// The E(t) (2.15) snapshots of a run's sampling window: the series' points from the end of
/// its transient on; an error naming `what` for a run without a series.
pub fn window_energy(r: &RunResult, what: &str) -> Result<Vec<f64>> {
    let s = r
        .series
        .as_ref()
        .with_context(|| format!("{what} has no E(t) series"))?;
    let t0 = r.transient.cpp;
    Ok(s.cpp
        .iter()
        .zip(&s.energy)
        .filter(|(&x, _)| x >= t0)
        .map(|(_, &e)| e)
        .collect())
}

/// Share of the record, at its end, whose mean is taken as the plateau y_inf.
const TAIL: f64 = 0.15;
/// Blocks the record is cut into (block means smooth the snapshot-to-snapshot noise).
const SETTLING_BLOCKS: usize = 100;

/// The end of the last block whose mean lies outside y_inf (1 +- `band`): the record has
/// settled from there on. `Some(first x)` when no block leaves the band; `None` when the record
/// is too short to block, or its last block is itself outside the band (noise wider than the
/// band, or still drifting).
pub fn settling(record: &[(f64, f64)], band: f64) -> Option<f64> {
    let size = record.len() / SETTLING_BLOCKS;
    if size == 0 {
        return None;
    }
    let tail = &record[((1.0 - TAIL) * record.len() as f64) as usize..];
    let y_inf = tail.iter().map(|p| p.1).sum::<f64>() / tail.len() as f64;
    let outside = |b: &[(f64, f64)]| {
        let mean = b.iter().map(|p| p.1).sum::<f64>() / b.len() as f64;
        (mean - y_inf).abs() > band * y_inf.abs()
    };
    let blocks: Vec<&[(f64, f64)]> = record.chunks_exact(size).collect();
    match blocks.iter().rposition(|b| outside(b)) {
        None => Some(record[0].0),
        Some(i) if i + 1 == blocks.len() => None,
        Some(i) => Some(blocks[i].last().expect("blocks are not empty").0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped approach with a 25 % overshoot, as the wide channels' E(t): y = 1 - exp(-x/tau)
    /// cos(x/tau) reaches the 5 % band for good near x = 3 tau (exp(-3) = 0.050); with 100 blocks
    /// of 50 the answer is read to a block, so 10 % of 3 tau is the tolerance.
    #[test]
    fn settles_where_a_damped_overshoot_stays_in_the_band() {
        let tau = 1000.0;
        let record: Vec<(f64, f64)> = (0..5000)
            .map(|i| {
                let x = i as f64 * 4.0;
                (x, 1.0 - (-x / tau).exp() * (x / tau).cos())
            })
            .collect();
        let got = settling(&record, 0.05).unwrap();
        assert!((got / (3.0 * tau) - 1.0).abs() < 0.1, "settled at {got}");
    }

    /// A flat record has settled from its start; a record still ramping at its end has not
    /// settled at all; one point cannot be blocked.
    #[test]
    fn flat_records_settle_at_once_and_ramps_never() {
        let flat: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64, 1.0)).collect();
        assert_eq!(settling(&flat, 0.05), Some(0.0));
        let ramp: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64, 1.0 + i as f64)).collect();
        assert_eq!(settling(&ramp, 0.05), None);
        assert_eq!(settling(&[(0.0, 1.0)], 0.05), None);
    }
}
