//! The (r, z) fields of the 3D Taylor-Couette cylinder (chapters 3 and 5): bin-wise density,
//! velocities and temperature (3.27)-(3.31), their radial and axial profiles with angular
//! velocity and angular momentum (5.5)-(5.8), the vortex count and strength read off the
//! (r, theta)-averaged V_r(z), and the vorticity-band contrasts Delta nu / nu_av and
//! Delta T / T_av of sec. 5.2.
//!
//! Every quantity is computed batch by batch from the run's per-batch bin sums and its error is
//! the batch-means standard error of that quantity itself (rule 6), so averages over
//! neighbouring bins carry the bins' correlation. A window of batches gives the running time
//! average (5.1).

use std::f64::consts::PI;
use std::ops::Range;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::blocking::BatchBlocking;
use super::claim::{Row, Test};
use super::curve::k_family;
use super::lean::Lean;
use super::multiplicity::k_t;
use super::vortex_count::{self, VortexRule};
use super::{fmt_sig, Estimate, Needs, Outcome};
use crate::observe::result::{RadialBatch, RadialSums};
use crate::scenes::Ends;

/// A quantity of the (r, z) field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Quantity {
    /// Volume fraction (3.27), normalised as the thesis writes it: by the mean bin volume.
    Nu,
    /// Volume fraction from each bin's own volume, reported beside (3.27).
    NuLocal,
    /// Volume fraction from the part of each bin that sphere centres can reach (the bin less
    /// the half-diameter contact layer at the radial walls, and at reflecting ends).
    NuAccessible,
    /// Radial velocity (3.28).
    Vr,
    /// Azimuthal velocity (3.29).
    Vt,
    /// Axial velocity (3.30).
    Vz,
    /// Granular temperature (3.31).
    T,
    /// Angular velocity V_theta / r, (5.5)-(5.6).
    Omega,
    /// Angular momentum density nu V_theta r, (5.7)-(5.8).
    L,
}

impl Quantity {
    /// Axis label.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Nu => "nu (3.27)",
            Quantity::NuLocal => "nu (own bin volume)",
            Quantity::NuAccessible => "nu (accessible volume)",
            Quantity::Vr => "V_r",
            Quantity::Vt => "V_theta",
            Quantity::Vz => "V_z",
            Quantity::T => "T",
            Quantity::Omega => "omega / omega_i",
            Quantity::L => "l / (d_w^2 omega_i)",
        }
    }
}

/// One batch's bin values, row-major `[r][z]`; `w` is the bin's particle count (the weight of
/// the bin in mass-weighted averages), 0 where the bin was empty in that batch.
#[derive(Clone, Debug)]
struct BinValues {
    w: Vec<f64>,
    nu: Vec<f64>,
    nu_local: Vec<f64>,
    vr: Vec<f64>,
    vt: Vec<f64>,
    vz: Vec<f64>,
    t: Vec<f64>,
}

/// The (r, z) field of one run: its geometry and the bin values of every batch.
#[derive(Clone, Debug)]
pub struct Field {
    /// Inner and outer radius.
    pub r_in: f64,
    /// Outer radius.
    pub r_out: f64,
    /// Cylinder length.
    pub length: f64,
    /// Radial bins.
    pub nr: usize,
    /// Axial bins.
    pub nz: usize,
    /// Radial bin centres.
    pub r: Vec<f64>,
    /// Axial bin centres.
    pub z: Vec<f64>,
    /// Inner-wall angular velocity, for omega and l in the thesis's units.
    pub omega_in: f64,
    /// The blocking check of the batch means, whose `scale` every error of the field carries.
    pub blocking: Blocking,
    /// Reflecting axial ends (set by [`Field::at_ends`]): the contact layer cuts the end bins.
    pub reflecting: bool,
    /// Per bin, own volume / volume centres can reach (row-major `[r][z]`).
    access: Vec<f64>,
    batches: Vec<BinValues>,
}

/// Sphere diameter, the unit of length of the cylinder scene (nu = count x pi/6 / volume).
pub const DIAMETER: f64 = 1.0;

/// A bin's span `[a, b]` less the contact layer of half a diameter inside `[lo, hi]`.
fn reachable(a: f64, b: f64, lo: f64, hi: f64) -> (f64, f64) {
    (a.max(lo + 0.5 * DIAMETER), b.min(hi - 0.5 * DIAMETER))
}

/// The vortex strength of rule 6: the amplitude of V_r(z)'s leading axial mode with its noise
/// bias removed ([`Field::strength`]), beside the raw amplitude and Delta V_r.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Strength {
    /// The mode: half-waves over L (reflecting ends) or whole waves (periodic).
    pub mode: usize,
    /// Debiased amplitude sqrt(max(a^2 - s.e.(a)^2, 0)), first-order error.
    pub amplitude: Estimate,
    /// The same without the bias removed, |a|.
    pub raw: f64,
    /// Debiased power a^2 - s.e.(a)^2 (negative where noise dominates).
    pub power: f64,
}

impl Strength {
    /// Upper `k`-sigma bound of the debiased amplitude (k as the t quantile of its dof).
    pub fn upper(&self, k: f64) -> f64 {
        self.amplitude.value + k_t(k, self.amplitude.dof) * self.amplitude.stderr
    }
}

/// Rule 6's check that the batches are longer than the flow's correlation time: one and two
/// levels of blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)) of the batch
/// means. For every bin and quantity (nu, T, V_r, V_theta, V_z) it takes the standard error of
/// the mean from the batches merged in pairs, and in fours, over that from the batches
/// themselves, and the median over the bins of each quantity. Uncorrelated batches give
/// medians just below 1 (about 0.99 and 0.95 at 20 batches, the small-sample bias of a
/// standard deviation); batches shorter than the correlation time give medians above 1, by
/// sqrt((1 + rho)/(1 - rho)) for neighbouring batch means correlated by rho.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Blocking {
    /// Largest median over the quantities of SE(pairs of batches) / SE(batches).
    pub pairs: f64,
    /// The same for blocks of four batches (NaN with fewer than 16 batches).
    pub fours: f64,
    /// Factor every standard error of the field carries: the larger of the two, at least 1.
    pub scale: f64,
}

/// Blocks asked of a blocking level before its standard error is compared.
const MIN_BLOCKS: usize = 4;

impl Blocking {
    /// The check on the batches' bin values.
    fn of(field: &Field) -> Blocking {
        let n = field.batches.len();
        let levels = [2, 4];
        // Per quantity, the median over bins of each level's ratio (NaN with too few blocks).
        let medians: Vec<[f64; 2]> = [
            Quantity::Nu,
            Quantity::T,
            Quantity::Vr,
            Quantity::Vt,
            Quantity::Vz,
        ]
        .iter()
        .map(|&q| {
            let per: Vec<Vec<f64>> = field
                .batches
                .iter()
                .map(|b| field.bin_values(b, q))
                .collect();
            levels.map(|m| {
                if n / m < MIN_BLOCKS {
                    return f64::NAN;
                }
                let mut ratios: Vec<f64> = (0..field.nr * field.nz)
                    .filter_map(|i| {
                        let v: Vec<f64> = per.iter().map(|p| p[i]).collect();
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
            })
        })
        .collect();
        let largest = |k: usize| medians.iter().map(|m| m[k]).fold(f64::NAN, f64::max);
        let (pairs, fours) = (largest(0), largest(1));
        Blocking {
            pairs,
            fours,
            scale: [1.0, pairs, fours].into_iter().fold(1.0, f64::max),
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
            "merging batches in pairs gives {} times the standard error, in fours {}; errors carry x{}",
            level(self.pairs),
            level(self.fours),
            fmt_sig(self.scale, 2)
        )
    }
}

/// Median of finite values (NaN if none), sorting `v`.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        k if k % 2 == 1 => v[k / 2],
        k => 0.5 * (v[k / 2 - 1] + v[k / 2]),
    }
}

