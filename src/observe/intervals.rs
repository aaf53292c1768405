//! Distribution of collision intervals (the thesis's collision times, Figs 3.10-3.11, (3.33)):
//! the shorter of the two partners' times since their previous collision, log-binned, and the
//! series of the shortest interval in each block of N consecutive pair collisions. The
//! histogram is kept whole and per batch of the sampling window.

use super::probe::Probe;
use super::result::{IntervalBatch, IntervalHistogram, RunResult};
use crate::engine::{Observer, Vect};

#[derive(serde::Serialize, serde::Deserialize)]
pub struct IntervalProbe {
    /// Batch now being sampled, `None` during the transient.
    batch: Option<usize>,
    hist: IntervalHistogram,
    /// Collisions so far in the current block, and its shortest interval.
    in_block: u64,
    block_min: f64,
}

impl IntervalProbe {
    /// 10 bins per decade from 1e-16 over 20 decades; blocks of `n` collisions (one per
    /// particle of an `n`-particle system); `batches` batches.
    pub fn new(n: usize, batches: usize) -> Self {
        let bins = 200;
        IntervalProbe {
            batch: None,
            hist: IntervalHistogram {
                log10_min: -16.0,
                per_decade: 10,
                counts: vec![0; bins],
                sum: 0.0,
                sum_sq: 0.0,
                n: 0,
                block: n.max(1) as u64,
                block_min: Vec::new(),
                batches: vec![
                    IntervalBatch {
                        counts: vec![0; bins],
                        ..Default::default()
                    };
                    batches
                ],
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
        let Some(b) = self.batch else { return };
        if !interval.is_finite() {
            return;
        }
        let h = &mut self.hist;
        let k = ((interval.max(1e-300).log10() - h.log10_min) * h.per_decade as f64).floor();
        let k = (k.max(0.0) as usize).min(h.counts.len() - 1);
        h.counts[k] += 1;
        h.sum += interval;
        h.sum_sq += interval * interval;
        h.n += 1;
        let batch = &mut h.batches[b];
        batch.counts[k] += 1;
        batch.sum += interval;
        batch.sum_sq += interval * interval;
        batch.n += 1;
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
        self.batch = batch;
    }
    fn snapshot(&mut self, _: &[Vect<D>], _: &[Vect<D>]) {}
    /// A continuation's batches, empty, after the earlier windows' ones.
    fn add_batches(&mut self, more: usize) {
        let h = &mut self.hist;
        let total = h.batches.len() + more;
        let empty = IntervalBatch {
            counts: vec![0; h.counts.len()],
            ..Default::default()
        };
        h.batches.resize(total, empty);
    }
    fn finish(self, result: &mut RunResult, _: f64) {
        result.intervals = Some(self.hist);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_add_up_to_the_whole_histogram() {
        // One interval in the transient (not recorded), two in batch 0 and one in batch 1:
        // the batches' counts and sums add up to the totals exactly (integer counts; the
        // intervals are powers of 2, so their sums are exact in any order).
        let mut p = IntervalProbe::new(4, 2);
        let z = Vect::<2>::zeros();
        let hit =
            |p: &mut IntervalProbe, x: f64| Observer::<2>::pair(p, 0.0, 0, 1, &z, &z, &z, 1.0, x);
        Probe::<2>::set_batch(&mut p, None);
        hit(&mut p, 0.5);
        Probe::<2>::set_batch(&mut p, Some(0));
        hit(&mut p, 0.25);
        hit(&mut p, 0.5);
        Probe::<2>::set_batch(&mut p, Some(1));
        hit(&mut p, 0.125);
        let h = &p.hist;
        assert_eq!((h.n, h.batches[0].n, h.batches[1].n), (3, 2, 1));
        assert_eq!(h.batches[0].sum + h.batches[1].sum, h.sum);
        assert_eq!(h.counts_over(0..2).unwrap(), h.counts);
        let second = h.counts_over(1..2).unwrap();
        assert_eq!(second.iter().sum::<u64>(), 1);
        assert!(h.counts_over(0..3).is_none());
    }
}
