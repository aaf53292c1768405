//! Cluster measures of one particle snapshot in an annulus (chapters 3 and 4): the thesis shows
//! clusters as pictures; these turn a picture into numbers fixed before any run is looked at.
//!
//! * Clusters are the connected groups of disks whose centres lie within [`CONTACT`] of each
//!   other (union-find over a cell grid). [`ClusterMeasures`] gives the number of clusters of
//!   at least [`MIN_CLUSTER`] disks, the largest cluster's share of N, its radial extent, its
//!   mean radius and its angular extent (2 pi minus the widest empty angular gap between its
//!   members).
//! * The angular density variance on a coarse polar grid of [`GRID_RINGS`] rings by
//!   [`GRID_SECTORS`] sectors: in each ring, the variance of the sector counts over the square
//!   of their mean, less the Poisson value 1/mean that independent positions give; averaged
//!   over the rings weighted by their share of the particles. Zero for an azimuthally uniform
//!   state, of order one when most of a ring's particles sit in a few sectors.
//!
//! A run's value of each measure is the mean over its frames with the standard error of that
//! mean ([`over_frames`]); frames one per batch are as far apart as the batches.

use std::f64::consts::PI;

use serde::Serialize;

use super::Estimate;

/// Two disks touch when their centres are closer than this (d = 1): contact within 10 % of a
/// diameter, wide enough for the gaps of a dense liquid-like packing, narrow enough that in a
/// dilute gas (nu = 0.02) a disk has such a neighbour with probability of about 1 %.
pub const CONTACT: f64 = 1.1;
/// Clusters of fewer disks are not counted (pairs and triplets form by chance in any gas).
pub const MIN_CLUSTER: usize = 10;
/// Rings of the coarse polar grid.
pub const GRID_RINGS: usize = 4;
/// Sectors of the coarse polar grid.
pub const GRID_SECTORS: usize = 16;

/// The cluster measures of one snapshot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClusterMeasures {
    /// Clusters of at least [`MIN_CLUSTER`] disks.
    pub clusters: usize,
    /// Size of the largest cluster over N.
    pub largest_share: f64,
    /// Largest cluster: max r - min r of its members (in d).
    pub radial_extent: f64,
    /// Largest cluster: mean radius of its members, as a fraction of the gap (0 at the inner
    /// wall, 1 at the outer).
    pub mean_radius: f64,
    /// Largest cluster: angular extent in radians (2 pi for a closed ring).
    pub angular_extent: f64,
    /// Angular density variance on the coarse polar grid, Poisson part removed.
    pub angular_variance: f64,
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Cluster labels (the root of each disk's cluster) of disks at `xy`, contact within
/// `contact`.
fn labels(xy: &[(f64, f64)], contact: f64) -> Vec<usize> {
    let n = xy.len();
    let mut parent: Vec<usize> = (0..n).collect();
    if n == 0 {
        return parent;
    }
    let (mut x0, mut y0) = (f64::INFINITY, f64::INFINITY);
    let (mut x1, mut y1) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &(x, y) in xy {
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let nx = (((x1 - x0) / contact).floor() as usize + 1).max(1);
    let ny = (((y1 - y0) / contact).floor() as usize + 1).max(1);
    let cell = |x: f64, y: f64| {
        let cx = (((x - x0) / contact) as usize).min(nx - 1);
        let cy = (((y - y0) / contact) as usize).min(ny - 1);
        (cx, cy)
    };
    let mut heads = vec![usize::MAX; nx * ny];
    let mut next = vec![usize::MAX; n];
    for (i, &(x, y)) in xy.iter().enumerate() {
        let (cx, cy) = cell(x, y);
        next[i] = heads[cx * ny + cy];
        heads[cx * ny + cy] = i;
    }
    let c2 = contact * contact;
    for (i, &(x, y)) in xy.iter().enumerate() {
        let (cx, cy) = cell(x, y);
        for ax in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
            for ay in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                let mut j = heads[ax * ny + ay];
                while j != usize::MAX {
                    if j > i {
                        let (dx, dy) = (xy[j].0 - x, xy[j].1 - y);
                        if dx * dx + dy * dy < c2 {
                            let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                            if a != b {
                                parent[a.max(b)] = a.min(b);
                            }
                        }
                    }
                    j = next[j];
                }
            }
        }
    }
    (0..n).map(|i| find(&mut parent, i)).collect()
}

