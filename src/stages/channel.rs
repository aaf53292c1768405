//! Shared chapter-2 analysis (granular Poiseuille flow in the `channel2d` scene), used by every
//! `tab2_1`, `fig2_04` .. `fig2_20` stage:
//!
//! * [`ChannelCommon`], the settings every chapter-2 run shares, read from the profile's
//!   `shared: { "channel": (...) }` block, and [`channel_run`], the one constructor of channel
//!   runs: every stage asking for the same (W, N, beta_w, e_n, L) builds an identical
//!   [`RunConfig`], so the pipeline computes it once;
//! * the thesis's Table 2.1 ([`TABLE2_1`]), copied here so nothing reads the thesis at run time;
//! * [`ChannelStats`]: bin profiles (2.9)-(2.11), the kinetic pressure tensor, N_1 (2.20), local
//!   mean free paths and Kn (2.7), Q (2.16), U_slip (2.18), U_0, Delta nu (2.19), all with
//!   batch-means standard errors (every quantity is computed per batch, then averaged);
//! * trend tests ([`monotonic`], [`non_monotonic`], [`extremum`], [`sign_change`]) that turn a
//!   curve with error bars into a verdict, significant only beyond `k` combined standard errors.
//!
//! Units: d = m = 1; lengths scaled by W (2.12), velocities by sqrt(gW) (2.14), temperature by
//! gW.

use std::f64::consts::PI;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::{round_sig, Estimate, Outcome, Part};
use crate::observe::result::ChannelBatch;
use crate::observe::stats::{batch_means, MeanErr};
use crate::pipeline::{Profile, Run};
use crate::report::plot::{Series, Style};
use crate::scenes::{CollisionModel, Init, ObserveConfig, RunConfig, RunLength, SceneConfig};

/// Channel length of Table 2.1 (L/d = 500); particle numbers are scaled from it.
pub const TABLE_LENGTH: f64 = 500.0;

/// One row of the thesis's Table 2.1 (nu_av = 0.01, L/d = 500, e_n = 0.9999 unless stated).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table21Row {
    /// Channel width W/d.
    pub width: f64,
    /// Particles at L/d = 500.
    pub n: usize,
    /// The thesis's bin count n_bin.
    pub bins: usize,
    /// Kn at beta_w = -0.95.
    pub kn_smooth: f64,
    /// Kn at beta_w = 0.95.
    pub kn_rough: f64,
    /// Kn at beta_w = 0 (none listed for the widest channel).
    pub kn_mixed: Option<f64>,
    /// Kn at beta_w = 0, e_n = 0.99.
    pub kn_mixed_099: Option<f64>,
}

/// Table 2.1 of the thesis, verbatim (the bin count 325 of W/d = 942.48 is as printed; it
/// does not match the stated bin width 4d, which gives 235).
pub const TABLE2_1: [Table21Row; 8] = [
    row(5497.78, 35000, 1374, 0.001, 0.00075, None, None),
    row(1413.71, 9000, 353, 0.012, 0.006, Some(0.0085), Some(0.0127)),
    row(942.48, 6000, 325, 0.027, 0.012, Some(0.016), Some(0.0245)),
    row(392.70, 2500, 98, 0.15, 0.043, Some(0.055), Some(0.056)),
    row(157.08, 1000, 39, 0.526, 0.14, Some(0.185), Some(0.192)),
    row(62.83, 400, 15, 2.19, 0.33, Some(0.45), Some(0.46)),
    row(23.56, 150, 19, 5.25, 0.62, Some(1.048), Some(1.06)),
    row(15.71, 100, 13, 6.99, 0.75, Some(1.47), Some(1.47)),
];

const fn row(
    width: f64,
    n: usize,
    bins: usize,
    kn_smooth: f64,
    kn_rough: f64,
    kn_mixed: Option<f64>,
    kn_mixed_099: Option<f64>,
) -> Table21Row {
    Table21Row {
        width,
        n,
        bins,
        kn_smooth,
        kn_rough,
        kn_mixed,
        kn_mixed_099,
    }
}

/// The Table 2.1 row of a width (to 0.01 d).
pub fn table_row(width: f64) -> Option<&'static Table21Row> {
    TABLE2_1.iter().find(|r| (r.width - width).abs() < 0.01)
}

/// Settings shared by every chapter-2 run at a profile: the profile's `shared` block
/// `"channel"`. Stages add only their own sweep lists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelCommon {
    /// Channel length L/d of the runs (the thesis: 500). Particle numbers given at L/d = 500
    /// are scaled by L/500 so that nu_av (2.8) is kept.
    pub length: f64,
    /// The Table 2.1 widths W/d run at this profile (the Kn sweeps).
    pub table_widths: Vec<f64>,
    /// Gravity along +x.
    pub g: f64,
    /// Wall normal restitution e_w of (2.6) (the thesis: 1).
    pub e_w: f64,
    /// TC-rule time t_c (the thesis: 1e-9).
    pub tc: f64,
    /// Minimum transient, collisions per particle.
    pub transient_cpp: f64,
    /// Extend the transient until E(t) has a plateau.
    pub detect_plateau: bool,
    /// Longest transient, collisions per particle.
    pub max_transient_cpp: f64,
    /// Sampling window, collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot spacing, collisions per particle.
    pub snapshot_every_cpp: f64,
    /// Batches for batch-means errors.
    pub batches: usize,
    /// Bin width for W/d >= `narrow_below` (Table 2.1: 4d).
    pub bin_width_wide: f64,
    /// Bin width below (Table 2.1: 1.2d).
    pub bin_width_narrow: f64,
    /// Width below which the narrow bins are used (Table 2.1: between 23.56 and 62.83).
    pub narrow_below: f64,
}

