//! Error against run time (issue 30): each stage is judged again on the first 1/2, 1/4 (and
//! 1/8 where that keeps at least [`MIN_EIGHTH_BATCHES`] batches) of its runs' sampling
//! windows, so every deciding number gets its standard error at three or four costs without
//! a run more. A prefix keeps the first batches of every batched observable, rebuilds the
//! whole-window sums from them, and cuts the time series, frames and centre-of-mass track at
//! the prefix's end; the transient is untouched.
//!
//! For a stationary series with batches longer than its correlation time, batch-means errors
//! fall as cost^-1/2; a fitted exponent away from -1/2 points to drift inside the window or
//! to batches too short, and the report flags it (Holm over every number of the report).

use serde::Serialize;

use super::{AnyStage, ErrorSource, Profile, Run};
use crate::analysis::{Estimate, Key, Keyed, Needs, Outcome, Verdict};
use crate::observe::result::RunResult;
use crate::observe::stats::batch_means;

/// Divisors of the sampling window judged besides the whole: 1/8, 1/4 and 1/2.
pub const DIVISORS: [usize; 3] = [8, 4, 2];

/// The 1/8 prefix is judged only where every run keeps at least this many batches there
/// (errors from fewer are too rough to place on a slope).
pub const MIN_EIGHTH_BATCHES: usize = 8;

/// Part name of a verdict decided without parts.
pub const WHOLE_CLAIM: &str = "(claim)";

/// The cost of one prefix of a stage's sampling windows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PrefixCost {
    /// Fraction of each run's sampling window.
    pub fraction: f64,
    /// Fewest batches any batched run of the stage keeps at this prefix.
    pub batches: usize,
    /// Pair collisions of the stage's sampling windows up to the prefix's end, N x cpp as
    /// planned (deterministic).
    pub collisions: f64,
    /// Measured CPU seconds of the stage's runs up to the prefix's end, transient included
    /// (each run's CPU time pro rata of its collisions per particle).
    pub cpu_seconds: f64,
}

/// One deciding number's standard error at each prefix.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NumberAtCost {
    /// Claim id.
    pub claim: String,
    /// The part's name, or [`WHOLE_CLAIM`].
    pub part: String,
    /// What the number is.
    pub quantity: String,
    /// The number over the whole window.
    pub value: f64,
    /// Its standard error at each of [`ErrorCost::prefixes`] (None: the stage's analysis
    /// gave no finite error there).
    pub stderr: Vec<Option<f64>>,
    /// The exponent of its error against collisions, fitted over the prefixes ([`exponent`]).
    pub exponent: Option<Estimate>,
    /// For a part inconclusive over the whole window and error-limited there: its error over
    /// the error that would decide it ([`Needs::Error`]) at each prefix where it is so (1 or
    /// below: decided).
    pub to_decide: Vec<Option<f64>>,
}

/// One judged number as found in a stage's verdicts.
struct Found {
    claim: String,
    part: String,
    quantity: String,
    value: Estimate,
    /// error / decisive error when inconclusive and error-limited.
    to_decide: Option<f64>,
}

/// error / decisive error of an error-limited open part.
fn ratio(needs: &Option<Needs>) -> Option<f64> {
    match needs {
        Some(Needs::Error {
            error,
            decisive_error,
        }) if *decisive_error > 0.0 => Some(error / decisive_error),
        _ => None,
    }
}

/// A stage's deciding numbers against the cost of its sampling windows.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ErrorCost {
    /// The prefixes judged, shortest first, the whole window last; empty when the stage's
    /// runs hold no batches.
    pub prefixes: Vec<PrefixCost>,
    /// Every deciding number with a finite, positive error over the whole window.
    pub numbers: Vec<NumberAtCost>,
    /// Where the numbers' errors come from ([`AnyStage::errors_from`]): only batch-means
    /// numbers enter the report's stationarity family.
    pub source: ErrorSource,
}

/// Batches a run holds: the most of any batched observable (each holds the configured
/// count, times 1 + extensions).
pub fn batches(r: &RunResult) -> usize {
    [
        r.channel.as_ref().map_or(0, |c| c.batches.len()),
        r.radial.as_ref().map_or(0, |c| c.batches.len()),
        r.spectrum.as_ref().map_or(0, |c| c.batches.len()),
        r.intervals.as_ref().map_or(0, |c| c.batches.len()),
        r.wall_exchange.as_ref().map_or(0, |c| c.batches.len()),
        r.pressure_z.as_ref().map_or(0, |c| c.batches.len()),
    ]
    .into_iter()
    .max()
    .unwrap_or(0)
}

