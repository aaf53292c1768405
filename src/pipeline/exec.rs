//! Execution: look every planned run up in the cache, compute the missing ones on a rayon
//! pool of `jobs` worker threads that each take the largest run not yet started (longest-processing-time
//! order, so the longest runs never wait behind short ones at the end), store each atomically
//! as soon as it finishes, and show per-run and overall progress bars with ETA on a terminal,
//! or a progress line at most once a minute in a log ([`super::progress`]).
//!
//! In a plan extended by k windows ([`Plan::extended`]) each run is looked up continued by
//! k windows; a missing one starts from the newest final state of its run after fewer
//! windows, or from its start when there is none. Each computed run keeps its final state
//! when the profile or the options ask, and drops its older ones.

use std::path::Path;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::progress::{Progress, Throttle, LINE_EVERY};
use super::{
    estimated_collisions, estimated_cpu_seconds, Cache, Executed, Lookup, Options, Plan,
    PlannedRun, Runner, SourceState,
};
use crate::pipeline::{Run, Timing};
use crate::scenes::{Checkpoints, Continuation};

/// Progress resolution: positions per run.
const TICKS: u64 = 1000;

/// Split `plan` into cached runs and runs to compute (misses and corrupt files).
fn lookup_all<'p>(plan: &'p Plan, cache: &Cache) -> (Executed, Vec<&'p PlannedRun>) {
    let mut done = Executed::default();
    let mut todo = Vec::new();
    for run in plan.runs.values() {
        match cache.lookup_extended(&run.hash, plan.master_seed, plan.extensions) {
            Lookup::Hit(r) => {
                done.runs.insert(run.hash.clone(), Arc::new(*r));
            }
            Lookup::Miss => todo.push(run),
            Lookup::Corrupt(why) => {
                eprintln!(
                    "warning: cache file {} is corrupt ({why}); treating it as missing",
                    cache
                        .path_extended(&run.hash, plan.master_seed, plan.extensions)
                        .display()
                );
                done.corrupt.push(run.hash.clone());
                todo.push(run);
            }
        }
    }
    (done, todo)
}

/// Finish what a killed execution left undone after storing a run: its checkpoints, and the
/// final states a kept newer one makes redundant ([`compute`] removes both right after
/// storing, so a kill between the two would otherwise leave them, and a rerun finding the
/// run cached would never remove them).
fn tidy_cached(plan: &Plan, cache: &Cache, done: &Executed, keep_final_states: bool) -> Result<()> {
    for hash in done.runs.keys() {
        let stem = cache.checkpoint_stem(hash, plan.master_seed, plan.extensions);
        Checkpoints {
            stem: &stem,
            every_cpp: f64::INFINITY,
            after: None,
        }
        .remove_all()?;
        if keep_final_states
            && cache
                .final_state_path(hash, plan.master_seed, plan.extensions)
                .is_file()
        {
            cache.remove_older_final_states(hash, plan.master_seed, plan.extensions)?;
        }
    }
    Ok(())
}

/// Only the cached runs of `plan` (nothing is computed); corrupt files are reported.
pub fn load_cached(plan: &Plan, results_dir: &Path) -> Executed {
    lookup_all(plan, &Cache::new(results_dir)).0
}

