//! Replayable specs of the trend tests (rule 11's reachability): every test of
//! [`super::curve`] records in its [`Test`] what it was (its [`Kind`] with the parameters it was
//! called with: target, factor, band, k) and what it was applied to (its curves' abscissae,
//! ordinates, standard errors, degrees of freedom and places). [`Spec::replay`] runs the same
//! test again on those numbers, or on constructed ones ([`super::reach`]), through the same
//! code: a replay cannot drift from the judgement it replays.

use serde::{Deserialize, Serialize};

use super::claim::Test;
use super::curve::{self, Curve, CurvePt};
use super::exact::ExactRule;
use super::trend::{Dir, Turn};
use super::vortex_count::VortexRule;
use super::{Estimate, Outcome};

/// How a part's specs combine into its outcome.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Join {
    /// One test: the part is its one spec's outcome.
    #[default]
    Single,
    /// [`Test::every`] over one spec per point: reproduced when every point is, refuted when
    /// a point's refutation survives Bonferroni.
    Every,
    /// [`super::readings::judged_under`] over one spec per reading: the readings' outcome
    /// where they agree, inconclusive where they do not.
    Readings,
    /// [`Test::against_null`] of two specs: the first must hold (its refutation refutes the
    /// part), the second is the null reference that must hold too for the part to.
    AgainstNull,
    /// Combined from tests that were themselves combinations: not replayable as a whole.
    Opaque,
}

impl Join {
    /// Whether it is [`Join::Single`] (left out of serialised tests).
    pub fn is_single(&self) -> bool {
        *self == Join::Single
    }

    /// The join of a combination of `children`: `join` when each child is a single test
    /// with one spec, otherwise [`Join::Opaque`].
    pub fn of<'a>(join: Join, children: impl IntoIterator<Item = &'a Test>) -> Join {
        if children
            .into_iter()
            .all(|t| t.join == Join::Single && t.specs.len() == 1)
        {
            join
        } else {
            Join::Opaque
        }
    }

    /// The outcome of a part joined this way from `specs`, each replayed as it stands (None
    /// for [`Join::Opaque`], or a single join without exactly one spec).
    pub fn replay(&self, specs: &[Spec]) -> Option<Outcome> {
        match self {
            Join::Single => match specs {
                [s] => Some(s.replay().outcome),
                _ => None,
            },
            Join::Every => Some(
                Test::every(
                    "replayed",
                    specs
                        .iter()
                        .map(|s| (String::new(), None, s.replay()))
                        .collect(),
                )
                .outcome,
            ),
            Join::Readings => Some(
                super::readings::judged_under(
                    specs
                        .iter()
                        .enumerate()
                        .map(|(i, s)| (i.to_string(), s.replay()))
                        .collect(),
                )
                .outcome,
            ),
            Join::AgainstNull => match specs {
                [a, b] => Some(Test::null_outcome(a.replay().outcome, b.replay().outcome)),
                _ => None,
            },
            Join::Opaque => None,
        }
    }
}

