//! The wall temperature of chapter 4. The thesis gives none; only the drive
//! omega_i R_i / sqrt(T_w) matters (the `fig4_02` T_w check shows it), but the thesis does
//! bound the collision rate at Fig. 4.24's point (nu_av = 0.4, d_w = 75, e_n = 0.99,
//! omega_i = 1): its series ends at the snapshot t = 16882 (line 1171) after N x 40000
//! collisions (Fig. 4.17's length, line 1134), at most 40000 / 16882 = 2.37 collisions per
//! particle per unit time. That holds if the series has Fig. 4.17's N x 40000 collisions and
//! if its time is in 1/omega_i units (so t is the engine's t at omega_i = 1).
//!
//! The T_w sweep ([`TcCommon::t_wall_sweep`]) measures our rate at that point for each T_w;
//! [`select`] picks the largest T_w within the bound, and [`judged_at_both`] judges a
//! T_w-dependent part at T_w = 1 and at that T_w (rule 13 of the verdict rules: a part that
//! holds at one and fails at the other is "inconclusive: T_w not given").

use anyhow::{Context, Result};

use super::runs::{Case, TcCommon, MILD, WIDE};
use crate::analysis::{fmt_sig, Estimate, Keyed, Needs, Outcome, RunSet, Test};
use crate::pipeline::Run;

/// Collisions per particle of the thesis's centre-of-mass series (line 1134).
pub const THESIS_CPP: f64 = 40000.0;
/// Time of the thesis's last snapshot of Fig. 4.24 (line 1171), in 1/omega_i units.
pub const THESIS_T_END: f64 = 16882.0;
/// Blocks of the sampling window for the rate's batch-means error.
const RATE_BLOCKS: usize = 10;

/// The thesis's bound on the collision rate at Fig. 4.24's point: 40000 / 16882 collisions
/// per particle per unit time.
pub fn rate_bound() -> f64 {
    THESIS_CPP / THESIS_T_END
}

/// The sweep's case at wall temperature `t_wall`: nu_av = 0.4, d_w = 75, e_n = 0.99 and the
/// highest omega_i (1).
pub fn sweep_case(c: &TcCommon, t_wall: f64) -> Case {
    let top = *c.omega.last().unwrap_or(&1.0);
    c.at_t_wall(&c.case(2, WIDE, c.e_n[MILD], top), t_wall)
}

/// The omega_i from which a part depends on T_w (the issue: the omega_i >= 0.5 parts of C4.3
/// and C4.7, where the wall moves at 19-90 times its thermal speed).
pub const HIGH_OMEGA: f64 = 0.5;

/// `case` at the reruns' wall temperature [`TcCommon::t_wall_low`].
pub fn low(c: &TcCommon, case: &Case) -> Case {
    c.at_t_wall(case, c.t_wall_low)
}

/// The profile's omega_i at and above [`HIGH_OMEGA`].
pub fn high_omegas(c: &TcCommon) -> Vec<f64> {
    c.omega
        .iter()
        .copied()
        .filter(|&w| w >= HIGH_OMEGA)
        .collect()
}

/// Every run of the sweep.
pub fn sweep_runs(c: &TcCommon) -> RunSet {
    let mut set = RunSet::new();
    for &t in &c.t_wall_sweep {
        let (k, cfg) = c.run(&sweep_case(c, t));
        set.push(k, cfg);
    }
    set
}

/// Collisions per particle per unit time over a series' sampling window (points at or after
/// `from_cpp`): the total slope, with the batch-means error of the slopes of
/// [`RATE_BLOCKS`] equal blocks. `None` with fewer than two points per block.
pub fn window_rate(t: &[f64], cpp: &[f64], from_cpp: f64) -> Option<Estimate> {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(cpp)
        .filter(|(_, &c)| c >= from_cpp)
        .map(|(&t, &c)| (t, c))
        .collect();
    let per = pts.len() / RATE_BLOCKS;
    if per < 2 {
        return None;
    }
    let slope = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1) / (b.0 - a.0);
    let total = slope(pts[0], pts[pts.len() - 1]);
    let blocks: Vec<f64> = (0..RATE_BLOCKS)
        .map(|k| slope(pts[k * per], pts[(k + 1) * per - 1]))
        .collect();
    let n = blocks.len() as f64;
    let mean = blocks.iter().sum::<f64>() / n;
    let var = blocks.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Some(Estimate::new(total, (var / n).sqrt()))
}

/// A grid run's collision rate over its sampling window.
pub fn collision_rate(run: &Run) -> Result<Estimate> {
    let s = run
        .result
        .series
        .as_ref()
        .context("sweep run has no series")?;
    window_rate(&s.t, &s.cpp, run.result.transient.cpp)
        .context("sweep run's series has too few points for a rate")
}