fn batch_values(s: &RadialSums, b: &RadialBatch) -> BinValues {
    let (nr, nz) = (s.bins, s.axial_bins);
    let dr = (s.r_out - s.r_in) / nr as f64;
    let dz = s.length / nz as f64;
    let snaps = b.snapshots.max(1) as f64;
    let mean_volume =
        s.sector * PI * (s.r_out * s.r_out - s.r_in * s.r_in) * s.length / (nr * nz) as f64;
    let mut v = BinValues {
        w: vec![0.0; nr * nz],
        nu: vec![f64::NAN; nr * nz],
        nu_local: vec![f64::NAN; nr * nz],
        vr: vec![f64::NAN; nr * nz],
        vt: vec![f64::NAN; nr * nz],
        vz: vec![f64::NAN; nr * nz],
        t: vec![f64::NAN; nr * nz],
    };
    for ir in 0..nr {
        let (a, c) = (s.r_in + ir as f64 * dr, s.r_in + (ir + 1) as f64 * dr);
        let volume = s.sector * PI * (c * c - a * a) * dz;
        for iz in 0..nz {
            let i = ir * nz + iz;
            let n = b.count[i];
            v.nu[i] = n / snaps * (PI / 6.0) / mean_volume;
            v.nu_local[i] = n / snaps * (PI / 6.0) / volume;
            if n <= 0.0 {
                continue;
            }
            v.w[i] = n;
            v.vr[i] = b.vr[i] / n;
            v.vt[i] = b.vt[i] / n;
            v.vz[i] = b.vz[i] / n;
            let var = |sq: f64, lin: f64| sq - lin * lin / n;
            v.t[i] = (var(b.vrr[i], b.vr[i]) + var(b.vtt[i], b.vt[i]) + var(b.vzz[i], b.vz[i]))
                / (3.0 * n);
        }
    }
    v
}

/// Pearson correlation of two equally long series (NaN entries left out pairwise).
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let n = pairs.len() as f64;
    let (mx, my) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

/// Weighted mean of `x` with weights `w`, entries with zero weight or NaN left out.
fn weighted(x: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (mut s, mut sw) = (0.0, 0.0);
    for (xi, wi) in x {
        if wi > 0.0 && xi.is_finite() {
            s += wi * xi;
            sw += wi;
        }
    }
    if sw > 0.0 {
        s / sw
    } else {
        f64::NAN
    }
}

impl Field {
    /// The field of a run's (r, z) bin sums; `omega_in` is the inner wall's angular velocity.
    pub fn from_sums(s: &RadialSums, omega_in: f64) -> Result<Field> {
        if s.batches.len() < 2 {
            bail!(
                "cylinder field: {} batches, batch-means errors need at least 2",
                s.batches.len()
            );
        }
        if s.length <= 0.0 || s.bins == 0 || s.axial_bins == 0 {
            bail!(
                "cylinder field: the run has no (r, z) bins (length {})",
                s.length
            );
        }
        let dr = (s.r_out - s.r_in) / s.bins as f64;
        let dz = s.length / s.axial_bins as f64;
        let mut field = Field {
            r_in: s.r_in,
            r_out: s.r_out,
            length: s.length,
            nr: s.bins,
            nz: s.axial_bins,
            r: (0..s.bins)
                .map(|i| s.r_in + (i as f64 + 0.5) * dr)
                .collect(),
            z: (0..s.axial_bins).map(|i| (i as f64 + 0.5) * dz).collect(),
            omega_in,
            blocking: Blocking {
                pairs: f64::NAN,
                fours: f64::NAN,
                scale: 1.0,
            },
            reflecting: false,
            access: Vec::new(),
            batches: s.batches.iter().map(|b| batch_values(s, b)).collect(),
        };
        field.access = field.access_ratios();
        field.blocking = Blocking::of(&field);
        Ok(field)
    }

    /// The field with the axial ends its run had: at reflecting ends the contact layer cuts
    /// the first and last axial bins too.
    pub fn at_ends(mut self, ends: Ends) -> Field {
        self.reflecting = ends == Ends::Reflecting;
        self.access = self.access_ratios();
        self
    }

    fn r_edges(&self, ir: usize) -> (f64, f64) {
        let dr = self.gap() / self.nr as f64;
        (self.r_in + ir as f64 * dr, self.r_in + (ir + 1) as f64 * dr)
    }

    fn z_edges(&self, iz: usize) -> (f64, f64) {
        let dz = self.length / self.nz as f64;
        (iz as f64 * dz, (iz + 1) as f64 * dz)
    }

    fn access_ratios(&self) -> Vec<f64> {
        (0..self.nr * self.nz)
            .map(|i| {
                let ((a, b), (z0, z1)) = (self.r_edges(i / self.nz), self.z_edges(i % self.nz));
                let (ra, rb) = reachable(a, b, self.r_in, self.r_out);
                let (za, zb) = if self.reflecting {
                    reachable(z0, z1, 0.0, self.length)
                } else {
                    (z0, z1)
                };
                let own = (b * b - a * a) * (z1 - z0);
                let reach = (rb * rb - ra * ra).max(0.0) * (zb - za).max(0.0);
                if reach > 0.0 {
                    own / reach
                } else {
                    f64::NAN
                }
            })
            .collect()
    }

    /// Radial bins the contact layer (half a diameter at each wall) does not cut.
    pub fn uncut_r(&self) -> Vec<usize> {
        (0..self.nr)
            .filter(|&ir| {
                let (a, b) = self.r_edges(ir);
                reachable(a, b, self.r_in, self.r_out) == (a, b)
            })
            .collect()
    }

    /// Axial bins the contact layer does not cut: all with periodic ends, all but the end
    /// bins (at the usual bin widths) with reflecting ends.
    pub fn uncut_z(&self) -> Vec<usize> {
        (0..self.nz)
            .filter(|&iz| {
                let (a, b) = self.z_edges(iz);
                !self.reflecting || reachable(a, b, 0.0, self.length) == (a, b)
            })
            .collect()
    }

    /// Radial profile of `q` over the uncut radial bins, each averaged over the uncut axial
    /// bins: (reduced radius (r - R_i)/d_w, value) pairs. Shape claims are judged on it.
    pub fn radial_uncut(&self, q: Quantity) -> (Vec<f64>, Vec<Estimate>) {
        let zs = self.uncut_z();
        self.uncut_r()
            .into_iter()
            .map(|ir| {
                (
                    (self.r[ir] - self.r_in) / self.gap(),
                    self.average(q, |j, iz| j == ir && zs.contains(&iz)),
                )
            })
            .unzip()
    }

    /// Axial profile of `q` over the uncut axial bins, each averaged over the uncut radial
    /// bins: (z / d_w, value) pairs.
    pub fn axial_uncut(&self, q: Quantity) -> (Vec<f64>, Vec<Estimate>) {
        let rs = self.uncut_r();
        self.uncut_z()
            .into_iter()
            .map(|iz| {
                (
                    self.z[iz] / self.gap(),
                    self.average(q, |ir, j| j == iz && rs.contains(&ir)),
                )
            })
            .unzip()
    }

