//! Shared helpers for the pipeline integration tests: scratch folders and a cheap,
//! deterministic fake engine.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use grainflow::observe::result::{Counters, PressureZ, RunResult, Transient};
use grainflow::scenes::{RunConfig, SceneConfig, SimError};

/// A fresh, empty folder under cargo's per-target scratch space.
pub fn scratch(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!(
        "{name}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `grainflow` binary run in `dir` with stdout and stderr piped (not terminals); fails the
/// test, with its stderr, unless it exits 0.
pub fn grainflow_ok(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Files under `dir` (recursively), sorted, with their bytes.
pub fn tree(dir: &std::path::Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

/// A cheap deterministic stand-in for `scenes::run`: Z from the reference equations plus a
/// seed-dependent wiggle well inside the error bar.
pub fn fake_run(
    cfg: &RunConfig,
    seed: u64,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<RunResult, SimError> {
    cfg.validate()?;
    for i in 0..=4 {
        progress(i as f64 / 4.0);
    }
    let n = cfg.scene.n();
    let z = match cfg.scene {
        SceneConfig::Box { dim: 2, nu, .. } => (1.0 + nu * nu / 8.0) / (1.0 - nu).powi(2),
        SceneConfig::Box { nu, .. } => (1.0 + nu + nu * nu - nu.powi(3)) / (1.0 - nu).powi(3),
        _ => 1.0,
    };
    let wiggle = (seed % 1000) as f64 / 1000.0 - 0.5;
    let stderr = 1e-4 * z;
    let collisions = (n as f64 * cfg.length.sample_cpp / 2.0) as u64;
    Ok(RunResult {
        counters: Counters {
            n,
            collisions,
            cpu_seconds: collisions as f64 * 1e-7,
            collisions_per_second: 1e7,
            ..Default::default()
        },
        transient: Transient {
            cpp: cfg.length.transient_cpp,
            time: 1.0,
            plateau_reached: true,
            plateau: None,
        },
        temperature: 1.0,
        temperature_final: 1.0,
        energy_drift: Some(0.0),
        pressure_z: Some(PressureZ {
            mean: z + wiggle * stderr,
            stderr,
            batches: vec![z; cfg.length.batches],
        }),
        series: None,
        channel: None,
        spectrum: None,
        radial: None,
        intervals: None,
        collapse: None,
        placed: None,
        frames: None,
        centre_of_mass: None,
        wall_exchange: None,
    })
}
