//! Progress as plain lines, for logs: when standard error is not a terminal (CI, `nohup`, a
//! pipe), execution prints a line at most once a minute (runs done and left, collisions done
//! and left, CPU time, ETA from the cost estimates), and every command that computes prints the
//! same summary at the end. The terminal gets progress bars instead ([`super::exec`]).

use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Shortest interval between two progress lines.
pub const LINE_EVERY: Duration = Duration::from_secs(60);

/// Lets a line through at most once per `every`: the first call passes, later calls pass when
/// `every` has gone by since the last line that passed. The clock is a parameter so the
/// throttle can be tested without waiting.
#[derive(Debug)]
pub struct Throttle {
    every: Duration,
    last: Option<Instant>,
}

impl Throttle {
    /// A throttle that has let nothing through yet.
    pub fn new(every: Duration) -> Self {
        Throttle { every, last: None }
    }

    /// Whether a line may be printed at `now`; if so, `now` becomes the last line's time.
    pub fn due(&mut self, now: Instant) -> bool {
        let pass = self
            .last
            .is_none_or(|last| now.saturating_duration_since(last) >= self.every);
        if pass {
            self.last = Some(now);
        }
        pass
    }
}

/// Where a set of runs stands: done and left, in runs, collisions and estimated CPU seconds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Runs to compute in this invocation.
    pub runs: usize,
    /// Of those, finished (stored or failed).
    pub finished: usize,
    /// Of the finished, failed.
    pub failed: usize,
    /// Runs found in the cache (not computed).
    pub cached: usize,
    /// Estimated pair collisions of the runs to compute (N x cpp, [`super::estimated_collisions`]).
    pub collisions_planned: f64,
    /// Pair collisions done so far: exact counts of finished runs, the completed fraction of the
    /// estimate for running ones.
    pub collisions_done: f64,
    /// Estimated CPU seconds of the runs to compute ([`super::estimated_cpu_seconds`]).
    pub cpu_planned: f64,
    /// Estimated CPU seconds of the work done so far (same measure as `cpu_planned`).
    pub cpu_planned_done: f64,
    /// CPU seconds the finished runs took (their engine timings).
    pub cpu_seconds: f64,
    /// Worker threads.
    pub workers: usize,
}

impl Tally {
    /// Seconds of wall time left: the estimated CPU seconds still to do, corrected by how the
    /// finished runs' measured CPU time compared with their estimate, spread over the workers.
    /// `None` before any run has finished (nothing to calibrate with) or when nothing is left.
    pub fn eta_seconds(&self, finished_estimate: f64) -> Option<f64> {
        let left = (self.cpu_planned - self.cpu_planned_done).max(0.0);
        if self.finished == 0 || finished_estimate <= 0.0 || left <= 0.0 {
            return None;
        }
        let ratio = self.cpu_seconds / finished_estimate;
        Some(left * ratio / self.workers.max(1) as f64)
    }

    /// One line: `runs 3 done, 5 left (12 cached) | collisions 1.2e8 done, 3.4e8 left | CPU 96 s
    /// | ETA 4 min`.
    pub fn line(&self, elapsed: Duration, eta: Option<f64>) -> String {
        let left = self.runs - self.finished;
        let collisions_left = (self.collisions_planned - self.collisions_done).max(0.0);
        let eta = match eta {
            Some(s) => format!("ETA {}", duration_words(s)),
            None if left == 0 => "done".to_string(),
            None => format!("ETA {} (estimate)", duration_words(self.cpu_planned_left())),
        };
        format!(
            "progress: runs {} done, {left} left ({} cached) | collisions {:.2e} done, {collisions_left:.2e} left | CPU {:.0} s | wall {} | {eta}",
            self.finished,
            self.cached,
            self.collisions_done,
            self.cpu_seconds,
            duration_words(elapsed.as_secs_f64()),
        )
    }

    /// The end-of-run summary: what was computed and what it cost.
    pub fn summary(&self, wall: Duration) -> String {
        format!(
            "summary: {} runs computed ({} failed), {} cached | {:.2e} collisions | CPU {:.0} s | wall {}",
            self.finished - self.failed,
            self.failed,
            self.cached,
            self.collisions_done,
            self.cpu_seconds,
            duration_words(wall.as_secs_f64()),
        )
    }

    /// Estimated wall seconds left from the cost estimates alone.
    fn cpu_planned_left(&self) -> f64 {
        (self.cpu_planned - self.cpu_planned_done).max(0.0) / self.workers.max(1) as f64
    }
}

/// `42 s`, `7 min 5 s`, `2 h 3 min`.
pub fn duration_words(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    match s {
        0..=59 => format!("{s} s"),
        60..=3599 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, (s % 3600) / 60),
    }
}

/// Per-run state the log needs.
#[derive(Clone, Copy, Debug, Default)]
struct RunState {
    collisions: f64,
    cpu_estimate: f64,
    fraction: f64,
    finished: bool,
}

/// The shared progress of one execution: updated by the workers, read by the line printer.
#[derive(Debug)]
pub struct Progress {
    state: Mutex<(Vec<RunState>, Tally, f64)>,
    start: Instant,
}