    /// Pearson correlation, over the uncut axial bins, of the axial profiles of `a` and `b`
    /// (each averaged over the uncut radial bins in every batch, then over batches), with a
    /// jackknife error over the batches (leave one batch out), carrying the blocking scale.
    /// C5.5's "T opposite to nu" along z is a negative correlation of T(z) with nu(z).
    pub fn axial_correlation(&self, a: Quantity, b: Quantity) -> Estimate {
        let (rs, zs) = (self.uncut_r(), self.uncut_z());
        let profile = |bt: &BinValues, q: Quantity| -> Vec<f64> {
            let v = self.bin_values(bt, q);
            zs.iter()
                .map(|&iz| {
                    weighted(rs.iter().map(|&ir| {
                        let i = ir * self.nz + iz;
                        (v[i], Self::weight(bt, q, i))
                    }))
                })
                .collect()
        };
        let pa: Vec<Vec<f64>> = self.batches.iter().map(|bt| profile(bt, a)).collect();
        let pb: Vec<Vec<f64>> = self.batches.iter().map(|bt| profile(bt, b)).collect();
        let n = self.batches.len();
        let sum = |p: &[Vec<f64>]| -> Vec<f64> {
            (0..zs.len())
                .map(|j| p.iter().map(|v| v[j]).sum::<f64>())
                .collect()
        };
        let (sa, sb) = (sum(&pa), sum(&pb));
        let without = |s: &[f64], p: Option<&Vec<f64>>, m: f64| -> Vec<f64> {
            s.iter()
                .enumerate()
                .map(|(j, x)| (x - p.map_or(0.0, |p| p[j])) / m)
                .collect()
        };
        let full = pearson(&without(&sa, None, n as f64), &without(&sb, None, n as f64));
        let loo: Vec<f64> = (0..n)
            .map(|i| {
                pearson(
                    &without(&sa, Some(&pa[i]), (n - 1) as f64),
                    &without(&sb, Some(&pb[i]), (n - 1) as f64),
                )
            })
            .collect();
        let mean = loo.iter().sum::<f64>() / n as f64;
        let var = loo.iter().map(|x| (x - mean).powi(2)).sum::<f64>() * (n - 1) as f64 / n as f64;
        Estimate::new(full, var.sqrt() * self.blocking.scale)
    }

    /// The modes a strength may take: half-waves 1..=n_z/2 over L at reflecting ends (n
    /// vortices are n half-waves of V_r(z)), whole waves 1..n_z/2 at periodic ends.
    fn modes(&self, ends: Ends) -> std::ops::RangeInclusive<usize> {
        match ends {
            Ends::Reflecting => 1..=(self.nz / 2).max(1),
            Ends::Periodic => 1..=(self.nz / 2).saturating_sub(1).max(1),
        }
    }

    /// The Fourier coefficients of the (r, theta)-averaged V_r(z) at mode `m`, each averaged
    /// over batches: (2/n_z) sum_z V_r(z) cos(pi m z / L) at reflecting ends; the cosine and
    /// sine at 2 pi m z / L at periodic ends. A pure mode of amplitude A gives A (periodic:
    /// the root of the two squares), since sum cos^2 = n_z/2 on bin centres for 0 < m < n_z.
    fn coefficients(&self, ends: Ends, m: usize) -> Vec<Estimate> {
        let k = match ends {
            Ends::Reflecting => PI * m as f64 / self.length,
            Ends::Periodic => 2.0 * PI * m as f64 / self.length,
        };
        let basis: Vec<fn(f64) -> f64> = match ends {
            Ends::Reflecting => vec![f64::cos],
            Ends::Periodic => vec![f64::cos, f64::sin],
        };
        let profiles: Vec<Vec<f64>> = self
            .batches
            .iter()
            .map(|b| {
                let v = self.bin_values(b, Quantity::Vr);
                (0..self.nz)
                    .map(|iz| {
                        weighted((0..self.nr).map(|ir| {
                            let i = ir * self.nz + iz;
                            (v[i], Self::weight(b, Quantity::Vr, i))
                        }))
                    })
                    .collect()
            })
            .collect();
        basis
            .iter()
            .map(|f| {
                self.over_batches(profiles.iter().map(|p| {
                    2.0 / self.nz as f64
                        * p.iter()
                            .zip(&self.z)
                            .map(|(v, z)| if v.is_finite() { v * f(k * z) } else { 0.0 })
                            .sum::<f64>()
                }))
            })
            .collect()
    }

    /// The strength at one mode: debiased power sum (a^2 - s.e.(a)^2) over the mode's
    /// coefficients, its root the amplitude, error by first order (the root of the summed
    /// squared errors where the debiased power is not positive).
    fn strength_at(&self, ends: Ends, m: usize) -> Strength {
        let a = self.coefficients(ends, m);
        let raw2: f64 = a.iter().map(|e| e.value * e.value).sum();
        let power: f64 = a
            .iter()
            .map(|e| e.value * e.value - e.stderr * e.stderr)
            .sum();
        let noise2: f64 = a.iter().map(|e| e.stderr * e.stderr).sum();
        let dof = a.iter().filter_map(|e| e.dof).reduce(f64::min);
        let amplitude = if power > 0.0 {
            let s = power.sqrt();
            let var: f64 = a.iter().map(|e| (e.value * e.stderr).powi(2)).sum::<f64>() / power;
            Estimate::new(s, var.sqrt())
        } else {
            Estimate::new(0.0, noise2.sqrt())
        };
        let amplitude = match dof {
            Some(d) => amplitude.with_dof(d),
            None => amplitude,
        };
        Strength {
            mode: m,
            amplitude,
            raw: raw2.sqrt(),
            power,
        }
    }

    /// Rule 6's vortex strength: the amplitude of V_r(z)'s axial mode `mode` (or, with `None`,
    /// of the leading mode, the one of largest debiased power) with its noise bias removed.
    /// max - min over n_z bins (Delta V_r) is biased upward by the largest of n_z noisy
    /// values; a Fourier coefficient is a linear, unbiased estimate, and its square's bias is
    /// its own variance, subtracted here. Choosing the leading mode keeps a small upward bias
    /// where no mode stands out, which makes "no vortices" harder to conclude, not easier.
    pub fn strength(&self, ends: Ends, mode: Option<usize>) -> Strength {
        match mode {
            Some(m) => self.strength_at(ends, m),
            None => self
                .modes(ends)
                .map(|m| self.strength_at(ends, m))
                .max_by(|a, b| a.amplitude.value.total_cmp(&b.amplitude.value))
                .unwrap_or_else(|| self.strength_at(ends, 1)),
        }
    }