/// A chapter-2 stage's parameters: its own profile block `own` plus the profile's shared
/// [`ChannelCommon`], filled in by the stage's `with_shared` through [`Ch2::load`].
#[derive(Clone, Debug, Deserialize)]
#[serde(transparent)]
pub struct Ch2<P> {
    /// The stage's own block.
    pub own: P,
    #[serde(skip)]
    common: Option<ChannelCommon>,
}

impl<P> Ch2<P> {
    /// Attach the profile's `shared.channel` block.
    pub fn load(self, profile: &Profile) -> Result<Self> {
        Ok(Ch2 {
            own: self.own,
            common: Some(profile.shared("channel")?),
        })
    }

    /// The shared settings (filled in by [`Ch2::load`]).
    pub fn common(&self) -> &ChannelCommon {
        self.common
            .as_ref()
            .expect("Ch2::common before Ch2::load: the stage's with_shared must call load")
    }
}

impl ChannelCommon {
    /// The shared chapter-2 run length.
    pub fn run_length(&self) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: self.detect_plateau,
            max_transient_cpp: self.max_transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: self.batches,
        }
    }

    /// Particles for a run of length `length` from a count given at L/d = 500:
    /// round(N_500 L / 500), so nu_av (2.8) is unchanged.
    pub fn scaled_n(&self, n_500: usize, length: f64) -> usize {
        ((n_500 as f64 * length / TABLE_LENGTH).round() as usize).max(1)
    }

    /// Bins across W: floor(W / w) with w = 4d for W/d >= `narrow_below`, 1.2d below. Floor,
    /// not round, reproduces 7 of the 8 bin counts of Table 2.1 (all but the misprinted 325).
    pub fn bins(&self, width: f64) -> usize {
        let w = if width >= self.narrow_below {
            self.bin_width_wide
        } else {
            self.bin_width_narrow
        };
        ((width / w).floor() as usize).max(1)
    }

    /// The Table 2.1 (W/d, N at L/d = 500) pairs run at this profile.
    pub fn table_pairs(&self) -> Result<Vec<(f64, usize)>> {
        self.table_widths
            .iter()
            .map(|&w| {
                table_row(w)
                    .map(|r| (r.width, r.n))
                    .with_context(|| format!("table_widths: {w} is not a width of Table 2.1"))
            })
            .collect()
    }

    /// The Kn sweep at (beta_w, e_n): one [`channel_run`] per Table 2.1 width of the profile.
    pub fn table_sweep(&self, beta_w: f64, e_n: f64) -> Result<Vec<RunConfig>> {
        Ok(self
            .table_pairs()?
            .into_iter()
            .map(|(w, n)| channel_run(self, w, n, beta_w, e_n))
            .collect())
    }

    /// One [`ChannelCommon::table_sweep`] per (beta_w, e_n), concatenated in order.
    pub fn table_sweeps(
        &self,
        cells: impl IntoIterator<Item = (f64, f64)>,
    ) -> Result<Vec<RunConfig>> {
        let mut runs = Vec::new();
        for (beta_w, e_n) in cells {
            runs.extend(self.table_sweep(beta_w, e_n)?);
        }
        Ok(runs)
    }

    /// For each beta_w in turn, one [`channel_run`] per width of `widths` (Table 2.1 widths,
    /// with their N), at `e_n`.
    pub fn width_runs(&self, beta_w: &[f64], widths: &[f64], e_n: f64) -> Result<Vec<RunConfig>> {
        let mut runs = Vec::new();
        for &b in beta_w {
            for &w in widths {
                let r = table_row(w)
                    .with_context(|| format!("widths: {w} is not a width of Table 2.1"))?;
                runs.push(channel_run(self, w, r.n, b, e_n));
            }
        }
        Ok(runs)
    }
}

/// The chapter-2 run at (W/d, N_500, beta_w, e_n) with the profile's length: N = round(N_500
/// L / 500) particles ([`ChannelCommon::scaled_n`]). Use this (never a hand-built config) so
/// that stages sharing a run share its cache entry.
pub fn channel_run(
    common: &ChannelCommon,
    width: f64,
    n_500: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    channel_run_scaled(common, common.length, width, n_500, beta_w, e_n)
}

/// As [`channel_run`] at another channel length L (e.g. the L-independence check of
/// Fig. 2.7); N is still scaled from its L/d = 500 value.
pub fn channel_run_scaled(
    common: &ChannelCommon,
    length: f64,
    width: f64,
    n_500: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    let n = common.scaled_n(n_500, length);
    channel_run_exact(common, length, width, n, beta_w, e_n)
}

/// A channel run with exactly `n` particles in a channel of length `length` (for runs the
/// thesis specifies at their own L, e.g. Fig. 2.17's L/d = 294.5). The spectrum is off; a
/// stage needing it sets `observe.spectrum` on the result (a different run).
pub fn channel_run_exact(
    common: &ChannelCommon,
    length: f64,
    width: f64,
    n: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    RunConfig {
        scene: SceneConfig::Channel2d {
            n,
            width,
            length,
            beta_w,
            e_w: common.e_w,
            g: common.g,
        },
        model: CollisionModel {
            e_n,
            tc: common.tc,
            dr_tol: None,
            init: Init::Random,
        },
        length: common.run_length(),
        observe: ObserveConfig {
            series: true,
            channel_bins: Some(common.bins(width)),
            ..Default::default()
        },
    }
}

