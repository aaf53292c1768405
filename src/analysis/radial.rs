//! Polar profile analysis of annulus runs (chapters 3 and 4, the `annulus2d` scene): the
//! azimuthally averaged bin profiles (3.19)-(3.22) of area fraction nu(r), radial and azimuthal
//! velocity V_r(r), V_theta(r) and granular temperature T(r), the angular velocity omega(r)
//! (4.1) and angular momentum density l(r) (4.2), each per batch and then combined by batch
//! means (so every value has a batch-means standard error), on the thesis's scaled axes
//! (3.23)-(3.26); and band averages of nu over a range of radii, taken per batch as well
//! (rule 6: batch means of the averaged quantity itself, not of correlated bins).

use std::f64::consts::PI;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::blocking::{of_radial, BatchBlocking};
use super::curve::{Curve, CurvePt};
use super::Estimate;
use crate::observe::result::{RadialBatch, RadialSums, RunResult};
use crate::observe::stats::{batch_means, MeanErr};
use crate::scenes::{RunConfig, SceneConfig};

/// The reference scales of (3.23)-(3.26): length L_r = d_w, time t_r = 1/omega, velocity
/// U_r = d_w omega, temperature T_r = (d_w omega)^2, omega the inner wall's angular velocity.
/// A run whose walls are at rest (the Minguito & Meerson variant of chapter 3) has no omega;
/// its velocity scale is the thermal speed sqrt(T_w) of the wall temperature, as the thesis
/// scales time in Fig. 3.10 (t_r = d_w / sqrt(T_w)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Scales {
    /// L_r = d_w (3.23).
    pub length: f64,
    /// U_r (3.25): d_w omega_i, or sqrt(T_w) at rest.
    pub velocity: f64,
    /// T_r (3.26): U_r^2.
    pub temperature: f64,
    /// t_r (3.24): L_r / U_r (1/omega_i when rotating).
    pub time: f64,
    /// Whether U_r is the wall's speed scale d_w omega_i (else the thermal speed).
    pub rotating: bool,
}

impl Scales {
    /// The scales of an annulus of gap `d_w` with inner angular velocity `omega_in` and wall
    /// temperature `t_wall`.
    pub fn new(d_w: f64, omega_in: f64, t_wall: f64) -> Scales {
        let rotating = omega_in != 0.0;
        let velocity = if rotating {
            d_w * omega_in.abs()
        } else {
            t_wall.sqrt()
        };
        Scales {
            length: d_w,
            velocity,
            temperature: velocity * velocity,
            time: d_w / velocity,
            rotating,
        }
    }

    /// Name of the velocity scale, for axis labels.
    pub fn velocity_name(&self) -> &'static str {
        if self.rotating {
            "d_w omega_i"
        } else {
            "sqrt(T_w)"
        }
    }
}

/// Azimuthally averaged profiles, one value per radial bin with its batch-means error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RadialProfiles {
    /// Bin centres r / d_w, the scaled radius (3.23).
    pub r: Vec<f64>,
    /// Area fraction nu(r) (3.19), from the number of centres in each ring over the ring's
    /// own area. (3.19) as printed divides every bin by the mean bin area
    /// (R_o^2 - R_i^2)/(n_binr n_bintheta) instead, which would weight a ring at radius r by
    /// r / ((R_i + R_o)/2); the ring's own area makes nu(r) an area fraction.
    pub nu: Vec<MeanErr>,
    /// Radial velocity V_r(r) (3.20) over U_r.
    pub v_r: Vec<MeanErr>,
    /// Azimuthal velocity V_theta(r) (3.21) over U_r.
    pub v_theta: Vec<MeanErr>,
    /// Granular temperature T(r) (3.22) over T_r, peculiar to (V_r, V_theta) of the bin.
    pub t: Vec<MeanErr>,
    /// Angular velocity omega(r) = V_theta(r) / r (4.1), times t_r.
    pub omega: Vec<MeanErr>,
    /// Angular momentum density l(r) = nu(r) V_theta(r) r (4.2), over U_r L_r.
    pub l: Vec<MeanErr>,
}