    /// Mean and batch-means standard error of per-batch values, NaN batches left out, the
    /// error multiplied by the blocking check's scale (rule 6).
    fn over_batches(&self, values: impl Iterator<Item = f64>) -> Estimate {
        let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return Estimate::new(f64::NAN, f64::NAN);
        }
        let e = Estimate::from_samples(&v);
        Estimate::new(e.value, e.stderr * self.blocking.scale).with_dof(self.dof(v.len()))
    }

    /// Degrees of freedom of an error over `n` of the field's batches at the blocking level
    /// its errors carry (rule 6, [`BatchBlocking::dof`]): blocks - 1.
    fn dof(&self, n: usize) -> f64 {
        let b = BatchBlocking {
            batches: n,
            pairs: self.blocking.pairs,
            fours: self.blocking.fours,
        };
        b.dof()
    }

    /// Gap width d_w = R_o - R_i.
    pub fn gap(&self) -> f64 {
        self.r_out - self.r_in
    }

    /// Number of batches.
    pub fn batches(&self) -> usize {
        self.batches.len()
    }

    /// The same field over the batches `range` only: the running time average (5.1) over the
    /// window they span. It keeps the whole run's blocking check: a window has too few batches
    /// to repeat it.
    pub fn window(&self, range: Range<usize>) -> Result<Field> {
        if range.len() < 2 || range.end > self.batches.len() {
            bail!(
                "cylinder field: window {range:?} of {} batches (at least 2 needed)",
                self.batches.len()
            );
        }
        Ok(Field {
            batches: self.batches[range].to_vec(),
            r: self.r.clone(),
            z: self.z.clone(),
            access: self.access.clone(),
            ..*self
        })
    }

    /// The per-bin values of `q` in batch `b` (omega and l at each bin's own radius).
    fn bin_values(&self, b: &BinValues, q: Quantity) -> Vec<f64> {
        let scale_l = 1.0 / (self.gap() * self.gap() * self.omega_in);
        match q {
            Quantity::Nu => b.nu.clone(),
            Quantity::NuLocal => b.nu_local.clone(),
            Quantity::NuAccessible => b
                .nu_local
                .iter()
                .zip(&self.access)
                .map(|(n, a)| n * a)
                .collect(),
            Quantity::Vr => b.vr.clone(),
            Quantity::Vt => b.vt.clone(),
            Quantity::Vz => b.vz.clone(),
            Quantity::T => b.t.clone(),
            Quantity::Omega => (0..self.nr * self.nz)
                .map(|i| b.vt[i] / self.r[i / self.nz] / self.omega_in)
                .collect(),
            Quantity::L => (0..self.nr * self.nz)
                .map(|i| b.nu[i] * b.vt[i] * self.r[i / self.nz] * scale_l)
                .collect(),
        }
    }

    /// Weight of bin `i` of batch `b` in an average of `q`: volume fractions and the angular
    /// momentum density (a volume density) average over bins, the rest over particles.
    fn weight(b: &BinValues, q: Quantity, i: usize) -> f64 {
        match q {
            Quantity::Nu | Quantity::NuLocal | Quantity::NuAccessible | Quantity::L => 1.0,
            _ => b.w[i],
        }
    }

    /// `q` in every (r, z) bin, row-major `[r][z]`: (3.27)-(3.31) time-averaged over the
    /// window, with batch-means errors.
    pub fn map(&self, q: Quantity) -> Vec<Estimate> {
        let per: Vec<Vec<f64>> = self.batches.iter().map(|b| self.bin_values(b, q)).collect();
        (0..self.nr * self.nz)
            .map(|i| self.over_batches(per.iter().map(|v| v[i])))
            .collect()
    }

    /// Average of `q` over the bins `select(ir, iz)` in each batch, then batch means.
    fn average(&self, q: Quantity, select: impl Fn(usize, usize) -> bool) -> Estimate {
        self.over_batches(self.batches.iter().map(|b| {
            let v = self.bin_values(b, q);
            weighted((0..self.nr * self.nz).filter_map(|i| {
                let (ir, iz) = (i / self.nz, i % self.nz);
                select(ir, iz).then(|| (v[i], Self::weight(b, q, i)))
            }))
        }))
    }

    /// Radial profile q(r), averaged over z (and theta): (5.5), (5.7) for omega and l.
    pub fn radial(&self, q: Quantity) -> Vec<Estimate> {
        (0..self.nr)
            .map(|ir| self.average(q, |j, _| j == ir))
            .collect()
    }

    /// Axial profile q(z), averaged over r (and theta): (5.6), (5.8) for omega and l.
    pub fn axial(&self, q: Quantity) -> Vec<Estimate> {
        (0..self.nz)
            .map(|iz| self.average(q, |_, j| j == iz))
            .collect()
    }

    /// Average of `q` over the radial bins whose reduced radius (r - R_i)/d_w lies in
    /// `[lo, hi]`, all z.
    pub fn band(&self, q: Quantity, lo: f64, hi: f64) -> Estimate {
        let reduced: Vec<f64> = self
            .r
            .iter()
            .map(|r| (r - self.r_in) / self.gap())
            .collect();
        self.average(q, |ir, _| (lo..=hi).contains(&reduced[ir]))
    }

    /// Delta q = q_max - q_min of the axial profile q(z) (sec. 5.2: Delta nu, Delta T,
    /// Delta V_r), its bins fixed by the window's mean profile and its error the batch means
    /// of that difference. Every bin counts, the wall and end bins included.
    pub fn axial_contrast(&self, q: Quantity) -> Contrast {
        let (rs, zs): (Vec<usize>, Vec<usize>) = ((0..self.nr).collect(), (0..self.nz).collect());
        self.contrast_over(q, &rs, &zs)
    }

    /// [`Field::axial_contrast`] over the bins the contact layer does not cut
    /// ([`Field::uncut_r`], [`Field::uncut_z`]): the shape of q(z) without the end bins that
    /// read low in nu only because centres cannot enter their outer half-diameter (issue 28's
    /// reading of (3.27), thesis line 832). Delta nu/nu_av and Delta T/T_av of C5.9 use it.
    pub fn axial_contrast_uncut(&self, q: Quantity) -> Contrast {
        self.contrast_over(q, &self.uncut_r(), &self.uncut_z())
    }

    /// Delta q over the axial bins `zs`, each bin's value averaged over the radial bins `rs`.
    fn contrast_over(&self, q: Quantity, rs: &[usize], zs: &[usize]) -> Contrast {
        let prof: Vec<(usize, Estimate)> = zs
            .iter()
            .map(|&iz| (iz, self.average(q, |ir, j| j == iz && rs.contains(&ir))))
            .filter(|(_, e)| e.value.is_finite())
            .collect();
        let by = |a: &&(usize, Estimate), b: &&(usize, Estimate)| a.1.value.total_cmp(&b.1.value);
        let (Some(hi), Some(lo)) = (prof.iter().max_by(by), prof.iter().min_by(by)) else {
            return Contrast {
                delta: Estimate::new(f64::NAN, f64::NAN),
                mean: Estimate::new(f64::NAN, f64::NAN),
                z_max: f64::NAN,
                z_min: f64::NAN,
            };
        };
        let (ih, il) = (hi.0, lo.0);
        let at = |b, v: &[f64], iz: usize| {
            weighted(rs.iter().map(|&ir| {
                let i = ir * self.nz + iz;
                (v[i], Self::weight(b, q, i))
            }))
        };
        let delta = self.over_batches(self.batches.iter().map(|b| {
            let v = self.bin_values(b, q);
            at(b, &v, ih) - at(b, &v, il)
        }));
        let mean = self.over_batches(self.batches.iter().map(|b| {
            let v = self.bin_values(b, q);
            let vals: Vec<f64> = zs
                .iter()
                .map(|&iz| at(b, &v, iz))
                .filter(|x| x.is_finite())
                .collect();
            vals.iter().sum::<f64>() / vals.len() as f64
        }));
        Contrast {
            delta,
            mean,
            z_max: self.z[ih],
            z_min: self.z[il],
        }
    }

    /// The vortices of the field: the sign changes of the (r, theta)-averaged V_r(z) resolved
    /// beyond k_m sigma (k corrected for the n_z bins, rule 5), cyclic for periodic ends, each
    /// checked against the circulation of its cell.
    pub fn vortices(&self, ends: Ends, k: f64) -> Vortices {
        let vr = self.axial(Quantity::Vr);
        let km = k_family(k, self.nz);
        let sign: Vec<i8> = vr
            .iter()
            .map(|e| {
                let kt = k_t(km, e.dof);
                if !(e.value.is_finite() && e.stderr.is_finite()) {
                    0
                } else if e.value > kt * e.stderr {
                    1
                } else if e.value < -kt * e.stderr {
                    -1
                } else {
                    0
                }
            })
            .collect();
        let periodic = ends == Ends::Periodic;
        let resolved: Vec<usize> = (0..self.nz).filter(|&i| sign[i] != 0).collect();
        let dz = self.length / self.nz as f64;
        // Consecutive resolved bins (cyclically for periodic ends) of opposite sign: one
        // crossing each, placed midway between them.
        let mut crossings = Vec::new();
        let pairs = resolved.len().saturating_sub(usize::from(!periodic));
        for j in 0..pairs {
            let (a, b) = (resolved[j], resolved[(j + 1) % resolved.len()]);
            if sign[a] != sign[b] {
                let mut zc = 0.5 * (self.z[a] + self.z[b]);
                if b < a {
                    zc = (0.5 * (self.z[a] + self.z[b] + self.length)) % self.length;
                }
                crossings.push((a, b, zc));
            }
        }
        // Unresolved stretches long enough to hide a pair of cells (half a gap width, below
        // the smallest cell the thesis reports, 0.83 d_w at L/d_w = 5) raise the bound by two;
        // at a reflecting end, by one.
        let min_hidden = 0.5 * self.gap();
        let mut hidden = 0;
        if resolved.is_empty() {
            hidden = (self.length / min_hidden).floor() as usize;
        } else if periodic {
            for j in 0..resolved.len() {
                let (a, b) = (resolved[j], resolved[(j + 1) % resolved.len()]);
                let gap_bins = (b + self.nz - a - 1) % self.nz;
                if gap_bins as f64 * dz >= min_hidden {
                    hidden += 2;
                }
            }
        } else {
            for w in resolved.windows(2) {
                if (w[1] - w[0] - 1) as f64 * dz >= min_hidden {
                    hidden += 2;
                }
            }
            let first = resolved[0];
            let last = self.nz - 1 - resolved[resolved.len() - 1];
            hidden += [first, last]
                .iter()
                .filter(|&&m| m as f64 * dz >= min_hidden)
                .count();
        }
        let cells = self.cells(&vr, &crossings, periodic);
        let circulation = cells.iter().map(|&(a, b)| self.circulation(a, b)).collect();
        Vortices {
            count: crossings.len(),
            max_count: crossings.len() + hidden,
            crossings: crossings.iter().map(|c| c.2).collect(),
            cells,
            circulation,
            k,
            km,
            periodic,
            resolved: resolved.len(),
            nz: self.nz,
        }
    }

    /// The cells around the crossings: each from the strongest jet (largest |V_r|) before its
    /// crossing to the strongest after it, the ends' segments included for reflecting ends.
    fn cells(
        &self,
        vr: &[Estimate],
        crossings: &[(usize, usize, f64)],
        periodic: bool,
    ) -> Vec<(usize, usize)> {
        let n = crossings.len();
        if n == 0 {
            return Vec::new();
        }
        let strongest = |from: usize, to: usize| {
            // Bins from..=to, cyclically.
            let len = (to + self.nz - from) % self.nz + 1;
            (0..len)
                .map(|j| (from + j) % self.nz)
                .max_by(|&a, &b| vr[a].value.abs().total_cmp(&vr[b].value.abs()))
                .unwrap_or(from)
        };
        let mut jets = Vec::new();
        if periodic {
            for j in 0..n {
                jets.push(strongest(crossings[j].1, crossings[(j + 1) % n].0));
            }
            (0..n).map(|j| (jets[(j + n - 1) % n], jets[j])).collect()
        } else {
            jets.push(strongest(0, crossings[0].0));
            for j in 0..n - 1 {
                jets.push(strongest(crossings[j].1, crossings[j + 1].0));
            }
            jets.push(strongest(crossings[n - 1].1, self.nz - 1));
            (0..n).map(|j| (jets[j], jets[j + 1])).collect()
        }
    }

    /// Circulation of the velocity (V_r, V_z) around the rectangle from the first to the last
    /// radial bin and from axial bin `a` up to `b` (cyclically), counter-clockwise in the
    /// (r, z) plane: sum of V_r dr along z_a, V_z dz up the outer side, -V_r dr along z_b, -V_z
    /// dz down the inner side. Batch means.
    pub fn circulation(&self, a: usize, b: usize) -> Estimate {
        let dr = self.gap() / self.nr as f64;
        let dz = self.length / self.nz as f64;
        let len = (b + self.nz - a) % self.nz;
        self.over_batches(self.batches.iter().map(|bv| {
            let at = |v: &[f64], ir: usize, iz: usize| v[ir * self.nz + iz];
            let mut g = 0.0;
            for ir in 0..self.nr {
                g += (at(&bv.vr, ir, a) - at(&bv.vr, ir, b)) * dr;
            }
            for j in 0..=len {
                let iz = (a + j) % self.nz;
                let edge = if j == 0 || j == len { 0.5 } else { 1.0 };
                g += edge * (at(&bv.vz, self.nr - 1, iz) - at(&bv.vz, 0, iz)) * dz;
            }
            g
        }))
    }
}