/// Which local mean free path defines Kn (2.7). The thesis does not say how lambda(y) was
/// measured; `tab2_1` reports both beside Table 2.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KnDef {
    /// Mean lab-frame displacement between a particle's successive pair collisions, binned
    /// where the flight ends (includes the drift U(y) tau and wall reflections).
    Flight,
    /// Mean peculiar speed sqrt(pi T(y)/2) (2D Maxwellian) times the mean free time.
    Peculiar,
}

/// The lambda definition of every chapter-2 Kn axis (chosen in `tab2_1` by comparison with
/// Table 2.1; see its Assumptions).
pub const KN_AXIS: KnDef = KnDef::Peculiar;

/// Profiles across the channel, one value per bin with its batch-means error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Profiles {
    /// Bin centres y/W in (-1/2, 1/2).
    pub y: Vec<f64>,
    /// Area fraction nu(y), (2.9).
    pub nu: Vec<MeanErr>,
    /// Streamwise velocity U(y)/sqrt(gW), (2.10).
    pub u: Vec<MeanErr>,
    /// Temperature T(y)/(gW), (2.11) in 2D: (<C_x^2> + <C_y^2>)/2 with C = c - U(y) x.
    pub t: Vec<MeanErr>,
    /// Kinetic pressure tensor rho <C_i C_j> / (rho_av g W), rho = number density (m = 1).
    pub pxx: Vec<MeanErr>,
    /// See `pxx`.
    pub pyy: Vec<MeanErr>,
    /// See `pxx`.
    pub pxy: Vec<MeanErr>,
    /// Scaled pressure p = (p_xx + p_yy)/2, same units as `pxx`.
    pub p: Vec<MeanErr>,
    /// First normal stress difference N_1 = 2 (p_xx - p_yy)/(p_xx + p_yy), (2.20).
    pub n1: Vec<MeanErr>,
    /// Local Kn(y) = lambda(y)/W from the flight lengths ([`KnDef::Flight`]).
    pub kn_flight: Vec<MeanErr>,
    /// Local Kn(y) from peculiar speed x free time ([`KnDef::Peculiar`]).
    pub kn_pec: Vec<MeanErr>,
}

/// Everything chapter-2 stages derive from one channel run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelStats {
    /// W/d.
    pub width: f64,
    /// L/d.
    pub length: f64,
    /// Particles.
    pub n: usize,
    /// Wall roughness beta_w (2.6).
    pub beta_w: f64,
    /// Normal restitution e_n.
    pub e_n: f64,
    /// Mean area fraction (2.8).
    pub nu_av: f64,
    /// Bin profiles.
    pub profiles: Profiles,
    /// Flow rate Q (2.16).
    pub q: MeanErr,
    /// Slip velocity U_slip (2.18), scaled by sqrt(gW).
    pub u_slip: MeanErr,
    /// Centreline velocity U_0 (middle bin, or mean of the two middle bins), scaled.
    pub u0: MeanErr,
    /// Centreline temperature T_0 (middle bin(s)), scaled by gW.
    pub t0: MeanErr,
    /// Excess centreline density Delta nu = nu(0)/nu_av - 1, (2.19).
    pub delta_nu: MeanErr,
    /// Channel-averaged N_1 (2.20): mean over bins, per batch.
    pub n1_mean: MeanErr,
    /// Modulation of the local Kn(y) on the axis definition: (Kn(0) - Kn(wall))/<Kn(y)>_y per
    /// batch, Kn(wall) the mean of the two wall bins.
    pub kn_contrast: MeanErr,
    /// Kn (2.7) = <lambda(y)>_y / W, flight-length lambda.
    pub kn_flight: MeanErr,
    /// Kn (2.7) with the peculiar-speed lambda.
    pub kn_pec: MeanErr,
    /// Kn (2.7) with lambda = lab-frame rms speed sqrt(<c_x^2 + c_y^2>) (drift included) x
    /// mean free time; reported by `tab2_1` only.
    pub kn_lab: MeanErr,
    /// Dilute-gas Kn: lambda = 1/(2 sqrt(2) n d), n = N/(L W), over W.
    pub kn_dilute: f64,
    /// Collisions per particle discarded as transient.
    pub transient_cpp: f64,
    /// Whether the E(t) plateau test passed within the longest transient allowed.
    pub plateau_reached: bool,
    /// Collisions per particle of the sampling window.
    pub sample_cpp: f64,
}

impl ChannelStats {
    /// Kn on the chapter-2 axes ([`KN_AXIS`]).
    pub fn kn(&self) -> Estimate {
        match KN_AXIS {
            KnDef::Flight => self.kn_flight.into(),
            KnDef::Peculiar => self.kn_pec.into(),
        }
    }

    /// One-line label `W/d = 62.83, N = 80, beta_w = -0.95, e_n = 0.9999`.
    pub fn label(&self) -> String {
        format!(
            "W/d = {}, N = {}, beta_w = {}, e_n = {}",
            self.width, self.n, self.beta_w, self.e_n
        )
    }

    /// Local Kn(y) on the axis definition.
    pub fn kn_profile(&self) -> &[MeanErr] {
        match KN_AXIS {
            KnDef::Flight => &self.profiles.kn_flight,
            KnDef::Peculiar => &self.profiles.kn_pec,
        }
    }
}

/// Per-bin quantities of one batch, in scaled units; NaN where a bin is empty.
struct BatchProfile {
    nu: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
    pxx: Vec<f64>,
    pyy: Vec<f64>,
    pxy: Vec<f64>,
    kn_flight: Vec<f64>,
    kn_pec: Vec<f64>,
    kn_lab: Vec<f64>,
}

