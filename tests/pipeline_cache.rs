//! Caching, resume, deduplication, determinism and corruption handling of the pipeline,
//! against a fake engine.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Result;
use grainflow::analysis::{key, ClaimSpec, Estimate, Keyed, Outcome, RunSet, Verdict};
use grainflow::observe::result::RunResult;
use grainflow::pipeline::{
    self, Cache, ConfigHash, Lookup, Options, Plan, Profile, Run, RunHash, SourceState, SOURCE_HASH,
};
use grainflow::pipeline::{AnyStage, Scene, StageOutput};
use grainflow::registry::{self as stages, REGISTRY};
use grainflow::scenes::{RunConfig, SimError};
use grainflow::thesis::Stage;
use serde::Deserialize;

use common::{fake_run, scratch, tree};

fn box_eos_plan(seed: u64) -> Plan {
    let stage = stages::find("box_eos").unwrap();
    pipeline::plan(
        &[stage],
        &stages::ids(),
        &Profile::resolve("ci").unwrap(),
        seed,
    )
    .unwrap()
}

fn opts(dir: &std::path::Path, jobs: usize) -> Options {
    Options {
        results_dir: dir.to_path_buf(),
        jobs,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    }
}

fn analysed_json(plan: &Plan, done: &pipeline::Executed) -> String {
    let source = SourceState::current();
    let r = pipeline::analyse(plan, done, &plan.stages[0], &source).unwrap();
    serde_json::to_string(&(&r.verdicts, &r.metrics, &r.cost)).unwrap()
}

#[test]
fn rerun_is_a_cache_hit_with_identical_analysis() {
    let dir = scratch("rerun");
    let plan = box_eos_plan(1);
    let first = pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    assert_eq!(first.computed.len(), plan.runs.len());
    let second = pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    assert!(
        second.computed.is_empty(),
        "second execution must only hit the cache"
    );
    assert_eq!(analysed_json(&plan, &first), analysed_json(&plan, &second));
    let loaded = pipeline::load_cached(&plan, &dir);
    assert_eq!(loaded.runs.len(), plan.runs.len());
}

#[test]
fn interrupted_execution_resumes_with_finished_runs() {
    let dir = scratch("resume");
    let plan = box_eos_plan(1);
    // First attempt: every run at nu >= 0.3 "dies" (as if killed before finishing).
    let dying =
        |cfg: &RunConfig, seed: u64, p: &(dyn Fn(f64) + Sync)| -> Result<RunResult, SimError> {
            if cfg.scene.nu_av() >= 0.3 {
                return Err(SimError::Collapse {
                    time: 0.0,
                    collisions: 0,
                    why: "killed".into(),
                });
            }
            fake_run(cfg, seed, p)
        };
    let first = pipeline::execute(&plan, &dying, &opts(&dir, 2)).unwrap();
    let unfinished = first.failures.len();
    assert!(unfinished > 0 && !first.runs.is_empty());
    // A kill during a write leaves only a temporary file behind; it must be ignored.
    let runs_dir = dir.join("runs");
    std::fs::write(runs_dir.join(".tmp-99999-0-partial.ron"), b"(hash: \"trunc").unwrap();

    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let counting = |cfg: &RunConfig, seed: u64, p: &(dyn Fn(f64) + Sync)| {
        CALLS.fetch_add(1, Ordering::SeqCst);
        fake_run(cfg, seed, p)
    };
    let second = pipeline::execute(&plan, &counting, &opts(&dir, 2)).unwrap();
    assert_eq!(
        CALLS.load(Ordering::SeqCst),
        unfinished,
        "only unfinished runs are recomputed"
    );
    assert_eq!(second.computed.len(), unfinished);
    assert_eq!(second.runs.len(), plan.runs.len());
    assert!(second.failures.is_empty());
}

#[test]
fn results_are_byte_identical_for_one_and_two_jobs() {
    let (a, b) = (scratch("jobs1"), scratch("jobs2"));
    let plan = box_eos_plan(7);
    let one = pipeline::execute(&plan, &fake_run, &opts(&a, 1)).unwrap();
    let two = pipeline::execute(&plan, &fake_run, &opts(&b, 2)).unwrap();
    let (ta, tb) = (tree(&a), tree(&b));
    assert_eq!(
        ta.len(),
        2 * plan.runs.len(),
        "one run file and one timing sidecar per run"
    );
    assert!(
        ta == tb,
        "result files differ between --jobs 1 and --jobs 2"
    );
    assert_eq!(analysed_json(&plan, &one), analysed_json(&plan, &two));
}

