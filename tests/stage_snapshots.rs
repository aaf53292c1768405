//! One snapshot test per stage at the `ci` profile, all analysing one shared run cache (every
//! stage's runs are computed once, on first use, with the real engine), so one failing stage
//! does not hide the others. `expected/<id>.snap` locks, per claim part, one line
//! `C2.5 | Q max near Kn 2.5 | reproduced`: a change there is a change of verdict. The numbers
//! behind them (`expected/<id>.values.ron`) are compared within `TOLERANCE` combined standard
//! errors rather than digit by digit, so a change in round-off passes and a change in physics
//! does not. `make bless` rewrites both after a deliberate change.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use grainflow::analysis::Verdict;
use grainflow::pipeline::{self, Executed, Options, Plan, Profile, SourceState};
use grainflow::registry::{self, REGISTRY};
use serde::{Deserialize, Serialize};

/// Numbers may move by this many combined standard errors before the test fails: a change of
/// more than 4 sigma in a deterministic ci run is a change of physics, not noise (the runs are
/// seeded, so an unchanged engine reproduces them bit for bit; 4 sigma leaves room for
/// round-off-level changes such as a reordered sum).
const TOLERANCE: f64 = 4.0;

/// Relative change allowed in a number without a finite standard error (an exact count or
/// a location on a grid): none beyond round-off.
const EXACT: f64 = 1e-9;

fn shared() -> &'static (Plan, Executed) {
    static CACHE: OnceLock<(Plan, Executed)> = OnceLock::new();
    CACHE.get_or_init(|| {
        let profile = Profile::resolve("ci").unwrap();
        let plan = pipeline::plan(
            &REGISTRY,
            &registry::ids(),
            &profile,
            grainflow::cli::DEFAULT_SEED,
        )
        .unwrap();
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("stage-snapshots");
        let opts = Options {
            results_dir: dir,
            jobs: 2,
            progress: false,
            log_lines: false,
            checkpoint_every_cpp: None,
            keep_final_states: false,
        };
        let done = pipeline::execute(&plan, &grainflow::scenes::run, &opts).unwrap();
        (plan, done)
    })
}

/// One judged number: claim, part, value and standard error.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Value {
    claim: String,
    part: String,
    value: f64,
    stderr: f64,
}

/// Whether a headline is a timing (collisions per CPU second), which no two runs share and
/// so is not locked.
fn is_timing(quantity: &str) -> bool {
    quantity.contains("CPU second")
}

/// The verdict lines and numbers of a stage's verdicts.
fn lines_and_values(verdicts: &[Verdict]) -> (String, Vec<Value>) {
    let mut lines = String::new();
    let mut values = Vec::new();
    for v in verdicts {
        lines.push_str(&format!("{} | (claim) | {}\n", v.claim, v.verdict));
        if !is_timing(&v.quantity) {
            values.push(Value {
                claim: v.claim.clone(),
                part: "(claim)".into(),
                value: v.measured,
                stderr: v.error,
            });
        }
        for p in &v.parts {
            lines.push_str(&format!("{} | {} | {}\n", v.claim, p.name, p.test.outcome));
            if let Some(e) = p.test.value {
                values.push(Value {
                    claim: v.claim.clone(),
                    part: p.name.clone(),
                    value: e.value,
                    stderr: e.stderr,
                });
            }
        }
    }
    (lines, values)
}

/// Whether `new` agrees with `old` within [`TOLERANCE`] combined standard errors (or exactly,
/// for values without a finite error).
fn agrees(old: &Value, new: &Value) -> bool {
    if old.value.is_nan() || new.value.is_nan() {
        return old.value.is_nan() && new.value.is_nan();
    }
    let se = old.stderr.hypot(new.stderr);
    if se.is_finite() && se > 0.0 {
        (old.value - new.value).abs() <= TOLERANCE * se
    } else {
        (old.value - new.value).abs() <= EXACT * old.value.abs().max(1e-300)
    }
}

