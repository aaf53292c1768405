//! Checkpointed runs (issue 21): a run stopped right after a seeded choice of checkpoints and
//! resumed each time, over and over, must end with the same result, byte for byte once
//! serialised, as the run never interrupted, in every scene and probe combination below
//! (periodic channel with gravity, spectrum, frames and intervals; annulus with thermal walls,
//! which draw random numbers; a dense box on neighbour lists; a cylinder quadrant with its
//! rotating seams). A truncated or damaged newest checkpoint falls back to the one before, and
//! with every checkpoint damaged the run starts afresh; the result is the same each time.

mod common;

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use common::scratch;
use grainflow::observe::result::RunResult;
use grainflow::scenes::{
    run, run_checkpointed, Checkpoints, CollisionModel, Ends, Init, ObserveConfig, OuterWall,
    RunConfig, RunLength, SceneConfig, SimError, WallKind,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SEED: u64 = 11;

fn length(transient: f64, sample: f64, detect_plateau: bool) -> RunLength {
    RunLength {
        transient_cpp: transient,
        detect_plateau,
        max_transient_cpp: 2.0 * transient,
        sample_cpp: sample,
        snapshot_every_cpp: 1.0,
        batches: 4,
    }
}

fn model(e_n: f64) -> CollisionModel {
    CollisionModel {
        e_n,
        tc: 1e-9,
        dr_tol: None,
        init: Init::Random,
    }
}

fn channel() -> RunConfig {
    RunConfig {
        scene: SceneConfig::Channel2d {
            n: 300,
            width: 30.0,
            length: 60.0,
            beta_w: -0.5,
            e_w: 0.97,
            g: 0.5,
        },
        model: model(0.9),
        length: length(20.0, 40.0, true),
        observe: ObserveConfig {
            series: true,
            channel_bins: Some(8),
            spectrum: Some((8, 4)),
            collision_intervals: true,
            frames: Some(3),
            ..Default::default()
        },
        replica: 0,
    }
}

fn annulus() -> RunConfig {
    RunConfig {
        scene: SceneConfig::Annulus2d {
            n: 400,
            r_in: 8.0,
            r_out: 25.0,
            omega_in: 0.3,
            t_wall: 1.0,
            outer: OuterWall::Thermal,
            omega_out: 0.0,
            inner: WallKind::Thermal,
        },
        model: model(0.95),
        length: length(20.0, 40.0, false),
        observe: ObserveConfig {
            series: true,
            radial_bins: Some(6),
            ..Default::default()
        },
        replica: 0,
    }
}

fn dense_box() -> RunConfig {
    RunConfig {
        scene: SceneConfig::Box {
            dim: 3,
            n: 500,
            nu: 0.45,
        },
        model: CollisionModel {
            init: Init::Lattice,
            ..model(1.0)
        },
        length: length(12.0, 40.0, false),
        observe: ObserveConfig {
            collision_intervals: true,
            ..Default::default()
        },
        replica: 0,
    }
}

fn quadrant() -> RunConfig {
    RunConfig {
        scene: SceneConfig::Cylinder3d {
            n: 400,
            r_in: 6.0,
            r_out: 12.0,
            length: 8.0,
            omega_in: 0.2,
            t_wall: 1.0,
            ends: Ends::Periodic,
            quadrant: true,
            omega_out: 0.0,
            inner: WallKind::Thermal,
            outer: WallKind::Thermal,
        },
        model: model(0.95),
        length: length(12.0, 40.0, false),
        observe: ObserveConfig {
            radial_bins: Some(5),
            ..Default::default()
        },
        replica: 0,
    }
}

/// The result as the cache stores it, timings (which can never match) left out.
fn bytes(mut r: RunResult) -> String {
    r.counters.cpu_seconds = 0.0;
    r.counters.collisions_per_second = 0.0;
    ron::ser::to_string_pretty(&r, ron::ser::PrettyConfig::new()).expect("serialises")
}

/// Run `cfg` with a checkpoint every `every` collisions per particle under `stem`, stopped
/// right after checkpoint `stop_at` (never, for `None`); also returns the last checkpoint
/// written.
fn attempt(
    cfg: &RunConfig,
    stem: &Path,
    stop_at: Option<u64>,
) -> (Result<RunResult, SimError>, u64) {
    let last = AtomicU64::new(0);
    let after = |k: u64| {
        last.store(k, Ordering::Relaxed);
        Some(k) != stop_at
    };
    let ck = Checkpoints {
        stem,
        every_cpp: 1.0,
        after: Some(&after),
    };
    let r = run_checkpointed(cfg, SEED, &|_| {}, Some(ck));
    (r, last.load(Ordering::Relaxed))
}

fn checkpoint_files(stem: &Path) -> Vec<u64> {
    let ck = Checkpoints {
        stem,
        every_cpp: 1.0,
        after: None,
    };
    let mut k: Vec<u64> = ck.existing().into_iter().map(|(k, _)| k).collect();
    k.sort();
    k
}

/// Stop `cfg` after seeded checkpoints, resume, and so on until it completes; the result
/// must equal the uninterrupted one, and the run must have been stopped at least 3 times.
fn resumes_identically(name: &str, cfg: RunConfig) {
    let reference = bytes(run(&cfg, SEED, &|_| {}).expect("uninterrupted run"));
    let dir = scratch(name);
    let stem = dir.join("run");
    // With checkpoints but no stop, the result is the same and shows how many are written.
    let (whole, written) = attempt(&cfg, &stem, None);
    assert_eq!(bytes(whole.expect("checkpointed run")), reference);
    assert!(
        written >= 6,
        "{name}: only {written} checkpoints in the run"
    );
    assert_eq!(
        checkpoint_files(&stem),
        vec![written - 1, written],
        "{name}: the last two checkpoints are kept"
    );
    std::fs::remove_dir_all(&dir).expect("clean");
    std::fs::create_dir_all(&dir).expect("scratch folder");

    let mut rng = ChaCha8Rng::seed_from_u64(name.len() as u64);
    let (mut stops, mut at) = (0, 0);
    let result = loop {
        let stop = at + rng.random_range(1..=written / 3);
        match attempt(&cfg, &stem, Some(stop)) {
            (Ok(r), _) => break r,
            (Err(SimError::Interrupted { checkpoint }), _) => {
                assert_eq!(checkpoint, stop);
                stops += 1;
                at = stop;
            }
            (Err(e), _) => panic!("{name}: {e}"),
        }
    };
    assert!(stops >= 3, "{name}: stopped only {stops} times");
    assert_eq!(bytes(result), reference, "{name}: resumed result differs");
}

#[test]
fn channel_with_spectrum_and_frames_resumes_identically() {
    resumes_identically("ckpt-channel", channel());
}

#[test]
fn annulus_with_thermal_walls_resumes_identically() {
    resumes_identically("ckpt-annulus", annulus());
}

#[test]
fn dense_box_on_neighbour_lists_resumes_identically() {
    resumes_identically("ckpt-box", dense_box());
}

#[test]
fn cylinder_quadrant_resumes_identically() {
    resumes_identically("ckpt-quadrant", quadrant());
}

/// A truncated newest checkpoint is detected and the run resumes from the one before; with
/// both damaged (one byte changed in the older) it starts from the beginning. Both give the
/// uninterrupted result.
#[test]
fn damaged_checkpoints_fall_back_to_the_previous_one_or_the_start() {
    let cfg = annulus();
    let reference = bytes(run(&cfg, SEED, &|_| {}).expect("uninterrupted run"));
    let dir = scratch("ckpt-damaged");
    let stem = dir.join("run");
    for damage_both in [false, true] {
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch folder");
        let (r, _) = attempt(&cfg, &stem, Some(4));
        assert!(matches!(r, Err(SimError::Interrupted { checkpoint: 4 })));
        assert_eq!(checkpoint_files(&stem), vec![3, 4]);
        let newest = dir.join("run.ckpt.4");
        let text = std::fs::read(&newest).expect("checkpoint 4");
        std::fs::write(&newest, &text[..text.len() / 2]).expect("truncate");
        if damage_both {
            let older = dir.join("run.ckpt.3");
            let mut text = std::fs::read(&older).expect("checkpoint 3");
            let k = text.len() - 10;
            text[k] = if text[k] == b'1' { b'2' } else { b'1' };
            std::fs::write(&older, text).expect("damage");
        }
        // Resumed from checkpoint 3 the run writes 4 again; from the start, 1 first.
        let first = AtomicU64::new(0);
        let after = |k: u64| {
            let _ = first.compare_exchange(0, k, Ordering::Relaxed, Ordering::Relaxed);
            true
        };
        let ck = Checkpoints {
            stem: &stem,
            every_cpp: 1.0,
            after: Some(&after),
        };
        let r = run_checkpointed(&cfg, SEED, &|_| {}, Some(ck)).expect("resumed run");
        assert_eq!(bytes(r), reference, "damage_both = {damage_both}");
        let expected_first = if damage_both { 1 } else { 4 };
        assert_eq!(first.load(Ordering::Relaxed), expected_first);
    }
}
