//! What the radial walls of an annulus or a cylinder exchange with the particles, and what the
//! pair collisions dissipate: per batch, for the torques on the two cylinders, and over the
//! sampling window, for the exact balances of energy and angular momentum
//! ([`crate::observe::result::WallExchange`]). Masses are 1 (d = m = 1 units).

use serde::{Deserialize, Serialize};

use crate::engine::{Observer, Vect};
use crate::observe::probe::Probe;
use crate::observe::result::{Balance, ExchangeBatch, RunResult, WallExchange};

/// z component of `r x c`: the angular momentum about the axis of unit mass at `r` moving at
/// `c` (a contact point on the axis's other side of a seam has the same value, rotations
/// about z keeping it).
#[inline(always)]
fn cross_z<const D: usize>(r: &Vect<D>, c: &Vect<D>) -> f64 {
    r[0] * c[1] - r[1] * c[0]
}

/// Accumulates the wall exchanges and the pair dissipation, per batch and since the first
/// sampling snapshot.
#[derive(Serialize, Deserialize)]
pub struct WallExchangeProbe {
    batch: Option<usize>,
    batches: Vec<ExchangeBatch>,
    /// Sums since the first sampling snapshot.
    running: Balance,
    /// The balance from the first sampling snapshot to the latest one.
    window: Option<Balance>,
}

impl WallExchangeProbe {
    pub fn new(batches: usize) -> Self {
        WallExchangeProbe {
            batch: None,
            batches: vec![ExchangeBatch::default(); batches],
            running: Balance::default(),
            window: None,
        }
    }

    /// The books from the first sampling snapshot to the latest (`None` before the second).
    pub fn window(&self) -> Option<&Balance> {
        self.window.as_ref().filter(|w| w.energy_scale > 0.0)
    }
}

impl<const D: usize> Observer<D> for WallExchangeProbe {
    /// Pair rule (2.1) dissipates (1 - e^2)(m/4) g_n^2; with |dv| = (1 + e) g_n / 2 that is
    /// (1 - e)/(1 + e) |dv|^2. Smooth pairs conserve L_z: r_i x dv + r_j x (-dv) = -r_ij x dv
    /// = 0, dv lying along r_ij.
    #[inline(always)]
    fn pair(
        &mut self,
        _t: f64,
        _i: usize,
        _j: usize,
        ri: &Vect<D>,
        rij: &Vect<D>,
        dv: &Vect<D>,
        e: f64,
        _interval: f64,
    ) {
        let dv2 = dv.norm_squared();
        let lost = if e < 1.0 {
            (1.0 - e) / (1.0 + e) * dv2
        } else {
            0.0
        };
        let li = cross_z(ri, dv);
        let lj = li + cross_z(rij, dv);
        let s = &mut self.running;
        s.dissipation += lost;
        s.energy_scale += dv2 + lost;
        s.angular_scale += li.abs() + lj.abs();
        if let Some(b) = self.batch {
            self.batches[b].dissipation += lost;
        }
    }

    #[inline(always)]
    fn wall(
        &mut self,
        _t: f64,
        _i: usize,
        wall: u8,
        r: &Vect<D>,
        before: &Vect<D>,
        after: &Vect<D>,
    ) {
        // Reflecting ends (walls 2, 3) change v_z only: no energy, no L_z.
        if wall > 1 {
            return;
        }
        let w = wall as usize;
        let de = 0.5 * (after.norm_squared() - before.norm_squared());
        let dl = cross_z(r, &(after - before));
        let s = &mut self.running;
        s.wall_energy[w] += de;
        s.wall_angular[w] += dl;
        s.energy_scale += de.abs();
        s.angular_scale += dl.abs();
        if let Some(b) = self.batch {
            let acc = &mut self.batches[b];
            acc.energy[w] += de;
            acc.angular[w] += dl;
            acc.hits[w] += 1;
        }
    }
}

impl<const D: usize> Probe<D> for WallExchangeProbe {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.batch = batch;
    }

    /// A continuation's batches, empty; the books run on across the windows.
    fn add_batches(&mut self, more: usize) {
        let total = self.batches.len() + more;
        self.batches.resize(total, ExchangeBatch::default());
    }

    /// Sampling snapshots bound the window: the first sets its start state (and clears the
    /// running sums), each later one its end.
    fn snapshot(&mut self, r: &[Vect<D>], v: &[Vect<D>]) {
        let Some(b) = self.batch else { return };
        self.batches[b].snapshots += 1;
        let energy = 0.5 * v.iter().map(|c| c.norm_squared()).sum::<f64>();
        let angular: f64 = r.iter().zip(v).map(|(p, c)| cross_z(p, c)).sum();
        match &mut self.window {
            None => {
                self.running = Balance {
                    energy: [energy; 2],
                    angular: [angular; 2],
                    ..Balance::default()
                };
                self.window = Some(self.running.clone());
            }
            Some(w) => {
                let start = (w.energy[0], w.angular[0]);
                *w = Balance {
                    energy: [start.0, energy],
                    angular: [start.1, angular],
                    ..self.running.clone()
                };
            }
        }
    }

    fn finish(self, result: &mut RunResult, sample_time: f64) {
        let snapshots: u64 = self.batches.iter().map(|b| b.snapshots).sum();
        result.wall_exchange = Some(WallExchange {
            snapshot_time: sample_time / snapshots.max(1) as f64,
            batches: self.batches,
            window: self.window.unwrap_or_default(),
        });
    }
}
