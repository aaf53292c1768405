//! The elastic periodic-box runs of `box_eos` (its profile block, [`Params`], and the one
//! constructor of its runs, [`Params::run`]), shared with the `seeds` stage so that its
//! replica 0 of a box is `box_eos`'s own cached run.

use serde::Deserialize;

use crate::scenes::{CollisionModel, Init, ObserveConfig, RunConfig, RunLength, SceneConfig};

/// Packing fractions for one dimension.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Particles per run.
    pub n: usize,
    /// Packing fractions.
    pub nu: Vec<f64>,
}

/// Profile block of `box_eos`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// 2D runs (hard disks).
    pub disks: Sweep,
    /// 3D runs (hard spheres).
    pub spheres: Sweep,
    /// Equilibration, collisions per particle.
    pub transient_cpp: f64,
    /// Sampling window, collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot spacing, collisions per particle.
    pub snapshot_every_cpp: f64,
    /// Batches for the batch-means error.
    pub batches: usize,
}

impl Params {
    /// Every (dimension, N, packing fraction) run: the disks, then the spheres.
    pub fn points(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let disks = self.disks.nu.iter().map(|&nu| (2, self.disks.n, nu));
        let spheres = self.spheres.nu.iter().map(|&nu| (3, self.spheres.n, nu));
        disks.chain(spheres)
    }

    /// The elastic box run at dimension `dim`, N = `n`, packing fraction `nu`: a lattice start
    /// for nu >= 0.35 (disks) and nu >= 0.25 (spheres), a random start below.
    pub fn run(&self, dim: usize, n: usize, nu: f64) -> RunConfig {
        let lattice = nu >= if dim == 2 { 0.35 } else { 0.25 };
        RunConfig {
            scene: SceneConfig::Box { dim, n, nu },
            model: CollisionModel {
                e_n: 1.0,
                tc: 0.0,
                dr_tol: None,
                init: if lattice { Init::Lattice } else { Init::Random },
            },
            length: RunLength {
                transient_cpp: self.transient_cpp,
                detect_plateau: false,
                max_transient_cpp: self.transient_cpp,
                sample_cpp: self.sample_cpp,
                snapshot_every_cpp: self.snapshot_every_cpp,
                batches: self.batches,
            },
            observe: ObserveConfig {
                series: true,
                ..Default::default()
            },
            replica: 0,
        }
    }
}