/// Which T_w the sweep selects.
#[derive(Clone, Debug, PartialEq)]
pub enum Selection {
    /// The largest swept T_w whose rate is at most the bound.
    At(f64),
    /// No swept T_w reaches the bound (the rate at the lowest is the second field).
    NotInferable(f64),
}

/// The largest T_w of `rates` (T_w, rate) whose measured rate is at most `bound`. The
/// thesis's figure carries no error, so the measured mean is compared (our errors are below
/// 1 % of the rate).
pub fn select(rates: &[(f64, Estimate)], bound: f64) -> Selection {
    rates
        .iter()
        .filter(|(_, r)| r.value <= bound)
        .map(|&(t, _)| t)
        .max_by(f64::total_cmp)
        .map_or_else(
            || {
                let lowest = rates
                    .iter()
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .map_or(f64::NAN, |p| p.1.value);
                Selection::NotInferable(lowest)
            },
            Selection::At,
        )
}

/// The sweep measured: the rate at each T_w, and the selection.
pub struct Sweep {
    /// (T_w, collisions per particle per unit time), as swept.
    pub rates: Vec<(f64, Estimate)>,
    /// The selected T_w.
    pub selection: Selection,
}

impl Sweep {
    /// Measure the sweep's runs.
    pub fn measure(c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Sweep> {
        let mut rates = Vec::new();
        for &t in &c.t_wall_sweep {
            let run = c.get(r, &sweep_case(c, t))?;
            rates.push((t, collision_rate(run)?));
        }
        let selection = select(&rates, rate_bound());
        Ok(Sweep { rates, selection })
    }

    /// The sentence the T_w-dependent stages state among their assumptions.
    pub fn statement(&self, c: &TcCommon) -> String {
        let rates: Vec<String> = self
            .rates
            .iter()
            .map(|(t, r)| {
                format!(
                    "T_w = {t}: {} +/- {}",
                    fmt_sig(r.value, 3),
                    fmt_sig(r.stderr, 2)
                )
            })
            .collect();
        let chosen = match self.selection {
            Selection::At(t) if t == c.t_wall_low => format!("the largest T_w within it is {t}, at which the T_w-dependent parts are judged a second time"),
            Selection::At(t) => format!("the largest T_w within it is {t}, but this profile reruns the T_w-dependent parts at T_w = {} (chosen from the quick sweep): the second judgement is at {}", c.t_wall_low, c.t_wall_low),
            Selection::NotInferable(low) => format!("no swept T_w reaches it (the rate at the lowest is {}): T_w not inferable; the second judgement is at T_w = {}", fmt_sig(low, 3), c.t_wall_low),
        };
        format!(
            "T_w (not given by the thesis): the thesis's collision rate at Fig. 4.24's point is at most {THESIS_CPP} / {THESIS_T_END} = {} collisions per particle per unit time (last snapshot t = {THESIS_T_END}, line 1171), assuming its series has Fig. 4.17's N x {THESIS_CPP} collisions (line 1134) and its time is in 1/omega_i units. Ours over the sampling window at nu_av = 0.4, d_w = 75, e_n = 0.99, omega_i = 1 (collisions per particle = pair collisions / N): {}; {chosen}. Only omega_i R_i / sqrt(T_w) matters (the fig4_02 T_w check).",
            fmt_sig(rate_bound(), 3),
            rates.join(", ")
        )
    }
}

/// Rule 13: a T_w-dependent part judged at T_w = 1 (`main`) and at [`TcCommon::t_wall_low`]
/// (`low`). The same outcome at both stands; one that holds at one and fails at the other is
/// "inconclusive: T_w not given". When the sweep reaches the thesis's rate at no T_w, the
/// part says "T_w not inferable" and, with no T_w to judge it at a second time (the profile
/// then sets t_wall_low = t_wall), stands at T_w = 1.
pub fn judged_at_both(c: &TcCommon, sweep: &Sweep, main: Test, low: Test) -> Test {
    let shown = |v: Option<Estimate>| {
        v.map_or("-".to_string(), |v| {
            format!("{} +/- {}", fmt_sig(v.value, 3), fmt_sig(v.stderr, 2))
        })
    };
    let note = match sweep.selection {
        Selection::NotInferable(rate) => format!(
            " T_w not inferable: the collision rate at Fig. 4.24's point stays above the thesis's {} at every swept T_w ({} at the lowest), so this T_w-dependent part is judged at T_w = {} alone; revised 2026-12-23 after review; from thesis lines 1134 and 1171 (rule 13).",
            fmt_sig(rate_bound(), 3),
            fmt_sig(rate, 3),
            c.t_wall
        ),
        Selection::At(t) if t != c.t_wall_low => format!(
            " The sweep selects T_w = {t}, but this profile's second judgement is at T_w = {}.",
            c.t_wall_low
        ),
        Selection::At(_) => String::new(),
    };
    if c.t_wall_low == c.t_wall {
        let mut t = main;
        t.criterion.push_str(&note);
        return t;
    }
    let (om, vm, qm) = (main.outcome, main.value, main.quantity.clone());
    let (ol, vl) = (low.outcome, low.value);
    let criterion = format!(
        "{} Judged at T_w = {} ({om}, {qm} = {}) and at T_w = {} ({ol}, {}); revised 2026-12-23 after review; from thesis lines 1134 and 1171 (rule 13: the thesis gives no T_w).{note}",
        main.criterion,
        c.t_wall,
        shown(vm),
        c.t_wall_low,
        shown(vl)
    );
    let mut t = main;
    t.criterion = criterion;
    match rule13(om, ol) {
        Rule13::Stands => {}
        Rule13::TwNotGiven => {
            t.outcome = Outcome::Inconclusive;
            t.needs = Some(Needs::Other(
                "T_w not given: the outcome differs between T_w = 1 and the T_w of the thesis's collision rate".into(),
            ));
        }
        Rule13::UndecidedAtLow => {
            t.outcome = Outcome::Inconclusive;
            t.needs = low.needs;
        }
    }
    t
}

/// How rule 13 combines the outcomes at the two T_w.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule13 {
    /// The outcome at T_w = 1 stands (the same at both, or undecided at T_w = 1).
    Stands,
    /// Holds at one T_w and fails at the other: "inconclusive: T_w not given".
    TwNotGiven,
    /// Decided at T_w = 1, undecided at the other: inconclusive, needing what that one needs.
    UndecidedAtLow,
}