struct Geometry {
    width: f64,
    length: f64,
    n: usize,
    g: f64,
}

impl Geometry {
    fn bin_width(&self, bins: usize) -> f64 {
        self.width / bins as f64
    }
    fn u_ref(&self) -> f64 {
        (self.g * self.width).sqrt()
    }
    fn rho_av(&self) -> f64 {
        self.n as f64 / (self.length * self.width)
    }
}

fn batch_profile(b: &ChannelBatch, geo: &Geometry) -> BatchProfile {
    let bins = b.count.len();
    let w = geo.bin_width(bins);
    let snaps = b.snapshots.max(1) as f64;
    let (ur, tr) = (geo.u_ref(), geo.g * geo.width);
    let mut out = BatchProfile {
        nu: Vec::with_capacity(bins),
        u: Vec::with_capacity(bins),
        t: Vec::with_capacity(bins),
        pxx: Vec::with_capacity(bins),
        pyy: Vec::with_capacity(bins),
        pxy: Vec::with_capacity(bins),
        kn_flight: Vec::with_capacity(bins),
        kn_pec: Vec::with_capacity(bins),
        kn_lab: Vec::with_capacity(bins),
    };
    for i in 0..bins {
        let c = b.count[i];
        // (2.9) with d = 1: nu = pi/(4 w L) <number in the bin>.
        let rho = c / snaps / (w * geo.length);
        out.nu.push(PI / 4.0 * rho);
        let (u, cxx, cyy, cxy) = if c > 0.0 {
            let u = b.cx[i] / c;
            // C = c - U(y) x_hat, (2.11).
            (
                u,
                b.cxx[i] / c - u * u,
                b.cyy[i] / c,
                b.cxy[i] / c - u * b.cy[i] / c,
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN, f64::NAN)
        };
        let t = 0.5 * (cxx + cyy);
        out.u.push(u / ur);
        out.t.push(t / tr);
        let p_ref = geo.rho_av() * tr;
        out.pxx.push(rho * cxx / p_ref);
        out.pyy.push(rho * cyy / p_ref);
        out.pxy.push(rho * cxy / p_ref);
        let f = b.flights[i];
        let (lf, lp, ll) = if f > 0.0 && c > 0.0 {
            let tau = b.flight_time[i] / f;
            (
                b.flight_len[i] / f,
                (PI * t / 2.0).sqrt() * tau,
                ((b.cxx[i] + b.cyy[i]) / c).sqrt() * tau,
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        out.kn_flight.push(lf / geo.width);
        out.kn_pec.push(lp / geo.width);
        out.kn_lab.push(ll / geo.width);
    }
    out
}

/// Mean of the finite values.
fn finite_mean(v: &[f64]) -> f64 {
    let (s, k) = v
        .iter()
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, k), x| (s + x, k + 1));
    if k == 0 {
        f64::NAN
    } else {
        s / k as f64
    }
}

/// Value at the centreline: the middle bin, or the mean of the two middle bins.
fn centre(v: &[f64]) -> f64 {
    let m = v.len();
    if m % 2 == 1 {
        v[m / 2]
    } else {
        0.5 * (v[m / 2 - 1] + v[m / 2])
    }
}

/// Batch means of a scalar computed per batch (non-finite batch values dropped).
fn scalar(batches: &[BatchProfile], f: impl Fn(&BatchProfile) -> f64) -> MeanErr {
    let vals: Vec<f64> = batches.iter().map(f).filter(|x| x.is_finite()).collect();
    batch_means(&vals)
}

/// Derive every chapter-2 observable of a channel run (see [`ChannelStats`]).
pub fn analyse(run: &Run) -> Result<ChannelStats> {
    let SceneConfig::Channel2d {
        n,
        width,
        length,
        beta_w,
        g,
        ..
    } = run.config.scene
    else {
        bail!("not a channel2d run: {:?}", run.config.scene);
    };
    let sums = run
        .result
        .channel
        .as_ref()
        .context("channel run has no bin sums (observe.channel_bins unset)")?;
    let geo = Geometry {
        width,
        length,
        n,
        g,
    };
    let nu_av = run.config.scene.nu_av();
    let batches: Vec<BatchProfile> = sums
        .batches
        .iter()
        .map(|b| batch_profile(b, &geo))
        .collect();
    let bins = sums.bins;
    let y: Vec<f64> = (0..bins)
        .map(|i| (i as f64 + 0.5) / bins as f64 - 0.5)
        .collect();
    let dy = 1.0 / bins as f64;
    // (2.16) by the midpoint rule in y/W; an empty bin has nu = 0 and contributes nothing.
    let q = scalar(&batches, |b| {
        b.nu.iter()
            .zip(&b.u)
            .filter(|(nu, _)| **nu > 0.0)
            .map(|(nu, u)| nu * u * dy)
            .sum::<f64>()
            / nu_av
    });
    let profiles = Profiles {
        y,
        nu: batches_map(&batches, |b, i| b.nu[i]),
        u: batches_map(&batches, |b, i| b.u[i]),
        t: batches_map(&batches, |b, i| b.t[i]),
        pxx: batches_map(&batches, |b, i| b.pxx[i]),
        pyy: batches_map(&batches, |b, i| b.pyy[i]),
        pxy: batches_map(&batches, |b, i| b.pxy[i]),
        p: batches_map(&batches, |b, i| 0.5 * (b.pxx[i] + b.pyy[i])),
        n1: batches_map(&batches, |b, i| {
            2.0 * (b.pxx[i] - b.pyy[i]) / (b.pxx[i] + b.pyy[i])
        }),
        kn_flight: batches_map(&batches, |b, i| b.kn_flight[i]),
        kn_pec: batches_map(&batches, |b, i| b.kn_pec[i]),
    };
    let number_density = n as f64 / (length * width);
    Ok(ChannelStats {
        width,
        length,
        n,
        beta_w,
        e_n: run.config.model.e_n,
        nu_av,
        q,
        u_slip: scalar(&batches, |b| 0.5 * (b.u[0] + b.u[bins - 1])),
        u0: scalar(&batches, |b| centre(&b.u)),
        t0: scalar(&batches, |b| centre(&b.t)),
        delta_nu: scalar(&batches, |b| centre(&b.nu) / nu_av - 1.0),
        n1_mean: scalar(&batches, |b| {
            let n1: Vec<f64> = (0..bins)
                .map(|i| 2.0 * (b.pxx[i] - b.pyy[i]) / (b.pxx[i] + b.pyy[i]))
                .collect();
            finite_mean(&n1)
        }),
        kn_contrast: scalar(&batches, |b| {
            let kn = match KN_AXIS {
                KnDef::Flight => &b.kn_flight,
                KnDef::Peculiar => &b.kn_pec,
            };
            (centre(kn) - 0.5 * (kn[0] + kn[bins - 1])) / finite_mean(kn)
        }),
        kn_flight: scalar(&batches, |b| finite_mean(&b.kn_flight)),
        kn_pec: scalar(&batches, |b| finite_mean(&b.kn_pec)),
        kn_lab: scalar(&batches, |b| finite_mean(&b.kn_lab)),
        kn_dilute: 1.0 / (2.0 * 2f64.sqrt() * number_density) / width,
        profiles,
        transient_cpp: run.result.transient.cpp,
        plateau_reached: run.result.transient.plateau_reached,
        sample_cpp: run.config.length.sample_cpp,
    })
}

