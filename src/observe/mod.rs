//! Observables: accumulators run inside a simulation (probes), the result types they fill,
//! and the statistics and spectra stages derive from them.

pub mod channel;
pub mod intervals;
pub mod probe;
pub mod radial;
pub mod result;
pub mod spectrum;
pub mod stats;
pub mod virial;
pub mod wall_exchange;

use crate::engine::Vect;

/// Kinetic energy per particle, (2.15): sum |c|^2 / 2N.
pub fn energy_per_particle<const D: usize>(v: &[Vect<D>]) -> f64 {
    v.iter().map(|c| c.norm_squared()).sum::<f64>() / (2.0 * v.len() as f64)
}

/// Granular temperature about the mean velocity: `sum |c - <c>|^2 / (D N)`.
pub fn temperature<const D: usize>(v: &[Vect<D>]) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().fold(Vect::<D>::zeros(), |s, c| s + c) / n;
    v.iter().map(|c| (c - mean).norm_squared()).sum::<f64>() / (D as f64 * n)
}
