//! Initial states: random non-overlapping insertion where it can reach the requested density,
//! a lattice (triangular in 2D, FCC in 3D) for denser states, and seeded normal velocities.

use super::{Init, SimError};
use crate::engine::cells::{CellGrid, INDEX_MASK};
use crate::engine::random::{gauss, EngineRng};
use crate::engine::Vect;
use rand::Rng;

/// The region particle centres may occupy: a bounding box, its periodic axes, and a test for
/// the curved or inset walls.
pub struct Region<'a, const D: usize> {
    pub lo: Vect<D>,
    pub len: Vect<D>,
    pub periodic: [bool; D],
    pub inside: &'a dyn Fn(&Vect<D>) -> bool,
}

/// Minimum centre distance at placement: one diameter plus a margin so that no pair starts
/// closer than round-off can resolve.
const MIN_GAP: f64 = 1.0 + 1e-9;

pub fn place<const D: usize>(
    n: usize,
    nu: f64,
    init: Init,
    region: &Region<D>,
    rng: &mut EngineRng,
) -> Result<Vec<Vect<D>>, SimError> {
    match init {
        Init::Random => random_insertion(n, nu, region, rng),
        Init::Lattice => lattice(n, nu, region, rng),
    }
}

fn random_insertion<const D: usize>(
    n: usize,
    nu: f64,
    region: &Region<D>,
    rng: &mut EngineRng,
) -> Result<Vec<Vect<D>>, SimError> {
    let mut grid = CellGrid::new(region.lo, region.len, region.periodic, MIN_GAP, MIN_GAP, n);
    let mut pos: Vec<Vect<D>> = Vec::with_capacity(n);
    let max_attempts = 1000 * n as u64 + 100_000;
    let mut attempts = 0u64;
    while pos.len() < n {
        attempts += 1;
        if attempts > max_attempts {
            return Err(SimError::Packing {
                n,
                nu,
                init: "random",
                why: format!(
                    "random insertion stalled after {} of {n} particles; use --init lattice",
                    pos.len()
                ),
            });
        }
        let mut r = region.lo;
        for a in 0..D {
            r[a] += rng.random::<f64>() * region.len[a];
        }
        if !(region.inside)(&r) {
            continue;
        }
        let c = grid.locate(&r);
        let clear = grid.particles(grid.neighbours(&c)).all(|j| {
            grid.min_image(pos[(j & INDEX_MASK) as usize] - r)
                .norm_squared()
                >= MIN_GAP * MIN_GAP
        });
        if clear {
            grid.insert(pos.len(), c);
            pos.push(r);
        }
    }
    Ok(pos)
}

/// Lattice sites with nearest-neighbour distance `a` (stretched along periodic axes to fit
/// the period exactly), filtered by the region.
fn lattice_sites<const D: usize>(a: f64, region: &Region<D>) -> Vec<Vect<D>> {
    // Basis and cell edge of the conventional cell: triangular (rectangular cell of 2 sites)
    // or FCC (cubic cell of 4 sites).
    let (edge, basis): (Vec<f64>, Vec<Vec<f64>>) = if D == 2 {
        (
            vec![a, a * 3f64.sqrt()],
            vec![vec![0.0, 0.0], vec![0.5, 0.5]],
        )
    } else {
        let c = a * 2f64.sqrt();
        (
            vec![c, c, c],
            vec![
                vec![0.0, 0.0, 0.0],
                vec![0.5, 0.5, 0.0],
                vec![0.5, 0.0, 0.5],
                vec![0.0, 0.5, 0.5],
            ],
        )
    };
    let mut counts = [0usize; D];
    let mut step = [0f64; D];
    for k in 0..D {
        let m = (region.len[k] / edge[k]).floor() as usize;
        counts[k] = m.max(1);
        step[k] = if region.periodic[k] {
            region.len[k] / counts[k] as f64
        } else {
            edge[k]
        };
    }
    let total: usize = counts.iter().product();
    let mut sites = Vec::new();
    for idx in 0..total {
        let mut rest = idx;
        let mut cell = [0usize; D];
        for k in 0..D {
            cell[k] = rest % counts[k];
            rest /= counts[k];
        }
        for b in &basis {
            let mut r = region.lo;
            for k in 0..D {
                let offset = if region.periodic[k] { 0.25 } else { 0.5 };
                r[k] += (cell[k] as f64 + b[k] + offset) * step[k];
            }
            if (region.inside)(&r) {
                sites.push(r);
            }
        }
    }
    sites
}

fn lattice<const D: usize>(
    n: usize,
    nu: f64,
    region: &Region<D>,
    rng: &mut EngineRng,
) -> Result<Vec<Vect<D>>, SimError> {
    let volume: f64 = region.len.iter().product();
    let per_site = volume / n as f64;
    // Area per site a^2 sqrt(3)/2 (triangular) or volume a^3/sqrt(2) (FCC).
    let mut a = if D == 2 {
        (per_site * 2.0 / 3f64.sqrt()).sqrt()
    } else {
        (per_site * 2f64.sqrt()).cbrt()
    };
    loop {
        if a < MIN_GAP {
            return Err(SimError::Packing {
                n,
                nu,
                init: "lattice",
                why: "the lattice does not fit this many particles in the region".into(),
            });
        }
        let mut sites = lattice_sites(a, region);
        if sites.len() >= n {
            for k in 0..n {
                let pick = rng.random_range(k..sites.len());
                sites.swap(k, pick);
            }
            sites.truncate(n);
            return Ok(sites);
        }
        a = (a * 0.99).max(if a > MIN_GAP { MIN_GAP } else { 0.0 });
    }
}

/// Velocities from a seeded normal distribution at temperature `t0`; with `zero_momentum`
/// the mean is removed and the temperature restored.
pub fn velocities<const D: usize>(
    n: usize,
    t0: f64,
    zero_momentum: bool,
    rng: &mut EngineRng,
) -> Vec<Vect<D>> {
    let sd = t0.sqrt();
    let mut v: Vec<Vect<D>> = (0..n)
        .map(|_| Vect::<D>::from_fn(|_, _| sd * gauss(rng)))
        .collect();
    if zero_momentum && n > 1 {
        let mean = v.iter().fold(Vect::<D>::zeros(), |s, x| s + x) / n as f64;
        v.iter_mut().for_each(|x| *x -= mean);
        let t = v.iter().map(|x| x.norm_squared()).sum::<f64>() / (D * n) as f64;
        let scale = (t0 / t).sqrt();
        v.iter_mut().for_each(|x| *x *= scale);
    }
    v
}