/// Batch means per bin of a quantity combining several per-bin fields of a batch.
fn batches_map(batches: &[BatchProfile], f: impl Fn(&BatchProfile, usize) -> f64) -> Vec<MeanErr> {
    let bins = batches.first().map_or(0, |b| b.nu.len());
    (0..bins)
        .map(|i| {
            let vals: Vec<f64> = batches
                .iter()
                .map(|b| f(b, i))
                .filter(|x| x.is_finite())
                .collect();
            batch_means(&vals)
        })
        .collect()
}

/// Steady-state summary of a set of runs for Assumptions: how many reached the E(t) plateau
/// and the longest transient.
pub fn steady_state_note(stats: &[&ChannelStats]) -> String {
    let reached = stats.iter().filter(|s| s.plateau_reached).count();
    let longest = stats.iter().map(|s| s.transient_cpp).fold(0.0, f64::max);
    let missed: Vec<String> = stats
        .iter()
        .filter(|s| !s.plateau_reached)
        .map(|s| s.label())
        .collect();
    let mut note = format!(
        "Steady state: {reached} of {} runs reached the E(t) plateau; longest transient {:.0} collisions per particle.",
        stats.len(),
        longest
    );
    if !missed.is_empty() {
        note.push_str(&format!(
            " No plateau (data sampled anyway, treat with care): {}.",
            missed.join("; ")
        ));
    }
    note
}

/// A claim judged on runs that have not all reached the E(t) plateau is inconclusive: its runs
/// are too short at this profile (the reason is in [`steady_state_note`]).
pub fn steady_gate(outcome: Outcome, stats: &[&ChannelStats]) -> Outcome {
    if stats.iter().all(|s| s.plateau_reached) {
        outcome
    } else {
        Outcome::Inconclusive
    }
}

/// [`steady_gate`] for a claim [`Part`]: with runs short of the E(t) plateau the claim is
/// inconclusive and not error-limited (its runs need longer transients, not more samples).
pub fn steady_gate_part(part: Part, stats: &[&ChannelStats]) -> Part {
    let missed = stats.iter().filter(|s| !s.plateau_reached).count();
    if missed == 0 {
        part
    } else {
        Part::not_error_limited(
            Outcome::Inconclusive,
            format!(
                "longer transients ({missed} of {} runs short of the E(t) plateau)",
                stats.len()
            ),
        )
    }
}

/// A point of a curve: abscissa and measured ordinate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pt {
    /// Abscissa (e.g. Kn); its error is ignored by the trend tests (it only orders points).
    pub x: f64,
    /// Ordinate with its standard error.
    pub y: Estimate,
}

impl Pt {
    /// A point.
    pub fn new(x: f64, y: impl Into<Estimate>) -> Self {
        Pt { x, y: y.into() }
    }
}

/// Significance (in combined standard errors) of y_j - y_i.
fn signif(a: Estimate, b: Estimate) -> f64 {
    let d = b.minus(a);
    if d.stderr > 0.0 {
        d.value / d.stderr
    } else if d.value == 0.0 {
        0.0
    } else {
        d.value.signum() * f64::INFINITY
    }
}

/// Points sorted by x, non-finite values dropped.
fn sorted(pts: &[Pt]) -> Vec<Pt> {
    let mut p: Vec<Pt> = pts
        .iter()
        .copied()
        .filter(|p| p.x.is_finite() && p.y.value.is_finite() && !p.y.stderr.is_nan())
        .collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x));
    p
}

/// Direction of a trend along x.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Dir {
    /// y rises with x.
    Increasing,
    /// y falls with x.
    Decreasing,
}

