//! Rule 6's blocking check of batch errors for any scene (chapter 5 has its own on the
//! cylinder's field, [`super::cylinder::Blocking`]): one and two levels of blocking
//! (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)) of the batch values, the errors at
//! the batch level against the batches merged in pairs and in fours, and the degrees of
//! freedom of the level an error carries, so that t quantiles follow it
//! ([`super::multiplicity::k_t`]).

use serde::Serialize;

use super::{fmt_sig, Estimate};
use crate::observe::result::{ChannelBatch, PressureZ, RadialBatch};
use crate::observe::stats::MeanErr;

/// Blocks asked of a blocking level before its standard error is compared.
const MIN_BLOCKS: usize = 4;

/// The blocking check of a run's batch values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BatchBlocking {
    /// Batches of the run.
    pub batches: usize,
    /// Largest median over the quantities of SE(pairs of batches) / SE(batches), NaN with
    /// fewer than 8 batches.
    pub pairs: f64,
    /// The same for blocks of four batches, NaN with fewer than 16.
    pub fours: f64,
}

impl BatchBlocking {
    /// The check on `per_batch[b][i]`, batch b's value of quantity (or bin) i: for each i the
    /// ratio of the standard error from the merged batches to that from the batches, and the
    /// median over i at each level. Quantities with a non-finite value in any batch, or no
    /// scatter, are left out. Uncorrelated batches give medians just below 1 (about 0.99 and
    /// 0.95 at 20 batches, the small-sample bias of a standard deviation); neighbouring batch
    /// means correlated by rho give sqrt((1 + rho)/(1 - rho)).
    pub fn of(per_batch: &[Vec<f64>]) -> BatchBlocking {
        let n = per_batch.len();
        let width = per_batch.iter().map(Vec::len).min().unwrap_or(0);
        let level = |m: usize| {
            if n / m < MIN_BLOCKS {
                return f64::NAN;
            }
            let mut ratios: Vec<f64> = (0..width)
                .filter_map(|i| {
                    let v: Vec<f64> = per_batch.iter().map(|b| b[i]).collect();
                    if v.iter().any(|x| !x.is_finite()) {
                        return None;
                    }
                    let merged: Vec<f64> = v
                        .chunks_exact(m)
                        .map(|c| c.iter().sum::<f64>() / m as f64)
                        .collect();
                    let base = Estimate::from_samples(&v).stderr;
                    (base > 0.0).then(|| Estimate::from_samples(&merged).stderr / base)
                })
                .collect();
            median(&mut ratios)
        };
        BatchBlocking {
            batches: n,
            pairs: level(2),
            fours: level(4),
        }
    }

    /// Factor every standard error of the run carries: the larger ratio, at least 1.
    pub fn scale(&self) -> f64 {
        [1.0, self.pairs, self.fours]
            .into_iter()
            .fold(1.0, f64::max)
    }

    /// Blocks of the level whose error the run carries: the batches themselves when merging
    /// raises no error, else the merged level that raised it most.
    pub fn blocks_carried(&self) -> usize {
        let raised = |x: f64| x.is_finite() && x > 1.0;
        let fours_most = raised(self.fours) && (self.fours >= self.pairs || !raised(self.pairs));
        if fours_most {
            self.batches / 4
        } else if raised(self.pairs) {
            self.batches / 2
        } else {
            self.batches
        }
    }

    /// Degrees of freedom of an error at the level carried, blocks - 1 (for
    /// [`super::multiplicity::k_t`]): 19 for 20 independent batches, 9 where pairs carry.
    pub fn dof(&self) -> f64 {
        self.blocks_carried().saturating_sub(1) as f64
    }

    /// A batch-means result of this run as its errors are carried: the standard error times
    /// [`BatchBlocking::scale`], and n the blocks of the level carried (so that its estimate
    /// has [`BatchBlocking::dof`] degrees of freedom when the result spans every batch; fewer
    /// when batches were dropped, in proportion).
    pub fn carry(&self, m: MeanErr) -> MeanErr {
        let n = (m.n * self.blocks_carried())
            .checked_div(self.batches)
            .unwrap_or(m.n);
        MeanErr {
            stderr: m.stderr * self.scale(),
            n,
            ..m
        }
    }

    /// The check in words, for a stage's Assumptions.
    pub fn describe(&self) -> String {
        let level = |x: f64| {
            if x.is_finite() {
                fmt_sig(x, 2)
            } else {
                "(too few batches)".into()
            }
        };
        format!(
            "{} batches; merging them in pairs gives {} times the standard error, in fours {}; errors carry x{} at {} degrees of freedom",
            self.batches,
            level(self.pairs),
            level(self.fours),
            fmt_sig(self.scale(), 2),
            self.dof()
        )
    }
}

