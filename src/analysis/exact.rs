//! Tests decided by exact values, with no standard error (rule 11's replayable specs for the
//! tests a stage used to build by hand): a count that must be zero or not (C4.10's overlapped
//! particles), one run's extreme value at or below a limit (C3.4's shortest collision
//! interval), the largest shift of a located feature within a limit (C5.7's vortex centres),
//! and two counts known between bounds that must agree (C5.7's and Q1-Q2's vortex counts).
//! Each records a [`Spec`] whose [`Spec::replay`] calls the same function on the recorded
//! numbers.

use serde::{Deserialize, Serialize};

use super::claim::Test;
use super::spec::{Kind, Point, Spec};
use super::{Estimate, Outcome};

/// The rule an exact value must obey.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ExactRule {
    /// Exactly zero (a count of what must not happen).
    Zero,
    /// Above zero (a count of what must happen).
    Positive,
    /// At or below the limit.
    AtMost(f64),
}

impl ExactRule {
    /// Whether `value` obeys the rule.
    pub fn holds(&self, value: f64) -> bool {
        match self {
            ExactRule::Zero => value == 0.0,
            ExactRule::Positive => value > 0.0,
            ExactRule::AtMost(limit) => value <= *limit,
        }
    }
}

/// An exact value under `rule`: reproduced when it obeys it, not reproduced otherwise (there
/// is no error to be inconclusive about). The criterion is the caller's; the deciding number
/// is `value` as `quantity`, exact.
pub fn exact(rule: ExactRule, criterion: impl Into<String>, quantity: &str, value: f64) -> Test {
    let outcome = if rule.holds(value) {
        Outcome::Reproduced
    } else {
        Outcome::NotReproduced
    };
    let e = Estimate::new(value, 0.0);
    Test::new(outcome, criterion)
        .deciding(quantity, e)
        .recorded(Spec::single(Kind::Exact { rule }, 0.0, e), true)
}

/// A count known between a lower and an upper bound (equal when it is bounded exactly).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bounded {
    /// The lower bound (the count found).
    pub count: usize,
    /// The upper bound.
    pub max: usize,
}

impl Bounded {
    /// Whether the bounds meet.
    pub fn exact(&self) -> bool {
        self.count == self.max
    }

    /// The bounds as a spec's curve: lower, then upper, exact.
    pub(crate) fn points(&self) -> Vec<Point> {
        [("lower bound", self.count), ("upper bound", self.max)]
            .into_iter()
            .enumerate()
            .map(|(i, (at, n))| Point {
                x: i as f64,
                y: Estimate::new(n as f64, 0.0),
                at: at.to_string(),
            })
            .collect()
    }

    /// The bounds a spec's curve records (as [`Bounded::points`] wrote them).
    pub(crate) fn of_points(c: &[Point]) -> Bounded {
        let n = |i: usize| c.get(i).map_or(0, |p| p.y.value.max(0.0).round() as usize);
        Bounded {
            count: n(0),
            max: n(1),
        }
    }
}

/// "The two counts are equal" (C5.7's "e_n = 0.99 has the elastic vortex count", Q1-Q2's
/// "same vortex count"): reproduced when both are bounded exactly and equal, not reproduced
/// when both are bounded exactly and differ, inconclusive otherwise. The deciding number is
/// `a`'s count as `quantity`.
pub fn same_count(criterion: &str, quantity: String, a: Bounded, b: Bounded) -> Test {
    let outcome = match (a.exact() && b.exact(), a.count == b.count) {
        (true, true) => Outcome::Reproduced,
        (true, false) => Outcome::NotReproduced,
        _ => Outcome::Inconclusive,
    };
    let spec = Spec {
        kind: Kind::SameCount,
        k: 0.0,
        curves: vec![a.points(), b.points()],
        negated: false,
        outcome: None,
    };
    Test::new(outcome, criterion)
        .deciding(quantity, Estimate::new(a.count as f64, 0.0))
        .recorded(spec, true)
}

/// [`same_count`] again on a spec's two bounded counts.
pub(crate) fn replay_same_count(spec: &Spec) -> Test {
    let c = |i: usize| Bounded::of_points(spec.curves.get(i).map_or(&[], Vec::as_slice));
    same_count("replayed", String::new(), c(0), c(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each rule decides both ways, and its spec replays to the same outcome.
    #[test]
    fn an_exact_value_decides_and_replays() {
        for (rule, good, bad) in [
            (ExactRule::Zero, 0.0, 3.0),
            (ExactRule::Positive, 2.0, 0.0),
            (ExactRule::AtMost(1e-11), 1e-12, 1e-10),
        ] {
            let t = exact(rule, "c", "n", good);
            assert_eq!(t.outcome, Outcome::Reproduced, "{rule:?}");
            assert_eq!(t.specs[0].replay().outcome, Outcome::Reproduced);
            let t = exact(rule, "c", "n", bad);
            assert_eq!(t.outcome, Outcome::NotReproduced, "{rule:?}");
            assert_eq!(t.specs[0].replay().outcome, Outcome::NotReproduced);
        }
    }

    /// Equal exact counts agree; unequal exact ones do not; an open bound leaves it open.
    #[test]
    fn two_bounded_counts_agree_only_when_exact() {
        let b = |count, max| Bounded { count, max };
        let t = same_count("c", "n".into(), b(4, 4), b(4, 4));
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(
            same_count("c", "n".into(), b(4, 4), b(2, 2)).outcome,
            Outcome::NotReproduced
        );
        let open = same_count("c", "n".into(), b(2, 4), b(4, 4));
        assert_eq!(open.outcome, Outcome::Inconclusive);
        assert_eq!(open.specs[0].replay().outcome, Outcome::Inconclusive);
        assert_eq!(t.specs[0].replay().outcome, Outcome::Reproduced);
    }
}
