//! Rule 3 of the verdict rules, by influence: a run that never reached its steady state gates
//! a curve test only if the test's outcome depends on it. The test is replayed with that run's
//! points left out, moved far above the rest and moved far below the rest; if any replay
//! changes the outcome, the run gates the test ([`Test::gated`]); otherwise the test is judged
//! and its criterion names the unsteady runs it does not depend on. Every single-curve test of
//! [`Curve`] goes through [`Curve::judged`], so the rule is applied once, uniformly.

use super::claim::Test;
use super::curve::{Curve, CurvePt};
use super::Estimate;

/// How far "far above or far below the rest" is: this many times the span of the other
/// points' values plus their largest error, beyond their extreme.
const FAR: f64 = 100.0;

impl Curve {
    /// The runs behind unsteady points, each once.
    pub fn unsteady_runs(&self) -> Vec<String> {
        let mut runs: Vec<String> = Vec::new();
        for r in self.pts.iter().filter_map(|p| p.unsteady.as_ref()) {
            if !runs.contains(r) {
                runs.push(r.clone());
            }
        }
        runs
    }

    /// The same curve with every point marked steady.
    fn marked_steady(&self) -> Curve {
        let mut c = self.clone();
        for p in &mut c.pts {
            p.unsteady = None;
        }
        c
    }

    /// The three replays of rule 3 for run `run`: its points left out, moved far above the
    /// others and moved far below them (errors kept). None when the run holds every finite
    /// point (nothing to compare it with).
    fn without(&self, run: &str) -> Option<[Curve; 3]> {
        let mine = |p: &CurvePt| p.unsteady.as_deref() == Some(run);
        let rest: Vec<&CurvePt> = self
            .pts
            .iter()
            .filter(|p| !mine(p) && p.y.value.is_finite())
            .collect();
        if rest.is_empty() {
            return None;
        }
        let lo = rest.iter().map(|p| p.y.value).fold(f64::INFINITY, f64::min);
        let hi = rest
            .iter()
            .map(|p| p.y.value)
            .fold(f64::NEG_INFINITY, f64::max);
        let err = rest
            .iter()
            .map(|p| p.y.stderr)
            .filter(|e| e.is_finite())
            .fold(0.0, f64::max);
        let reach = FAR * ((hi - lo) + err).max(f64::MIN_POSITIVE);
        let steady = self.marked_steady();
        let mut left_out = steady.clone();
        left_out.pts.retain(|p| {
            !self
                .pts
                .iter()
                .any(|q| mine(q) && q.x == p.x && q.at == p.at)
        });
        let moved = |to: f64| {
            let mut c = steady.clone();
            for (p, q) in c.pts.iter_mut().zip(&self.pts) {
                if mine(q) {
                    p.y = Estimate::new(to, q.y.stderr);
                }
            }
            c
        };
        Some([left_out, moved(hi + reach), moved(lo - reach)])
    }

    /// Rule 3 by influence: `judge` is the test, replayed on this curve with every point marked
    /// steady and then once per unsteady run with that run's points left out, moved far above
    /// and moved far below the rest. The runs whose replays change the outcome gate it; if
    /// none does, it is judged, and its criterion names the unsteady runs it does not depend
    /// on. A curve without unsteady points is judged directly.
    pub fn judged(&self, judge: impl Fn(&Curve) -> Test) -> Test {
        let runs = self.unsteady_runs();
        let steady = self.marked_steady();
        let test = judge(&steady);
        if runs.is_empty() {
            return test;
        }
        let influential: Vec<String> = runs
            .iter()
            .filter(|r| match self.without(r) {
                None => true,
                Some(replays) => replays.iter().any(|c| judge(c).outcome != test.outcome),
            })
            .cloned()
            .collect();
        if !influential.is_empty() {
            return test.gated(&influential);
        }
        let mut test = test;
        test.criterion = format!(
            "{} Judged although {} of its runs never reached a steady state ({}): its outcome is the same with their points left out, or moved far above or far below the rest (rule 3, revised 2026-12-23 after review).",
            test.criterion,
            runs.len(),
            runs.join("; ")
        );
        test
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Outcome;

    /// C2.18's case: 8 points of which 6 are resolved outside the band of a reference, and one
    /// unsteady point at e_n = 0.2 whose removal, or its move far above or below the rest,
    /// leaves the majority outside: the part keeps its outcome (reproduced: it departs) and
    /// its criterion names the run. An unsteady point that decides a two-point monotonic test
    /// still gates it.
    #[test]
    fn an_unsteady_run_that_changes_nothing_does_not_gate() {
        let mut c = Curve::new("Q / Q_theory", "e_n");
        let ys = [1.6, 1.7, 1.8, 1.9, 1.95, 2.0, 1.02, 0.99];
        for (i, &y) in ys.iter().enumerate() {
            let x = 0.2 + 0.1 * i as f64;
            c.push(CurvePt {
                unsteady: (i == 0).then(|| "e_n = 0.2".to_string()),
                ..CurvePt::new(x, Estimate::new(y, 0.02), format!("e_n = {x}"))
            });
        }
        let t = c.departs_from("theory", |_| 1.0, 0.1, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced, "{}", t.criterion);
        assert!(t.criterion.contains("Judged although 1 of its runs"));
        assert!(t.criterion.contains("e_n = 0.2"));

        let mut two = Curve::new("y", "x");
        two.push(CurvePt::new(1.0, Estimate::new(1.0, 0.01), "x = 1"));
        two.push(CurvePt {
            unsteady: Some("run 2".into()),
            ..CurvePt::new(2.0, Estimate::new(2.0, 0.01), "x = 2")
        });
        let t = two.monotonic(crate::analysis::trend::Dir::Increasing, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("not steady"));
    }
}