/// 2 pi minus the widest gap between consecutive angles (in [-pi, pi]) on the circle.
fn angular_extent(angles: &mut [f64]) -> f64 {
    if angles.len() < 2 {
        return 0.0;
    }
    angles.sort_by(f64::total_cmp);
    let wrap = angles[0] + 2.0 * PI - angles[angles.len() - 1];
    let widest = angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
    2.0 * PI - widest
}

/// The angular density variance of disks at `xy` on the coarse polar grid over the annulus
/// `r_in < r < r_out` (see the module documentation).
pub fn angular_variance(xy: &[(f64, f64)], r_in: f64, r_out: f64) -> f64 {
    let mut counts = vec![[0.0f64; GRID_SECTORS]; GRID_RINGS];
    for &(x, y) in xy {
        let r = x.hypot(y);
        let ring = (((r - r_in) / (r_out - r_in) * GRID_RINGS as f64).max(0.0) as usize)
            .min(GRID_RINGS - 1);
        let f = (y.atan2(x) + PI) / (2.0 * PI);
        let sector = ((f * GRID_SECTORS as f64) as usize).min(GRID_SECTORS - 1);
        counts[ring][sector] += 1.0;
    }
    let total = xy.len() as f64;
    let mut v = 0.0;
    for ring in &counts {
        let n_ring: f64 = ring.iter().sum();
        if n_ring == 0.0 {
            continue;
        }
        let mean = n_ring / GRID_SECTORS as f64;
        let var = ring.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / GRID_SECTORS as f64;
        v += n_ring / total * (var / (mean * mean) - 1.0 / mean);
    }
    v
}

/// The cluster measures of one snapshot of disks at `xy` in the annulus `r_in < r < r_out`
/// (radii of the walls).
pub fn measure(xy: &[(f64, f64)], r_in: f64, r_out: f64) -> ClusterMeasures {
    let n = xy.len();
    let roots = labels(xy, CONTACT);
    let mut size = vec![0usize; n];
    for &r in &roots {
        size[r] += 1;
    }
    let clusters = size.iter().filter(|&&s| s >= MIN_CLUSTER).count();
    let (largest, &big) = size
        .iter()
        .enumerate()
        .max_by_key(|&(i, s)| (*s, std::cmp::Reverse(i)))
        .unwrap_or((0, &0));
    let members: Vec<(f64, f64)> = xy
        .iter()
        .zip(&roots)
        .filter(|(_, &r)| r == largest)
        .map(|(&p, _)| p)
        .collect();
    let radii: Vec<f64> = members.iter().map(|&(x, y)| x.hypot(y)).collect();
    let (lo, hi) = radii
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    let mean_r = radii.iter().sum::<f64>() / radii.len().max(1) as f64;
    let mut angles: Vec<f64> = members.iter().map(|&(x, y)| y.atan2(x)).collect();
    ClusterMeasures {
        clusters,
        largest_share: big as f64 / n.max(1) as f64,
        radial_extent: if members.is_empty() { 0.0 } else { hi - lo },
        mean_radius: (mean_r - r_in) / (r_out - r_in),
        angular_extent: angular_extent(&mut angles),
        angular_variance: angular_variance(xy, r_in, r_out),
    }
}