/// Point of a run's sampling window at `fraction` of it, in collisions per particle.
fn window_end(run: &Run, fraction: f64) -> f64 {
    let window = run.config.length.sample_cpp * (1 + run.extensions) as f64;
    run.result.transient.cpp + fraction * window
}

/// The batches of a list that lie in the fractions `from..to` of it (at least one).
fn keep_batches<T>(v: &mut Vec<T>, from: f64, to: f64) {
    let n = v.len();
    let end = ((n as f64 * to).floor() as usize).clamp(1, n.max(1));
    let start = ((n as f64 * from).floor() as usize).min(end.saturating_sub(1));
    v.truncate(end);
    v.drain(..start);
}

/// The points of a cpp series to keep for the window `start..=end`: those of the transient
/// (up to `transient`) and those inside the window.
fn kept(cpp: &[f64], transient: f64, start: f64, end: f64) -> Vec<bool> {
    let tol = 1e-12;
    cpp.iter()
        .map(|&c| {
            c <= transient * (1.0 + tol) || (c >= start * (1.0 - tol) && c <= end * (1.0 + tol))
        })
        .collect()
}

/// Keep the flagged entries of each of `vs` (parallel series).
fn keep_flagged<T>(v: &mut Vec<T>, flags: &[bool]) {
    let mut i = 0;
    v.retain(|_| {
        let k = flags.get(i).copied().unwrap_or(false);
        i += 1;
        k
    });
}

/// `run` as if its sampling window had stopped at `fraction` of its length.
pub fn truncate(run: &Run, fraction: f64) -> Run {
    window(run, 0.0, fraction)
}

/// `run` as if it had sampled only the fractions `from..to` of its window: the batches in
/// that part, every whole-window sum rebuilt from them, and the series, frames and
/// centre-of-mass track cut to the transient and that part. A window that starts later
/// moves the transient's end there, so that window means read the part alone.
pub fn window(run: &Run, from: f64, to: f64) -> Run {
    let (start, end) = (window_end(run, from), window_end(run, to));
    let transient = run.result.transient.cpp;
    let mut out = run.clone();
    let r = &mut out.result;
    if let Some(c) = r.channel.as_mut() {
        keep_batches(&mut c.batches, from, to);
    }
    if let Some(c) = r.radial.as_mut() {
        keep_batches(&mut c.batches, from, to);
    }
    if let Some(s) = r.spectrum.as_mut().filter(|s| !s.batches.is_empty()) {
        keep_batches(&mut s.batches, from, to);
        s.snapshots = s.batches.iter().map(|b| b.snapshots).sum();
        s.power = (0..s.power.len())
            .map(|i| s.batches.iter().map(|b| b.power[i]).sum::<f64>())
            .collect();
    }
    if let Some(h) = r.intervals.as_mut().filter(|h| !h.batches.is_empty()) {
        keep_batches(&mut h.batches, from, to);
        h.counts = (0..h.counts.len())
            .map(|i| h.batches.iter().map(|b| b.counts[i]).sum::<u64>())
            .collect();
        h.sum = h.batches.iter().map(|b| b.sum).sum();
        h.sum_sq = h.batches.iter().map(|b| b.sum_sq).sum();
        h.n = h.batches.iter().map(|b| b.n).sum();
        let blocks = h.block_min.len() as f64;
        let (a, b) = (
            (blocks * from).floor() as usize,
            (blocks * to).floor() as usize,
        );
        h.block_min.truncate(b);
        h.block_min.drain(..a.min(b));
    }
    if let Some(w) = r.wall_exchange.as_mut() {
        keep_batches(&mut w.batches, from, to);
    }
    if let Some(p) = r.pressure_z.as_mut().filter(|p| !p.batches.is_empty()) {
        keep_batches(&mut p.batches, from, to);
        let m = batch_means(&p.batches);
        (p.mean, p.stderr) = (m.mean, m.stderr);
    }
    if let Some(s) = r.series.as_mut() {
        let k = kept(&s.cpp, transient, start, end);
        if from > 0.0 {
            if let Some(i) = s.cpp.iter().position(|&c| c >= start * (1.0 - 1e-12)) {
                r.transient.time = s.t[i];
            }
        }
        keep_flagged(&mut s.t, &k);
        keep_flagged(&mut s.cpp, &k);
        keep_flagged(&mut s.energy, &k);
        keep_flagged(&mut s.temperature, &k);
    }
    if let Some(f) = r.frames.as_mut() {
        let mut k = kept(&f.cpp, transient, start, end);
        if !k.iter().any(|&x| x) {
            if let Some(first) = k.first_mut() {
                *first = true;
            }
        }
        keep_flagged(&mut f.t, &k);
        keep_flagged(&mut f.cpp, &k);
        keep_flagged(&mut f.positions, &k);
    }
    if let Some(c) = r.centre_of_mass.as_mut() {
        let k = kept(&c.cpp, transient, start, end);
        keep_flagged(&mut c.t, &k);
        keep_flagged(&mut c.cpp, &k);
        keep_flagged(&mut c.x, &k);
        keep_flagged(&mut c.y, &k);
    }
    if from > 0.0 {
        r.transient.cpp = start;
    }
    out
}