fn check(id: &str) {
    let (plan, done) = shared();
    let planned = plan
        .stages
        .iter()
        .find(|s| s.stage.id() == id)
        .unwrap_or_else(|| panic!("stage {id} is not registered"));
    let r = pipeline::analyse(plan, done, planned, &SourceState::current()).unwrap();
    let (lines, values) = lines_and_values(&r.verdicts);
    let expected = Path::new(env!("CARGO_MANIFEST_DIR")).join("expected");
    let values_path = expected.join(format!("{id}.values.ron"));
    let bless = std::env::var("INSTA_UPDATE").is_ok_and(|v| v == "always");
    if bless {
        let text = ron::ser::to_string_pretty(&values, ron::ser::PrettyConfig::default()).unwrap();
        std::fs::write(&values_path, text + "\n").unwrap();
    } else {
        let text = std::fs::read_to_string(&values_path)
            .unwrap_or_else(|_| panic!("{} is missing: run `make bless`", values_path.display()));
        let old: Vec<Value> = ron::from_str(&text).unwrap();
        for new in &values {
            let matching = old
                .iter()
                .find(|o| o.claim == new.claim && o.part == new.part);
            if let Some(o) = matching {
                assert!(
                    agrees(o, new),
                    "{id} {} / {}: {} ± {} moved to {} ± {} (more than {TOLERANCE} combined standard errors)",
                    new.claim,
                    new.part,
                    o.value,
                    o.stderr,
                    new.value,
                    new.stderr
                );
            }
        }
    }
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(&expected);
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    settings.bind(|| insta::assert_snapshot!(id.to_string(), lines));
}

macro_rules! stages {
    ($($id:ident),* $(,)?) => {
        $(
            #[test]
            fn $id() {
                check(stringify!($id));
            }
        )*

        /// Every registered stage has its test here, and every file in expected/ belongs to
        /// a registered stage.
        #[test]
        fn every_stage_has_a_snapshot_test_and_no_snapshot_is_orphaned() {
            let tested = [$(stringify!($id)),*];
            let ids = registry::ids();
            for id in &ids {
                assert!(tested.contains(id), "stage {id} has no snapshot test: add it to stages!");
            }
            for id in tested {
                assert!(ids.contains(&id), "snapshot test {id} names no registered stage");
            }
            let expected = Path::new(env!("CARGO_MANIFEST_DIR")).join("expected");
            for e in std::fs::read_dir(&expected).unwrap() {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                let id = name.split('.').next().unwrap_or_default().to_string();
                if name.ends_with(".snap") || name.ends_with(".values.ron") {
                    assert!(ids.contains(&id.as_str()), "expected/{name} belongs to no registered stage; delete it");
                }
            }
        }
    };
}

stages!(
    box_eos, tab2_1, fig2_04, fig2_05, fig2_06, fig2_07, fig2_08, fig2_09, fig2_10, fig2_11,
    fig2_12, fig2_13, fig2_14, fig2_15, fig2_16, fig2_17, fig2_18, fig2_19, fig2_20, stiff,
    identities, seeds, conv, fig3_06, fig3_08, fig3_09, fig3_10, fig3_11, tab3_1, fig3_12, fig3_13,
    fig3_14, tab4_1, tab4_2, tab4_3, fig4_01, fig4_02, fig4_03, fig4_04, fig4_05, fig4_06, fig4_07,
    fig4_08, fig4_09, fig4_10, fig4_11, fig4_12, fig4_13, fig4_14, fig4_15, fig4_16, fig4_17,
    fig4_18, fig4_19, fig4_20, fig4_21, fig4_22, fig4_23, fig4_24, fig4_25, fig4_26, fig4_27,
    fig4_28, fig4_29, fig4_30, fig5_02, fig5_04, fig5_05, fig5_07, fig5_08, fig5_09, fig5_10,
    fig5_11, fig5_12, fig5_13, fig5_14, fig5_15, fig5_16, fig5_17, fig5_18, fig5_19, fig5_20,
    fig5_21, fig5_22, fig5_23, fig5_24, fig5_25, fig5_26,
);

