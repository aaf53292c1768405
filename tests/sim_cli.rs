//! The `grainflow sim` command-line contract (issue 2): one JSON object with the agreed keys
//! for every scene, the quadrant domain, and a one-line exit-2 error naming the option for
//! bad arguments or impossible states.

use std::process::{Command, Output};

fn sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainflow"))
        .arg("sim")
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = sim(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

const KEYS: [&str; 13] = [
    "collisions",
    "events",
    "wall_collisions",
    "cpu_seconds",
    "collisions_per_second",
    "temperature",
    "temperature_final",
    "pressure_z",
    "overlaps",
    "energy_drift",
    "min_collision_interval",
    "tc_activations",
    "n",
];

/// Every scene answers with every contract key; the elastic box reports an energy drift at
/// round-off and a compressibility factor, the others null where the quantity is undefined.
#[test]
fn every_scene_prints_the_contract_keys() {
    let runs: [&[&str]; 4] = [
        &["box", "--dim", "2", "--n", "400", "--nu", "0.3", "--series"],
        &[
            "channel2d",
            "--width",
            "20",
            "--length",
            "40",
            "--n",
            "100",
            "--beta-w",
            "-0.9",
        ],
        &[
            "annulus2d",
            "--r-in",
            "10",
            "--r-out",
            "20",
            "--nu",
            "0.2",
            "--omega-in",
            "0.5",
        ],
        &[
            "cylinder3d",
            "--r-in",
            "10",
            "--r-out",
            "15",
            "--length",
            "10",
            "--nu",
            "0.2",
            "--quadrant",
        ],
    ];
    for args in runs {
        let mut all = args.to_vec();
        all.extend(["--collisions-per-particle", "20", "--seed", "3", "--json"]);
        let v = json(&all);
        for k in KEYS {
            assert!(v.get(k).is_some(), "{args:?}: no `{k}` in {v}");
        }
        assert_eq!(v["overlaps"], 0, "{args:?}");
        assert!(v["collisions"].as_u64().unwrap() > 0, "{args:?}");
    }
    let b = json(&[
        "box",
        "--dim",
        "2",
        "--n",
        "400",
        "--nu",
        "0.3",
        "--series",
        "--collisions-per-particle",
        "20",
        "--json",
    ]);
    assert!(b["energy_drift"].as_f64().unwrap() < 1e-10);
    assert!(b["pressure_z"].as_f64().unwrap() > 1.0);
    assert!(
        b["series"]["t"].as_array().unwrap().len()
            == b["series"]["temperature"].as_array().unwrap().len()
    );
}

/// Bad arguments and impossible states: exit 2, one line, the option named.
#[test]
fn bad_arguments_name_the_option() {
    let cases: [(&[&str], &str); 12] = [
        (&["box", "--quadrant"], "--quadrant"),
        (&["channel2d", "--n", "10", "--beta-w", "-3"], "beta_w"),
        (&["channel2d", "--n", "10", "--length", "3"], "length"),
        (&["box", "--e-n", "1.5"], "e_n"),
        (&["box", "--dim", "3", "--n", "1000", "--nu", "0.7"], "nu"),
        // Inverted or touching radii: named as options, not as the N = 0 that --nu derives
        // from the (negative) area between them, and likewise with --n given.
        (&["annulus2d", "--r-in", "10", "--r-out", "5"], "--r-out"),
        (
            &["annulus2d", "--r-in", "10", "--r-out", "10.5", "--n", "50"],
            "--r-out",
        ),
        (&["cylinder3d", "--r-in", "10", "--r-out", "5"], "--r-out"),
        (&["cylinder3d", "--r-in", "0", "--n", "50"], "--r-in"),
        // A rough wall's beta_w outside [-1, 1], named by the wall it belongs to.
        (
            &[
                "annulus2d",
                "--n",
                "50",
                "--inner",
                "rough",
                "--beta-w",
                "1.5",
            ],
            "inner",
        ),
        (
            &["cylinder3d", "--n", "50", "--outer", "rough", "--beta-w=-2"],
            "outer",
        ),
        // A negative length gives N = 0 too; the length is reported.
        (&["channel2d", "--nu", "0.2", "--length=-3"], "length"),
    ];
    for (args, needle) in cases {
        let out = sim(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected `{needle}` in {err}"
        );
        assert_eq!(
            err.lines().filter(|l| !l.trim().is_empty()).count(),
            1,
            "{err}"
        );
        assert!(!err.contains("panicked"));
    }
}

/// Rough and rotating walls from the command line: both cylinders turning, the outer one
/// rough, in the annulus and the quadrant cylinder with reflecting ends. The output carries the torques on
/// both cylinders with their errors and the energy and angular-momentum books, which close to
/// round-off (1e-9 of what moved: a wall whose exchange went unrecorded would leave a residual
/// of order one).
#[test]
fn rough_rotating_walls_report_torques_and_closed_books() {
    let runs: [&[&str]; 2] = [
        &[
            "annulus2d",
            "--r-in",
            "5",
            "--r-out",
            "12",
            "--n",
            "60",
            "--e-n",
            "0.8",
            "--outer",
            "rough",
            "--beta-w",
            "0.5",
            "--omega-out=-0.05",
            "--collisions-per-particle",
            "40",
        ],
        &[
            "cylinder3d",
            "--r-in",
            "5",
            "--r-out",
            "10",
            "--length",
            "6",
            "--quadrant",
            "--n",
            "80",
            "--outer",
            "rough",
            "--beta-w",
            "0.3",
            "--omega-out",
            "0.05",
            "--ends",
            "reflecting",
            "--collisions-per-particle",
            "40",
        ],
    ];
    for args in runs {
        let v = json(args);
        for key in [
            "torque_inner",
            "torque_inner_stderr",
            "torque_outer",
            "torque_outer_stderr",
        ] {
            assert!(
                v[key].as_f64().is_some_and(f64::is_finite),
                "{args:?}: {key} = {}",
                v[key]
            );
        }
        for key in ["energy_books_residual", "angular_books_residual"] {
            let r = v[key].as_f64().unwrap_or(f64::NAN);
            assert!(r.abs() < 1e-9, "{args:?}: {key} = {r}");
        }
    }
}

/// `--help` describes the wall options.
#[test]
fn help_describes_the_wall_options() {
    let out = sim(&["--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for option in ["--omega-out", "--inner", "--outer", "rough", "--beta-w"] {
        assert!(text.contains(option), "--help lacks {option}");
    }
}