/// Delta q of an axial profile and the profile's mean (the thesis's q_av).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Contrast {
    /// q_max - q_min.
    pub delta: Estimate,
    /// Mean of the profile over z.
    pub mean: Estimate,
    /// Where the maximum is.
    pub z_max: f64,
    /// Where the minimum is.
    pub z_min: f64,
}

impl Contrast {
    /// Delta q / q_av with first-order errors (the two share batches; treated as independent,
    /// which overstates the error of the ratio slightly).
    pub fn relative(&self) -> Estimate {
        self.delta.ratio(self.mean)
    }
}

/// The vortices read off V_r(z).
#[derive(Clone, Debug, Serialize)]
pub struct Vortices {
    /// Resolved sign changes of V_r(z): the vortex count, a lower bound.
    pub count: usize,
    /// Upper bound: the count plus the sign changes unresolved stretches could hide.
    pub max_count: usize,
    /// Axial positions of the resolved sign changes (vortex centres).
    pub crossings: Vec<f64>,
    /// Each vortex's cell: axial bins of the jets that bound it.
    pub cells: Vec<(usize, usize)>,
    /// Each cell's circulation.
    pub circulation: Vec<Estimate>,
    /// Significance asked of each cell's circulation.
    pub k: f64,
    /// Significance asked of each V_r(z) bin (k corrected for n_z bins).
    pub km: f64,
    /// Periodic ends (sign changes counted cyclically).
    pub periodic: bool,
    /// Bins resolved beyond km.
    pub resolved: usize,
    /// Axial bins.
    pub nz: usize,
}

impl Vortices {
    /// Whether every cell's circulation is resolved beyond k, adjacent cells of opposite sense:
    /// Some(true) when so, Some(false) when two adjacent cells are resolved with the same
    /// sense, None when some circulation is not resolved.
    pub fn alternating(&self) -> Option<bool> {
        let s: Vec<i8> = self
            .circulation
            .iter()
            .map(|g| match g.sign_test(true, self.k) {
                Outcome::Reproduced => 1,
                Outcome::NotReproduced => -1,
                Outcome::Inconclusive => 0,
            })
            .collect();
        let n = s.len();
        let adjacent = if self.periodic {
            n
        } else {
            n.saturating_sub(1)
        };
        let same = (0..adjacent).any(|j| s[j] != 0 && s[j] == s[(j + 1) % n]);
        if same && n > 1 {
            Some(false)
        } else if s.contains(&0) {
            None
        } else {
            Some(true)
        }
    }

