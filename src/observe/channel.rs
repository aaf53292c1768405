//! Channel observables: bin sums for (2.9)-(2.11) and the pressure tensor, local mean free
//! paths from the flights between successive pair collisions, and the coarse-grained density
//! power spectrum (2.27)-(2.28). Stages turn the sums into profiles with their errors.

use super::probe::Probe;
use super::result::{ChannelBatch, ChannelSums, RunResult, SpectrumBatch, SpectrumSums};
use super::spectrum::{coarse_density, SpectrumPlanner};
use crate::engine::{Observer, Vect};

#[derive(serde::Serialize, serde::Deserialize)]
pub struct ChannelProbe {
    bins: usize,
    width: f64,
    length: f64,
    batch: Option<usize>,
    batches: Vec<ChannelBatch>,
    /// Position and absolute time of each particle's previous pair collision.
    last_pos: Vec<Vect<2>>,
    last_time: Vec<f64>,
    spectrum: Option<(SpectrumPlanner, Vec<f64>, SpectrumSums)>,
}

impl ChannelProbe {
    pub fn new(
        n: usize,
        bins: Option<usize>,
        spectrum: Option<(usize, usize)>,
        width: f64,
        length: f64,
        batches: usize,
    ) -> Self {
        let bins = bins.unwrap_or(0);
        let batch = empty_batch(bins);
        ChannelProbe {
            bins,
            width,
            length,
            batch: None,
            batches: vec![batch; batches],
            last_pos: vec![Vect::<2>::zeros(); n],
            last_time: vec![f64::NAN; n],
            spectrum: spectrum.map(|(nx, ny)| {
                (
                    SpectrumPlanner::new(nx, ny),
                    vec![0.0; nx * ny],
                    SpectrumSums {
                        nx,
                        ny,
                        snapshots: 0,
                        power: vec![0.0; nx * ny],
                        batches: vec![
                            SpectrumBatch {
                                snapshots: 0,
                                power: vec![0.0; nx * ny],
                            };
                            batches
                        ],
                    },
                )
            }),
        }
    }

    #[inline(always)]
    fn bin(&self, y: f64) -> usize {
        let f = (y + 0.5 * self.width) / self.width;
        ((f * self.bins as f64).max(0.0) as usize).min(self.bins - 1)
    }

    #[inline(always)]
    fn flight(&mut self, k: usize, t: f64, r: Vect<2>) {
        let t0 = self.last_time[k];
        if let (Some(b), false) = (self.batch, t0.is_nan()) {
            if self.bins > 0 {
                let mut d = r - self.last_pos[k];
                d[0] -= self.length * (d[0] / self.length).round();
                let bin = self.bin(r[1]);
                let acc = &mut self.batches[b];
                acc.flights[bin] += 1.0;
                acc.flight_len[bin] += d.norm();
                acc.flight_time[bin] += t - t0;
            }
        }
        self.last_pos[k] = r;
        self.last_time[k] = t;
    }
}

impl Observer<2> for ChannelProbe {
    #[inline(always)]
    fn pair(
        &mut self,
        t: f64,
        i: usize,
        j: usize,
        ri: &Vect<2>,
        rij: &Vect<2>,
        _dv: &Vect<2>,
        _e: f64,
        _interval: f64,
    ) {
        self.flight(i, t, *ri);
        self.flight(j, t, ri + rij);
    }

    #[inline(always)]
    fn wall(
        &mut self,
        _t: f64,
        _i: usize,
        _wall: u8,
        _r: &Vect<2>,
        _before: &Vect<2>,
        _after: &Vect<2>,
    ) {
        if let Some(b) = self.batch {
            self.batches[b].wall_hits += 1;
        }
    }
}

/// A batch with nothing recorded in any of its `bins` bins.
fn empty_batch(bins: usize) -> ChannelBatch {
    ChannelBatch {
        count: vec![0.0; bins],
        cx: vec![0.0; bins],
        cy: vec![0.0; bins],
        cxx: vec![0.0; bins],
        cyy: vec![0.0; bins],
        cxy: vec![0.0; bins],
        flights: vec![0.0; bins],
        flight_len: vec![0.0; bins],
        flight_time: vec![0.0; bins],
        ..Default::default()
    }
}

impl Probe<2> for ChannelProbe {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.batch = batch;
    }

    fn snapshot(&mut self, r: &[Vect<2>], v: &[Vect<2>]) {
        let Some(b) = self.batch else { return };
        if self.bins > 0 {
            for (ri, vi) in r.iter().zip(v) {
                let bin = self.bin(ri[1]);
                let acc = &mut self.batches[b];
                acc.count[bin] += 1.0;
                acc.cx[bin] += vi[0];
                acc.cy[bin] += vi[1];
                acc.cxx[bin] += vi[0] * vi[0];
                acc.cyy[bin] += vi[1] * vi[1];
                acc.cxy[bin] += vi[0] * vi[1];
            }
        }
        self.batches[b].snapshots += 1;
        if let Some((planner, out, sums)) = &mut self.spectrum {
            let grid = coarse_density(
                r.iter().map(|p| (p[0], p[1])),
                self.length,
                self.width,
                0.0,
                -0.5 * self.width,
                sums.nx,
                sums.ny,
            );
            planner.power_into(&grid, out);
            sums.power
                .iter_mut()
                .zip(out.iter())
                .for_each(|(s, p)| *s += p);
            sums.snapshots += 1;
            let batch = &mut sums.batches[b];
            batch
                .power
                .iter_mut()
                .zip(out.iter())
                .for_each(|(s, p)| *s += p);
            batch.snapshots += 1;
        }
    }

    fn add_batches(&mut self, more: usize) {
        let total = self.batches.len() + more;
        self.batches.resize(total, empty_batch(self.bins));
        if let Some((_, _, sums)) = self.spectrum.as_mut() {
            let total = sums.batches.len() + more;
            let empty = SpectrumBatch {
                snapshots: 0,
                power: vec![0.0; sums.nx * sums.ny],
            };
            sums.batches.resize(total, empty);
        }
    }

    fn finish(self, result: &mut RunResult, _sample_time: f64) {
        if self.bins > 0 {
            result.channel = Some(ChannelSums {
                bins: self.bins,
                width: self.width,
                length: self.length,
                batches: self.batches,
            });
        }
        result.spectrum = self.spectrum.map(|(_, _, s)| s);
    }
}