/// Everything derived from one annulus run's radial bin sums.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RadialStats {
    /// Inner radius R_i.
    pub r_in: f64,
    /// Outer radius R_o.
    pub r_out: f64,
    /// Particles.
    pub n: usize,
    /// Mean area fraction (3.3).
    pub nu_av: f64,
    /// Normal restitution.
    pub e_n: f64,
    /// Reference scales (3.23)-(3.26).
    pub scales: Scales,
    /// The profiles.
    pub profiles: RadialProfiles,
    /// Whether the run reached its E(t) plateau.
    pub plateau_reached: bool,
    /// Per-batch area fractions of each bin, for band averages.
    #[serde(skip)]
    nu_batches: Vec<Vec<f64>>,
    /// Per-batch scaled temperatures of each bin, for the location of the minimum.
    #[serde(skip)]
    t_batches: Vec<Vec<f64>>,
    /// Per-batch scaled angular momentum of each bin, for the location of its maximum.
    #[serde(skip)]
    l_batches: Vec<Vec<f64>>,
    /// Ring areas of the bins.
    #[serde(skip)]
    areas: Vec<f64>,
    /// Bin edges, R_i first.
    #[serde(skip)]
    edges: Vec<f64>,
    /// Rule 6's blocking check of the batches: every batch-means error of these statistics
    /// carries its factor.
    pub blocking: BatchBlocking,
}

/// Half a particle diameter (the engine's unit d = 1): the layer beside a wall that no
/// centre can enter.
pub const CONTACT: f64 = 0.5;

/// Which profile an extremum is located on (see [`RadialStats::extremum`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field {
    /// Own-volume nu(r) (3.19).
    Nu,
    /// T(r) (3.22).
    T,
    /// l(r) (4.2).
    L,
}

/// Where a profile's maximum (or minimum) lies over a range of bins, located per batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// Location in bin-index units (bin i's centre at i), batch means over the batches.
    pub at: MeanErr,
    /// Per-batch locations, for differences taken within a batch.
    pub batches: Vec<f64>,
    /// Whether the extremum of the mean profile is the first or last bin of the range (then
    /// located at that bin's centre, not fitted).
    pub edge: bool,
}

/// Vertex offset, in bins, of the parabola through (-1, y0), (0, y1), (1, y2), clamped to
/// [-1, 1] (a flat or wrongly curved triple puts the vertex outside the stencil).
pub fn parabola_vertex(y0: f64, y1: f64, y2: f64) -> f64 {
    let curv = y0 - 2.0 * y1 + y2;
    if curv == 0.0 || !curv.is_finite() {
        return 0.0;
    }
    (0.5 * (y0 - y2) / curv).clamp(-1.0, 1.0)
}

/// Locate the maximum (`max`) or minimum of a profile over the bins `lo..=hi`: the extreme
/// bin i of the batch-mean profile fixes the stencil, and in each batch the top of the
/// parabola through bins i - 1, i, i + 1 locates it; the location is the batch mean of
/// those, with its batch-means error (rule 6: the error of the located quantity itself).
/// When i is `lo` or `hi`, the extremum lies at the range's edge and is located at that bin.
/// `None` when the range has fewer than three bins or no finite value.
pub fn locate(batches: &[Vec<f64>], lo: usize, hi: usize, max: bool) -> Option<Located> {
    if hi < lo + 2 || batches.is_empty() {
        return None;
    }
    let mean: Vec<f64> = (lo..=hi)
        .map(|i| {
            let v: Vec<f64> = batches
                .iter()
                .map(|b| b[i])
                .filter(|x| x.is_finite())
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        })
        .collect();
    let sign = if max { 1.0 } else { -1.0 };
    let k = (0..mean.len())
        .filter(|&k| mean[k].is_finite())
        .max_by(|&a, &b| (sign * mean[a]).total_cmp(&(sign * mean[b])))?;
    let i = lo + k;
    if i == lo || i == hi {
        let batches = vec![i as f64; batches.len()];
        return Some(Located {
            at: MeanErr {
                mean: i as f64,
                stderr: 0.0,
                n: batches.len(),
            },
            batches,
            edge: true,
        });
    }
    let per: Vec<f64> = batches
        .iter()
        .map(|b| i as f64 + parabola_vertex(b[i - 1], b[i], b[i + 1]))
        .collect();
    Some(Located {
        at: batch_means(&per),
        batches: per,
        edge: false,
    })
}

