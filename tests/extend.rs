//! Continued runs (issue 29): a run continued by k windows of its own length and batch count
//! must give the same bytes however it is computed: all windows at once, chained window by
//! window from kept final states, resumed from checkpoints after seeded stops, and, through
//! the binary, chained, sharded or killed and rerun. The run continued by no window is the
//! run as configured: the forced re-sort at its window's end comes after its last batch.
//! Damaged, missing or foreign final states fail with a clear error and write nothing.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use common::{scratch, tree};
use grainflow::observe::result::RunResult;
use grainflow::scenes::{
    run, run_continued, Checkpoints, CollisionModel, Continuation, Init, ObserveConfig, OuterWall,
    RunConfig, RunLength, SceneConfig, SimError,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SEED: u64 = 29;

fn length(transient: f64, sample: f64) -> RunLength {
    RunLength {
        transient_cpp: transient,
        detect_plateau: false,
        max_transient_cpp: transient,
        sample_cpp: sample,
        snapshot_every_cpp: 1.0,
        batches: 4,
    }
}

fn model(e_n: f64, init: Init) -> CollisionModel {
    CollisionModel {
        e_n,
        tc: 1e-9,
        dr_tol: None,
        init,
    }
}

/// A dense 3D box on neighbour lists (the virial probe and interval histogram).
fn dense_box() -> RunConfig {
    RunConfig {
        scene: SceneConfig::Box {
            dim: 3,
            n: 500,
            nu: 0.45,
        },
        model: model(1.0, Init::Lattice),
        length: length(10.0, 16.0),
        observe: ObserveConfig {
            collision_intervals: true,
            ..Default::default()
        },
        replica: 0,
    }
}

/// An annulus with thermal walls, which draw random numbers, and frames.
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
            inner: OuterWall::Thermal,
        },
        model: model(0.95, Init::Random),
        length: length(10.0, 16.0),
        observe: ObserveConfig {
            series: true,
            radial_bins: Some(6),
            frames: Some(2),
            ..Default::default()
        },
        replica: 0,
    }
}