/// Compute every run of `plan` that is not in the cache. Finished runs are stored one by one,
/// so an interrupted execution resumes with them. A failing run does not stop the others; it
/// is reported in [`Executed::failures`].
pub fn execute(plan: &Plan, runner: &dyn Runner, opts: &Options) -> Result<Executed> {
    let start = Instant::now();
    let cache = Cache::new(&opts.results_dir);
    let (mut done, mut todo) = lookup_all(plan, &cache);
    done.tally.cached = done.runs.len();
    let keep_final_states = opts.keep_final_states || plan.profile.keep_final_states;
    tidy_cached(plan, &cache, &done, keep_final_states)?;
    if todo.is_empty() {
        done.wall = start.elapsed();
        return Ok(done);
    }
    todo.sort_by(|a, b| {
        estimated_cpu_seconds(&b.config)
            .total_cmp(&estimated_cpu_seconds(&a.config))
            .then_with(|| a.hash.cmp(&b.hash))
    });

    let source = SourceState::current();
    let runs = RunsAs {
        master_seed: plan.master_seed,
        extensions: plan.extensions,
        checkpoint_every_cpp: opts.checkpoint_every_cpp,
        keep_final_states,
    };
    let bars = Bars::new(opts.progress, &todo);
    let outcomes = Mutex::new(Vec::with_capacity(todo.len()));
    // One shared queue, not a parallel iterator: a parallel iterator splits the list into
    // contiguous chunks, and a thread inside a chunk of long runs leaves the others idle while
    // runs remain (a quick report from an empty cache ran on one core with 78 runs still to go).
    let next = AtomicUsize::new(0);
    let workers = opts.jobs.max(1).min(todo.len());
    let estimates: Vec<(f64, f64)> = todo
        .iter()
        .map(|r| {
            (
                estimated_collisions(&r.config),
                estimated_cpu_seconds(&r.config),
            )
        })
        .collect();
    let progress = Progress::new(&estimates, done.runs.len(), workers, start);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .build()
        .context("starting worker threads")?;
    let (stop, stopped) = mpsc::channel::<()>();
    std::thread::scope(|threads| {
        if opts.log_lines {
            let progress = &progress;
            threads.spawn(move || print_lines(progress, &stopped));
        }
        pool.scope(|scope| {
            for _ in 0..workers {
                scope.spawn(|_| loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(planned) = todo.get(i) else {
                        break;
                    };
                    let outcome = compute(
                        planned,
                        runner,
                        &cache,
                        &runs,
                        &source,
                        (&bars, &progress),
                        i,
                    );
                    outcomes
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .push((planned.hash.clone(), outcome));
                });
            }
        });
        drop(stop);
    });
    bars.finish();
    done.tally = progress.tally();
    done.wall = start.elapsed();

    let mut outcomes = outcomes.into_inner().unwrap_or_else(|e| e.into_inner());
    outcomes.sort_by(|a, b| a.0.cmp(&b.0));
    for (hash, outcome) in outcomes {
        match outcome {
            Ok(Ok(run)) => {
                done.computed.push(hash.clone());
                done.runs.insert(hash, Arc::new(run));
            }
            Ok(Err(sim)) => {
                done.failures.insert(hash, sim);
            }
            Err(io) => return Err(io),
        }
    }
    Ok(done)
}

/// Print a progress line on stderr at most once a minute ([`LINE_EVERY`]), the first at once,
/// until `stopped` is closed.
fn print_lines(progress: &Progress, stopped: &mpsc::Receiver<()>) {
    let mut throttle = Throttle::new(LINE_EVERY);
    loop {
        let now = Instant::now();
        if throttle.due(now) {
            eprintln!("{}", progress.line(now));
        }
        match stopped.recv_timeout(Duration::from_secs(1)) {
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            _ => return,
        }
    }
}

type Outcome = Result<Result<Run, crate::scenes::SimError>>;

/// How every run of one execution is computed and kept.
struct RunsAs {
    master_seed: u64,
    /// Windows after the run's own (the plan's extensions).
    extensions: usize,
    checkpoint_every_cpp: Option<f64>,
    keep_final_states: bool,
}

