//! A probe is an observer that also samples snapshots; the run driver switches it between the
//! transient (no batch: nothing recorded) and the sampling batches.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::engine::{Observer, Vect};
use crate::observe::result::RunResult;

/// Serialisable whole: a checkpoint holds every accumulator.
pub trait Probe<const D: usize>: Observer<D> + Serialize + DeserializeOwned {
    /// Batch now being sampled, or `None` during the transient.
    fn set_batch(&mut self, batch: Option<usize>);
    /// A snapshot with every particle at the same time.
    fn snapshot(&mut self, r: &[Vect<D>], v: &[Vect<D>]);
    /// Append `more` empty batches after the existing ones (a continued run samples further
    /// windows of the same batch count).
    fn add_batches(&mut self, more: usize);
    /// Move the accumulated sums into the result.
    fn finish(self, result: &mut RunResult, sample_time: f64);
}

/// Two probes side by side.
#[derive(Serialize, Deserialize)]
pub struct Both<A, B>(pub A, pub B);

impl<const D: usize, A: Observer<D>, B: Observer<D>> Observer<D> for Both<A, B> {
    #[inline(always)]
    fn pair(
        &mut self,
        t: f64,
        i: usize,
        j: usize,
        ri: &Vect<D>,
        rij: &Vect<D>,
        dv: &Vect<D>,
        e: f64,
        interval: f64,
    ) {
        self.0.pair(t, i, j, ri, rij, dv, e, interval);
        self.1.pair(t, i, j, ri, rij, dv, e, interval);
    }

    #[inline(always)]
    fn wall(&mut self, t: f64, i: usize, wall: u8, r: &Vect<D>, before: &Vect<D>, after: &Vect<D>) {
        self.0.wall(t, i, wall, r, before, after);
        self.1.wall(t, i, wall, r, before, after);
    }
}

impl<const D: usize, A: Probe<D>, B: Probe<D>> Probe<D> for Both<A, B> {
    fn set_batch(&mut self, batch: Option<usize>) {
        self.0.set_batch(batch);
        self.1.set_batch(batch);
    }

    fn snapshot(&mut self, r: &[Vect<D>], v: &[Vect<D>]) {
        self.0.snapshot(r, v);
        self.1.snapshot(r, v);
    }

    fn add_batches(&mut self, more: usize) {
        self.0.add_batches(more);
        self.1.add_batches(more);
    }

    fn finish(self, result: &mut RunResult, sample_time: f64) {
        self.0.finish(result, sample_time);
        self.1.finish(result, sample_time);
    }
}

/// Records nothing.
#[derive(Serialize, Deserialize)]
pub struct NoProbe;

impl<const D: usize> Observer<D> for NoProbe {}

impl<const D: usize> Probe<D> for NoProbe {
    fn set_batch(&mut self, _: Option<usize>) {}
    fn snapshot(&mut self, _: &[Vect<D>], _: &[Vect<D>]) {}
    fn add_batches(&mut self, _: usize) {}
    fn finish(self, _: &mut RunResult, _: f64) {}
}

/// An optional probe: `None` records nothing.
impl<const D: usize, P: Observer<D>> Observer<D> for Option<P> {
    #[inline(always)]
    fn pair(
        &mut self,
        t: f64,
        i: usize,
        j: usize,
        ri: &Vect<D>,
        rij: &Vect<D>,
        dv: &Vect<D>,
        e: f64,
        interval: f64,
    ) {
        if let Some(p) = self {
            p.pair(t, i, j, ri, rij, dv, e, interval);
        }
    }

    #[inline(always)]
    fn wall(&mut self, t: f64, i: usize, wall: u8, r: &Vect<D>, before: &Vect<D>, after: &Vect<D>) {
        if let Some(p) = self {
            p.wall(t, i, wall, r, before, after);
        }
    }
}

impl<const D: usize, P: Probe<D>> Probe<D> for Option<P> {
    fn set_batch(&mut self, batch: Option<usize>) {
        if let Some(p) = self {
            p.set_batch(batch);
        }
    }

    fn snapshot(&mut self, r: &[Vect<D>], v: &[Vect<D>]) {
        if let Some(p) = self {
            p.snapshot(r, v);
        }
    }

    fn add_batches(&mut self, more: usize) {
        if let Some(p) = self {
            p.add_batches(more);
        }
    }

    fn finish(self, result: &mut RunResult, sample_time: f64) {
        if let Some(p) = self {
            p.finish(result, sample_time);
        }
    }
}
