//! Chapter-2 profile analysis (granular Poiseuille flow in the `channel2d` scene): the
//! thesis's Table 2.1 ([`TABLE2_1`], copied here so nothing reads the thesis at run time), and
//! [`ChannelStats`]: bin profiles (2.9)-(2.11), the kinetic pressure tensor, N_1 (2.20), local
//! mean free paths and Kn (2.7), Q (2.16), U_slip (2.18), U_0, Delta nu (2.19), all with
//! batch-means standard errors (every quantity is computed per batch, then averaged).
//!
//! Units: d = m = 1; lengths scaled by W (2.12), velocities by sqrt(gW) (2.14), temperature by
//! gW.

use std::f64::consts::PI;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::axis::ThesisAxis;
use super::blocking::{of_channel, BatchBlocking};
use super::curve::{Curve, CurvePt};
use super::mean_free_path;
use super::trend::Pt;
use super::{round_sig, Estimate, Outcome, Part};
use crate::observe::result::{ChannelBatch, ChannelSums, RunResult};
use crate::observe::stats::{batch_means, MeanErr};
use crate::scenes::{RunConfig, SceneConfig};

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

/// Which local mean free path defines Kn (2.7). The thesis does not say how lambda(y) was
/// measured; `tab2_1` reports every definition beside Table 2.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KnDef {
    /// Mean lab-frame displacement between a particle's successive pair collisions, binned
    /// where the flight ends (includes the drift U(y) tau and wall reflections).
    Flight,
    /// Mean peculiar speed sqrt(pi T(y)/2) (2D Maxwellian) times the mean free time.
    Peculiar,
    /// The Enskog local mean free path of the bin's area fraction
    /// ([`mean_free_path::enskog_lambda`]), the one estimator of chapters 2 and 4.
    Enskog,
}

/// The lambda definition of every chapter-2 Kn axis: the Enskog local lambda, fixed from
/// kinetic theory (revised 2026-12-23 after review; from thesis line 380: "the mean free path
/// (lambda) varies across the channel width"). Before, the peculiar-speed definition was
/// chosen after comparing definitions with Table 2.1.
pub const KN_AXIS: KnDef = KnDef::Enskog;

/// Profiles across the channel, one value per bin with its batch-means error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Profiles {
    /// Bin centres y/W in (-1/2, 1/2).
    pub y: Vec<f64>,
    /// Area fraction nu(y), (2.9): the bin's count over its own area w L. With equal bins this
    /// is also (3.27)'s count over the mean bin area.
    pub nu: Vec<MeanErr>,
    /// Accessible-area nu(y): the count over the part of the bin that particle centres can
    /// reach (centres stay d/2 from each wall, so only the two wall bins differ from `nu`).
    pub nu_accessible: Vec<MeanErr>,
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
    /// Local Enskog Kn(y) ([`KnDef::Enskog`]).
    pub kn_enskog: Vec<MeanErr>,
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
    /// Kn (2.7) with the Enskog local lambda (the axis, [`KN_AXIS`]).
    pub kn_enskog: MeanErr,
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
    /// Rule 6's blocking check of the batches: every batch-means error above (and the
    /// jackknife errors of [`super::temperature::shape`]) carries its factor.
    pub blocking: BatchBlocking,
    /// The temperature profile T(y)/(gW) of each batch (NaN in a bin empty in that batch), for
    /// estimators that take batch means of a quantity derived from a whole profile.
    #[serde(skip)]
    pub t_batches: Vec<Vec<f64>>,
    /// The local Kn(y) on the axis definition ([`KN_AXIS`]) of each batch, likewise.
    #[serde(skip)]
    pub kn_batches: Vec<Vec<f64>>,
}

impl AsRef<ChannelStats> for ChannelStats {
    fn as_ref(&self) -> &ChannelStats {
        self
    }
}