fn rule13(main: Outcome, low: Outcome) -> Rule13 {
    use Outcome::*;
    match (main, low) {
        (Reproduced, NotReproduced) | (NotReproduced, Reproduced) => Rule13::TwNotGiven,
        (Reproduced | NotReproduced, Inconclusive) => Rule13::UndecidedAtLow,
        _ => Rule13::Stands,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound is the thesis's two numbers' ratio: 2.37, below the 2.4 quoted in the issue.
    #[test]
    fn bound_is_collisions_over_time() {
        assert!((rate_bound() - 2.3694).abs() < 1e-4);
    }

    /// The selection takes the largest T_w at or below the bound, whatever the sweep order,
    /// and calls a sweep that never reaches it not inferable, with the lowest T_w's rate.
    #[test]
    fn selects_largest_t_wall_within_bound() {
        let e = |v| Estimate::new(v, 0.01);
        let rates = vec![
            (1.0, e(6.4)),
            (0.3, e(3.5)),
            (0.1, e(2.0)),
            (0.03, e(1.1)),
            (0.01, e(0.6)),
        ];
        assert_eq!(select(&rates, 2.37), Selection::At(0.1));
        let mut shuffled = rates.clone();
        shuffled.reverse();
        assert_eq!(select(&shuffled, 2.37), Selection::At(0.1));
        // Exactly at the bound counts as within it ("at most").
        assert_eq!(
            select(&[(1.0, e(3.0)), (0.3, e(2.37))], 2.37),
            Selection::At(0.3)
        );
        let flat = vec![(1.0, e(6.4)), (0.1, e(5.9)), (0.01, e(5.8))];
        assert_eq!(select(&flat, 2.37), Selection::NotInferable(5.8));
    }

    /// Rule 13: a part that holds at one T_w and fails at the other is "T_w not given"; the
    /// same outcome at both stands; undecided at the second T_w leaves it undecided.
    #[test]
    fn rule_13_combines_two_wall_temperatures() {
        use Outcome::*;
        assert_eq!(rule13(Reproduced, NotReproduced), Rule13::TwNotGiven);
        assert_eq!(rule13(NotReproduced, Reproduced), Rule13::TwNotGiven);
        assert_eq!(rule13(Reproduced, Reproduced), Rule13::Stands);
        assert_eq!(rule13(NotReproduced, NotReproduced), Rule13::Stands);
        assert_eq!(rule13(Reproduced, Inconclusive), Rule13::UndecidedAtLow);
        assert_eq!(rule13(Inconclusive, Reproduced), Rule13::Stands);
    }

    /// A series at a constant rate of 3 collisions per particle per unit time gives 3 with a
    /// zero error; the transient before `from_cpp` (at another rate) is left out; a series
    /// too short for the blocks gives none.
    #[test]
    fn window_rate_is_slope_of_window() {
        let mut t = Vec::new();
        let mut cpp = Vec::new();
        for i in 0..50 {
            t.push(i as f64);
            cpp.push(10.0 * i as f64);
        }
        for i in 1..=100 {
            t.push(49.0 + i as f64);
            cpp.push(490.0 + 3.0 * i as f64);
        }
        let r = window_rate(&t, &cpp, 490.0).unwrap();
        assert!((r.value - 3.0).abs() < 1e-12, "{r:?}");
        assert!(r.stderr < 1e-12);
        assert!(window_rate(&t[..10], &cpp[..10], 0.0).is_none());
    }
}