/// The cost of a stage's runs (each counted once) at `fraction` of their windows.
fn cost_at(unique: &[&Run], fraction: f64, batches_kept: usize) -> PrefixCost {
    let mut collisions = 0.0;
    let mut cpu = 0.0;
    for r in unique {
        let n = r.result.counters.n as f64;
        let window = r.config.length.sample_cpp * (1 + r.extensions) as f64;
        collisions += n * fraction * window;
        let total = r.result.transient.cpp + window;
        if total > 0.0 {
            cpu += r.timing.cpu_seconds * window_end(r, fraction) / total;
        }
    }
    PrefixCost {
        fraction,
        batches: batches_kept,
        collisions,
        cpu_seconds: cpu,
    }
}

/// The deciding numbers of a stage's verdicts: each part with a number, or the headline of
/// a verdict decided without parts. Timings (collisions per CPU second) are left out: no two
/// machines share them.
fn deciding(verdicts: &[Verdict]) -> Vec<Found> {
    let mut out = Vec::new();
    for v in verdicts {
        if v.parts.is_empty() {
            if !v.quantity.contains("CPU second") {
                out.push(Found {
                    claim: v.claim.clone(),
                    part: WHOLE_CLAIM.to_string(),
                    quantity: v.quantity.clone(),
                    value: Estimate::new(v.measured, v.error),
                    to_decide: (v.verdict == Outcome::Inconclusive)
                        .then(|| ratio(&v.needs))
                        .flatten(),
                });
            }
            continue;
        }
        for p in &v.parts {
            if let Some(e) = p.test.value {
                out.push(Found {
                    claim: v.claim.clone(),
                    part: p.name.clone(),
                    quantity: p.test.quantity.clone(),
                    value: e,
                    to_decide: (p.test.outcome == Outcome::Inconclusive)
                        .then(|| ratio(&p.test.needs))
                        .flatten(),
                });
            }
        }
    }
    out
}

/// The number named (claim, part, at position `index` among the claim's parts of that
/// name) in another judgement of the same stage: its standard error when finite and
/// positive, and its error / decisive error when open.
fn find(verdicts: &[Verdict], claim: &str, part: &str, index: usize) -> (Option<f64>, Option<f64>) {
    let Some(found) = deciding(verdicts)
        .into_iter()
        .filter(|f| f.claim == claim && f.part == part)
        .nth(index)
    else {
        return (None, None);
    };
    let se = found.value.stderr;
    let finite = se.is_finite() && se > 0.0 && found.value.value.is_finite();
    (finite.then_some(se), found.to_decide)
}