fn compute(
    planned: &PlannedRun,
    runner: &dyn Runner,
    cache: &Cache,
    runs: &RunsAs,
    source: &SourceState,
    (bars, progress): (&Bars, &Progress),
    index: usize,
) -> Outcome {
    let master_seed = runs.master_seed;
    let extensions = runs.extensions;
    let bar = bars.start(planned, index);
    let last = AtomicU64::new(0);
    let weight = bars.weight(planned);
    let report = |fraction: f64| {
        let pos = (fraction.clamp(0.0, 1.0) * TICKS as f64) as u64;
        bar.set_position(pos);
        let prev = last.fetch_max(pos, Ordering::Relaxed);
        if pos > prev {
            bars.overall.inc((pos - prev) * weight);
        }
        progress.advance(index, fraction);
    };
    let stem = cache.checkpoint_stem(&planned.hash, master_seed, extensions);
    let checkpoints = runs.checkpoint_every_cpp.map(|every_cpp| Checkpoints {
        stem: &stem,
        every_cpp,
        after: None,
    });
    let start = match cache.newest_final_state(&planned.hash, master_seed, extensions) {
        Some((_, path)) => Some(path),
        None => {
            if extensions > 0 && cache.contains(&planned.hash, master_seed) {
                bars.println(format!(
                    "note: run {} kept no final state; computing its {} windows from the start",
                    planned.hash.short(),
                    extensions + 1
                ));
            }
            None
        }
    };
    let keep = cache.final_state_path(&planned.hash, master_seed, extensions);
    let continuation = Continuation {
        extensions,
        start: start.as_deref(),
        keep: runs.keep_final_states.then_some(keep.as_path()),
    };
    let result = runner.run_continued(
        &planned.config,
        planned.seed,
        &report,
        checkpoints,
        continuation,
    );
    report(1.0);
    bar.finish_and_clear();
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            progress.fail(index);
            bars.println(format!("run {} failed: {e}", planned.hash.short()));
            return Ok(Err(e));
        }
    };
    progress.finish(
        index,
        result.counters.collisions as f64,
        result.counters.cpu_seconds,
    );
    let run = Run {
        hash: planned.hash.clone(),
        master_seed,
        seed: planned.seed,
        source: source.clone(),
        timing: Timing {
            cpu_seconds: result.counters.cpu_seconds,
            collisions_per_second: result.counters.collisions_per_second,
        },
        config: planned.config.clone(),
        result,
        extensions,
    };
    let stored = cache.store(&run)?;
    if let Some(c) = checkpoints {
        c.remove_all()?;
    }
    if runs.keep_final_states && keep.is_file() {
        cache.remove_older_final_states(&planned.hash, master_seed, extensions)?;
    }
    Ok(Ok(stored))
}

/// Overall and per-run progress bars; all hidden when progress is off.
struct Bars {
    multi: MultiProgress,
    overall: ProgressBar,
    /// Weight of the smallest run, so weights stay small integers.
    unit: f64,
    total: usize,
}

impl Bars {
    fn new(enabled: bool, todo: &[&PlannedRun]) -> Self {
        let target = if enabled {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let multi = MultiProgress::with_draw_target(target);
        let unit = todo
            .iter()
            .map(|r| estimated_cpu_seconds(&r.config))
            .fold(f64::INFINITY, f64::min)
            .max(1e-9);
        let total: u64 = todo.iter().map(|r| TICKS * Self::weight_of(unit, r)).sum();
        let overall = multi.add(ProgressBar::new(total));
        overall.set_style(
            ProgressStyle::with_template(
                "{prefix:>12} [{bar:40.cyan/blue}] {percent:>3}%  elapsed {elapsed_precise}  ETA {eta_precise}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        overall.set_prefix(format!("{} runs", todo.len()));
        Bars {
            multi,
            overall,
            unit,
            total: todo.len(),
        }
    }

    fn weight_of(unit: f64, run: &PlannedRun) -> u64 {
        (estimated_cpu_seconds(&run.config) / unit)
            .round()
            .clamp(1.0, 1e6) as u64
    }

    fn weight(&self, run: &PlannedRun) -> u64 {
        Self::weight_of(self.unit, run)
    }

    fn start(&self, run: &PlannedRun, index: usize) -> ProgressBar {
        let bar = self.multi.add(ProgressBar::new(TICKS));
        bar.set_style(
            ProgressStyle::with_template("{prefix:>12} [{bar:40}] {percent:>3}%  ETA {eta}  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(format!("{}/{}", index + 1, self.total));
        bar.set_message(format!("{} {}", run.stages.join(","), run.hash.short()));
        bar
    }

    fn println(&self, line: String) {
        if self.multi.is_hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }

    fn finish(&self) {
        self.overall.finish_and_clear();
    }
}