/// Which trend test a spec replays, with the parameters it was called with (other than k).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Kind {
    /// [`curve::sign`]: one estimate above (`positive`) or below zero.
    Sign { positive: bool },
    /// [`curve::beyond`]: one estimate above or below `threshold`.
    Beyond { threshold: f64, above: bool },
    /// [`curve::matches`]: one estimate equal to `reference` within `tolerance`.
    Matches { reference: f64, tolerance: f64 },
    /// [`curve::among_top`]: the first curve's one point among the `r` largest of itself and
    /// the second curve's points.
    AmongTop { r: usize },
    /// [`Curve::monotonic`].
    Monotonic { dir: Dir },
    /// [`Curve::non_monotonic`].
    NonMonotonic,
    /// [`Curve::rise`].
    Rise,
    /// [`Curve::saturates`].
    Saturates,
    /// [`Curve::extremum_near`].
    ExtremumNear {
        turn: Turn,
        target: f64,
        factor: f64,
    },
    /// [`Curve::plateau_near`].
    PlateauNear { target: f64, factor: f64 },
    /// [`Curve::sign_change`].
    SignChange,
    /// [`Curve::sign_change_near`].
    SignChangeNear { target: f64, factor: f64 },
    /// [`Curve::directed_sign_change_near`].
    DirectedSignChangeNear { dir: Dir, target: f64, factor: f64 },
    /// [`Curve::signed`].
    Signed { positive: bool },
    /// [`Curve::of_sign`].
    OfSign { positive: bool },
    /// [`Curve::co_moves`] of the first curve and the second.
    CoMoves,
    /// [`Curve::above`]: the first curve above the second.
    Above,
    /// [`Curve::coincides`] within `tolerance`.
    Coincides { tolerance: f64 },
    /// [`Curve::meets`] at x of at least `at_least`, within `fraction`.
    Meets { at_least: f64, fraction: f64 },
    /// [`Curve::departs_from`] a reference, by more than `band` of it; `reference` holds its
    /// value at each point of the curve, in the curve's order.
    DepartsFrom { band: f64, reference: Vec<f64> },
    /// [`super::exact::exact`]: one exact value under an exact rule (a count, one run's
    /// extreme value).
    Exact { rule: ExactRule },
    /// [`super::exact::same_count`]: two counts, each recorded as its lower and upper bound.
    SameCount,
    /// The vortex-count tests of [`super::cylinder::Vortices`] ([`super::vortex_count`]): the
    /// count's bounds, then each cell's circulation at its centre; `k` is the spec's.
    Vortices {
        rule: VortexRule,
        periodic: bool,
        km: f64,
        resolved: usize,
        nz: usize,
    },
    /// [`super::seed_ratio::judged`]: each replica's value and batch error, with the batch
    /// counts its error is from.
    SeedRatio { batches: Vec<usize> },
    /// [`super::agreement::agreement`]: a difference within `within` standard errors of zero.
    Agrees { within: f64 },
    /// [`super::plateau::plateau_within`]: a transient's length and whether it reached its
    /// plateau, against `limit` with at most `max_transient` allowed.
    Plateau { limit: f64, max_transient: f64 },
    /// [`super::step_agreement::same_shape`]: the steps at two lengths (one curve each).
    SameSteps { lengths: [f64; 2] },
    /// [`super::interior_max::interior_max`]: an interior maximum of one curve.
    InteriorMax,
    /// [`super::bracket::rises`]: the brackets (lower, upper bound; NaN where missing) on a
    /// critical value at two levels, `levels` (the first's, then the one it must rise to).
    Rises { levels: [f64; 2] },
    /// [`super::plateau::window_flat`]: a window's second-half over first-half ratio within
    /// `tolerance` of 1 when the window starts (the second curve's one point) by `limit`.
    WindowFlat { limit: f64, tolerance: f64 },
    /// [`super::centres::periodic`]: a count's bounds, then the vortex centres (axial bins
    /// of `dz`).
    Periodic { dz: f64 },
    /// [`super::centres::same_place`]: each count's bounds and centres (the case's, then the
    /// reference's), centres within `shift` gaps of `gap`.
    SamePlace { gap: f64, shift: f64 },
}

impl Kind {
    /// The test's name as the harness reports it.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Sign { .. } => "sign",
            Kind::Beyond { .. } => "beyond",
            Kind::Matches { .. } => "matches",
            Kind::AmongTop { .. } => "among_top",
            Kind::Monotonic { .. } => "monotonic",
            Kind::NonMonotonic => "non_monotonic",
            Kind::Rise => "rise",
            Kind::Saturates => "saturates",
            Kind::ExtremumNear { .. } => "extremum_near",
            Kind::PlateauNear { .. } => "plateau_near",
            Kind::SignChange => "sign_change",
            Kind::SignChangeNear { .. } => "sign_change_near",
            Kind::DirectedSignChangeNear { .. } => "directed_sign_change_near",
            Kind::Signed { .. } => "signed",
            Kind::OfSign { .. } => "of_sign",
            Kind::CoMoves => "co_moves",
            Kind::Above => "above",
            Kind::Coincides { .. } => "coincides",
            Kind::Meets { .. } => "meets",
            Kind::DepartsFrom { .. } => "departs_from",
            Kind::Exact { .. } => "exact",
            Kind::SameCount => "same_count",
            Kind::Vortices { .. } => "vortices",
            Kind::SeedRatio { .. } => "seed_ratio",
            Kind::Agrees { .. } => "agrees",
            Kind::Plateau { .. } => "plateau",
            Kind::SameSteps { .. } => "same_steps",
            Kind::InteriorMax => "interior_max",
            Kind::Rises { .. } => "rises",
            Kind::WindowFlat { .. } => "window_flat",
            Kind::Periodic { .. } => "periodic",
            Kind::SamePlace { .. } => "same_place",
        }
    }
}