#[test]
fn seeds_depend_on_master_seed_and_configuration_only() {
    let (p1, p2) = (box_eos_plan(1), box_eos_plan(2));
    for (h, r) in &p1.runs {
        assert_eq!(r.seed, ConfigHash::of(&r.config).unwrap().seed(1));
        assert_ne!(r.seed, p2.runs[h].seed);
    }
    let seeds: std::collections::BTreeSet<u64> = p1.runs.values().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), p1.runs.len());
}

/// Different sources key a run differently (an engine edit recomputes it) but seed it the
/// same (the edit does not reseed it, so only a change in the physics moves its numbers): a
/// run recorded as computed by other sources is a valid cache entry under its own key, with
/// the seed of the current one, and is not served for the current key.
#[test]
fn source_hash_changes_the_cache_key_but_not_the_seed() {
    let dir = scratch("source-key");
    let plan = box_eos_plan(1);
    let done = pipeline::execute(&plan, &fake_run, &opts(&dir, 1)).unwrap();
    let planned = plan.runs.values().next().unwrap();
    let config = ConfigHash::of(&planned.config).unwrap();
    assert_eq!(planned.hash, RunHash::keyed(&config, SOURCE_HASH));

    let mut other = (*done.runs[&planned.hash]).clone();
    other.source.source_hash = "0".repeat(32);
    other.hash = RunHash::keyed(&config, &other.source.source_hash);
    assert_ne!(
        other.hash, planned.hash,
        "the source hash is part of the key"
    );
    assert_eq!(other.seed, planned.seed);
    let cache = Cache::new(&dir);
    cache
        .store(&other)
        .expect("its seed checks out under its own key");
    assert!(matches!(cache.lookup(&other.hash, 1), Lookup::Hit(_)));
    let current = cache.lookup(&planned.hash, 1);
    assert!(matches!(current, Lookup::Hit(r) if r.source.source_hash == SOURCE_HASH));
}

/// A run file written before the source hash was recorded still parses (the field defaults
/// to empty) but no longer keys to its name, so it is recomputed rather than trusted.
#[test]
fn run_files_without_a_source_hash_are_recomputed() {
    let dir = scratch("old-format");
    let plan = box_eos_plan(1);
    pipeline::execute(&plan, &fake_run, &opts(&dir, 1)).unwrap();
    let hash = plan.runs.keys().next().unwrap();
    let path = Cache::new(&dir).path(hash, 1);
    let text = std::fs::read_to_string(&path).unwrap();
    let field = format!("source_hash: \"{SOURCE_HASH}\",");
    assert!(text.contains(&field), "{text}");
    std::fs::write(&path, text.replace(&field, "")).unwrap();
    let old: Run = ron::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(old.source.source_hash.is_empty());

    let again = pipeline::execute(&plan, &fake_run, &opts(&dir, 1)).unwrap();
    assert_eq!(again.corrupt, std::slice::from_ref(hash));
    assert_eq!(again.computed, std::slice::from_ref(hash));
}

#[test]
fn corrupt_or_mismatched_cache_files_are_recomputed() {
    let dir = scratch("corrupt");
    let plan = box_eos_plan(1);
    pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    let cache = pipeline::Cache::new(&dir);
    let hashes: Vec<_> = plan.runs.keys().cloned().collect();
    // Truncated file.
    let p0 = cache.path(&hashes[0], 1);
    let text = std::fs::read(&p0).unwrap();
    std::fs::write(&p0, &text[..text.len() / 2]).unwrap();
    // Another run's (valid) content under this run's name.
    let p1 = cache.path(&hashes[1], 1);
    std::fs::copy(cache.path(&hashes[2], 1), &p1).unwrap();
    // Garbage.
    std::fs::write(cache.path(&hashes[3], 1), b"\0\xff not ron").unwrap();

    let again = pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    let mut corrupt = again.corrupt.clone();
    corrupt.sort();
    let mut expected = hashes[..2].to_vec();
    expected.push(hashes[3].clone());
    expected.sort();
    assert_eq!(corrupt, expected);
    assert_eq!(again.computed.len(), 3);
    let third = pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    assert!(third.computed.is_empty() && third.corrupt.is_empty());
}