/// Median of `v` (NaN if empty), sorting it.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        k if k % 2 == 1 => v[k / 2],
        k => 0.5 * (v[k / 2 - 1] + v[k / 2]),
    }
}

/// The channel's check: per bin, the particle count per snapshot and the mean c_x and c_y
/// of each batch (the density and velocity profiles (2.9)-(2.10)).
pub fn of_channel(batches: &[ChannelBatch]) -> BatchBlocking {
    BatchBlocking::of(
        &batches
            .iter()
            .map(|b| {
                let snaps = b.snapshots.max(1) as f64;
                let per = |sum: &[f64]| -> Vec<f64> {
                    sum.iter().zip(&b.count).map(|(x, c)| x / c).collect()
                };
                b.count
                    .iter()
                    .map(|c| c / snaps)
                    .chain(per(&b.cx))
                    .chain(per(&b.cy))
                    .collect()
            })
            .collect::<Vec<_>>(),
    )
}

/// The annulus's and cylinder's check: per bin, the count per snapshot and the mean V_r,
/// V_theta and V_z of each batch.
pub fn of_radial(batches: &[RadialBatch]) -> BatchBlocking {
    BatchBlocking::of(
        &batches
            .iter()
            .map(|b| {
                let snaps = b.snapshots.max(1) as f64;
                let per = |sum: &[f64]| -> Vec<f64> {
                    sum.iter().zip(&b.count).map(|(x, c)| x / c).collect()
                };
                b.count
                    .iter()
                    .map(|c| c / snaps)
                    .chain(per(&b.vr))
                    .chain(per(&b.vt))
                    .chain(per(&b.vz))
                    .collect()
            })
            .collect::<Vec<_>>(),
    )
}

/// The box's check: the compressibility factor of each batch.
pub fn of_values(values: &[f64]) -> BatchBlocking {
    BatchBlocking::of(&values.iter().map(|&v| vec![v]).collect::<Vec<_>>())
}

/// A box's compressibility factor Z with its batch-means error times the blocking factor of
/// its batches (rule 6).
pub fn z_estimate(z: &PressureZ) -> Estimate {
    let b = of_values(&z.batches);
    Estimate::new(z.mean, z.stderr * b.scale()).with_dof(b.dof())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::stats::synthetic::{ar1, gaussians};

    /// 40 quantities over `batches` batches, each an AR(1) series in the batch index.
    fn batches(batches: usize, phi: f64) -> Vec<Vec<f64>> {
        let series: Vec<Vec<f64>> = (0..40).map(|q| ar1(q + 1, batches, phi)).collect();
        (0..batches)
            .map(|b| series.iter().map(|s| s[b]).collect())
            .collect()
    }

    #[test]
    fn independent_batches_carry_their_own_level() {
        // White-noise batches: merging raises no error (medians over 40 quantities within
        // 0.8-1.2 of 1: the small-sample bias is ~0.95-0.99, the scatter of a median of 40
        // ratios with 9 and 19 dof ~ 0.05); the run carries the batch level, 39 dof at 40.
        let per: Vec<Vec<f64>> = (0..40).map(|b| gaussians(b as u64, 40)).collect();
        let c = BatchBlocking::of(&per);
        assert!(
            (0.8..1.2).contains(&c.pairs) && (0.8..1.2).contains(&c.fours),
            "{c:?}"
        );
        assert!(c.scale() < 1.2, "{c:?}");
        let forced = BatchBlocking {
            batches: 40,
            pairs: 0.97,
            fours: 0.94,
        };
        assert_eq!((forced.blocks_carried(), forced.dof()), (40, 39.0));
    }

    #[test]
    fn correlated_batches_raise_the_error_and_lower_the_dof() {
        // Batches an AR(1) series with rho = 0.6: blocks of m raise the error by
        // sqrt(1 + 2 sum_{k<m} (1 - k/m) rho^k), 1.26 for pairs and 1.54 for fours. Require
        // pairs above 1.15 (the scatter of a median of 40 ratios at 39 and 19 dof is ~0.05),
        // fours above pairs, and the dof of the carried level, 80 / 4 - 1 = 19.
        let c = BatchBlocking::of(&batches(80, 0.6));
        assert!(c.pairs > 1.15 && c.fours > c.pairs, "{c:?}");
        assert_eq!(c.dof(), 19.0);
        assert!(
            c.describe().contains("19 degrees of freedom"),
            "{}",
            c.describe()
        );
        // Too few batches for either level: NaN, and the batch level is carried.
        let few = BatchBlocking::of(&batches(6, 0.6));
        assert!(few.pairs.is_nan() && few.fours.is_nan());
        assert_eq!(few.dof(), 5.0);
    }
}