/// One recorded point: abscissa, ordinate with its error, and its place (which the two-curve
/// tests pair points by).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate with its standard error and degrees of freedom.
    pub y: Estimate,
    /// Where the point is (e.g. `W/d = 62.83`).
    pub at: String,
}

/// A replayable record of one trend test.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spec {
    /// The test and its parameters.
    pub kind: Kind,
    /// Its k (before any family correction, which the test applies itself).
    pub k: f64,
    /// The curves it read: one, or two for the two-curve tests and [`Kind::AmongTop`].
    pub curves: Vec<Vec<Point>>,
    /// Whether the part holds when the test does not ([`Test::negated`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub negated: bool,
    /// The test's outcome on these numbers, where no steady-state gate applied (None: some
    /// point came from an unsteady run, so the recorded outcome is the gate's).
    pub outcome: Option<Outcome>,
}

impl Spec {
    /// The spec of a test of `kind` at `k` applied to `curves` (their finite points, sorted).
    pub fn of(kind: Kind, k: f64, curves: &[&Curve]) -> Spec {
        Spec {
            kind,
            k,
            curves: curves
                .iter()
                .map(|c| {
                    c.sorted()
                        .into_iter()
                        .map(|p| Point {
                            x: p.x,
                            y: p.y,
                            at: p.at,
                        })
                        .collect()
                })
                .collect(),
            negated: false,
            outcome: None,
        }
    }

    /// The spec of a single-estimate test (sign, threshold, band).
    pub fn single(kind: Kind, k: f64, e: Estimate) -> Spec {
        Spec {
            kind,
            k,
            curves: vec![vec![Point {
                x: 0.0,
                y: e,
                at: String::new(),
            }]],
            negated: false,
            outcome: None,
        }
    }

    /// The same spec with the ordinates `ys` (one value per point of each curve, standard
    /// errors and degrees of freedom kept).
    pub fn with_values(&self, ys: &[Vec<f64>]) -> Spec {
        let mut s = self.clone();
        for (c, y) in s.curves.iter_mut().zip(ys) {
            for (p, &v) in c.iter_mut().zip(y) {
                p.y.value = v;
            }
        }
        s
    }

    /// The same spec with every standard error multiplied by `factor` (a longer or shorter
    /// run of the same system).
    pub fn with_errors_scaled(&self, factor: f64) -> Spec {
        let mut s = self.clone();
        for p in s.curves.iter_mut().flatten() {
            p.y.stderr *= factor;
        }
        s
    }

    fn curve(&self, i: usize) -> Curve {
        let mut c = Curve::new("y", "x");
        for p in self.curves.get(i).into_iter().flatten() {
            c.push(CurvePt::new(p.x, p.y, p.at.clone()));
        }
        c
    }

    fn only(&self) -> Estimate {
        self.curves
            .first()
            .and_then(|c| c.first())
            .map_or(Estimate::new(f64::NAN, f64::NAN), |p| p.y)
    }