/// Error against run time (issue 30, `pipeline::prefix`): half of a box run's window keeps
/// the first half of its Z batches and their mean, and the E(t) series up to the window's
/// half; judged on prefixes, box_eos's numbers get one error per prefix, at collisions in
/// proportion to the prefix, and those errors grow as the window shrinks: for a stationary
/// series by sqrt(2) from the whole to the half. The median over its numbers must exceed 1
/// (at 5 and 10 batches one ratio scatters by about 30 %, the median of seven by less).
#[test]
fn prefixes_cut_windows_and_errors_grow_as_they_shrink() {
    let (plan, done) = shared();
    let planned = plan
        .stages
        .iter()
        .find(|s| s.stage.id() == "box_eos")
        .unwrap();
    let run = done.runs.get(&planned.hashes[0]).unwrap();
    let z = run.result.pressure_z.as_ref().unwrap();
    let half = pipeline::prefix::truncate(run, 0.5);
    let hz = half.result.pressure_z.as_ref().unwrap();
    assert_eq!(hz.batches.len(), z.batches.len() / 2);
    assert_eq!(hz.batches[..], z.batches[..z.batches.len() / 2]);
    let mean = hz.batches.iter().sum::<f64>() / hz.batches.len() as f64;
    assert!((hz.mean - mean).abs() < 1e-12 * mean.abs());
    let end = run.result.transient.cpp + 0.5 * run.config.length.sample_cpp;
    let series = half.result.series.as_ref().unwrap();
    assert!(series.cpp.last().unwrap() <= &(end * (1.0 + 1e-12)));
    assert!(series.cpp.len() < run.result.series.as_ref().unwrap().cpp.len());

    let r = pipeline::analyse(plan, done, planned, &SourceState::current()).unwrap();
    let ec = &r.error_cost;
    let fractions: Vec<f64> = ec.prefixes.iter().map(|p| p.fraction).collect();
    assert_eq!(fractions.last(), Some(&1.0), "{fractions:?}");
    assert!(fractions.len() >= 3, "{fractions:?}");
    let all = ec.prefixes.last().unwrap().collisions;
    for p in &ec.prefixes {
        assert!(
            (p.collisions - p.fraction * all).abs() < 1e-9 * all,
            "{p:?}"
        );
    }
    assert!(!ec.numbers.is_empty());
    let i = fractions.iter().position(|&f| f == 0.5).unwrap();
    let mut ratios: Vec<f64> = ec
        .numbers
        .iter()
        .filter_map(|n| Some(n.stderr[i]? / n.stderr.last().copied().flatten()?))
        .collect();
    assert!(ratios.len() >= 5, "{ratios:?}");
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    assert!(
        median > 1.0,
        "median s.e.(1/2) / s.e.(all) {median}: {ratios:?}"
    );
}

/// Rule 11's reachability harness, live at ci: every stage's trend tests record replayable
/// specs, and each replays, on the numbers it recorded, to the outcome it recorded wherever no
/// steady-state gate applied (the spec holds everything the outcome depends on; a replay that
/// differs is a recording defect). Every spec's replays on constructed ordinates are run too
/// (far inside, far outside, on the threshold): the count of those reaching both verdicts is
/// printed, and tests/reachability.rs judges the parts across ci, quick and paper's errors.
#[test]
fn every_recorded_spec_replays_to_its_recorded_outcome() {
    use grainflow::analysis::reach::PartReach;
    let (plan, done) = shared();
    let (mut specs, mut deciding, mut parts, mut mismatched) = (0, 0, 0, Vec::new());
    let (mut reported, mut without) = (0, Vec::new());
    for planned in &plan.stages {
        let r = pipeline::analyse(plan, done, planned, &SourceState::current()).unwrap();
        for v in &r.verdicts {
            for p in v.parts.iter().filter(|p| p.test.specs.is_empty()) {
                if p.test.not_judged {
                    reported += 1;
                } else {
                    without.push(format!("{} {} / {}", r.id, v.claim, p.name));
                }
            }
            for p in v.parts.iter().filter(|p| !p.test.specs.is_empty()) {
                let reach = PartReach::of(&p.test.specs, p.test.join, 1.0);
                parts += 1;
                specs += reach.specs;
                deciding += usize::from(reach.decides());
                if reach.mismatched > 0 {
                    mismatched.push(format!("{} {} / {}", r.id, v.claim, p.name));
                }
            }
        }
    }
    eprintln!("ci: {parts} parts hold {specs} specs; {deciding} parts can reach both verdicts");
    eprintln!(
        "ci: {reported} parts reported, not judged (no spec); {} other parts without a spec: {without:#?}",
        without.len()
    );
    assert!(specs > 200, "only {specs} specs recorded at ci");
    assert!(
        mismatched.is_empty(),
        "replays differ from the recorded outcome: {mismatched:#?}"
    );
}