impl Progress {
    /// Progress of `todo` runs, given as (estimated collisions, estimated CPU seconds), with
    /// `cached` runs already in the cache, on `workers` threads, starting at `start`.
    pub fn new(todo: &[(f64, f64)], cached: usize, workers: usize, start: Instant) -> Self {
        let runs: Vec<RunState> = todo
            .iter()
            .map(|&(collisions, cpu_estimate)| RunState {
                collisions,
                cpu_estimate,
                ..RunState::default()
            })
            .collect();
        let tally = Tally {
            runs: runs.len(),
            cached,
            collisions_planned: runs.iter().map(|r| r.collisions).sum(),
            cpu_planned: runs.iter().map(|r| r.cpu_estimate).sum(),
            workers,
            ..Tally::default()
        };
        Progress {
            state: Mutex::new((runs, tally, 0.0)),
            start,
        }
    }

    fn with<T>(&self, f: impl FnOnce(&mut (Vec<RunState>, Tally, f64)) -> T) -> T {
        f(&mut self.state.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// Run `i` has completed `fraction` of its work.
    pub fn advance(&self, i: usize, fraction: f64) {
        self.with(|(runs, tally, _)| {
            let Some(r) = runs.get_mut(i) else { return };
            if r.finished || fraction <= r.fraction {
                return;
            }
            let step = fraction.min(1.0) - r.fraction;
            r.fraction = fraction.min(1.0);
            tally.collisions_done += step * r.collisions;
            tally.cpu_planned_done += step * r.cpu_estimate;
        });
    }

    /// Run `i` failed.
    pub fn fail(&self, i: usize) {
        self.finish(i, 0.0, 0.0);
        self.with(|(_, tally, _)| tally.failed += 1);
    }

    /// Run `i` finished with `collisions` pair collisions in `cpu_seconds`.
    pub fn finish(&self, i: usize, collisions: f64, cpu_seconds: f64) {
        self.with(|(runs, tally, finished_estimate)| {
            let Some(r) = runs.get_mut(i) else { return };
            if r.finished {
                return;
            }
            tally.collisions_done += collisions - r.fraction * r.collisions;
            tally.cpu_planned_done += (1.0 - r.fraction) * r.cpu_estimate;
            r.fraction = 1.0;
            r.finished = true;
            tally.finished += 1;
            tally.cpu_seconds += cpu_seconds;
            *finished_estimate += r.cpu_estimate;
        });
    }

    /// The current tally.
    pub fn tally(&self) -> Tally {
        self.with(|(_, tally, _)| tally.clone())
    }

    /// The progress line at `now`.
    pub fn line(&self, now: Instant) -> String {
        self.with(|(_, tally, finished_estimate)| {
            tally.line(
                now.saturating_duration_since(self.start),
                tally.eta_seconds(*finished_estimate),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The throttle lets the first line through, then nothing until a full minute has passed
    /// since the last line that went through (59 s is too early, 60 s is due), however often
    /// it is asked.
    #[test]
    fn at_most_one_line_a_minute() {
        let t0 = Instant::now();
        let at = |s: u64| t0 + Duration::from_secs(s);
        let mut throttle = Throttle::new(LINE_EVERY);
        let passed: Vec<u64> = (0..=200).filter(|&s| throttle.due(at(s))).collect();
        assert_eq!(passed, vec![0, 60, 120, 180]);
        let mut late = Throttle::new(LINE_EVERY);
        assert!(late.due(at(5)));
        assert!(!late.due(at(64)));
        assert!(late.due(at(65)));
    }

    /// Two runs estimated at 100 and 300 CPU s on 2 workers: after the first finishes in 200 s
    /// (twice its estimate) and the second is half done, 150 estimated CPU s are left, which at
    /// twice the estimate on 2 workers is 150 s of wall time. Collisions count the finished
    /// run's exact number and the running one's fraction of its estimate.
    #[test]
    fn tally_and_eta_from_the_estimates() {
        let t0 = Instant::now();
        let p = Progress::new(&[(1e6, 100.0), (3e6, 300.0)], 4, 2, t0);
        assert_eq!(p.tally().runs, 2);
        p.advance(0, 0.5);
        p.finish(0, 1.1e6, 200.0);
        p.advance(1, 0.5);
        let t = p.tally();
        assert_eq!((t.finished, t.cached), (1, 4));
        assert!((t.collisions_done - 2.6e6).abs() < 1.0, "{t:?}");
        assert!((t.cpu_planned_done - 250.0).abs() < 1e-9, "{t:?}");
        assert_eq!(t.eta_seconds(100.0), Some(150.0));
        let line = p.line(t0 + Duration::from_secs(125));
        assert!(line.contains("runs 1 done, 1 left (4 cached)"), "{line}");
        assert!(
            line.contains("collisions 2.60e6 done, 1.40e6 left"),
            "{line}"
        );
        assert!(line.contains("CPU 200 s"), "{line}");
        assert!(line.contains("wall 2 min 5 s"), "{line}");
        assert!(line.contains("ETA 2 min 30 s"), "{line}");
    }

    /// Before any run finishes the ETA is the raw estimate, marked as such; at the end the line
    /// says done.
    #[test]
    fn eta_before_the_first_run_and_at_the_end() {
        let t0 = Instant::now();
        let p = Progress::new(&[(1e6, 120.0)], 0, 1, t0);
        assert!(p.line(t0).contains("ETA 2 min 0 s (estimate)"));
        p.finish(0, 1e6, 100.0);
        assert!(p.line(t0).ends_with("| done"), "{}", p.line(t0));
        let end = p.tally().summary(Duration::from_secs(61));
        assert_eq!(
            end,
            "summary: 1 runs computed (0 failed), 0 cached | 1.00e6 collisions | CPU 100 s | wall 1 min 1 s"
        );
    }
}