    /// The count as the report gives it: `4` when bounded exactly, else `2 to 6`.
    pub fn range(&self) -> String {
        if self.count == self.max_count {
            self.count.to_string()
        } else {
            format!("{} to {}", self.count, self.max_count)
        }
    }

    fn criterion(&self, what: &str) -> String {
        format!(
            "{what}: vortices are the sign changes of the (r, theta)-averaged V_r(z) between bins resolved beyond {} sigma (k = {} corrected for {} bins){}; unresolved stretches of half a gap width or more could hide two more (one at a reflecting end), giving an upper bound; every cell's circulation of (V_r, V_z) must be resolved beyond {} sigma with adjacent cells turning opposite ways.",
            fmt_sig(self.km, 3),
            fmt_sig(self.k, 3),
            self.nz,
            if self.periodic { ", counted cyclically (periodic ends)" } else { "" },
            fmt_sig(self.k, 3)
        )
    }

    fn rows(&self) -> Vec<Row> {
        self.crossings
            .iter()
            .zip(&self.circulation)
            .map(|(z, g)| Row {
                at: format!("vortex centre z = {}", fmt_sig(*z, 3)),
                value: *g,
                thesis: None,
                outcome: if g.sign_test(true, self.k) == Outcome::Inconclusive {
                    Outcome::Inconclusive
                } else {
                    Outcome::Reproduced
                },
            })
            .collect()
    }

    /// "there are `expected` vortices": reproduced when the count is bounded exactly at
    /// `expected` and the cells' circulations alternate, resolved; not reproduced when the
    /// lower bound exceeds it, the upper bound falls short of it, or resolved adjacent cells
    /// turn the same way; otherwise inconclusive.
    /// An open count leans as its bounds do ([`Lean::count_bound`]): towards reproduced when
    /// one bound equals `expected`.
    pub fn count_test(&self, expected: usize) -> Test {
        let t = self.judge(
            &format!("{expected} vortices"),
            VortexRule::Exactly(expected),
        );
        if t.outcome != Outcome::Inconclusive {
            return t;
        }
        let (lean, why) =
            Lean::count_bound(self.count as u64, self.max_count as u64, expected as u64);
        let mut t = t.leaning(lean);
        t.criterion = format!("{} Open: {why}.", t.criterion);
        t
    }

    /// "an even number of vortices (at least two)".
    pub fn even_test(&self) -> Test {
        self.judge("an even number of vortices, at least two", VortexRule::Even)
    }

    /// "at least `n` vortices" (for "V_r(z) periodic", two; for "vortices present", two with
    /// periodic ends, where sign changes come in pairs, one with reflecting ends); refuted when
    /// the upper bound is below `n`.
    pub fn at_least_test(&self, what: &str, n: usize) -> Test {
        self.judge(
            &format!("{what} (at least {n} resolved sign changes)"),
            VortexRule::AtLeast(n),
        )
    }

    /// The fewest sign changes that make vortices present with these ends.
    pub fn minimum(&self) -> usize {
        if self.periodic {
            2
        } else {
            1
        }
    }

    /// The test of `rule` on these vortices, with its replayable spec
    /// ([`super::vortex_count`]).
    fn judge(&self, what: &str, rule: VortexRule) -> Test {
        let alternating = self.alternating();
        let settled = (self.count..=self.max_count).all(|n| rule.holds(n));
        let outcome = if rule.refuted(self.count, self.max_count) || alternating == Some(false) {
            Outcome::NotReproduced
        } else if settled && (self.count == 0 || alternating == Some(true)) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(outcome, self.criterion(what))
            .deciding(
                format!("vortex count (bounded {})", self.range()),
                Estimate::new(self.count as f64, 0.0),
            )
            .needs(Needs::Other(format!(
                "longer runs: {} of {} V_r(z) bins resolved, count between {}",
                self.resolved,
                self.nz,
                self.range()
            )))
            .rows(self.rows())
            .recorded(vortex_count::spec(self, rule), true)
    }
}