impl Dir {
    fn sign(self) -> f64 {
        match self {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        }
    }
}

/// Verdict on "y(x) is monotonic in direction `dir`": not reproduced when some pair of points
/// (x_i < x_j) changes against `dir` by more than `k` combined standard errors; reproduced when
/// none does and some pair changes along `dir` by more than `k` (a net trend); otherwise
/// inconclusive. A reversal smaller than the error bars cannot be excluded.
pub fn monotonic(pts: &[Pt], dir: Dir, k: f64) -> Outcome {
    let p = sorted(pts);
    let (mut along, mut against) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let s = dir.sign() * signif(p[i].y, p[j].y);
            along = along.max(s);
            against = against.max(-s);
        }
    }
    if against > k {
        Outcome::NotReproduced
    } else if along > k {
        Outcome::Reproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Kind of interior extremum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Turn {
    /// Local minimum.
    Min,
    /// Local maximum.
    Max,
}

/// An interior extremum resolved beyond the error bars.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Extremum {
    /// Minimum or maximum.
    pub kind: Turn,
    /// Position (x of the extreme point).
    pub x: f64,
    /// Value there.
    pub y: Estimate,
    /// Significance of the weaker side: the smaller of the largest rise (for a minimum) to its
    /// left and to its right, in combined standard errors.
    pub significance: f64,
}

