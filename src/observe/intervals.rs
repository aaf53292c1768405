//! Distribution of collision intervals (the thesis's collision times, Figs 3.10-3.11, (3.33)):
//! the shorter of the two partners' times since their previous collision, log-binned, and the
//! series of the shortest interval in each block of N consecutive pair collisions.

use super::probe::Probe;
use super::result::{IntervalHistogram, RunResult};
use crate::engine::{Observer, Vect};

#[derive(serde::Serialize, serde::Deserialize)]
pub struct IntervalProbe {
    active: bool,
    hist: IntervalHistogram,
    /// Collisions so far in the current block, and its shortest interval.
    in_block: u64,
    block_min: f64,
}

impl IntervalProbe {
    /// 10 bins per decade from 1e-16 over 20 decades; blocks of `n` collisions (one per
    /// particle of an `n`-particle system).
    pub fn new(n: usize) -> Self {
        IntervalProbe {
            active: false,
            hist: IntervalHistogram {
                log10_min: -16.0,
                per_decade: 10,
                counts: vec![0; 200],
                sum: 0.0,
                sum_sq: 0.0,
                n: 0,
                block: n.max(1) as u64,
                block_min: Vec::new(),
            },
            in_block: 0,
            block_min: f64::INFINITY,
        }
    }
}

impl<const D: usize> Observer<D> for IntervalProbe {
    #[inline(always)]
    fn pair(
        &mut self,
        _t: f64,
        _i: usize,
        _j: usize,
        _ri: &Vect<D>,
        _rij: &Vect<D>,
        _dv: &Vect<D>,
        _e: f64,
        interval: f64,
    ) {
        if !self.active || !interval.is_finite() {
            return;
        }
        let h = &mut self.hist;
        let k = ((interval.max(1e-300).log10() - h.log10_min) * h.per_decade as f64).floor();
        let k = (k.max(0.0) as usize).min(h.counts.len() - 1);
        h.counts[k] += 1;
        h.sum += interval;
        h.sum_sq += interval * interval;
        h.n += 1;
        self.block_min = self.block_min.min(interval);
        self.in_block += 1;
        if self.in_block == h.block {
            h.block_min.push(self.block_min);
            self.in_block = 0;
            self.block_min = f64::INFINITY;
        }
    }
}

impl<const D: usize> Probe<D> for IntervalProbe {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.active = batch.is_some();
    }
    fn snapshot(&mut self, _: &[Vect<D>], _: &[Vect<D>]) {}
    fn finish(self, result: &mut RunResult, _: f64) {
        result.intervals = Some(self.hist);
    }
}