/// Per-bin quantities of one batch, scaled; NaN in an empty bin.
struct BatchProfile {
    nu: Vec<f64>,
    v_r: Vec<f64>,
    v_theta: Vec<f64>,
    t: Vec<f64>,
    omega: Vec<f64>,
    l: Vec<f64>,
}

/// Bin edges r_0 = R_i < r_1 < ... < r_bins = R_o of `bins` equal-width rings.
fn edges(r_in: f64, r_out: f64, bins: usize) -> Vec<f64> {
    (0..=bins)
        .map(|i| r_in + (r_out - r_in) * i as f64 / bins as f64)
        .collect()
}

fn batch_profile(
    b: &RadialBatch,
    sums: &RadialSums,
    areas: &[f64],
    scales: &Scales,
) -> BatchProfile {
    let snaps = b.snapshots.max(1) as f64;
    let e = edges(sums.r_in, sums.r_out, sums.bins);
    let axial = sums.axial_bins.max(1);
    let mut out = BatchProfile {
        nu: Vec::with_capacity(sums.bins),
        v_r: Vec::with_capacity(sums.bins),
        v_theta: Vec::with_capacity(sums.bins),
        t: Vec::with_capacity(sums.bins),
        omega: Vec::with_capacity(sums.bins),
        l: Vec::with_capacity(sums.bins),
    };
    for (i, area) in areas.iter().enumerate() {
        let sum = |v: &[f64]| v[i * axial..(i + 1) * axial].iter().sum::<f64>();
        let c = sum(&b.count);
        // A unit disk covers pi/4.
        let nu = PI / 4.0 * c / snaps / area;
        let r_mid = 0.5 * (e[i] + e[i + 1]);
        let (vr, vt, t) = if c > 0.0 {
            let (vr, vt) = (sum(&b.vr) / c, sum(&b.vt) / c);
            // (3.22) in 2D: C = c - (V_r, V_theta) of the bin, T = <C.C> / 2.
            let var = sum(&b.vrr) / c - vr * vr + sum(&b.vtt) / c - vt * vt;
            (vr, vt, var / 2.0)
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        out.nu.push(nu);
        out.v_r.push(vr / scales.velocity);
        out.v_theta.push(vt / scales.velocity);
        out.t.push(t / scales.temperature);
        out.omega.push(vt / r_mid * scales.time);
        out.l
            .push(nu * vt * r_mid / (scales.velocity * scales.length));
    }
    out
}

/// Per bin, batch means of `f`, the standard error times the run's blocking factor `k`
/// (rule 6, [`BatchBlocking::scale`]).
fn per_bin(
    batches: &[BatchProfile],
    k: &BatchBlocking,
    f: impl Fn(&BatchProfile) -> &[f64],
) -> Vec<MeanErr> {
    let bins = batches.first().map_or(0, |b| f(b).len());
    (0..bins)
        .map(|i| {
            let vals: Vec<f64> = batches
                .iter()
                .map(|b| f(b)[i])
                .filter(|x| x.is_finite())
                .collect();
            k.carry(batch_means(&vals))
        })
        .collect()
}

/// The annulus geometry of a run: (n, R_i, R_o, omega_i, T_w); an error for other scenes.
fn geometry(config: &RunConfig) -> Result<(usize, f64, f64, f64, f64)> {
    match config.scene {
        SceneConfig::Annulus2d {
            n,
            r_in,
            r_out,
            omega_in,
            t_wall,
            ..
        } => Ok((n, r_in, r_out, omega_in, t_wall)),
        ref other => bail!("not an annulus2d run: {other:?}"),
    }
}

/// The radial profiles of an annulus run (see [`RadialStats`]); an error for another scene or
/// a run without radial bins.
pub fn analyse(config: &RunConfig, result: &RunResult) -> Result<RadialStats> {
    let (n, r_in, r_out, omega_in, t_wall) = geometry(config)?;
    let sums = result
        .radial
        .as_ref()
        .context("annulus run has no radial bin sums (observe.radial_bins unset)")?;
    let scales = Scales::new(r_out - r_in, omega_in, t_wall);
    let blocking = of_radial(&sums.batches);
    let k = &blocking;
    let e = edges(sums.r_in, sums.r_out, sums.bins);
    let areas: Vec<f64> = e
        .windows(2)
        .map(|w| PI * (w[1] * w[1] - w[0] * w[0]) * sums.sector)
        .collect();
    let batches: Vec<BatchProfile> = sums
        .batches
        .iter()
        .map(|b| batch_profile(b, sums, &areas, &scales))
        .collect();
    let profiles = RadialProfiles {
        r: e.windows(2)
            .map(|w| 0.5 * (w[0] + w[1]) / scales.length)
            .collect(),
        nu: per_bin(&batches, k, |b| &b.nu),
        v_r: per_bin(&batches, k, |b| &b.v_r),
        v_theta: per_bin(&batches, k, |b| &b.v_theta),
        t: per_bin(&batches, k, |b| &b.t),
        omega: per_bin(&batches, k, |b| &b.omega),
        l: per_bin(&batches, k, |b| &b.l),
    };
    Ok(RadialStats {
        r_in,
        r_out,
        n,
        nu_av: config.scene.nu_av(),
        e_n: config.model.e_n,
        scales,
        profiles,
        plateau_reached: result.transient.plateau_reached,
        t_batches: batches.iter().map(|b| b.t.clone()).collect(),
        l_batches: batches.iter().map(|b| b.l.clone()).collect(),
        nu_batches: batches.into_iter().map(|b| b.nu).collect(),
        areas,
        edges: e,
        blocking,
    })
}

impl RadialStats {
    /// Batch means of per-batch values, the error times the run's blocking factor.
    fn batch_means(&self, v: &[f64]) -> MeanErr {
        self.blocking.carry(batch_means(v))
    }

    /// Area fraction of the ring between the fractions `lo` and `hi` of the gap (0: inner wall,
    /// 1: outer wall), over the bins whose centres lie in it, in each batch: the particle area
    /// in those bins over their area.
    fn band_batches(&self, lo: f64, hi: f64) -> Vec<f64> {
        let bins = self.areas.len();
        let inside: Vec<usize> = (0..bins)
            .filter(|&i| {
                let f = (i as f64 + 0.5) / bins as f64;
                f >= lo && f <= hi
            })
            .collect();
        let area: f64 = inside.iter().map(|&i| self.areas[i]).sum();
        self.nu_batches
            .iter()
            .map(|b| inside.iter().map(|&i| b[i] * self.areas[i]).sum::<f64>() / area)
            .collect()
    }

    /// Band area fraction (see `band_batches`) by batch means.
    pub fn band_nu(&self, lo: f64, hi: f64) -> MeanErr {
        let v: Vec<f64> = self
            .band_batches(lo, hi)
            .into_iter()
            .filter(|x| x.is_finite())
            .collect();
        self.batch_means(&v)
    }

    /// The difference of two band area fractions, `a` minus `b` (each a (lo, hi) fraction of
    /// the gap), by batch means of the per-batch difference: the two bands of one batch are
    /// correlated (particles leaving one fill another), so their errors do not add in
    /// quadrature.
    pub fn band_contrast(&self, a: (f64, f64), b: (f64, f64)) -> MeanErr {
        let v: Vec<f64> = self
            .band_batches(a.0, a.1)
            .into_iter()
            .zip(self.band_batches(b.0, b.1))
            .map(|(x, y)| x - y)
            .filter(|x| x.is_finite())
            .collect();
        self.batch_means(&v)
    }

    /// Mean radial position of the particles as a fraction of the gap (0: inner wall, 1: outer
    /// wall), by batch means of the per-batch value sum_i nu_i A_i f_i / sum_i nu_i A_i over the
    /// bins (f_i the bin centre's fraction of the gap): where the density sits, without locating
    /// a noisy maximum (chapter 4's peak that moves outward with omega_i).
    pub fn mean_radius(&self) -> MeanErr {
        let bins = self.areas.len() as f64;
        let v: Vec<f64> = self
            .nu_batches
            .iter()
            .map(|b| {
                let (mut w, mut wf) = (0.0, 0.0);
                for (i, (&nu, &a)) in b.iter().zip(&self.areas).enumerate() {
                    w += nu * a;
                    wf += nu * a * (i as f64 + 0.5) / bins;
                }
                wf / w
            })
            .filter(|x| x.is_finite())
            .collect();
        self.batch_means(&v)
    }

    /// nu by (3.27) as printed (thesis line 832): each bin's count over the mean bin area, so a
    /// uniform gas reads rising in r (as r / ((R_i + R_o)/2)). Batch means.
    pub fn nu_mean_bin_area(&self) -> Vec<MeanErr> {
        let mean_area = self.areas.iter().sum::<f64>() / self.areas.len() as f64;
        self.rescaled(|i| self.areas[i] / mean_area)
    }

    /// nu over the area of each bin that centres can reach, r in [R_i + d/2, R_o - d/2]:
    /// the edge bins' own-volume nu reads low by the contact layer alone; this one does not.
    /// NaN for a bin wholly inside the layer. Batch means.
    pub fn nu_accessible(&self) -> Vec<MeanErr> {
        let (a, b) = (self.r_in + CONTACT, self.r_out - CONTACT);
        let sector = self.areas[0] / (PI * (self.edges[1].powi(2) - self.edges[0].powi(2)));
        self.rescaled(|i| {
            let (lo, hi) = (self.edges[i].max(a), self.edges[i + 1].min(b));
            let acc = if hi > lo {
                PI * (hi * hi - lo * lo) * sector
            } else {
                0.0
            };
            self.areas[i] / acc
        })
    }

    /// Own-volume nu of each batch times `f(bin)`, by batch means.
    fn rescaled(&self, f: impl Fn(usize) -> f64) -> Vec<MeanErr> {
        (0..self.areas.len())
            .map(|i| {
                let v: Vec<f64> = self
                    .nu_batches
                    .iter()
                    .map(|b| b[i] * f(i))
                    .filter(|x| x.is_finite())
                    .collect();
                self.batch_means(&v)
            })
            .collect()
    }

    /// The bins the wall contact layer (half a diameter, [`CONTACT`]) does not cut: the first
    /// and last such bin, as indices. Shape claims are judged over these (issue 28: (3.27) and
    /// the edge bins); claims about the wall value keep the wall bins.
    pub fn uncut(&self) -> (usize, usize) {
        let (a, b) = (self.r_in + CONTACT, self.r_out - CONTACT);
        let n = self.areas.len();
        let lo = (0..n).find(|&i| self.edges[i] >= a - 1e-12).unwrap_or(n);
        let hi = (0..n)
            .rev()
            .find(|&i| self.edges[i + 1] <= b + 1e-12)
            .unwrap_or(0);
        (lo, hi)
    }

    /// The maximum (`max`) or minimum of a profile over the uncut bins ([`RadialStats::uncut`]),
    /// located by [`locate`], as a fraction of the gap (0: inner wall, 1: outer wall).
    pub fn extremum(&self, field: Field, max: bool) -> Option<Located> {
        let (lo, hi) = self.uncut();
        let batches = match field {
            Field::Nu => &self.nu_batches,
            Field::T => &self.t_batches,
            Field::L => &self.l_batches,
        };
        let n = self.areas.len() as f64;
        locate(batches, lo, hi, max).map(|l| Located {
            at: self.blocking.carry(MeanErr {
                mean: (l.at.mean + 0.5) / n,
                stderr: l.at.stderr / n,
                ..l.at
            }),
            batches: l.batches.iter().map(|x| (x + 0.5) / n).collect(),
            edge: l.edge,
        })
    }

    /// One bin's width as a fraction of the gap.
    pub fn bin_fraction(&self) -> f64 {
        1.0 / self.areas.len() as f64
    }

    /// One-line label `N = 6320, R_i = 22, R_o = 132`.
    pub fn label(&self) -> String {
        format!("N = {}, R_i = {}, R_o = {}", self.n, self.r_in, self.r_out)
    }

    /// A profile as a curve against the scaled radius r/d_w, for the trend tests (every point
    /// carries the run's steadiness).
    pub fn curve(&self, name: &str, values: &[MeanErr]) -> Curve {
        let mut c = Curve::new(name, "r/d_w");
        for (&r, v) in self.profiles.r.iter().zip(values) {
            c.push(CurvePt {
                x: r,
                ours: None,
                y: Estimate::from(*v),
                unsteady: (!self.plateau_reached).then(|| self.label()),
                at: format!("r/d_w = {r:.3} ({})", self.label()),
            });
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::result::{Counters, Transient};
    use crate::scenes::{CollisionModel, Init, ObserveConfig, OuterWall, RunLength, WallKind};

    fn config(n: usize) -> RunConfig {
        RunConfig {
            scene: SceneConfig::Annulus2d {
                n,
                r_in: 10.0,
                r_out: 20.0,
                omega_in: 0.5,
                t_wall: 1.0,
                outer: OuterWall::Thermal,
                omega_out: 0.0,
                inner: WallKind::Thermal,
            },
            model: CollisionModel {
                e_n: 0.9,
                tc: 0.0,
                dr_tol: None,
                init: Init::Random,
            },
            length: RunLength {
                transient_cpp: 1.0,
                detect_plateau: false,
                max_transient_cpp: 1.0,
                sample_cpp: 1.0,
                snapshot_every_cpp: 1.0,
                batches: 2,
            },
            observe: ObserveConfig {
                radial_bins: Some(2),
                ..Default::default()
            },
            replica: 0,
        }
    }

    /// Two batches over two rings (10-15, 15-20; areas 125 pi and 175 pi), built so each
    /// quantity has a value computed by hand below.
    fn result(count: [[f64; 2]; 2]) -> RunResult {
        let batch = |c: [f64; 2]| RadialBatch {
            snapshots: 10,
            count: c.to_vec(),
            // V_r = 0.5 and V_theta = 2 in every bin; <V_r^2> = 0.25 + 1, <V_theta^2> = 4 + 3.
            vr: c.iter().map(|x| 0.5 * x).collect(),
            vt: c.iter().map(|x| 2.0 * x).collect(),
            vz: vec![0.0; 2],
            vrr: c.iter().map(|x| 1.25 * x).collect(),
            vtt: c.iter().map(|x| 7.0 * x).collect(),
            vzz: vec![0.0; 2],
            flights: vec![0.0; 2],
            flight_len: vec![0.0; 2],
        };
        RunResult {
            counters: Counters::default(),
            transient: Transient {
                cpp: 1.0,
                time: 1.0,
                plateau_reached: true,
                plateau: None,
            },
            temperature: 1.0,
            temperature_final: 1.0,
            energy_drift: None,
            pressure_z: None,
            series: None,
            channel: None,
            spectrum: None,
            radial: Some(RadialSums {
                r_in: 10.0,
                r_out: 20.0,
                bins: 2,
                axial_bins: 1,
                length: 0.0,
                sector: 1.0,
                batches: vec![batch(count[0]), batch(count[1])],
            }),
            intervals: None,
            collapse: None,
            placed: None,
            frames: None,
            centre_of_mass: None,
            wall_exchange: None,
        }
    }

    /// (3.19) with the ring's own area, (3.20)-(3.22) peculiar to the bin's mean velocity,
    /// (4.1)-(4.2), on the scales (3.23)-(3.26) with omega_i = 0.5, d_w = 10 (U_r = 5).
    #[test]
    fn profiles_follow_the_thesis_definitions() {
        // 125 pi / (pi/4) = 500 centres per snapshot fill the inner ring at nu = 1; ask for
        // nu = 0.1 there and 0.2 in the outer ring (175 pi * 0.2 * 4 / pi = 140 per snapshot).
        let s = analyse(&config(190), &result([[500.0, 1400.0], [500.0, 1400.0]])).unwrap();
        let p = &s.profiles;
        assert_eq!(p.r, vec![1.25, 1.75]);
        assert!((p.nu[0].mean - 0.1).abs() < 1e-12 && (p.nu[1].mean - 0.2).abs() < 1e-12);
        assert_eq!(p.nu[0].stderr, 0.0, "identical batches");
        assert!((p.v_r[0].mean - 0.1).abs() < 1e-12, "0.5 / U_r");
        assert!((p.v_theta[1].mean - 0.4).abs() < 1e-12, "2 / U_r");
        // T = (1 + 3) / 2 = 2, over T_r = 25.
        assert!((p.t[0].mean - 0.08).abs() < 1e-12);
        // omega = V_theta / r at r = 12.5, times t_r = 1/omega_i = 2.
        assert!((p.omega[0].mean - 2.0 / 12.5 * 2.0).abs() < 1e-12);
        // l = nu V_theta r over U_r L_r = 50.
        assert!((p.l[1].mean - 0.2 * 2.0 * 17.5 / 50.0).abs() < 1e-12);
        // The band over the whole gap is the mean area fraction, weighted by ring area.
        let whole = s.band_nu(0.0, 1.0);
        assert!((whole.mean - (0.1 * 125.0 + 0.2 * 175.0) / 300.0).abs() < 1e-12);
        assert!((s.band_nu(0.5, 1.0).mean - 0.2).abs() < 1e-12);
    }

    /// Batches that differ give the standard error of their mean, and a band average is
    /// a batch mean of the band itself.
    #[test]
    fn errors_are_batch_means() {
        let s = analyse(&config(190), &result([[500.0, 1400.0], [1000.0, 1400.0]])).unwrap();
        let nu = s.profiles.nu[0];
        assert!((nu.mean - 0.15).abs() < 1e-12);
        assert!((nu.stderr - 0.05).abs() < 1e-12, "s/sqrt(2) of 0.1 and 0.2");
        let band = s.band_nu(0.0, 1.0);
        let (b1, b2) = ((12.5 + 35.0) / 300.0, (25.0 + 35.0) / 300.0);
        assert!((band.mean - 0.5 * (b1 + b2)).abs() < 1e-12);
        assert!((band.stderr - 0.5 * (b2 - b1)).abs() < 1e-12);
        // The outer ring is the same in both batches, the inner one is not: the contrast's
        // error is the inner ring's alone, not the two bands' errors in quadrature.
        let d = s.band_contrast((0.5, 1.0), (0.0, 0.5));
        assert!((d.mean - (0.2 - 0.15)).abs() < 1e-12 && (d.stderr - 0.05).abs() < 1e-12);
    }

    /// The mean radius weights each ring by its particles: 12.5 pi and 35 pi disk areas at gap
    /// fractions 0.25 and 0.75 put it at (0.25 x 12.5 + 0.75 x 35) / 47.5 (exact by hand).
    #[test]
    fn mean_radius_weights_rings_by_their_particles() {
        let s = analyse(&config(190), &result([[500.0, 1400.0], [500.0, 1400.0]])).unwrap();
        let m = s.mean_radius();
        assert!((m.mean - (0.25 * 12.5 + 0.75 * 35.0) / 47.5).abs() < 1e-12);
        assert_eq!(m.stderr, 0.0, "identical batches");
    }

    /// The parabola through three samples of a parabola has its top exactly at the
    /// parabola's: a peak at bin 4.3 is found at 4.3 with no spread over identical batches.
    #[test]
    fn parabola_top_of_exact_parabola() {
        let prof: Vec<f64> = (0..10)
            .map(|x| 1.0 - 0.1 * (x as f64 - 4.3).powi(2))
            .collect();
        let l = locate(&vec![prof.clone(); 5], 0, 9, true).unwrap();
        assert!((l.at.mean - 4.3).abs() < 1e-12 && l.at.stderr == 0.0 && !l.edge);
        // The same profile upside down has its minimum there.
        let neg: Vec<f64> = prof.iter().map(|y| -y).collect();
        let m = locate(&vec![neg; 5], 0, 9, false).unwrap();
        assert!((m.at.mean - 4.3).abs() < 1e-12);
    }

    /// With noise of 2 % of the peak height per bin and batch (a fixed pseudo-random
    /// sequence), the located top lies within 3 of its standard errors of the true 4.3 and
    /// the error is non-zero and below a bin: the error measures the spread it should.
    #[test]
    fn parabola_top_with_noise_has_honest_error() {
        let mut seed: u64 = 12345;
        let mut noise = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.04 * 3f64.sqrt()
        };
        let batches: Vec<Vec<f64>> = (0..40)
            .map(|_| {
                (0..10)
                    .map(|x| 1.0 - 0.05 * (x as f64 - 4.3).powi(2) + noise())
                    .collect()
            })
            .collect();
        let l = locate(&batches, 0, 9, true).unwrap();
        assert!(l.at.stderr > 0.0 && l.at.stderr < 1.0, "{:?}", l.at);
        assert!((l.at.mean - 4.3).abs() < 3.0 * l.at.stderr, "{:?}", l.at);
    }

    /// A profile rising over the whole range has its maximum at the range's last bin, flagged
    /// as an edge rather than fitted; a range of fewer than three bins locates nothing.
    #[test]
    fn extremum_at_range_edge_is_flagged() {
        let prof: Vec<f64> = (0..10).map(|x| x as f64).collect();
        let l = locate(&vec![prof.clone(); 3], 1, 8, true).unwrap();
        assert!(l.edge && l.at.mean == 8.0);
        assert!(locate(&vec![prof; 3], 2, 3, true).is_none());
    }

    /// A uniform gas of area fraction 0.3 in the accessible ring [10.5, 19.5] of the test
    /// annulus: the accessible-volume nu reads 0.3 in both bins; the own-volume nu reads low
    /// by each bin's accessible share of its area (the contact layer alone); (3.27) reads it
    /// times the bin's area over the mean bin area (rising in r); both bins are cut.
    #[test]
    fn edge_bins_and_mean_bin_area() {
        let acc = [
            15.0f64.powi(2) - 10.5f64.powi(2),
            19.5f64.powi(2) - 15.0f64.powi(2),
        ];
        // Centres per snapshot: 0.3 x accessible area pi (...) / (pi/4); 10 snapshots a batch.
        let count = |a: f64| 0.3 * a * 4.0 * 10.0;
        let s = analyse(&config(190), &result([[count(acc[0]), count(acc[1])]; 2])).unwrap();
        let own = [125.0, 175.0];
        for i in 0..2 {
            assert!((s.nu_accessible()[i].mean - 0.3).abs() < 1e-12);
            assert!((s.profiles.nu[i].mean - 0.3 * acc[i] / own[i]).abs() < 1e-12);
            let m = s.nu_mean_bin_area()[i].mean;
            assert!((m - 0.3 * acc[i] / 150.0).abs() < 1e-12);
        }
        assert_eq!(s.uncut(), (1, 0), "both bins touch a wall's contact layer");
    }

    /// At rest the velocity scale is the wall's thermal speed.
    #[test]
    fn scales_at_rest_are_thermal() {
        let s = Scales::new(110.0, 0.0, 4.0);
        assert_eq!((s.velocity, s.temperature, s.time), (2.0, 4.0, 55.0));
        assert!(!s.rotating);
        let r = Scales::new(75.0, 0.1, 1.0);
        assert!((r.velocity - 7.5).abs() < 1e-12 && (r.time - 10.0).abs() < 1e-12);
    }
}