/// A channel with gravity, profiles and the spectrum.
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
        model: model(0.9, Init::Random),
        length: length(10.0, 16.0),
        observe: ObserveConfig {
            series: true,
            channel_bins: Some(8),
            spectrum: Some((8, 4)),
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

/// `cfg` continued by `extensions` windows, from `start`, keeping its final state at `keep`.
fn continued(
    cfg: &RunConfig,
    extensions: usize,
    start: Option<&Path>,
    keep: Option<&Path>,
) -> Result<RunResult, SimError> {
    let c = Continuation {
        extensions,
        start,
        keep,
    };
    run_continued(cfg, SEED, &|_| {}, None, c)
}

/// Batches in a result, whichever probe recorded them.
fn batches(r: &RunResult) -> usize {
    r.pressure_z
        .as_ref()
        .map(|z| z.batches.len())
        .or(r.radial.as_ref().map(|s| s.batches.len()))
        .or(r.channel.as_ref().map(|s| s.batches.len()))
        .expect("a batched probe")
}

/// At once, chained and resumed after stops give the same bytes; returns the final state's
/// size per particle.
fn continues_identically(name: &str, cfg: RunConfig) -> f64 {
    let dir = scratch(name);
    let f = |k: usize| dir.join(format!("final.{k}"));
    // The run as configured, keeping its final state, is the plain run.
    let base = continued(&cfg, 0, None, Some(&f(0))).expect("base run");
    assert_eq!(
        bytes(base.clone()),
        bytes(run(&cfg, SEED, &|_| {}).expect("plain run")),
        "{name}: keeping a final state changed the run"
    );
    let at_once = continued(&cfg, 2, None, Some(&dir.join("at-once"))).expect("at once");
    assert_eq!(
        batches(&at_once),
        3 * batches(&base),
        "{name}: merged batches"
    );
    let one = continued(&cfg, 1, Some(&f(0)), Some(&f(1))).expect("first continuation");
    assert_eq!(
        bytes(one),
        bytes(continued(&cfg, 1, None, None).expect("one at once")),
        "{name}: one continuation, chained against at once"
    );
    let chained = continued(&cfg, 2, Some(&f(1)), Some(&f(2))).expect("second continuation");
    assert_eq!(
        bytes(chained),
        bytes(at_once.clone()),
        "{name}: chained against at once"
    );
    assert_eq!(
        std::fs::read(f(2)).expect("final state"),
        std::fs::read(dir.join("at-once")).expect("final state"),
        "{name}: final states differ"
    );
    // From the base's final state straight to two windows more, stopped at seeded
    // checkpoints and resumed until done.
    let stem = dir.join("ckpt");
    let mut rng = ChaCha8Rng::seed_from_u64(name.len() as u64);
    let (mut stops, mut at) = (0, 0);
    let resumed = loop {
        let stop = at + rng.random_range(1..=3);
        let after = |k: u64| k != stop;
        let ck = Checkpoints {
            stem: &stem,
            every_cpp: 1.0,
            after: Some(&after),
        };
        let c = Continuation {
            extensions: 2,
            start: Some(&f(0)),
            keep: None,
        };
        match run_continued(&cfg, SEED, &|_| {}, Some(ck), c) {
            Ok(r) => break r,
            Err(SimError::Interrupted { checkpoint }) => {
                stops += 1;
                at = checkpoint;
            }
            Err(e) => panic!("{name}: {e}"),
        }
    };
    assert!(stops >= 3, "{name}: stopped only {stops} times");
    assert_eq!(bytes(resumed), bytes(at_once), "{name}: resumed differs");
    let size = std::fs::metadata(f(0)).expect("final state").len() as f64;
    size / cfg.scene.n() as f64
}

#[test]
fn dense_box_continues_identically() {
    let per_particle = continues_identically("ext-box", dense_box());
    // The 3D state: 10 numbers per particle in RON (positions, velocities, clock, event
    // times) plus counters, ids, three cell coordinates and a neighbour list of ~13 entries.
    eprintln!("3D box final state: {per_particle:.0} bytes per particle");
    assert!(
        (150.0..700.0).contains(&per_particle),
        "{per_particle} bytes per particle"
    );
}

#[test]
fn annulus_continues_identically() {
    let per_particle = continues_identically("ext-annulus", annulus());
    eprintln!("2D annulus final state: {per_particle:.0} bytes per particle");
    assert!(
        (100.0..500.0).contains(&per_particle),
        "{per_particle} bytes per particle"
    );
}

#[test]
fn channel_continues_identically() {
    continues_identically("ext-channel", channel());
}

/// A final state that is missing, truncated, from another run or past the windows asked for
/// fails the run with [`SimError::FinalState`] naming the file, and keeps no final state.
#[test]
fn bad_final_states_fail_clearly() {
    let cfg = annulus();
    let dir = scratch("ext-bad");
    let good = dir.join("good");
    continued(&cfg, 1, None, Some(&good)).expect("run");
    let text = std::fs::read(&good).expect("final state");
    let truncated = dir.join("truncated");
    std::fs::write(&truncated, &text[..text.len() / 2]).expect("write");
    let cases: [(&str, PathBuf, usize); 3] = [
        ("No such file", dir.join("missing"), 2),
        ("checksum", truncated, 2),
        ("sampling windows", good.clone(), 0),
    ];
    for (why, path, extensions) in cases {
        let keep = dir.join("kept");
        match continued(&cfg, extensions, Some(&path), Some(&keep)) {
            Err(e @ SimError::FinalState { .. }) => {
                let msg = e.to_string();
                assert!(
                    msg.contains(&path.display().to_string()) && msg.contains(why),
                    "{msg}"
                );
            }
            other => panic!("{why}: {:?}", other.map(|_| ())),
        }
        assert!(!keep.exists(), "{why}: a final state was kept");
    }
    let other_seed = run_continued(
        &cfg,
        SEED + 1,
        &|_| {},
        None,
        Continuation {
            extensions: 2,
            start: Some(&good),
            keep: None,
        },
    );
    assert!(
        matches!(&other_seed, Err(SimError::FinalState { why, .. }) if why.contains("another run")),
        "{:?}",
        other_seed.map(|_| ())
    );
}

/// `grainflow run box_eos --profile ci` in `dir` with `args` added.
fn grainflow(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_grainflow"));
    c.args([
        "run",
        "box_eos",
        "--profile",
        "ci",
        "--results",
        "res",
        "--quiet",
    ])
    .args(args)
    .current_dir(dir)
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    c
}

fn ok(dir: &Path, args: &[&str]) {
    let out = grainflow(dir, args).output().expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The continued run files (`*.ext<k>.ron`) and final states under `dir`, by name.
fn extended_files(dir: &Path, k: usize) -> Vec<(PathBuf, Vec<u8>)> {
    let run = format!(".ext{k}.ron");
    tree(&dir.join("res/runs"))
        .into_iter()
        .filter(|(name, _)| {
            let name = name.to_string_lossy();
            !name.starts_with(".tmp-") && (name.ends_with(&run) || name.ends_with(".final"))
        })
        .collect()
}

/// Through the binary: continued at once from an empty cache, chained after the base run,
/// sharded, and killed and rerun, the continued run files and final states are the same.
#[test]
fn grainflow_run_extend_gives_the_same_files_however_computed() {
    let at_once = scratch("ext-cli-once");
    ok(&at_once, &["--extend", "2", "--checkpoint-every", "0"]);
    let reference = extended_files(&at_once, 2);
    assert_eq!(
        reference
            .iter()
            .filter(|(n, _)| n.to_string_lossy().ends_with(".final"))
            .count(),
        7,
        "one final state per box_eos run, the older ones dropped"
    );

    let chained = scratch("ext-cli-chained");
    ok(&chained, &[]);
    ok(&chained, &["--extend", "1"]);
    ok(&chained, &["--extend", "2"]);
    assert_eq!(extended_files(&chained, 2), reference, "chained");

    let sharded = scratch("ext-cli-sharded");
    ok(&sharded, &[]);
    ok(&sharded, &["--extend", "2", "--shard", "1/2"]);
    ok(&sharded, &["--extend", "2", "--shard", "2/2"]);
    assert_eq!(extended_files(&sharded, 2), reference, "sharded");

    // Killed a seeded number of new checkpoints after each start, until it finishes.
    let killed = scratch("ext-cli-killed");
    ok(&killed, &[]);
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let deadline = Instant::now() + Duration::from_secs(300);
    let mut kills = 0;
    let checkpoints = |dir: &Path| -> Vec<String> {
        std::fs::read_dir(dir.join("res/runs"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".ckpt.") && !n.starts_with(".tmp-"))
            .collect()
    };
    loop {
        assert!(
            Instant::now() < deadline,
            "no completion after {kills} kills"
        );
        let wait_for = rng.random_range(1..=3);
        let mut seen = checkpoints(&killed);
        let fresh = AtomicU64::new(0);
        let mut child = grainflow(
            &killed,
            &["--extend", "2", "--jobs", "1", "--checkpoint-every", "1"],
        )
        .spawn()
        .expect("the binary runs");
        let finished = loop {
            if let Some(status) = child.try_wait().expect("waiting") {
                assert!(status.success(), "grainflow run failed: {status}");
                break true;
            }
            for name in checkpoints(&killed) {
                if !seen.contains(&name) {
                    seen.push(name);
                    fresh.fetch_add(1, Ordering::Relaxed);
                }
            }
            if fresh.load(Ordering::Relaxed) >= wait_for {
                child.kill().expect("SIGKILL");
                child.wait().expect("reaped");
                kills += 1;
                break false;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        if finished {
            break;
        }
    }
    assert!(kills >= 3, "killed only {kills} times");
    assert_eq!(extended_files(&killed, 2), reference, "killed and rerun");
}

/// `grainflow report --extend K` and `grainflow show --extend K` judge the continued runs:
/// the report computes them (so `run --extend` afterwards computes nothing more), says so in
/// its header, and `show` reads the same continued runs from the cache, whose box_eos costs
/// count the continuation's collisions, more than the base runs' alone.
#[test]
fn report_and_show_read_the_continued_runs() {
    let dir = scratch("ext-cli-report");
    let bin = env!("CARGO_BIN_EXE_grainflow");
    let run = |args: &[&str]| {
        let out = Command::new(bin)
            .args(args)
            .current_dir(&dir)
            .output()
            .expect("the binary runs");
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let common = ["--profile", "ci", "--results", "res", "--quiet"];
    run(&[&["run", "box_eos"][..], &common[..]].concat());
    let report = [
        &["report", "box_eos", "--out", "out", "--extend", "1"][..],
        &common[..],
    ]
    .concat();
    run(&report);
    let md = std::fs::read_to_string(dir.join("out/REPORT.md")).expect("REPORT.md");
    assert!(md.contains("`--extend 1`"), "{}", &md[..md.len().min(600)]);
    assert!(!extended_files(&dir, 1).is_empty(), "continued runs stored");
    let cost = |out: &str| -> u64 {
        let line = out
            .lines()
            .find(|l| l.starts_with("cost:"))
            .expect("cost line");
        line.split_whitespace().nth(3).unwrap().parse().unwrap()
    };
    let show = |k: &str| run(&[&["show", "box_eos", "--extend", k][..], &common[..4]].concat());
    let (base, extended) = (show("0"), show("1"));
    assert!(
        cost(&extended) > cost(&base),
        "continued {} against base {}",
        cost(&extended),
        cost(&base)
    );
}

/// `--extend` with an unknown stage is a usage error (exit 2) naming it; a damaged final
/// state fails its run (exit 1) naming the file, and no continued run file is written.
#[test]
fn grainflow_run_extend_rejects_bad_input() {
    let dir = scratch("ext-cli-bad");
    let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .args(["run", "no_such_stage", "--profile", "ci", "--extend", "1"])
        .current_dir(&dir)
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown stage `no_such_stage`"));
    assert!(tree(&dir).is_empty(), "files written");

    ok(&dir, &[]);
    let finals: Vec<PathBuf> = tree(&dir.join("res/runs"))
        .into_iter()
        .map(|(n, _)| dir.join("res/runs").join(n))
        .filter(|p| p.to_string_lossy().ends_with(".final"))
        .collect();
    assert_eq!(finals.len(), 7, "ci keeps a final state per run");
    let text = std::fs::read(&finals[0]).expect("final state");
    std::fs::write(&finals[0], &text[..text.len() - 40]).expect("damage");
    let out = grainflow(&dir, &["--extend", "1"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot continue from final state") && err.contains("remove the file"),
        "{err}"
    );
    assert_eq!(
        extended_files(&dir, 1)
            .iter()
            .filter(|(n, _)| n.to_string_lossy().ends_with(".ron"))
            .count(),
        6
    );
    assert!(
        finals[0].exists(),
        "the damaged file is left for the user to inspect"
    );
}
