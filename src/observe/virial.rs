//! Compressibility factor of a periodic box from the collisional virial:
//! P V = N T + (1/D) sum_coll (r_i - r_j).dp_i / t, so Z = P/(n T) = 1 + sum r_ij.dv / (D N T t)
//! with m = 1 and rij = r_j - r_i, dv the velocity change of i (the sum is positive).

use super::probe::Probe;
use super::result::{PressureZ, RunResult};
use super::stats::batch_means;
use crate::engine::{Observer, Vect};

#[derive(serde::Serialize, serde::Deserialize)]
pub struct VirialProbe {
    n: usize,
    batch: Option<usize>,
    virial: Vec<f64>,
    kinetic: Vec<f64>,
    snapshots: Vec<u64>,
}

impl VirialProbe {
    pub fn new(n: usize, batches: usize) -> Self {
        VirialProbe {
            n,
            batch: None,
            virial: vec![0.0; batches],
            kinetic: vec![0.0; batches],
            snapshots: vec![0; batches],
        }
    }
}

impl<const D: usize> Observer<D> for VirialProbe {
    #[inline(always)]
    fn pair(
        &mut self,
        _t: f64,
        _i: usize,
        _j: usize,
        _ri: &Vect<D>,
        rij: &Vect<D>,
        dv: &Vect<D>,
        _e: f64,
        _interval: f64,
    ) {
        if let Some(b) = self.batch {
            self.virial[b] -= rij.dot(dv);
        }
    }
}

impl<const D: usize> Probe<D> for VirialProbe {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.batch = batch;
    }

    fn snapshot(&mut self, _r: &[Vect<D>], v: &[Vect<D>]) {
        if let Some(b) = self.batch {
            self.kinetic[b] += super::temperature(v);
            self.snapshots[b] += 1;
        }
    }

    fn add_batches(&mut self, more: usize) {
        let total = self.virial.len() + more;
        self.virial.resize(total, 0.0);
        self.kinetic.resize(total, 0.0);
        self.snapshots.resize(total, 0);
    }

    fn finish(self, result: &mut RunResult, sample_time: f64) {
        // Each snapshot closes one equal interval of the window; a batch lasts as many
        // intervals as it holds snapshots.
        let interval = sample_time / self.snapshots.iter().sum::<u64>().max(1) as f64;
        let z: Vec<f64> = (0..self.virial.len())
            .filter(|&b| self.snapshots[b] > 0)
            .map(|b| {
                let t = self.kinetic[b] / self.snapshots[b] as f64;
                let dt = interval * self.snapshots[b] as f64;
                1.0 + self.virial[b] / (D as f64 * self.n as f64 * t * dt)
            })
            .collect();
        let me = batch_means(&z);
        result.pressure_z = Some(PressureZ {
            mean: me.mean,
            stderr: me.stderr,
            batches: z,
        });
    }
}
