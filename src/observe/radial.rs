//! Annulus and cylinder observables: (r, z) bin sums of density and of the radial, azimuthal
//! and axial velocities and their squares, (3.19)-(3.22) and (3.27)-(3.31), and flight lengths
//! between pair collisions binned where the flight ends.

use super::probe::Probe;
use super::result::{RadialBatch, RadialSums, RunResult};
use crate::engine::cells::Rotation;
use crate::engine::{Observer, Vect};

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct RadialProbe<const D: usize> {
    r_in: f64,
    r_out: f64,
    bins: usize,
    axial: usize,
    length: f64,
    sector: f64,
    batch: Option<usize>,
    batches: Vec<RadialBatch>,
    last_pos: Vec<Vect<D>>,
    seen: Vec<bool>,
}

impl<const D: usize> RadialProbe<D> {
    pub fn new(
        n: usize,
        r_in: f64,
        r_out: f64,
        bins: usize,
        axial: usize,
        length: f64,
        batches: usize,
    ) -> Self {
        let batch = empty_batch(bins * axial);
        RadialProbe {
            r_in,
            r_out,
            bins,
            axial,
            length,
            sector: 1.0,
            batch: None,
            batches: vec![batch; batches],
            last_pos: vec![Vect::<D>::zeros(); n],
            seen: vec![false; n],
        }
    }

    /// Record that the system is the fraction `sector` of the annulus (0.25: the quadrant,
    /// whose particles re-enter turned by 90 degrees, so a flight is measured to the nearest
    /// rotated image of its start).
    pub fn with_sector(mut self, sector: f64) -> Self {
        self.sector = sector;
        self
    }

    #[inline(always)]
    fn bin(&self, p: &Vect<D>) -> usize {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let f = (rho - self.r_in) / (self.r_out - self.r_in);
        let br = ((f * self.bins as f64).max(0.0) as usize).min(self.bins - 1);
        let bz = if D == 3 && self.axial > 1 {
            ((p[2] / self.length * self.axial as f64).max(0.0) as usize).min(self.axial - 1)
        } else {
            0
        };
        br * self.axial + bz
    }

    fn flight(&mut self, k: usize, r: Vect<D>) {
        if let (Some(b), true) = (self.batch, self.seen[k]) {
            let start = self.last_pos[k];
            let length = |rot: Rotation| {
                let mut d = r - rot.apply(start);
                if D == 3 {
                    d[2] -= self.length * (d[2] / self.length).round();
                }
                d.norm()
            };
            let flight = if self.sector < 1.0 {
                Rotation::ALL
                    .into_iter()
                    .map(length)
                    .fold(f64::INFINITY, f64::min)
            } else {
                length(Rotation::Identity)
            };
            let bin = self.bin(&r);
            self.batches[b].flights[bin] += 1.0;
            self.batches[b].flight_len[bin] += flight;
        }
        self.last_pos[k] = r;
        self.seen[k] = true;
    }
}

impl<const D: usize> Observer<D> for RadialProbe<D> {
    #[inline(always)]
    fn pair(
        &mut self,
        _t: f64,
        i: usize,
        j: usize,
        ri: &Vect<D>,
        rij: &Vect<D>,
        _dv: &Vect<D>,
        _e: f64,
        _interval: f64,
    ) {
        self.flight(i, *ri);
        self.flight(j, ri + rij);
    }
}

/// A batch with nothing recorded in any of its `m` (r, z) bins.
fn empty_batch(m: usize) -> RadialBatch {
    let z = vec![0.0; m];
    RadialBatch {
        count: z.clone(),
        vr: z.clone(),
        vt: z.clone(),
        vz: z.clone(),
        vrr: z.clone(),
        vtt: z.clone(),
        vzz: z.clone(),
        flights: z.clone(),
        flight_len: z,
        ..Default::default()
    }
}

impl<const D: usize> Probe<D> for RadialProbe<D> {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.batch = batch;
    }

    fn snapshot(&mut self, r: &[Vect<D>], v: &[Vect<D>]) {
        let Some(b) = self.batch else { return };
        for (p, c) in r.iter().zip(v) {
            let bin = self.bin(p);
            let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
            let (ux, uy) = (p[0] / rho, p[1] / rho);
            // (3.6): V_r = c.r_hat, V_theta = c.theta_hat.
            let vr = c[0] * ux + c[1] * uy;
            let vt = -c[0] * uy + c[1] * ux;
            let vz = if D == 3 { c[2] } else { 0.0 };
            let acc = &mut self.batches[b];
            acc.count[bin] += 1.0;
            acc.vr[bin] += vr;
            acc.vt[bin] += vt;
            acc.vz[bin] += vz;
            acc.vrr[bin] += vr * vr;
            acc.vtt[bin] += vt * vt;
            acc.vzz[bin] += vz * vz;
        }
        self.batches[b].snapshots += 1;
    }

    fn add_batches(&mut self, more: usize) {
        let total = self.batches.len() + more;
        self.batches
            .resize(total, empty_batch(self.bins * self.axial));
    }

    fn finish(self, result: &mut RunResult, _sample_time: f64) {
        result.radial = Some(RadialSums {
            r_in: self.r_in,
            r_out: self.r_out,
            bins: self.bins,
            axial_bins: self.axial,
            length: self.length,
            sector: self.sector,
            batches: self.batches,
        });
    }
}