/// Weighted least-squares slope of ln(stderr) against ln(collisions), with its standard
/// error: each ln(stderr) from b batches has variance 1/(2(b - 1)) (the relative error of a
/// standard deviation from b samples). Nested prefixes are correlated, which the fit ignores,
/// so its error is approximate. None with fewer than three usable points.
pub fn exponent(points: &[(f64, f64, usize)]) -> Option<Estimate> {
    let pts: Vec<(f64, f64, f64)> = points
        .iter()
        .filter(|&&(c, s, b)| c > 0.0 && s > 0.0 && s.is_finite() && b >= 2)
        .map(|&(c, s, b)| (c.ln(), s.ln(), 2.0 * (b as f64 - 1.0)))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let w: f64 = pts.iter().map(|p| p.2).sum();
    let mx = pts.iter().map(|p| p.2 * p.0).sum::<f64>() / w;
    let my = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / w;
    let sxx: f64 = pts.iter().map(|p| p.2 * (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| p.2 * (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| Estimate::new(sxy / sxx, (1.0 / sxx).sqrt()))
}

/// Judge `stage` again on prefixes of its runs and collect every deciding number's error at
/// each. `keys` and `runs` are the stage's, in plan order; `full` its verdicts on the whole
/// windows. A prefix whose analysis fails leaves that prefix's errors empty.
pub fn error_cost(
    stage: &dyn AnyStage,
    profile: &Profile,
    keys: &[Key],
    runs: &[&Run],
    full: &[Verdict],
) -> ErrorCost {
    let mut unique: Vec<&Run> = runs.to_vec();
    unique.sort_by(|a, b| a.hash.cmp(&b.hash));
    unique.dedup_by(|a, b| a.hash == b.hash);
    let held: Vec<usize> = unique
        .iter()
        .map(|r| batches(&r.result))
        .filter(|&b| b > 0)
        .collect();
    let Some(&fewest) = held.iter().min() else {
        return ErrorCost::default();
    };
    let divisors: Vec<usize> = DIVISORS
        .into_iter()
        .filter(|&d| fewest / d >= 2 && (d != 8 || fewest / 8 >= MIN_EIGHTH_BATCHES))
        .collect();
    let mut prefixes = Vec::new();
    let mut judged: Vec<Option<Vec<Verdict>>> = Vec::new();
    for d in divisors {
        let fraction = 1.0 / d as f64;
        let cut: Vec<Run> = runs.iter().map(|r| truncate(r, fraction)).collect();
        let keyed = Keyed::from_pairs(keys.iter().zip(cut.iter()).collect());
        judged.push(
            stage
                .analyse_prefix_for(profile, &keyed)
                .ok()
                .map(|o| o.verdicts),
        );
        prefixes.push(cost_at(&unique, fraction, fewest / d));
    }
    prefixes.push(cost_at(&unique, 1.0, fewest));
    let mut seen: Vec<(String, String)> = Vec::new();
    let mut numbers = Vec::new();
    for f in deciding(full) {
        let index = seen
            .iter()
            .filter(|x| x.0 == f.claim && x.1 == f.part)
            .count();
        seen.push((f.claim.clone(), f.part.clone()));
        let e = f.value;
        if !(e.value.is_finite() && e.stderr.is_finite() && e.stderr > 0.0) {
            continue;
        }
        let at: Vec<(Option<f64>, Option<f64>)> = judged
            .iter()
            .map(|v| {
                v.as_deref()
                    .map_or((None, None), |v| find(v, &f.claim, &f.part, index))
            })
            .collect();
        let mut stderr: Vec<Option<f64>> = at.iter().map(|x| x.0).collect();
        stderr.push(Some(e.stderr));
        let to_decide: Vec<Option<f64>> = if f.to_decide.is_some() {
            at.iter().map(|x| x.1).chain([f.to_decide]).collect()
        } else {
            Vec::new()
        };
        let points: Vec<(f64, f64, usize)> = prefixes
            .iter()
            .zip(&stderr)
            .filter_map(|(p, s)| s.map(|s| (p.collisions, s, p.batches)))
            .collect();
        numbers.push(NumberAtCost {
            claim: f.claim,
            part: f.part,
            quantity: f.quantity,
            value: e.value,
            exponent: exponent(&points),
            stderr,
            to_decide,
        });
    }
    ErrorCost {
        prefixes,
        numbers,
        source: stage.errors_from(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Errors falling exactly as collisions^-1/2 fit an exponent of -1/2; errors that do not
    /// fall at all fit 0, about two of its standard errors away at 5, 10 and 20 batches (the
    /// fit can tell a flat error from a stationary one only roughly, which the Holm step of
    /// the report then accounts for).
    #[test]
    fn exponent_of_stationary_and_of_flat_errors() {
        let c: [f64; 3] = [1e6, 2e6, 4e6];
        let b = [5, 10, 20];
        let falling: Vec<(f64, f64, usize)> = (0..3)
            .map(|i| (c[i], 0.3 * (c[i] / 1e6).powf(-0.5), b[i]))
            .collect();
        let e = exponent(&falling).unwrap();
        assert!((e.value + 0.5).abs() < 1e-12, "{e}");
        let flat: Vec<(f64, f64, usize)> = (0..3).map(|i| (c[i], 0.3, b[i])).collect();
        let f = exponent(&flat).unwrap();
        assert!(f.value.abs() < 1e-12);
        let z = 0.5 / f.stderr;
        assert!(z > 1.5 && z < 2.5, "flat error {z} sigma from -1/2");
        assert!(exponent(&flat[..2]).is_none(), "two points fit no slope");
    }
}