/// Two test stages asking for overlapping runs.
struct Twin(&'static str, &'static [f64]);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TwinParams {
    n: usize,
}

const TWIN_CLAIMS: &[ClaimSpec] = &[ClaimSpec {
    id: "T1",
    statement: "Z is positive",
}];

impl Stage for Twin {
    type Params = TwinParams;
    fn id(&self) -> &'static str {
        self.0
    }
    fn title(&self) -> &'static str {
        "dedupe test"
    }
    fn scene(&self) -> Scene {
        Scene::Box
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        TWIN_CLAIMS
    }
    fn runs(&self, p: &TwinParams) -> anyhow::Result<RunSet> {
        let base = stages::find("box_eos")
            .unwrap()
            .runs_for(&Profile::resolve("ci")?)?
            .runs[0]
            .1
            .clone();
        let mut set = RunSet::new();
        for (i, &nu) in self.1.iter().enumerate() {
            let mut c = base.clone();
            c.scene = grainflow::scenes::SceneConfig::Box { dim: 2, n: p.n, nu };
            // The same configuration may be requested twice under two keys.
            set.push(key!(request = i, nu = nu), c);
        }
        Ok(set)
    }
    fn analyse(&self, _: &TwinParams, runs: &Keyed<'_, Run>) -> anyhow::Result<StageOutput> {
        let runs = runs.all();
        let z = runs[0].result.pressure_z.as_ref().unwrap();
        let est = Estimate::new(z.mean, z.stderr);
        Ok(StageOutput::new(&runs.len())?.verdict(Verdict::new(
            "T1",
            est.sign_test(true, 2.0),
            "Z",
            est,
        )))
    }
}

static TWIN_A: Twin = Twin("twin_a", &[0.1, 0.2, 0.2]);
static TWIN_B: Twin = Twin("twin_b", &[0.2, 0.3]);

#[test]
fn stages_share_runs_with_the_same_config() {
    let profile = Profile::parse(
        "twins",
        r#"(description: "t", stages: { "twin_a": (n: 100), "twin_b": (n: 100) })"#,
    )
    .unwrap();
    let stages: [&'static dyn AnyStage; 2] = [&TWIN_A, &TWIN_B];
    let plan = pipeline::plan(&stages, &stages::ids(), &profile, 1).unwrap();
    assert_eq!(plan.runs.len(), 3, "nu 0.1, 0.2, 0.3 once each");
    let dir = scratch("dedupe");
    let done = pipeline::execute(&plan, &fake_run, &opts(&dir, 2)).unwrap();
    assert_eq!(done.computed.len(), 3);
    let source = SourceState::current();
    for planned in &plan.stages {
        let r = pipeline::analyse(&plan, &done, planned, &source).unwrap();
        assert_eq!(r.verdicts[0].verdict, Outcome::Reproduced);
    }
    let a = pipeline::analyse(&plan, &done, &plan.stages[0], &source).unwrap();
    assert_eq!(a.cost.runs, 2, "cost counts a stage's unique runs");
}

#[test]
fn profile_typos_are_errors_naming_them() {
    let err = |text: &str| {
        let p = Profile::parse("typo", text).unwrap();
        let stage = stages::find("box_eos").unwrap();
        format!(
            "{:#}",
            pipeline::plan(&[stage], &stages::ids(), &p, 1)
                .err()
                .unwrap()
        )
    };
    let ci = grainflow::pipeline::profile::BUILTIN[0].1;
    let e = err(&ci.replace("transient_cpp", "transiant_cpp"));
    assert!(e.contains("transiant_cpp"), "{e}");
    let e = err(&ci.replace("\"box_eos\"", "\"box_eoss\""));
    assert!(e.contains("box_eoss"), "{e}");
    let e = format!(
        "{:#}",
        Profile::parse("x", "(description: \"\", stages: {}, extra: 1)").unwrap_err()
    );
    assert!(e.contains("extra"), "{e}");
    let e = format!("{:#}", Profile::resolve("fast").unwrap_err());
    assert!(e.contains("fast") && e.contains("ci, quick, paper"), "{e}");
}

#[test]
fn every_stage_plans_at_every_builtin_profile() {
    for (name, _) in grainflow::pipeline::profile::BUILTIN {
        let p = Profile::resolve(name).unwrap();
        let plan = pipeline::plan(&REGISTRY, &stages::ids(), &p, 1).unwrap();
        assert!(!plan.runs.is_empty(), "profile {name}");
    }
}