/// The (r, z) field of a run result, with context naming the run.
pub fn field_of(
    result: &crate::observe::result::RunResult,
    omega_in: f64,
    what: &str,
) -> Result<Field> {
    let sums = result
        .radial
        .as_ref()
        .with_context(|| format!("{what}: the run has no (r, z) bin sums"))?;
    Field::from_sums(sums, omega_in).with_context(|| what.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::result::RadialBatch;

    /// Bin sums of `batches` batches of a field with V_r(z) = amp sin(2 pi m z / L) at every
    /// radius and V_z(r) antisymmetric so each cell closes, `n` particles per bin, noise of
    /// standard deviation `noise` per batch added deterministically (a fixed alternating
    /// pattern times a slowly varying factor).
    fn sums(nr: usize, nz: usize, m: f64, amp: f64, noise: f64, batches: usize) -> RadialSums {
        let length = 50.0;
        let mut out = Vec::new();
        for b in 0..batches {
            let mut bt = RadialBatch {
                snapshots: 10,
                ..Default::default()
            };
            for ir in 0..nr {
                for iz in 0..nz {
                    let z = (iz as f64 + 0.5) * length / nz as f64;
                    let phase = 2.0 * PI * m * z / length;
                    let eps = noise * if (b + iz) % 2 == 0 { 1.0 } else { -1.0 };
                    let vr = amp * phase.sin() + eps;
                    let side = if ir < nr / 2 { -1.0 } else { 1.0 };
                    let vz = side * amp * phase.cos();
                    let n = 100.0;
                    bt.count.push(n);
                    bt.vr.push(vr * n);
                    bt.vt.push(1.0 * n);
                    bt.vz.push(vz * n);
                    bt.vrr.push((vr * vr + 1.0) * n);
                    bt.vtt.push(2.0 * n);
                    bt.vzz.push((vz * vz + 1.0) * n);
                    bt.flights.push(0.0);
                    bt.flight_len.push(0.0);
                }
            }
            out.push(bt);
        }
        RadialSums {
            r_in: 50.0,
            r_out: 75.0,
            bins: nr,
            axial_bins: nz,
            length,
            sector: 0.25,
            batches: out,
        }
    }

    /// A sinusoidal V_r(z) with m periods over a periodic length has 2m sign changes, i.e. 2m
    /// Taylor cells, and their circulations alternate: the count the thesis's Fig. 5.5 reads.
    #[test]
    fn a_resolved_sine_counts_two_vortices_per_period() {
        for m in [1.0, 2.0, 3.0] {
            let f = Field::from_sums(&sums(6, 40, m, 0.3, 0.01, 8), 0.1).unwrap();
            let v = f.vortices(Ends::Periodic, 2.0);
            assert_eq!(
                (v.count, v.max_count),
                (2 * m as usize, 2 * m as usize),
                "{v:?}"
            );
            assert_eq!(v.alternating(), Some(true), "{v:?}");
            assert_eq!(v.count_test(2 * m as usize).outcome, Outcome::Reproduced);
            assert_eq!(
                v.count_test(2 * m as usize + 2).outcome,
                Outcome::NotReproduced
            );
            assert_eq!(v.even_test().outcome, Outcome::Reproduced);
        }
    }

    /// With reflecting ends, half a period of V_r(z) (outflow in the middle, inflow at both
    /// ends, as in the thesis's Fig. 5.8(h)) is two cells: the count is not cyclic.
    #[test]
    fn reflecting_ends_count_sign_changes_along_z_only() {
        let mut s = sums(6, 36, 1.0, 0.3, 0.01, 8);
        // Shift to a cosine shape: -cos(2 pi z / L), two sign changes, not cyclic.
        for b in &mut s.batches {
            for ir in 0..6 {
                for iz in 0..36 {
                    let z = (iz as f64 + 0.5) * 50.0 / 36.0;
                    let vr = -0.3 * (2.0 * PI * z / 50.0).cos();
                    b.vr[ir * 36 + iz] = vr * 100.0;
                }
            }
        }
        let f = Field::from_sums(&s, 0.1).unwrap();
        let v = f.vortices(Ends::Reflecting, 2.0);
        assert_eq!(v.count, 2, "{v:?}");
        assert_eq!(v.count_test(2).outcome, Outcome::Reproduced, "{v:?}");
    }

    /// Pure noise resolves no sign change; the long unresolved stretch keeps the upper bound
    /// open, so "two vortices" is inconclusive, not refuted: an unresolved field decides
    /// nothing.
    #[test]
    fn noise_alone_is_inconclusive() {
        let f = Field::from_sums(&sums(6, 40, 1.0, 0.0, 0.05, 8), 0.1).unwrap();
        let v = f.vortices(Ends::Periodic, 2.0);
        assert_eq!(v.count, 0);
        assert!(v.max_count >= 2);
        assert_eq!(v.count_test(2).outcome, Outcome::Inconclusive);
    }

    /// Delta V_r of a sine of amplitude a is 2a (to the bins' sampling of the sine), and (3.31)
    /// removes each bin's mean velocity: the synthetic bins have unit variance about their mean
    /// in each of V_r, V_theta and V_z, so T = 1 exactly, whatever the flow.
    #[test]
    fn contrast_and_temperature_follow_their_definitions() {
        let f = Field::from_sums(&sums(6, 40, 1.0, 0.3, 0.0, 4), 0.1).unwrap();
        let c = f.axial_contrast(Quantity::Vr);
        assert!((c.delta.value - 0.6).abs() < 0.01, "{c:?}");
        let t = f.radial(Quantity::T);
        assert!(t.iter().all(|e| (e.value - 1.0).abs() < 1e-9), "{t:?}");
    }

    /// (3.27) divides each bin's count by the mean bin volume, the thesis's normalisation:
    /// a uniform count per equal-width radial bin reads flat there, while the bins' own volumes
    /// (growing as r) make the local density fall as 1/r.
    #[test]
    fn nu_as_the_thesis_normalises_it_and_by_own_volume() {
        let f = Field::from_sums(&sums(5, 10, 1.0, 0.1, 0.0, 3), 0.1).unwrap();
        let nu = f.radial(Quantity::Nu);
        let local = f.radial(Quantity::NuLocal);
        assert!((nu[0].value - nu[4].value).abs() < 1e-12);
        let ratio = local[0].value / local[4].value;
        assert!((ratio - f.r[4] / f.r[0]).abs() < 1e-9, "{ratio}");
    }

    /// Bin sums whose V_r is pure noise, independent from bin to bin; each batch's draw is
    /// repeated `repeat` times in a row (repeat = 1: independent batches).
    fn noise_sums(batches: usize, repeat: usize) -> RadialSums {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut s = sums(6, 20, 1.0, 0.0, 0.0, batches);
        let bins = 6 * 20;
        let mut draw = vec![0.0; bins];
        for (b, bt) in s.batches.iter_mut().enumerate() {
            if b % repeat == 0 {
                draw.iter_mut()
                    .for_each(|d| *d = rng.random_range(-1.0..1.0));
            }
            for (i, d) in draw.iter().enumerate() {
                bt.vr[i] = d * 100.0;
                bt.vrr[i] = (d * d + 1.0) * 100.0;
            }
        }
        s
    }

    /// Rule 6's blocking check. Independent batches: merging them changes no error (median
    /// ratio within the 0.1 its scatter over 120 bins allows), so the errors stay as they are.
    /// Batches repeated in pairs (neighbours correlated by 1): the pair means' standard error
    /// is sqrt(19/9) times the batches' at 20 batches, exactly, and every error carries that.
    #[test]
    fn blocking_inflates_errors_only_for_correlated_batches() {
        let f = Field::from_sums(&noise_sums(20, 1), 0.1).unwrap();
        assert!(
            f.blocking.pairs < 1.1 && f.blocking.fours < 1.1,
            "{:?}",
            f.blocking
        );
        assert!(f.blocking.scale < 1.1, "{:?}", f.blocking);

        let g = Field::from_sums(&noise_sums(20, 2), 0.1).unwrap();
        let exact = (19.0f64 / 9.0).sqrt();
        assert!((g.blocking.pairs - exact).abs() < 1e-9, "{:?}", g.blocking);
        assert!(g.blocking.scale >= exact, "{:?}", g.blocking);
        let raw = {
            let v: Vec<f64> = g.batches.iter().map(|b| b.vr[0]).collect();
            Estimate::from_samples(&v).stderr
        };
        let scaled = g.map(Quantity::Vr)[0].stderr;
        assert!((scaled / raw - g.blocking.scale).abs() < 1e-9);

        let few = Field::from_sums(&noise_sums(8, 1), 0.1).unwrap();
        assert!(few.blocking.fours.is_nan() && few.blocking.pairs.is_finite());
    }

    /// Bin sums with V_r(z) = amp f(z) at every radius plus independent noise of standard
    /// deviation `sd` in every bin and batch (uniform draws, seeded).
    fn mode_sums(
        nz: usize,
        f: impl Fn(f64) -> f64,
        sd: f64,
        batches: usize,
        seed: u64,
    ) -> RadialSums {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let nr = 4;
        let mut s = sums(nr, nz, 1.0, 0.0, 0.0, batches);
        for bt in &mut s.batches {
            for ir in 0..nr {
                for iz in 0..nz {
                    let z = (iz as f64 + 0.5) * s.length / nz as f64;
                    let v = f(z) + sd * 3f64.sqrt() * rng.random_range(-1.0..1.0);
                    bt.vr[ir * nz + iz] = v * 100.0;
                    bt.vrr[ir * nz + iz] = (v * v + 1.0) * 100.0;
                }
            }
        }
        s
    }

    /// Rule 6's debiased strength on a weak mode (amplitude 0.01, twice the coefficient's
    /// error of about 0.005) over 300 seeds: the mean debiased power a^2 - s.e.^2 matches
    /// A^2 within 3 standard errors of that mean, while the raw power a^2 exceeds A^2 by the
    /// noise variance, more than 3 of them (so the test would catch a bias left in).
    #[test]
    fn the_debiased_strength_removes_the_noise_bias() {
        let (amp, nz, length) = (0.01, 40, 50.0);
        let mode = 4;
        let shape = |z: f64| amp * (PI * mode as f64 * z / length).cos();
        let (mut debiased, mut raw) = (Vec::new(), Vec::new());
        for seed in 0..300 {
            let f = Field::from_sums(&mode_sums(nz, shape, 0.2, 20, seed), 0.1).unwrap();
            let st = f.strength(Ends::Reflecting, Some(mode));
            assert_eq!(st.mode, mode);
            debiased.push(
                st.amplitude.value.powi(2)
                    - if st.amplitude.value == 0.0 {
                        st.amplitude.stderr.powi(2)
                    } else {
                        0.0
                    },
            );
            raw.push(st.raw * st.raw);
        }
        let d = Estimate::from_samples(&debiased);
        let r = Estimate::from_samples(&raw);
        let a2 = amp * amp;
        assert!(
            (d.value - a2).abs() < 3.0 * d.stderr,
            "debiased {d:?} vs {a2}"
        );
        assert!(r.value - a2 > 3.0 * r.stderr, "raw {r:?} vs {a2}");
    }

    /// A strong mode is found as the leading one with its amplitude: 4 half-waves at reflecting
    /// ends (4 vortices), and 2 whole waves with an arbitrary phase at periodic ends (also 4
    /// vortices), within 2 % (the noise, 0.01 per bin, moves it by far less); Delta V_r of a
    /// cosine is about twice the amplitude.
    #[test]
    fn the_leading_mode_and_its_amplitude() {
        let length = 50.0;
        let reflect = |z: f64| 0.3 * (PI * 4.0 * z / length).cos();
        let f = Field::from_sums(&mode_sums(40, reflect, 0.01, 10, 1), 0.1).unwrap();
        let st = f.strength(Ends::Reflecting, None);
        assert_eq!(st.mode, 4, "{st:?}");
        assert!((st.amplitude.value / 0.3 - 1.0).abs() < 0.02, "{st:?}");
        let dv = f.axial_contrast(Quantity::Vr).delta.value;
        assert!((dv / (2.0 * st.amplitude.value) - 1.0).abs() < 0.05, "{dv}");

        let periodic = |z: f64| 0.2 * (2.0 * PI * 2.0 * z / length + 0.7).cos();
        let g = Field::from_sums(&mode_sums(40, periodic, 0.01, 10, 2), 0.1).unwrap();
        let sp = g.strength(Ends::Periodic, None);
        assert_eq!(sp.mode, 2, "{sp:?}");
        assert!((sp.amplitude.value / 0.2 - 1.0).abs() < 0.02, "{sp:?}");
    }

    /// Pure noise: the debiased strength's upper 2-sigma bound lies near the noise scale and
    /// its value near zero, so an equivalence test "below delta" can pass without vortices;
    /// the raw amplitude stays at the noise level.
    #[test]
    fn noise_alone_gives_a_small_debiased_strength() {
        let f = Field::from_sums(&mode_sums(40, |_| 0.0, 0.2, 20, 3), 0.1).unwrap();
        let st = f.strength(Ends::Reflecting, Some(2));
        // One coefficient's error: sqrt(2/40) x 0.2 / sqrt(4 radii x 20 batches) = 0.005.
        assert!(st.upper(2.0) < 0.03, "{st:?}");
        assert!(st.amplitude.value <= st.raw, "{st:?}");
    }

    /// A uniform gas of centres (each bin's count proportional to the volume centres can
    /// reach) reads flat in the accessible-volume nu, low in the edge bins by own volume, and
    /// rising as r in (3.27), by r_last / r_first = 74.17/50.83 = 1.46 across the gap
    /// (issue 28); the contact layer cuts the first and last radial bins (width 25/15 > 1/2)
    /// and, at reflecting ends only, the end axial bins.
    #[test]
    fn accessible_volume_and_the_bins_the_contact_layer_cuts() {
        let (nr, nz) = (15, 20);
        let mut s = sums(nr, nz, 1.0, 0.0, 0.0, 3);
        let probe = Field::from_sums(&s, 0.1).unwrap().at_ends(Ends::Reflecting);
        for bt in &mut s.batches {
            for i in 0..nr * nz {
                let (a, b) = probe.r_edges(i / nz);
                let (z0, z1) = probe.z_edges(i % nz);
                let own = (b * b - a * a) * (z1 - z0);
                bt.count[i] = 1000.0 * own / probe.access[i];
            }
        }
        let f = Field::from_sums(&s, 0.1).unwrap().at_ends(Ends::Reflecting);
        let acc = f.map(Quantity::NuAccessible);
        let first = acc[0].value;
        assert!(acc.iter().all(|e| (e.value / first - 1.0).abs() < 1e-9));
        let local = f.radial(Quantity::NuLocal);
        assert!(local[0].value < 0.8 * local[7].value, "{local:?}");
        let (rr, uncut) = f.radial_uncut(Quantity::NuLocal);
        assert_eq!(rr.len(), nr - 2);
        assert!(uncut
            .iter()
            .all(|e| (e.value / uncut[0].value - 1.0).abs() < 1e-9));
        assert_eq!(f.uncut_r(), (1..nr - 1).collect::<Vec<_>>());
        assert_eq!(f.uncut_z(), (1..nz - 1).collect::<Vec<_>>());
        let periodic = Field::from_sums(&s, 0.1).unwrap().at_ends(Ends::Periodic);
        assert_eq!(periodic.uncut_z().len(), nz);
        // C5.9's Delta nu of this gas, uniform where centres can go: the end bins alone make a
        // contrast over every bin; over the uncut bins nu(z) is flat (zero to round-off).
        let all = f.axial_contrast(Quantity::Nu);
        let inner = f.axial_contrast_uncut(Quantity::Nu);
        assert!(all.delta.value > 0.1 * all.mean.value, "{all:?}");
        assert!(
            inner.delta.value.abs() < 1e-9 * inner.mean.value,
            "{inner:?}"
        );
        // (3.27) of a gas uniform in the bulk (count proportional to own volume):
        let mut u = sums(nr, nz, 1.0, 0.0, 0.0, 3);
        for bt in &mut u.batches {
            for i in 0..nr * nz {
                let (a, b) = probe.r_edges(i / nz);
                bt.count[i] = 1000.0 * (b * b - a * a);
            }
        }
        let nu = Field::from_sums(&u, 0.1).unwrap().radial(Quantity::Nu);
        let rise = nu[nr - 1].value / nu[0].value;
        assert!((rise - 1.46).abs() < 0.01, "{rise}");
    }

    /// C5.5's axial test: T(z) running opposite to nu(z) (count 100 (1 + 0.2 cos), T = 1 -
    /// 0.2 cos, small noise) correlates at -1 within its jackknife error; in phase at +1.
    /// T is set through the bins' velocity variance, nu through the count.
    #[test]
    fn axial_correlation_of_opposite_and_aligned_profiles() {
        use rand::{Rng, SeedableRng};
        for (sense, expected) in [(-1.0, -1.0), (1.0, 1.0)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let (nr, nz) = (5, 30);
            let mut s = sums(nr, nz, 1.0, 0.0, 0.0, 12);
            for bt in &mut s.batches {
                for ir in 0..nr {
                    for iz in 0..nz {
                        let i = ir * nz + iz;
                        let z = (iz as f64 + 0.5) * s.length / nz as f64;
                        let wave = (2.0 * PI * z / s.length).cos();
                        let n = 100.0 * (1.0 + 0.2 * wave);
                        let t = 1.0 + sense * 0.2 * wave + 0.01 * rng.random_range(-1.0..1.0);
                        bt.count[i] = n;
                        bt.vr[i] = 0.0;
                        bt.vt[i] = 0.0;
                        bt.vz[i] = 0.0;
                        bt.vrr[i] = t * n;
                        bt.vtt[i] = t * n;
                        bt.vzz[i] = t * n;
                    }
                }
            }
            let f = Field::from_sums(&s, 0.1).unwrap().at_ends(Ends::Reflecting);
            let c = f.axial_correlation(Quantity::T, Quantity::NuLocal);
            assert!((c.value - expected).abs() < 0.01, "{c:?}");
            assert!(c.stderr < 0.01, "{c:?}");
        }
    }
}