impl ChannelStats {
    /// Kn on the chapter-2 axes ([`KN_AXIS`]).
    pub fn kn(&self) -> Estimate {
        match KN_AXIS {
            KnDef::Flight => self.kn_flight.into(),
            KnDef::Peculiar => self.kn_pec.into(),
            KnDef::Enskog => self.kn_enskog.into(),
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
            KnDef::Enskog => &self.profiles.kn_enskog,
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
    kn_enskog: Vec<f64>,
    nu_accessible: Vec<f64>,
}

impl BatchProfile {
    /// The local Kn(y) on the axis definition ([`KN_AXIS`]).
    fn kn_axis(&self) -> &[f64] {
        match KN_AXIS {
            KnDef::Flight => &self.kn_flight,
            KnDef::Peculiar => &self.kn_pec,
            KnDef::Enskog => &self.kn_enskog,
        }
    }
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
    /// The width of bin `i` of `bins` that particle centres can reach: its overlap with
    /// [d/2, W - d/2] (d = 1).
    fn accessible_width(&self, i: usize, bins: usize) -> f64 {
        let w = self.bin_width(bins);
        let (lo, hi) = (i as f64 * w, (i + 1) as f64 * w);
        (hi.min(self.width - 0.5) - lo.max(0.5)).max(0.0)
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
        kn_enskog: Vec::with_capacity(bins),
        nu_accessible: Vec::with_capacity(bins),
    };
    for i in 0..bins {
        let c = b.count[i];
        // (2.9) with d = 1: nu = pi/(4 w L) <number in the bin>.
        let rho = c / snaps / (w * geo.length);
        out.nu.push(PI / 4.0 * rho);
        let open = geo.accessible_width(i, bins);
        out.nu_accessible.push(if open > 0.0 {
            PI / 4.0 * rho * w / open
        } else {
            f64::NAN
        });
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
    out.kn_enskog = mean_free_path::enskog_kn_profile(&out.nu, geo.width);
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
/// Batch means of `f` over the batches, carried at the run's blocking level `k` (rule 6,
/// [`BatchBlocking::carry`]).
fn scalar(
    batches: &[BatchProfile],
    k: &BatchBlocking,
    f: impl Fn(&BatchProfile) -> f64,
) -> MeanErr {
    let vals: Vec<f64> = batches.iter().map(f).filter(|x| x.is_finite()).collect();
    k.carry(batch_means(&vals))
}

/// The geometry of a channel run and its bin sums; an error for any other run or one
/// without bin sums.
fn geometry_and_sums<'a>(
    config: &RunConfig,
    result: &'a RunResult,
) -> Result<(Geometry, &'a ChannelSums)> {
    let SceneConfig::Channel2d {
        n,
        width,
        length,
        g,
        ..
    } = config.scene
    else {
        bail!("not a channel2d run: {:?}", config.scene);
    };
    let sums = result
        .channel
        .as_ref()
        .context("channel run has no bin sums (observe.channel_bins unset)")?;
    Ok((
        Geometry {
            width,
            length,
            n,
            g,
        },
        sums,
    ))
}

/// Derive every chapter-2 observable of a channel run (see [`ChannelStats`]).
pub fn analyse(config: &RunConfig, result: &RunResult) -> Result<ChannelStats> {
    let (geo, sums) = geometry_and_sums(config, result)?;
    let Geometry {
        width, length, n, ..
    } = geo;
    let SceneConfig::Channel2d { beta_w, .. } = config.scene else {
        unreachable!("geometry_and_sums accepts channel2d runs only");
    };
    let nu_av = config.scene.nu_av();
    let batches: Vec<BatchProfile> = sums
        .batches
        .iter()
        .map(|b| batch_profile(b, &geo))
        .collect();
    let blocking = of_channel(&sums.batches);
    let k = &blocking;
    let bins = sums.bins;
    let y: Vec<f64> = (0..bins)
        .map(|i| (i as f64 + 0.5) / bins as f64 - 0.5)
        .collect();
    let dy = 1.0 / bins as f64;
    // (2.16) by the midpoint rule in y/W; an empty bin has nu = 0 and contributes nothing.
    let q = scalar(&batches, k, |b| {
        b.nu.iter()
            .zip(&b.u)
            .filter(|(nu, _)| **nu > 0.0)
            .map(|(nu, u)| nu * u * dy)
            .sum::<f64>()
            / nu_av
    });
    let profiles = Profiles {
        y,
        nu: batches_map(&batches, k, |b, i| b.nu[i]),
        nu_accessible: batches_map(&batches, k, |b, i| b.nu_accessible[i]),
        u: batches_map(&batches, k, |b, i| b.u[i]),
        t: batches_map(&batches, k, |b, i| b.t[i]),
        pxx: batches_map(&batches, k, |b, i| b.pxx[i]),
        pyy: batches_map(&batches, k, |b, i| b.pyy[i]),
        pxy: batches_map(&batches, k, |b, i| b.pxy[i]),
        p: batches_map(&batches, k, |b, i| 0.5 * (b.pxx[i] + b.pyy[i])),
        n1: batches_map(&batches, k, |b, i| {
            2.0 * (b.pxx[i] - b.pyy[i]) / (b.pxx[i] + b.pyy[i])
        }),
        kn_flight: batches_map(&batches, k, |b, i| b.kn_flight[i]),
        kn_pec: batches_map(&batches, k, |b, i| b.kn_pec[i]),
        kn_enskog: batches_map(&batches, k, |b, i| b.kn_enskog[i]),
    };
    let number_density = n as f64 / (length * width);
    Ok(ChannelStats {
        width,
        length,
        n,
        beta_w,
        e_n: config.model.e_n,
        nu_av,
        q,
        u_slip: scalar(&batches, k, |b| 0.5 * (b.u[0] + b.u[bins - 1])),
        u0: scalar(&batches, k, |b| centre(&b.u)),
        t0: scalar(&batches, k, |b| centre(&b.t)),
        delta_nu: scalar(&batches, k, |b| centre(&b.nu) / nu_av - 1.0),
        n1_mean: scalar(&batches, k, |b| {
            let n1: Vec<f64> = (0..bins)
                .map(|i| 2.0 * (b.pxx[i] - b.pyy[i]) / (b.pxx[i] + b.pyy[i]))
                .collect();
            finite_mean(&n1)
        }),
        kn_contrast: scalar(&batches, k, |b| {
            let kn = b.kn_axis();
            (centre(kn) - 0.5 * (kn[0] + kn[bins - 1])) / finite_mean(kn)
        }),
        kn_flight: scalar(&batches, k, |b| finite_mean(&b.kn_flight)),
        kn_pec: scalar(&batches, k, |b| finite_mean(&b.kn_pec)),
        kn_lab: scalar(&batches, k, |b| finite_mean(&b.kn_lab)),
        kn_enskog: scalar(&batches, k, |b| mean_free_path::enskog_kn(&b.nu, width)),
        kn_dilute: 1.0 / (2.0 * 2f64.sqrt() * number_density) / width,
        t_batches: batches.iter().map(|b| b.t.clone()).collect(),
        kn_batches: batches.iter().map(|b| b.kn_axis().to_vec()).collect(),
        profiles,
        transient_cpp: result.transient.cpp,
        plateau_reached: result.transient.plateau_reached,
        sample_cpp: config.length.sample_cpp,
        blocking,
    })
}

/// The edge bins against (3.27) (revised 2026-12-23 after review; from thesis line 832), for
/// Assumptions: in the channel every bin has the same area, so (3.27)'s count over the mean bin
/// area is the bin's own-area nu; the two wall bins include the d/2 layer that centres cannot
/// enter, so their accessible-area nu is higher. Density shapes (Delta nu (2.19), centreline
/// peaks, flatness) are judged on the own-area nu of bins the layer does not cut (Delta nu uses
/// the centre bins only); wall values such as U_slip (2.18) keep the wall bins. Lists each run's
/// wall-bin nu both ways.
pub fn edge_bins_note<'a>(stats: impl IntoIterator<Item = &'a ChannelStats>) -> String {
    let rows: Vec<String> = stats
        .into_iter()
        .filter_map(|s| {
            let own = s.profiles.nu.first()?;
            let open = s.profiles.nu_accessible.first()?;
            Some(format!(
                "{}: wall bin nu (own area = (3.27)) {}, accessible area {}",
                s.label(),
                Estimate::from(*own),
                Estimate::from(*open)
            ))
        })
        .collect();
    format!(
        "Edge bins (revised 2026-12-23 after review; from thesis line 832): with equal bins, (3.27) equals the own-area nu(y); the wall bins include the d/2 layer centres cannot reach, so density shapes are judged on bins that layer does not cut (Delta nu (2.19) uses the centre bins only) and wall values (U_slip (2.18)) keep the wall bins. {}.",
        rows.join("; ")
    )
}

/// Batch means per bin of a quantity combining several per-bin fields of a batch.
/// Per bin, [`scalar`] of `f`.
fn batches_map(
    batches: &[BatchProfile],
    k: &BatchBlocking,
    f: impl Fn(&BatchProfile, usize) -> f64,
) -> Vec<MeanErr> {
    let bins = batches.first().map_or(0, |b| b.nu.len());
    (0..bins)
        .map(|i| {
            let vals: Vec<f64> = batches
                .iter()
                .map(|b| f(b, i))
                .filter(|x| x.is_finite())
                .collect();
            k.carry(batch_means(&vals))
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

/// The labels of the runs among `stats` that never reached the E(t) plateau, for
/// [`super::Test::gated`].
pub fn unsteady<'a>(stats: impl IntoIterator<Item = &'a ChannelStats>) -> Vec<String> {
    stats
        .into_iter()
        .filter(|s| !s.plateau_reached)
        .map(|s| s.label())
        .collect()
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

/// A curve y(Kn) from runs: Kn on the axis definition ([`KN_AXIS`]) against `f`.
pub fn kn_curve(stats: &[ChannelStats], f: impl Fn(&ChannelStats) -> MeanErr) -> Vec<Pt> {
    stats.iter().map(|s| Pt::new(s.kn().value, f(s))).collect()
}

/// A `MeanErr` rounded to `digits` significant figures (value and error), for snapshot
/// metrics.
pub fn rounded(m: MeanErr, digits: u32) -> Estimate {
    Estimate::new(round_sig(m.mean, digits), round_sig(m.stderr, 2))
}

/// A curve of `f` against Kn over channel runs of one (beta_w, e_n) sweep, located on the
/// thesis's axis (rule 1): x is Table 2.1's Kn for the run's width where the table has a column
/// for that (beta_w, e_n) ([`ThesisAxis::table_2_1`]), with our Kn ([`KN_AXIS`]) beside it;
/// otherwise x is our Kn and the axis is named so. A width the table's column does not list
/// (beta_w = 0 at W/d = 5497.78) has no thesis Kn: its x is NaN, so the tests on the thesis's
/// axis leave it out rather than place it there at our Kn, and [`Curve::on_our_axis`] keeps
/// it. Each point is steady when its run reached the
/// E(t) plateau. The runs may be anything holding channel statistics (e.g. statistics with a
/// temperature shape), `f` anything giving an estimate.
pub fn kn_sweep_curve<'a, R: AsRef<ChannelStats> + 'a, E: Into<Estimate>>(
    name: &str,
    runs: impl IntoIterator<Item = &'a R>,
    f: impl Fn(&R) -> E,
) -> Curve {
    let runs: Vec<&R> = runs.into_iter().collect();
    let axis = runs
        .first()
        .map(|r| r.as_ref())
        .and_then(|s| ThesisAxis::table_2_1(s.beta_w, s.e_n));
    kn_sweep_curve_on(name, axis.as_ref(), runs, f)
}

/// [`kn_sweep_curve`] on a given map from W/d to the thesis's Kn (a Table 2.1 column chosen by
/// the stage, e.g. for a beta_w the table has no column for), or on our Kn when `axis` is None.
pub fn kn_sweep_curve_on<'a, R: AsRef<ChannelStats> + 'a, E: Into<Estimate>>(
    name: &str,
    axis: Option<&ThesisAxis>,
    runs: impl IntoIterator<Item = &'a R>,
    f: impl Fn(&R) -> E,
) -> Curve {
    let x_name = if axis.is_some() {
        "Kn (Table 2.1)"
    } else {
        "Kn (ours)"
    };
    let mut c = Curve::new(name, x_name);
    for r in runs {
        let s = r.as_ref();
        let ours = s.kn().value;
        let (x, ours) = match axis {
            Some(a) => (a.at(s.width).unwrap_or(f64::NAN), Some(ours)),
            None => (ours, None),
        };
        c.push(CurvePt {
            x,
            ours,
            y: f(r).into(),
            unsteady: (!s.plateau_reached).then(|| s.label()),
            at: format!("W/d = {}", s.width),
        });
    }
    c
}

/// Batch means of the bulk average of N_1 (2.20): per batch, the mean of N_1 over the bins
/// with |y| <= `half` W, then batch means of that average, so the correlation of neighbouring
/// bins is in its error (rule 6), which combining bin errors as independent would drop.
pub fn bulk_n1(config: &RunConfig, result: &RunResult, half: f64) -> Result<MeanErr> {
    let (geo, sums) = geometry_and_sums(config, result)?;
    Ok(bulk_n1_of(&sums.batches, &geo, half))
}

/// [`bulk_n1`] of the batches' bin sums.
fn bulk_n1_of(sums: &[ChannelBatch], geo: &Geometry, half: f64) -> MeanErr {
    let batches: Vec<BatchProfile> = sums.iter().map(|b| batch_profile(b, geo)).collect();
    let blocking = of_channel(sums);
    let k = &blocking;
    let bins = sums.first().map_or(0, |b| b.count.len());
    let bulk: Vec<usize> = (0..bins)
        .filter(|&i| ((i as f64 + 0.5) / bins as f64 - 0.5).abs() <= half)
        .collect();
    scalar(&batches, k, |b| {
        let n1: Vec<f64> = bulk
            .iter()
            .map(|&i| 2.0 * (b.pxx[i] - b.pyy[i]) / (b.pxx[i] + b.pyy[i]))
            .collect();
        finite_mean(&n1)
    })
}

/// A curve of `f` against e_n (the thesis's control parameter of sec. 2.5.3-2.5.5, its own
/// axis) over channel runs of one channel; steady as in [`kn_sweep_curve`].
pub fn en_curve<'a, R: AsRef<ChannelStats> + 'a, E: Into<Estimate>>(
    name: &str,
    runs: impl IntoIterator<Item = &'a R>,
    f: impl Fn(&R) -> E,
) -> Curve {
    let mut c = Curve::new(name, "e_n");
    for r in runs {
        let s = r.as_ref();
        c.push(CurvePt {
            x: s.e_n,
            ours: None,
            y: f(r).into(),
            unsteady: (!s.plateau_reached).then(|| s.label()),
            at: format!("W/d = {}, e_n = {}", s.width, s.e_n),
        });
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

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
        // Centres reach [0.5, 2] of the wall bin [0, 2]: the accessible nu is 2/1.5 times the
        // own-area nu. Enskog Kn = lambda(nu)/W; the empty bin has none.
        assert!((p.nu_accessible[0] - p.nu[0] * 2.0 / 1.5).abs() < 1e-12);
        let lambda = crate::analysis::mean_free_path::enskog_lambda(p.nu[0]);
        assert!((p.kn_enskog[0] - lambda / 4.0).abs() < 1e-12);
        assert!(p.kn_enskog[1].is_nan());
    }

    /// Rule 6: two bulk bins that move together batch by batch give the bulk average the
    /// error of one bin, not that error over sqrt(2) (bins combined as independent).
    #[test]
    fn bulk_n1_takes_batch_means_of_the_bulk_average() {
        let batch = |cxx: f64| ChannelBatch {
            snapshots: 1,
            count: vec![1.0, 1.0],
            cx: vec![0.0, 0.0],
            cy: vec![0.0, 0.0],
            cxx: vec![cxx, cxx],
            cyy: vec![1.0, 1.0],
            cxy: vec![0.0, 0.0],
            flights: vec![0.0, 0.0],
            flight_len: vec![0.0, 0.0],
            flight_time: vec![0.0, 0.0],
            wall_hits: 0,
        };
        let geo = Geometry {
            width: 4.0,
            length: 10.0,
            n: 2,
            g: 1.0,
        };
        let sums = [batch(1.0), batch(3.0)];
        // N_1 per batch: 0, then 2 (3 - 1)/(3 + 1) = 1, in both bins; mean 0.5, stderr 0.5.
        let m = bulk_n1_of(&sums, &geo, 0.25);
        assert!((m.mean - 0.5).abs() < 1e-12, "{m:?}");
        assert!((m.stderr - 0.5).abs() < 1e-12, "{m:?}");
        assert_eq!(bulk_n1_of(&sums, &geo, 0.1).n, 0, "no bin has |y| <= 0.1 W");
    }
}
