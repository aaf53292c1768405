//! Brackets on a critical value from a grid (C5.11's critical omega_i for Taylor-like
//! vortices at two e_n): each bounded below by the largest grid value decided without the
//! feature and above by the smallest decided with it, either bound possibly missing. "The
//! critical value at the second rises above the first's" is decided by the brackets alone,
//! exact. Its spec (rule 11) records the four bounds (NaN where missing), and its replay
//! calls the same function on them.

use serde::Serialize;

use super::claim::Test;
use super::spec::{Kind, Point, Spec};
use super::{fmt_sig, Estimate, Needs, Outcome};

/// Bounds (lo, hi] on a critical value: lo the largest grid value without the feature below
/// every grid value with it, hi the smallest with it; None where the grid does not bracket
/// it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bracket {
    /// The lower bound.
    pub lo: Option<f64>,
    /// The upper bound.
    pub hi: Option<f64>,
}

impl Bracket {
    /// The bracket of grid `points` (value, feature present or absent or undecided).
    pub fn of(points: &[(f64, Outcome)]) -> Bracket {
        let hi = points
            .iter()
            .filter(|p| p.1 == Outcome::Reproduced)
            .map(|p| p.0)
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.min(x))));
        let lo = points
            .iter()
            .filter(|p| p.1 == Outcome::NotReproduced && hi.is_none_or(|h| p.0 < h))
            .map(|p| p.0)
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        Bracket { lo, hi }
    }

    /// In words, as omega_c's bounds.
    pub fn describe(&self) -> String {
        match (self.lo, self.hi) {
            (Some(l), Some(h)) => format!("{} < omega_c <= {}", fmt_sig(l, 3), fmt_sig(h, 3)),
            (None, Some(h)) => format!(
                "omega_c <= {} (no lower omega_i decided vortex-free)",
                fmt_sig(h, 3)
            ),
            (Some(l), None) => format!(
                "omega_c > {} (no higher omega_i decided with vortices)",
                fmt_sig(l, 3)
            ),
            (None, None) => "undecided".into(),
        }
    }

    fn points(&self) -> Vec<Point> {
        [("lower bound", self.lo), ("upper bound", self.hi)]
            .into_iter()
            .enumerate()
            .map(|(i, (at, v))| Point {
                x: i as f64,
                y: Estimate::new(v.unwrap_or(f64::NAN), 0.0),
                at: at.to_string(),
            })
            .collect()
    }

    fn of_points(c: &[Point]) -> Bracket {
        let v = |i: usize| c.get(i).map(|p| p.y.value).filter(|v| v.is_finite());
        Bracket { lo: v(0), hi: v(1) }
    }
}

/// "omega_c(e_low) > omega_c(e_high)": reproduced when the brackets are disjoint that way,
/// not reproduced when disjoint the other way (or the low-e_n bound lies wholly below),
/// otherwise inconclusive; gated by the runs in `unsteady` (rule 3). `point_cost` says what
/// a grid point costs, for what the part needs.
pub fn rises(
    high: Bracket,
    low: Bracket,
    e_high: f64,
    e_low: f64,
    point_cost: &str,
    unsteady: &[String],
) -> Test {
    let crit = format!(
        "The critical omega_i at e_n = {e_low} lies above that at e_n = {e_high}: its lower bound at or above the other's upper bound (brackets from the grid; a point counts as with or without vortices only when decided, see the vortex count)."
    );
    let above = matches!((low.lo, high.hi), (Some(l), Some(h)) if l >= h);
    let below = matches!((low.hi, high.lo), (Some(h), Some(l)) if h <= l);
    let outcome = if above {
        Outcome::Reproduced
    } else if below {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    };
    let value = low.hi.or(low.lo).unwrap_or(f64::NAN);
    let spec = Spec {
        kind: Kind::Rises {
            levels: [e_high, e_low],
        },
        k: 0.0,
        curves: vec![high.points(), low.points()],
        negated: false,
        outcome: None,
    };
    Test::new(outcome, crit)
        .deciding(
            format!(
                "bound on omega_c at e_n = {e_low} ({}; at e_n = {e_high}: {})",
                low.describe(),
                high.describe()
            ),
            Estimate::new(value, 0.0),
        )
        .needs(Needs::Other(format!(
            "out of range at this profile: omega_i values bracketing the onset at both e_n, runs longer where undecided ({point_cost})"
        )))
        .recorded(spec, unsteady.is_empty())
        .gated(unsteady)
}

/// [`rises`] again on a spec's two brackets.
pub(crate) fn replay(spec: &Spec, levels: [f64; 2]) -> Test {
    let b = |i: usize| Bracket::of_points(spec.curves.get(i).map_or(&[], Vec::as_slice));
    rises(b(0), b(1), levels[0], levels[1], "", &[])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::reach::{reach, Reachability};

    /// Disjoint upward, disjoint downward, overlapping: each replays the same, gated or not,
    /// and the kind reaches both verdicts.
    #[test]
    fn brackets_decide_a_rise_and_replay() {
        let b = |lo: Option<f64>, hi: Option<f64>| Bracket { lo, hi };
        for (high, low, want) in [
            (
                b(Some(0.1), Some(0.2)),
                b(Some(0.3), Some(0.4)),
                Outcome::Reproduced,
            ),
            (
                b(Some(0.3), Some(0.4)),
                b(None, Some(0.2)),
                Outcome::NotReproduced,
            ),
            (
                b(None, Some(0.1)),
                b(None, Some(0.1)),
                Outcome::Inconclusive,
            ),
        ] {
            let t = rises(high, low, 1.0, 0.9, "", &[]);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs[0].outcome, Some(want));
            assert_eq!(t.specs[0].replay().outcome, want);
            assert_eq!(reach(&t.specs[0]).unwrap().1, Reachability::Both);
            let gated = rises(high, low, 1.0, 0.9, "", &["run".into()]);
            assert_eq!(gated.outcome, Outcome::Inconclusive);
            assert_eq!(gated.specs[0].outcome, None);
            assert_eq!(gated.specs[0].replay().outcome, want);
        }
        let grid = [
            (0.1, Outcome::NotReproduced),
            (0.2, Outcome::Inconclusive),
            (0.3, Outcome::Reproduced),
        ];
        assert_eq!(Bracket::of(&grid), b(Some(0.1), Some(0.3)));
    }
}