    /// The test run again on the recorded numbers, negated where the part was: its outcome is
    /// the recorded one wherever no gate applied.
    pub fn replay(&self) -> Test {
        let k = self.k;
        let (a, b) = (self.curve(0), self.curve(1));
        let t = match &self.kind {
            Kind::Sign { positive } => curve::sign("y", self.only(), *positive, k),
            Kind::Beyond { threshold, above } => {
                curve::beyond("y", self.only(), *threshold, *above, k)
            }
            Kind::Matches {
                reference,
                tolerance,
            } => curve::matches("y", self.only(), *reference, *tolerance, k),
            Kind::AmongTop { r } => {
                let others: Vec<(String, Estimate)> =
                    b.pts.iter().map(|p| (p.at.clone(), p.y)).collect();
                curve::among_top("y", self.only(), &others, *r, k)
            }
            Kind::Monotonic { dir } => a.monotonic(*dir, k),
            Kind::NonMonotonic => a.non_monotonic(k),
            Kind::Rise => a.rise(k),
            Kind::Saturates => a.saturates(k),
            Kind::ExtremumNear {
                turn,
                target,
                factor,
            } => a.extremum_near(*turn, *target, *factor, k),
            Kind::PlateauNear { target, factor } => a.plateau_near(*target, *factor, k),
            Kind::SignChange => a.sign_change(k),
            Kind::SignChangeNear { target, factor } => a.sign_change_near(*target, *factor, k),
            Kind::DirectedSignChangeNear {
                dir,
                target,
                factor,
            } => a.directed_sign_change_near(*dir, *target, *factor, k),
            Kind::Signed { positive } => a.signed(*positive, k),
            Kind::OfSign { positive } => a.of_sign(*positive, k),
            Kind::CoMoves => a.co_moves(&b, k),
            Kind::Above => a.above(&b, k),
            Kind::Coincides { tolerance } => a.coincides(&b, *tolerance, k),
            Kind::Meets { at_least, fraction } => a.meets(&b, *at_least, *fraction, k),
            Kind::DepartsFrom { band, reference } => {
                let xs: Vec<f64> = self.curves[0].iter().map(|p| p.x).collect();
                let at = |x: f64| {
                    xs.iter()
                        .position(|&q| q == x)
                        .and_then(|i| reference.get(i).copied())
                        .unwrap_or(f64::NAN)
                };
                a.departs_from("reference", at, *band, k)
            }
            Kind::Exact { rule } => super::exact::exact(*rule, "replayed", "y", self.only().value),
            Kind::SameCount => super::exact::replay_same_count(self),
            Kind::Vortices { .. } => super::vortex_count::replay(self)
                .unwrap_or_else(|| Test::new(Outcome::Inconclusive, "replayed")),
            Kind::SeedRatio { batches } => super::seed_ratio::replay(self, batches),
            Kind::Agrees { within } => super::agreement::replay_agreement(self, *within),
            Kind::Plateau {
                limit,
                max_transient,
            } => super::plateau::replay(self, *limit, *max_transient),
            Kind::SameSteps { lengths } => super::step_agreement::replay(self, *lengths),
            Kind::InteriorMax => super::interior_max::interior_max(&a, k),
            Kind::Rises { levels } => super::bracket::replay(self, *levels),
            Kind::WindowFlat { limit, tolerance } => {
                super::plateau::replay_window_flat(self, *limit, *tolerance)
            }
            Kind::Periodic { dz } => super::centres::replay_periodic(self, *dz),
            Kind::SamePlace { gap, shift } => super::centres::replay_same_place(self, *gap, *shift),
        };
        if self.negated {
            t.negated("replayed, negated")
        } else {
            t
        }
    }
}

impl Test {
    /// Record the spec of the test that made this one, with its outcome where no gate applied
    /// (`steady`). A spec recorded already (by the test on the curve marked steady, inside
    /// [`Curve::judged`]) is kept.
    pub(crate) fn recorded(mut self, mut spec: Spec, steady: bool) -> Test {
        if self.specs.is_empty() {
            spec.outcome = steady.then_some(self.outcome);
            self.specs.push(spec);
        }
        self
    }
}

