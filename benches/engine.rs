//! Criterion benchmark of the event loop (issue 2): pair collisions per second on small,
//! fixed, equilibrated periodic boxes of elastic disks and spheres, the systems of
//! `grainflow bench` scaled down so that a sample takes milliseconds. Run with
//! `cargo bench --bench engine`; criterion reports the throughput in collisions per second.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use grainflow::engine::pair::PairRule;
use grainflow::engine::random::rng_from_seed;
use grainflow::engine::streaming::Free;
use grainflow::engine::walls::NoWalls;
use grainflow::engine::Sim;
use grainflow::scenes::{periodic_box, Init};
use std::time::{Duration, Instant};

/// Collisions per timed batch.
const BATCH: u64 = 20_000;

/// An elastic periodic box at packing fraction `nu`, built as the `box` scene builds it
/// (cells, or neighbour lists when dense), run for 5 collisions per particle to forget its
/// start.
fn equilibrated_box<const D: usize>(n: usize, nu: f64, init: Init) -> Sim<D, Free, NoWalls> {
    let rule = PairRule {
        e_n: 1.0,
        tc: 0.0,
        dr_tol: None,
    };
    let mut sim = periodic_box::<D>(n, nu, init, rule, &mut rng_from_seed(1)).expect("box");
    sim.run_until(f64::INFINITY, 5 * n as u64, &mut ());
    sim
}

/// Time `iters` batches of [`BATCH`] collisions, continuing the same trajectory.
fn time_batches<const D: usize>(sim: &mut Sim<D, Free, NoWalls>, iters: u64) -> Duration {
    let start = Instant::now();
    for _ in 0..iters {
        let target = sim.counters.collisions + BATCH;
        sim.run_until(f64::INFINITY, target, &mut ());
    }
    start.elapsed()
}

fn event_loop(c: &mut Criterion) {
    let mut group = c.benchmark_group("event_loop");
    group
        .throughput(Throughput::Elements(BATCH))
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    let mut box3 = equilibrated_box::<3>(8000, 0.2, Init::Random);
    group.bench_function(BenchmarkId::new("box3d", "N=8000 nu=0.2"), |b| {
        b.iter_custom(|iters| time_batches(&mut box3, iters))
    });
    let mut dense3 = equilibrated_box::<3>(8000, 0.49, Init::Lattice);
    group.bench_function(BenchmarkId::new("box3d", "N=8000 nu=0.49"), |b| {
        b.iter_custom(|iters| time_batches(&mut dense3, iters))
    });
    let mut box2 = equilibrated_box::<2>(8000, 0.4, Init::Random);
    group.bench_function(BenchmarkId::new("box2d", "N=8000 nu=0.4"), |b| {
        b.iter_custom(|iters| time_batches(&mut box2, iters))
    });
    group.finish();
}

criterion_group!(benches, event_loop);
criterion_main!(benches);
