//! Replayable specs of the vortex-count tests of [`Vortices`] (rule 11): C5.2-C5.4's "n
//! vortices", C3.6's "an even number of vortices" and C5.5's "V_r(z) periodic" (at least n
//! sign changes). A spec records the count's two bounds (its first curve: lower, upper) and
//! each cell's circulation at its vortex centre (its second curve), with the significance
//! and bin counts in its [`Kind::Vortices`]; [`replay`] rebuilds the [`Vortices`] from them
//! and runs the same test.

use serde::{Deserialize, Serialize};

use super::claim::Test;
use super::cylinder::Vortices;
use super::exact::Bounded;
use super::spec::{Kind, Point, Spec};
use super::Estimate;

/// What a vortex count must be.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VortexRule {
    /// Exactly this many ([`Vortices::count_test`]).
    Exactly(usize),
    /// Even, at least two ([`Vortices::even_test`]).
    Even,
    /// At least this many sign changes ([`Vortices::at_least_test`]).
    AtLeast(usize),
}

impl VortexRule {
    /// Whether a count of exactly `n` obeys the rule.
    pub fn holds(&self, n: usize) -> bool {
        match self {
            VortexRule::Exactly(m) => n == *m,
            VortexRule::Even => n >= 2 && n.is_multiple_of(2),
            VortexRule::AtLeast(m) => n >= *m,
        }
    }

    /// Whether a count between `lo` and `hi` refutes the rule whatever it is.
    pub fn refuted(&self, lo: usize, hi: usize) -> bool {
        match self {
            VortexRule::Exactly(m) => lo > *m || hi < *m,
            VortexRule::Even => lo == hi && (lo < 2 || lo % 2 == 1),
            VortexRule::AtLeast(m) => hi < *m,
        }
    }

    /// The count the rule asks for (the least one, for a lower bound or an even count): what
    /// [`super::reach`] places the bounds at or away from.
    pub fn target(&self) -> usize {
        match self {
            VortexRule::Exactly(m) | VortexRule::AtLeast(m) => *m,
            VortexRule::Even => 2,
        }
    }
}

impl Vortices {
    /// The count with its bounds.
    pub fn bounds(&self) -> Bounded {
        Bounded {
            count: self.count,
            max: self.max_count,
        }
    }
}

/// The spec of a test of `rule` on `v`.
pub fn spec(v: &Vortices, rule: VortexRule) -> Spec {
    let bounds = v.bounds();
    let cells = v
        .crossings
        .iter()
        .zip(&v.circulation)
        .map(|(&z, &g)| Point {
            x: z,
            y: g,
            at: format!("vortex centre z = {}", super::fmt_sig(z, 3)),
        })
        .collect();
    Spec {
        kind: Kind::Vortices {
            rule,
            periodic: v.periodic,
            km: v.km,
            resolved: v.resolved,
            nz: v.nz,
        },
        k: v.k,
        curves: vec![bounds.points(), cells],
        negated: false,
        outcome: None,
    }
}

/// The test of `rule` run again on the vortices a spec records (None for another kind).
pub(crate) fn replay(spec: &Spec) -> Option<Test> {
    let Kind::Vortices {
        rule,
        periodic,
        km,
        resolved,
        nz,
    } = spec.kind
    else {
        return None;
    };
    let bounds = Bounded::of_points(spec.curves.first().map_or(&[], Vec::as_slice));
    let cells = spec.curves.get(1).map_or(&[][..], Vec::as_slice);
    let v = Vortices {
        count: bounds.count,
        max_count: bounds.max,
        crossings: cells.iter().map(|p| p.x).collect(),
        cells: Vec::new(),
        circulation: cells.iter().map(|p| p.y).collect(),
        k: spec.k,
        km,
        periodic,
        resolved,
        nz,
    };
    Some(match rule {
        VortexRule::Exactly(n) => v.count_test(n),
        VortexRule::Even => v.even_test(),
        VortexRule::AtLeast(n) => v.at_least_test("replayed", n),
    })
}

/// A spec of the same test on `count` vortices bounded by `max`, whose cells' circulations
/// alternate in sense at `far` (resolved), spread evenly over the recorded centres' span.
pub(crate) fn with_count(spec: &Spec, count: usize, max: usize, far: f64) -> Spec {
    let recorded = spec.curves.get(1).map_or(&[][..], Vec::as_slice);
    let (lo, hi) = recorded
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let error = recorded.first().map_or(Estimate::new(0.0, 1.0), |p| p.y);
    let cells = (0..count)
        .map(|i| {
            let x = lo + (hi - lo) * (i as f64 + 0.5) / count as f64;
            let sense = if i % 2 == 0 { 1.0 } else { -1.0 };
            Point {
                x,
                y: Estimate {
                    value: sense * far,
                    ..error
                },
                at: format!("vortex centre z = {}", super::fmt_sig(x, 3)),
            }
        })
        .collect();
    Spec {
        curves: vec![Bounded { count, max }.points(), cells],
        ..spec.clone()
    }
}