/// The most significant interior extremum of `kind`: for each interior point m, the largest
/// significance of a point on its left being above it (for a minimum; below it for a maximum)
/// and the same on its right; the point whose weaker side is strongest. Returned only when
/// that weaker side exceeds `k` standard errors.
pub fn extremum(pts: &[Pt], kind: Turn, k: f64) -> Option<Extremum> {
    let p = sorted(pts);
    let s = match kind {
        Turn::Min => 1.0,
        Turn::Max => -1.0,
    };
    let mut best: Option<Extremum> = None;
    for m in 1..p.len().saturating_sub(1) {
        let side = |r: &mut dyn Iterator<Item = &Pt>| {
            r.map(|q| s * signif(p[m].y, q.y))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let left = side(&mut p[..m].iter());
        let right = side(&mut p[m + 1..].iter());
        let weaker = left.min(right);
        if weaker > k && best.is_none_or(|b| weaker > b.significance) {
            best = Some(Extremum {
                kind,
                x: p[m].x,
                y: p[m].y,
                significance: weaker,
            });
        }
    }
    best
}

/// Whether every consecutive step is significant (beyond `k`) in one common direction.
fn strictly_monotonic(p: &[Pt], k: f64) -> bool {
    let steps: Vec<f64> = p.windows(2).map(|w| signif(w[0].y, w[1].y)).collect();
    p.len() >= 2 && (steps.iter().all(|&s| s > k) || steps.iter().all(|&s| s < -k))
}

/// Verdict on "y(x) has an interior extremum of `kind`": reproduced when [`extremum`] finds
/// one; not reproduced when every consecutive step is significant in one direction (the
/// sampled curve is resolved as monotonic); otherwise inconclusive.
pub fn extremum_claim(pts: &[Pt], kind: Turn, k: f64) -> Outcome {
    if extremum(pts, kind, k).is_some() {
        Outcome::Reproduced
    } else if strictly_monotonic(&sorted(pts), k) {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Verdict on "y(x) is non-monotonic": reproduced when a significant interior minimum or
/// maximum exists, not reproduced when every consecutive step is significant in one
/// direction, otherwise inconclusive.
pub fn non_monotonic(pts: &[Pt], k: f64) -> Outcome {
    let p = sorted(pts);
    if extremum(&p, Turn::Min, k).is_some() || extremum(&p, Turn::Max, k).is_some() {
        Outcome::Reproduced
    } else if strictly_monotonic(&p, k) {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Verdict on "y(x) changes sign": reproduced when one point is above zero and another below
/// zero, each beyond `k` standard errors; not reproduced when every point is beyond `k` on the
/// same side; otherwise inconclusive. Also returns the crossing, linearly interpolated in
/// log x (x > 0) or x between the last resolved point of one sign and the first of the other
/// (None unless reproduced).
pub fn sign_change(pts: &[Pt], k: f64) -> (Outcome, Option<f64>) {
    let p = sorted(pts);
    let sign = |q: &Pt| {
        if q.y.value > k * q.y.stderr {
            1
        } else if q.y.value < -k * q.y.stderr {
            -1
        } else {
            0
        }
    };
    let signs: Vec<i32> = p.iter().map(sign).collect();
    let resolved: Vec<(usize, i32)> = signs
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, s)| *s != 0)
        .collect();
    if let Some(w) = resolved.windows(2).find(|w| w[0].1 != w[1].1) {
        let (a, b) = (p[w[0].0], p[w[1].0]);
        let log = a.x > 0.0 && b.x > 0.0;
        let (xa, xb) = if log {
            (a.x.ln(), b.x.ln())
        } else {
            (a.x, b.x)
        };
        let f = a.y.value / (a.y.value - b.y.value);
        let x = xa + f * (xb - xa);
        return (Outcome::Reproduced, Some(if log { x.exp() } else { x }));
    }
    if !p.is_empty() && (signs.iter().all(|&s| s == 1) || signs.iter().all(|&s| s == -1)) {
        (Outcome::NotReproduced, None)
    } else {
        (Outcome::Inconclusive, None)
    }
}

/// Stats of every run, in order.
pub fn stats_of(runs: &[&Run]) -> Result<Vec<ChannelStats>> {
    runs.iter().map(|r| analyse(r)).collect()
}

/// A curve y(Kn) from runs: Kn on the axis definition ([`KN_AXIS`]) against `f`.
pub fn kn_curve(stats: &[ChannelStats], f: impl Fn(&ChannelStats) -> MeanErr) -> Vec<Pt> {
    stats.iter().map(|s| Pt::new(s.kn().value, f(s))).collect()
}

/// y at `x` by linear interpolation in log x between the two bracketing points (errors
/// interpolated the same way); None outside the sampled range.
pub fn interp_log(pts: &[Pt], x: f64) -> Option<Estimate> {
    let p = sorted(pts);
    let w = p.windows(2).find(|w| w[0].x <= x && x <= w[1].x)?;
    let f = if w[1].x > w[0].x {
        (x.ln() - w[0].x.ln()) / (w[1].x.ln() - w[0].x.ln())
    } else {
        0.0
    };
    Some(Estimate::new(
        w[0].y.value + f * (w[1].y.value - w[0].y.value),
        w[0].y.stderr + f * (w[1].y.stderr - w[0].y.stderr),
    ))
}

/// Verdict on "curve `a` lies above curve `b` at the same x": at every point of `b` inside the
/// range of `a`, `a` is interpolated ([`interp_log`]) and a - b tested. Reproduced when every
/// difference is positive beyond `k`, not reproduced when any is negative beyond `k`,
/// otherwise (or with no overlap) inconclusive. Returns the differences (x, a - b) too.
pub fn above_at_same_x(a: &[Pt], b: &[Pt], k: f64) -> (Outcome, Vec<(f64, Estimate)>) {
    let diffs: Vec<(f64, Estimate)> = sorted(b)
        .iter()
        .filter_map(|q| interp_log(a, q.x).map(|ya| (q.x, ya.minus(q.y))))
        .collect();
    let outcome = Outcome::all_of(diffs.iter().map(|(_, d)| d.sign_test(true, k)));
    (outcome, diffs)
}

/// Verdict on "the extremum lies near `target`": reproduced when a significant extremum
/// exists within a factor `factor` of `target` (in x), not reproduced when it exists but lies
/// outside, inconclusive when none is resolved.
pub fn location_claim(found: Option<Extremum>, target: f64, factor: f64) -> Outcome {
    match found {
        None => Outcome::Inconclusive,
        Some(e) if e.x >= target / factor && e.x <= target * factor => Outcome::Reproduced,
        Some(_) => Outcome::NotReproduced,
    }
}

/// `x: y ± e` list of a curve for verdict details (4 significant figures).
pub fn fmt_curve(pts: &[Pt]) -> String {
    sorted(pts)
        .iter()
        .map(|p| format!("{}: {}", super::fmt_sig(p.x, 3), p.y))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A curve as markers joined by lines with error bars, for figures.
pub fn curve_series(label: impl Into<String>, pts: &[Pt]) -> Series {
    Series::new(
        label,
        Style::LinePoints,
        sorted(pts)
            .iter()
            .map(|p| (p.x, p.y.value, finite_err(p.y.stderr))),
    )
}

/// A profile (value per bin against y/W) as a line with error bars.
pub fn profile_series(label: impl Into<String>, y: &[f64], v: &[MeanErr]) -> Series {
    Series::new(
        label,
        Style::LinePoints,
        y.iter()
            .zip(v)
            .filter(|(_, m)| m.mean.is_finite())
            .map(|(&y, m)| (y, m.mean, finite_err(m.stderr))),
    )
}

fn finite_err(e: f64) -> Option<f64> {
    e.is_finite().then_some(e)
}

/// A `MeanErr` rounded to `digits` significant figures (value and error), for snapshot
/// metrics.
pub fn rounded(m: MeanErr, digits: u32) -> Estimate {
    Estimate::new(round_sig(m.mean, digits), round_sig(m.stderr, 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64, f64)]) -> Vec<Pt> {
        v.iter()
            .map(|&(x, y, e)| Pt::new(x, Estimate::new(y, e)))
            .collect()
    }

    fn common() -> ChannelCommon {
        ChannelCommon {
            length: 100.0,
            table_widths: vec![62.83, 15.71],
            g: 1.0,
            e_w: 1.0,
            tc: 1e-9,
            transient_cpp: 100.0,
            detect_plateau: true,
            max_transient_cpp: 200.0,
            sample_cpp: 100.0,
            snapshot_every_cpp: 5.0,
            batches: 10,
            bin_width_wide: 4.0,
            bin_width_narrow: 1.2,
            narrow_below: 60.0,
        }
    }

    #[test]
    fn bin_rule_reproduces_table_2_1_except_the_misprint() {
        let c = common();
        for r in TABLE2_1 {
            if r.width == 942.48 {
                assert_eq!(c.bins(r.width), 235);
            } else {
                assert_eq!(c.bins(r.width), r.bins, "W/d = {}", r.width);
            }
        }
    }

    #[test]
    fn scaled_runs_keep_nu_av_and_identical_requests_give_identical_configs() {
        let c = common();
        let a = channel_run(&c, 62.83, 400, -0.95, 0.9999);
        let b = channel_run(&c, 62.83, 400, -0.95, 0.9999);
        assert_eq!(a, b);
        assert_eq!(a.scene.n(), 80);
        assert!((a.scene.nu_av() - 0.01).abs() < 1e-4);
        a.validate().unwrap();
        let sweep = c.table_sweep(0.0, 1.0).unwrap();
        assert_eq!(sweep.len(), 2);
        assert_eq!(sweep[1], channel_run(&c, 15.71, 100, 0.0, 1.0));
        let mut bad = c.clone();
        bad.table_widths = vec![100.0];
        assert!(bad.table_pairs().is_err());
    }

    #[test]
    fn monotonic_needs_a_resolved_net_trend_and_no_resolved_reversal() {
        let down = pts(&[(1.0, 3.0, 0.1), (2.0, 2.0, 0.1), (3.0, 1.9, 0.1)]);
        assert_eq!(monotonic(&down, Dir::Decreasing, 2.0), Outcome::Reproduced);
        assert_eq!(
            monotonic(&down, Dir::Increasing, 2.0),
            Outcome::NotReproduced
        );
        let flat = pts(&[(1.0, 1.0, 0.5), (2.0, 1.2, 0.5)]);
        assert_eq!(
            monotonic(&flat, Dir::Decreasing, 2.0),
            Outcome::Inconclusive
        );
    }

    #[test]
    fn extrema_and_non_monotonicity_need_both_sides_resolved() {
        let dip = pts(&[(0.01, 2.0, 0.1), (0.1, 1.0, 0.1), (1.0, 1.8, 0.1)]);
        let e = extremum(&dip, Turn::Min, 2.0).unwrap();
        assert_eq!(e.x, 0.1);
        assert_eq!(non_monotonic(&dip, 2.0), Outcome::Reproduced);
        assert_eq!(location_claim(Some(e), 0.05, 3.0), Outcome::Reproduced);
        assert_eq!(location_claim(Some(e), 2.5, 3.0), Outcome::NotReproduced);
        // One side within the errors: no resolved minimum, not resolved as monotonic either.
        let shallow = pts(&[(0.01, 1.1, 0.1), (0.1, 1.0, 0.1), (1.0, 1.8, 0.1)]);
        assert!(extremum(&shallow, Turn::Min, 2.0).is_none());
        assert_eq!(non_monotonic(&shallow, 2.0), Outcome::Inconclusive);
        let steep = pts(&[(0.01, 3.0, 0.1), (0.1, 2.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(non_monotonic(&steep, 2.0), Outcome::NotReproduced);
        assert_eq!(
            extremum_claim(&steep, Turn::Max, 2.0),
            Outcome::NotReproduced
        );
    }

    #[test]
    fn curves_compare_at_the_same_x_by_log_interpolation() {
        let a = pts(&[(0.01, 2.0, 0.1), (1.0, 1.0, 0.1)]);
        assert!((interp_log(&a, 0.1).unwrap().value - 1.5).abs() < 1e-12);
        assert!(interp_log(&a, 2.0).is_none());
        let below = pts(&[(0.1, 1.0, 0.1), (5.0, 9.0, 0.1)]);
        let (o, d) = above_at_same_x(&a, &below, 2.0);
        assert_eq!((o, d.len()), (Outcome::Reproduced, 1));
        let above = pts(&[(0.1, 2.5, 0.1)]);
        assert_eq!(above_at_same_x(&a, &above, 2.0).0, Outcome::NotReproduced);
    }

    #[test]
    fn sign_change_interpolates_the_crossing_in_log_x() {
        let p = pts(&[(0.01, -1.0, 0.1), (0.1, -0.5, 0.1), (1.0, 0.5, 0.1)]);
        let (o, x) = sign_change(&p, 2.0);
        assert_eq!(o, Outcome::Reproduced);
        assert!((x.unwrap() - 0.1f64.sqrt()).abs() < 1e-12);
        let neg = pts(&[(0.01, -1.0, 0.1), (1.0, -0.5, 0.1)]);
        assert_eq!(sign_change(&neg, 2.0).0, Outcome::NotReproduced);
        let unclear = pts(&[(0.01, -1.0, 0.1), (1.0, 0.1, 0.1)]);
        assert_eq!(sign_change(&unclear, 2.0).0, Outcome::Inconclusive);
    }

    #[test]
    fn profiles_from_sums_match_hand_computed_values() {
        // Two bins, one batch twice (so the batch-means error is zero), 2 snapshots.
        let batch = ChannelBatch {
            snapshots: 2,
            count: vec![4.0, 0.0],
            cx: vec![8.0, 0.0],
            cy: vec![0.0, 0.0],
            cxx: vec![20.0, 0.0],
            cyy: vec![4.0, 0.0],
            cxy: vec![0.0, 0.0],
            flights: vec![2.0, 0.0],
            flight_len: vec![6.0, 0.0],
            flight_time: vec![2.0, 0.0],
            wall_hits: 0,
        };
        let geo = Geometry {
            width: 4.0,
            length: 10.0,
            n: 2,
            g: 1.0,
        };
        let p = batch_profile(&batch, &geo);
        // w = 2: nu = pi/4 * (4/2)/(2*10); U = 2/sqrt(4) = 1; <Cx^2> = 5 - 4 = 1, <Cy^2> = 1,
        // T = 1 / (g W) = 0.25; lambda_flight = 3; lambda_pec = sqrt(pi/2) * 1.
        assert!((p.nu[0] - PI / 4.0 * 0.1).abs() < 1e-12);
        assert!((p.u[0] - 1.0).abs() < 1e-12);
        assert!((p.t[0] - 0.25).abs() < 1e-12);
        assert!((p.kn_flight[0] - 0.75).abs() < 1e-12);
        assert!((p.kn_pec[0] - (PI / 2.0).sqrt() / 4.0).abs() < 1e-12);
        assert!(p.u[1].is_nan() && p.kn_flight[1].is_nan());
        assert_eq!(p.pxx[0], p.pyy[0]);
    }
}