impl Curve {
    /// Run `test` and record `spec` in its result, with its outcome where every point of this
    /// curve and of `others` comes from a steady run.
    pub(crate) fn recording(
        &self,
        spec: Spec,
        others: &[&Curve],
        test: impl FnOnce() -> Test,
    ) -> Test {
        let steady = std::iter::once(self)
            .chain(others.iter().copied())
            .all(|c| c.pts.iter().all(|p| p.unsteady.is_none()));
        test().recorded(spec, steady)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(ys: &[(f64, f64)]) -> Curve {
        let mut c = Curve::new("Q", "Kn");
        for (i, &(y, e)) in ys.iter().enumerate() {
            let x = 0.1 * 2f64.powi(i as i32);
            c.push(CurvePt::new(x, Estimate::new(y, e), format!("Kn = {x}")));
        }
        c
    }

    /// A replay on the recorded numbers gives the recorded outcome, test by test (the spec
    /// holds everything the outcome depends on), including a negated part and a two-curve
    /// test that pairs points by place.
    #[test]
    fn a_replay_gives_the_recorded_outcome() {
        let a = curve(&[(1.0, 0.1), (0.5, 0.1), (0.4, 0.1), (0.9, 0.1), (1.5, 0.1)]);
        let b = curve(&[(0.2, 0.1), (0.2, 0.1), (0.3, 0.1), (0.35, 0.1), (0.3, 0.1)]);
        let tests = [
            a.extremum_near(Turn::Min, 0.4, 2.0, 2.0),
            a.extremum_near(Turn::Min, 10.0, 2.0, 2.0),
            a.monotonic(Dir::Increasing, 2.0),
            a.non_monotonic(2.0),
            a.rise(2.0),
            a.plateau_near(0.4, 1.5, 2.0),
            a.above(&b, 2.0),
            a.meets(&b, 1.0, 0.5, 2.0),
            a.departs_from("one", |_| 1.0, 0.1, 2.0),
            a.monotonic(Dir::Increasing, 2.0).negated("not rising"),
            curve::matches("Z", Estimate::new(1.01, 0.002), 1.0, 0.02, 2.0),
        ];
        for t in &tests {
            assert_eq!(t.specs.len(), 1, "{}", t.criterion);
            let s = &t.specs[0];
            assert_eq!(s.outcome, Some(t.outcome), "{}", t.criterion);
            assert_eq!(
                s.replay().outcome,
                t.outcome,
                "{}: {:?}",
                t.criterion,
                s.kind
            );
        }
        assert!(tests[9].specs[0].negated);
    }

    /// A test against its null reference keeps both specs and replays, joined, to its
    /// outcome in each of the three cases; only the first test's refutation refutes it, and
    /// the part can reach both verdicts.
    #[test]
    fn a_test_against_a_null_reference_replays_joined() {
        let a = curve(&[(1.0, 0.01), (1.0, 0.01), (1.0, 0.01)]);
        let near = curve(&[(1.001, 0.01), (1.0, 0.01), (0.999, 0.01)]);
        let far = curve(&[(2.0, 0.01), (2.0, 0.01), (2.0, 0.01)]);
        for (other, twin, want) in [
            (&far, &near, Outcome::Reproduced),
            (&near, &near, Outcome::NotReproduced),
            (&far, &far, Outcome::Inconclusive),
        ] {
            let differ = a.coincides(other, 0.1, 2.0).negated("differ");
            let null = a.coincides(twin, 0.1, 2.0);
            let t = Test::against_null("c", &differ, &null);
            assert_eq!(t.outcome, want, "{:?} {:?}", differ.outcome, null.outcome);
            assert_eq!(t.join, Join::AgainstNull);
            assert_eq!(t.join.replay(&t.specs), Some(want));
            let r = super::super::reach::PartReach::of(&t.specs, t.join, 1.0);
            assert!(r.decides() && r.mismatched == 0, "{r:?}");
        }
    }

    /// A test gated by an unsteady run records no comparable outcome for its two-curve gate,
    /// and the steady replay inside rule 3's influence test for one curve.
    #[test]
    fn a_gated_test_records_its_steady_outcome_or_none() {
        let mut a = curve(&[(1.0, 0.1), (2.0, 0.1), (3.0, 0.1)]);
        a.pts[2].unsteady = Some("run 3".into());
        let t = a.monotonic(Dir::Increasing, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive, "{}", t.criterion);
        assert_eq!(t.specs[0].outcome, Some(Outcome::Reproduced));
        let b = curve(&[(0.0, 0.1), (0.0, 0.1), (0.0, 0.1)]);
        let t = a.above(&b, 2.0);
        assert_eq!(t.specs[0].outcome, None);
    }
}
