//! The density power spectrum (2.27)-(2.28) of one channel run, averaged over its sampling
//! snapshots, with an error per mode (sec. 2.5.5 of the thesis). Power is given in units of the
//! ideal-gas level: N disks placed independently give P = 2 N (pi/4)^2/(L W)^2 at every k != 0
//! in the normalisation of (2.28) ([`crate::observe::spectrum`]), so P ~ 1 is structureless and
//! a plug or slug mode stands out as P >> 1.
//!
//! Errors: the engine accumulates the spectrum over the whole window, not per batch. A
//! Gaussian-fluctuating Fourier mode has |X|^2 exponentially distributed (relative standard
//! deviation 1) per independent sample; counting one independent sample per batch (snapshots
//! within a batch taken as fully correlated, the conservative end), the standard error of each
//! averaged P(k) is P(k)/sqrt(batches). Modes with a steady mean part (the (0, k_y) plug modes)
//! fluctuate less, so this overstates their errors.

use anyhow::{bail, Context, Result};

use super::Estimate;
use crate::observe::result::RunResult;
use crate::observe::spectrum::ranked_peaks;
use crate::scenes::{RunConfig, SceneConfig};

/// Snapshot-averaged spectrum of one run with the batch-count error model.
pub struct Spectrum {
    /// Grid cells along x (the channel length).
    pub nx: usize,
    /// Grid cells along y (the width).
    pub ny: usize,
    /// Mean power in units of the ideal-gas level, row-major `[k_x][k_y]`.
    pub mean: Vec<f64>,
    /// Relative standard error of every mode, 1/sqrt(batches).
    pub rel_err: f64,
}

impl Spectrum {
    /// The spectrum of a channel run that recorded one.
    pub fn of(config: &RunConfig, result: &RunResult) -> Result<Spectrum> {
        let SceneConfig::Channel2d {
            n, width, length, ..
        } = config.scene
        else {
            bail!("not a channel2d run: {:?}", config.scene);
        };
        let ideal =
            2.0 * n as f64 * (std::f64::consts::PI / 4.0).powi(2) / (length * width).powi(2);
        let s = result
            .spectrum
            .as_ref()
            .context("run has no density spectrum (observe.spectrum unset)")?;
        if s.snapshots == 0 {
            bail!("density spectrum has no snapshots");
        }
        Ok(Spectrum {
            nx: s.nx,
            ny: s.ny,
            mean: s
                .power
                .iter()
                .map(|p| p / s.snapshots as f64 / ideal)
                .collect(),
            rel_err: 1.0 / (config.length.batches as f64).sqrt(),
        })
    }

    /// P(k_x, k_y) with its error.
    pub fn at(&self, kx: usize, ky: usize) -> Estimate {
        let p = self.mean[kx * self.ny + ky];
        Estimate::new(p, p * self.rel_err)
    }

    /// Every mode of the non-negative quadrant but (0, 0), strongest first
    /// ([`ranked_peaks`]).
    pub fn modes(&self) -> Vec<(usize, usize)> {
        ranked_peaks(&self.mean, self.nx, self.ny, usize::MAX)
            .into_iter()
            .map(|(kx, ky, _)| (kx, ky))
            .collect()
    }

    /// Every mode but `mode`, labelled `(k_x, k_y)`, with its power, strongest first.
    pub fn others(&self, mode: (usize, usize)) -> Vec<(String, Estimate)> {
        self.modes()
            .into_iter()
            .filter(|&m| m != mode)
            .map(|(kx, ky)| (format!("({kx}, {ky})"), self.at(kx, ky)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_rank_the_quadrant_and_carry_the_batch_error() {
        // 4 x 4 grid: P(0,1) = 5, P(1,0) = 3, P(1,1) = 1, rest 0; 25 batches -> 20 % errors.
        let mut mean = vec![0.0; 16];
        mean[1] = 5.0;
        mean[4] = 3.0;
        mean[5] = 1.0;
        let sp = Spectrum {
            nx: 4,
            ny: 4,
            mean,
            rel_err: 0.2,
        };
        assert_eq!(&sp.modes()[..3], &[(0, 1), (1, 0), (1, 1)]);
        let others = sp.others((0, 1));
        assert_eq!(others.len(), 7);
        assert_eq!(others[0].0, "(1, 0)");
        assert!(
            (others[0].1.value - 3.0).abs() < 1e-12 && (others[0].1.stderr - 0.6).abs() < 1e-12
        );
    }
}
