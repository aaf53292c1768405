//! Trajectory fingerprints: one small run of every scene and engine mode through
//! `grainflow sim --json`, its event counts and end-state observables locked bit for bit in
//! `expected/engine/`. The engine is deterministic (seeded, no thread-dependent order), so
//! any change to the physics, the event order or the round-off of a prediction changes a
//! snapshot: speed work that claims to be behaviour-neutral must leave every one unchanged,
//! and a change that is meant to alter trajectories shows here which scenes it touches.
//! There is no tolerance on purpose: the numbers are exact outputs of a fixed computation.
//! `make bless` rewrites them.

use std::path::Path;
use std::process::Command;

/// The fields of the `sim` JSON that a run's physics determines (timings left out).
const FINGERPRINT: [&str; 13] = [
    "collisions",
    "events",
    "wall_collisions",
    "cell_crossings",
    "list_rebuilds",
    "tc_activations",
    "overlaps",
    "sim_time",
    "temperature",
    "temperature_final",
    "pressure_z",
    "energy_drift",
    "min_collision_interval",
];

/// The cylinder3d runs' common geometry (10 diameters long, radii 10 and 15, inner cylinder
/// turning at 0.5), followed by `$rest`.
macro_rules! cylinder {
    ($rest:literal) => {
        concat!(
            "cylinder3d --r-in 10 --r-out 15 --length 10 --nu 0.2 --omega-in 0.5 ",
            $rest
        )
    };
}

/// Named runs (`sim` arguments), each a few tenths of a second: every scene, both box
/// prediction modes (cells; neighbour lists from nu = 0.4 in 3D), gravity, flat walls with
/// beta_w, thermal and specular walls, a rotating inner cylinder, both cylinder ends and the
/// quadrant's seams.
const RUNS: [(&str, &str); 11] = [
    (
        "box2d_cells_inelastic",
        "box --dim 2 --n 2000 --nu 0.3 --e-n 0.9",
    ),
    ("box3d_cells_elastic", "box --dim 3 --n 3000 --nu 0.2"),
    (
        "box3d_lists_inelastic",
        "box --dim 3 --n 4000 --nu 0.45 --init lattice --e-n 0.8",
    ),
    (
        "box2d_overlap_check",
        "box --dim 2 --n 1000 --nu 0.5 --init lattice --e-n 0.7 --dr-tol 1e-6",
    ),
    (
        "channel2d_rough_walls",
        "channel2d --width 20 --length 40 --n 300 --beta-w -0.9 --e-n 0.9",
    ),
    (
        "channel2d_smooth_inelastic_walls",
        "channel2d --width 10 --length 60 --n 100 --beta-w 0.95 --e-w 0.9 --e-n 0.8",
    ),
    (
        "annulus2d_thermal",
        "annulus2d --r-in 10 --r-out 20 --nu 0.2 --omega-in 0.5 --e-n 0.9",
    ),
    (
        "annulus2d_minguito_meerson",
        "annulus2d --r-in 10 --r-out 20 --nu 0.3 --omega-in 0 --outer specular --e-n 0.9",
    ),
    (
        "cylinder3d_periodic",
        cylinder!("--ends periodic --e-n 0.9"),
    ),
    (
        "cylinder3d_reflecting",
        cylinder!("--ends reflecting --e-n 0.9"),
    ),
    (
        "cylinder3d_quadrant",
        cylinder!("--ends periodic --quadrant"),
    ),
];

fn fingerprint(args: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .arg("sim")
        .args(args.split_whitespace())
        .args(["--collisions-per-particle", "30", "--seed", "11", "--json"])
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let all: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let mut kept = serde_json::Map::new();
    for key in FINGERPRINT {
        let value = all.get(key).unwrap_or_else(|| panic!("{args}: no `{key}`"));
        kept.insert(key.to_owned(), value.clone());
    }
    serde_json::Value::Object(kept)
}

/// Every run's fingerprint equals its snapshot, and no run overlaps (the default pair rule
/// never lets pairs interpenetrate; the `--dr-tol` run counts the thesis's check (3.32)).
#[test]
fn every_scene_reproduces_its_trajectory_fingerprint() {
    let expected = Path::new(env!("CARGO_MANIFEST_DIR")).join("expected/engine");
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(&expected);
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    settings.bind(|| {
        for (name, args) in RUNS {
            let f = fingerprint(args);
            assert_eq!(f["overlaps"], 0, "{name}");
            assert!(f["collisions"].as_u64().unwrap() > 0, "{name}");
            insta::assert_snapshot!(name, serde_json::to_string_pretty(&f).unwrap());
        }
    });
}