/// Mean over frames of one measure, with the standard error of that mean (frames taken one
/// per batch count as independent samples).
pub fn over_frames(frames: &[ClusterMeasures], f: impl Fn(&ClusterMeasures) -> f64) -> Estimate {
    let v: Vec<f64> = frames.iter().map(f).collect();
    Estimate::from_samples(&v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed ring of touching disks at radius `r`, spacing 1.
    fn ring(r: f64) -> Vec<(f64, f64)> {
        let m = (2.0 * PI * r).floor() as usize;
        (0..m)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / m as f64;
                (r * a.cos(), r * a.sin())
            })
            .collect()
    }

    /// An arc of touching disks at radius `r` over angles [a0, a1].
    fn arc(r: f64, a0: f64, a1: f64) -> Vec<(f64, f64)> {
        let m = ((a1 - a0) * r).floor() as usize;
        (0..=m)
            .map(|k| {
                let a = a0 + (a1 - a0) * k as f64 / m as f64;
                (r * a.cos(), r * a.sin())
            })
            .collect()
    }

    /// A dense ring at the outer wall is one cluster spanning every angle, and spread evenly
    /// over angles it has (nearly) no angular variance beyond Poisson's, which the
    /// subtraction makes slightly negative for an evenly spaced ring (less scatter than
    /// Poisson).
    #[test]
    fn a_closed_ring_is_one_cluster_over_all_angles() {
        let xy = ring(39.0);
        let m = measure(&xy, 10.0, 40.0);
        assert_eq!(m.clusters, 1);
        assert_eq!(m.largest_share, 1.0);
        assert!(
            (m.angular_extent - 2.0 * PI).abs() < 0.05,
            "{}",
            m.angular_extent
        );
        assert!(m.radial_extent < 1e-9);
        assert!((m.mean_radius - 29.0 / 30.0).abs() < 1e-9);
        assert!(m.angular_variance < 0.0 && m.angular_variance > -0.1);
    }

    /// Half a ring plus a separate patch: two clusters; the largest spans pi; its particles
    /// in half the sectors of one ring give a variance near one (counts 2 mean or 0).
    #[test]
    fn arcs_and_patches_are_told_apart() {
        let mut xy = arc(39.0, 0.0, PI - 0.01);
        let arc_len = xy.len();
        // A 4 x 4 square patch with spacing 1.05 at radius ~ 20, well away from the arc.
        for i in 0..4 {
            for j in 0..4 {
                xy.push((-20.0 - 1.05 * i as f64, -1.05 * j as f64 - 3.0));
            }
        }
        let m = measure(&xy, 10.0, 40.0);
        assert_eq!(m.clusters, 2);
        assert!((m.largest_share - arc_len as f64 / xy.len() as f64).abs() < 1e-12);
        assert!((m.angular_extent - PI).abs() < 0.05, "{}", m.angular_extent);
        // The arc dominates the outer ring: 8 of 16 sectors hold it, so var/mean^2 = 1.
        let arc_only = angular_variance(&arc(39.0, 0.0, PI - 0.01), 10.0, 40.0);
        assert!(
            (arc_only - (1.0 - 16.0 / arc_len as f64)).abs() < 0.1,
            "{arc_only}"
        );
        assert!(m.angular_variance > 0.5);
    }

    /// Disks further apart than the contact distance are not joined; closer ones are.
    #[test]
    fn contact_distance_decides_joining() {
        let apart = [(20.0, 0.0), (20.0 + CONTACT + 1e-6, 0.0)];
        assert_eq!(measure(&apart, 10.0, 40.0).largest_share, 0.5);
        let touching = [(20.0, 0.0), (20.0 + CONTACT - 1e-6, 0.0)];
        assert_eq!(measure(&touching, 10.0, 40.0).largest_share, 1.0);
        // A chain across cell boundaries joins into one.
        let chain: Vec<(f64, f64)> = (0..30).map(|k| (12.0 + 1.05 * k as f64, 0.3)).collect();
        let m = measure(&chain, 10.0, 50.0);
        assert_eq!((m.clusters, m.largest_share), (1, 1.0));
        assert!((m.radial_extent - 1.05 * 29.0).abs() < 0.01);
    }

    #[test]
    fn frame_means_carry_their_standard_error() {
        let mut a = measure(&ring(39.0), 10.0, 40.0);
        let mut b = a;
        a.largest_share = 0.4;
        b.largest_share = 0.6;
        let e = over_frames(&[a, b], |m| m.largest_share);
        assert!((e.value - 0.5).abs() < 1e-12 && (e.stderr - 0.1).abs() < 1e-12);
    }
}
