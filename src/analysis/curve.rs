//! Curves with error bars and the trend tests a stage judges them by. Each test returns a
//! [`Test`] that carries its own criterion text, one [`Row`] per point or step, its deciding
//! number, and the steady-state gate on the runs its points come from. The verdict rules
//! (docs/VERDICTS.md) live here, once:
//!
//! * rule 1: a curve's x is the thesis's axis where the thesis defines one through its table
//!   ([`super::axis::ThesisAxis`]); our own axis value is kept beside it ([`CurvePt::ours`]);
//! * rule 2: a feature whose thesis location lies outside the sampled range is inconclusive,
//!   "out of range at this profile" ([`Curve::extremum_near`]);
//! * rule 3: only the points a test uses gate it ([`Test::gated`]);
//! * rule 4: a claimed extremum that the curve, resolved across its window, does not show is
//!   not reproduced ([`Curve::extremum_near`]);
//! * rule 5: a test over m points, steps or pairs where any one of them can decide uses the
//!   Bonferroni-corrected threshold [`k_family`] (for "any one decides", Holm's first step);
//!   tests that need every one of them (intersection-union tests) use k itself.

use statrs::distribution::{ContinuousCDF, Normal};

use super::claim::{Row, Test};
use super::trend::{self, Dir, Pt, Turn};
use super::{fmt_sig, Estimate, Needs, Outcome};

/// One point of a curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePt {
    /// Abscissa on the axis features are located on (the thesis's where it has one).
    pub x: f64,
    /// Our own value of that axis (e.g. our Kn), where it differs from `x`.
    pub ours: Option<f64>,
    /// Ordinate with its standard error.
    pub y: Estimate,
    /// Whether the run behind the point reached its steady state.
    pub steady: bool,
    /// Where the point is, for tables (e.g. `W/d = 62.83`).
    pub at: String,
}

/// A curve y(x), points in any order (tests sort by x).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curve {
    /// Name of the ordinate (e.g. `Q`).
    pub y_name: String,
    /// Name of the abscissa (e.g. `Kn (Table 2.1)`).
    pub x_name: String,
    /// Points.
    pub pts: Vec<CurvePt>,
}

/// Bonferroni-corrected threshold for m simultaneous tests at the family-wise level of one
/// two-sided k-sigma test: alpha = 2 (1 - Phi(k)), k_m = Phi^-1(1 - alpha / (2 m)). For
/// k = 2: 2.00 at m = 1, 2.61 at m = 5, 2.89 at m = 12.
pub fn k_family(k: f64, m: usize) -> f64 {
    if m <= 1 {
        return k;
    }
    let n = Normal::standard();
    let alpha = 2.0 * (1.0 - n.cdf(k));
    n.inverse_cdf(1.0 - alpha / (2.0 * m as f64))
}

/// Significance (in combined standard errors) of b - a.
fn signif(a: Estimate, b: Estimate) -> f64 {
    let d = b.minus(a);
    if d.stderr > 0.0 {
        d.value / d.stderr
    } else if d.value == 0.0 {
        0.0
    } else {
        d.value.signum() * f64::INFINITY
    }
}

fn fmt_k(k: f64) -> String {
    fmt_sig(k, 3)
}

impl Curve {
    /// An empty curve of `y_name` against `x_name`.
    pub fn new(y_name: impl Into<String>, x_name: impl Into<String>) -> Curve {
        Curve {
            y_name: y_name.into(),
            x_name: x_name.into(),
            pts: Vec::new(),
        }
    }

    /// The same curve on our own axis values (for comparisons between curves whose thesis
    /// axes differ, e.g. sweeps at two wall roughnesses, only one of which Table 2.1 lists).
    pub fn on_our_axis(mut self, x_name: impl Into<String>) -> Curve {
        for p in &mut self.pts {
            if let Some(o) = p.ours.take() {
                p.x = o;
            }
        }
        self.x_name = x_name.into();
        self
    }

    /// "this curve and `other`, sampled at the same runs, change in the same direction at
    /// every step where both changes are resolved beyond k": reproduced when at least one step
    /// is resolved in both and all such steps agree; not reproduced when one disagrees.
    pub fn co_moves(&self, other: &Curve, k: f64) -> Test {
        let (a, b) = (self.sorted(), other.sorted());
        let mut rows = Vec::new();
        for i in 1..a.len().min(b.len()) {
            let da = a[i].y.minus(a[i - 1].y);
            let db = b[i].y.minus(b[i - 1].y);
            let (sa, sb) = (da.sign_test(true, k), db.sign_test(true, k));
            if sa != Outcome::Inconclusive && sb != Outcome::Inconclusive {
                rows.push(Row {
                    at: format!("{} to {}", self.where_(&a[i - 1]), self.where_(&a[i])),
                    value: db,
                    thesis: None,
                    outcome: if sa == sb {
                        Outcome::Reproduced
                    } else {
                        Outcome::NotReproduced
                    },
                });
            }
        }
        let mut unsteady = Self::unsteady(&a);
        unsteady.extend(Self::unsteady(&b));
        Test::new(
            Outcome::all_of(rows.iter().map(|r| r.outcome)),
            format!(
                "{} follows {}: at every step where both changes are resolved beyond {} sigma they have the same sign (at least one such step).",
                other.y_name,
                self.y_name,
                fmt_k(k)
            ),
        )
        .rows(rows)
        .gated(&unsteady)
    }

    /// Add a point.
    pub fn push(&mut self, pt: CurvePt) {
        self.pts.push(pt);
    }

    /// Points sorted by x, non-finite ones dropped.
    pub fn sorted(&self) -> Vec<CurvePt> {
        let mut p: Vec<CurvePt> = self
            .pts
            .iter()
            .filter(|p| p.x.is_finite() && p.y.value.is_finite() && !p.y.stderr.is_nan())
            .cloned()
            .collect();
        p.sort_by(|a, b| a.x.total_cmp(&b.x));
        p
    }

    /// The points as plain (x, y) points of [`trend`].
    pub fn plain(&self) -> Vec<Pt> {
        self.sorted().iter().map(|p| Pt::new(p.x, p.y)).collect()
    }

    /// The runs behind unsteady points, for [`Test::gated`].
    fn unsteady(pts: &[CurvePt]) -> Vec<String> {
        pts.iter()
            .filter(|p| !p.steady)
            .map(|p| p.at.clone())
            .collect()
    }

    fn where_(&self, p: &CurvePt) -> String {
        match p.ours {
            Some(o) => format!(
                "{} ({} {}, ours {})",
                p.at,
                self.x_name,
                fmt_sig(p.x, 3),
                fmt_sig(o, 3)
            ),
            None => format!("{} ({} {})", p.at, self.x_name, fmt_sig(p.x, 3)),
        }
    }

    fn point_rows(&self, pts: &[CurvePt], outcome: Outcome) -> Vec<Row> {
        pts.iter()
            .map(|p| Row {
                at: self.where_(p),
                value: p.y,
                thesis: None,
                outcome,
            })
            .collect()
    }

    fn step_rows(&self, pts: &[CurvePt], k: f64) -> Vec<Row> {
        pts.windows(2)
            .map(|w| {
                let d = w[1].y.minus(w[0].y);
                let s = signif(w[0].y, w[1].y);
                Row {
                    at: format!("{} to {}", self.where_(&w[0]), self.where_(&w[1])),
                    value: d,
                    thesis: None,
                    outcome: if s.abs() > k {
                        Outcome::Reproduced
                    } else {
                        Outcome::Inconclusive
                    },
                }
            })
            .collect()
    }

    /// "y is monotonic in direction `dir`": not reproduced when some pair of points changes
    /// against `dir` beyond k_m (m = the number of pairs, rule 5); reproduced when none does and
    /// some pair changes along `dir` beyond k_m; otherwise inconclusive. The deciding number is
    /// the change from the first point to the last.
    pub fn monotonic(&self, dir: Dir, k: f64) -> Test {
        let p = self.sorted();
        let m = p.len() * p.len().saturating_sub(1) / 2;
        let km = k_family(k, m);
        let outcome = trend::monotonic(&self.plain(), dir, km);
        let word = match dir {
            Dir::Increasing => "rises",
            Dir::Decreasing => "falls",
        };
        let net = match (p.first(), p.last()) {
            (Some(a), Some(b)) if p.len() >= 2 => b.y.minus(a.y),
            _ => Estimate::new(f64::NAN, f64::NAN),
        };
        Test::new(
            outcome,
            format!(
                "{y} {word} with {x}: no pair of points reverses beyond {} sigma and some pair changes that way beyond it (k = {} corrected for {m} pairs).",
                fmt_k(km),
                fmt_k(k),
                y = self.y_name,
                x = self.x_name
            ),
        )
        .deciding(format!("{} change over the sampled range", self.y_name), net)
        .rows(self.step_rows(&p, km))
        .gated(&Self::unsteady(&p))
    }

    /// "y is non-monotonic": reproduced when an interior extremum is resolved beyond k_m on both
    /// sides (m = interior points, rule 5), not reproduced when every consecutive step is
    /// resolved beyond k in one direction, otherwise inconclusive.
    pub fn non_monotonic(&self, k: f64) -> Test {
        let p = self.sorted();
        let m = p.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let plain = self.plain();
        let found =
            trend::extremum(&plain, Turn::Min, km).or(trend::extremum(&plain, Turn::Max, km));
        let monotone = trend::strictly_monotonic(&plain, k);
        let outcome = if found.is_some() {
            Outcome::Reproduced
        } else if monotone {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{} non-monotonic in {}: an interior extremum resolved on both sides beyond {} sigma (k = {} corrected for {m} interior points); refuted when every step is resolved beyond {} sigma in one direction.",
                self.y_name,
                self.x_name,
                fmt_k(km),
                fmt_k(k),
                fmt_k(k)
            ),
        )
        .rows(self.step_rows(&p, k));
        if let Some(e) = found {
            test = test.deciding(
                format!(
                    "{} of the resolved extremum ({} sigma)",
                    self.x_name,
                    fmt_sig(e.significance, 2)
                ),
                Estimate::new(e.x, 0.0),
            );
        }
        test.gated(&Self::unsteady(&p))
    }

    /// "y has an interior extremum of `kind` near x = `target`, within a factor `factor`":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on
    ///   one side, since an interior extremum there cannot be resolved;
    /// * reproduced when the most significant extremum of that kind (resolved beyond k_m on
    ///   both sides) lies within the factor, not reproduced when it lies outside;
    /// * a missing feature (rule 4): with none resolved, not reproduced when every step between
    ///   points in [target / factor, target x factor] (and the points just outside it) is
    ///   resolved beyond k in one direction; otherwise inconclusive.
    pub fn extremum_near(&self, kind: Turn, target: f64, factor: f64, k: f64) -> Test {
        let p = self.sorted();
        let what = match kind {
            Turn::Min => "minimum",
            Turn::Max => "maximum",
        };
        let base = format!(
            "{} {what} near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        let below = p.iter().any(|q| q.x < target * (1.0 - 1e-6));
        let above = p.iter().any(|q| q.x > target * (1.0 + 1e-6));
        if !(below && above) {
            let range = match (p.first(), p.last()) {
                (Some(a), Some(b)) => format!("{}-{}", fmt_sig(a.x, 3), fmt_sig(b.x, 3)),
                _ => "nothing".to_string(),
            };
            return Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: it samples {} {range}, and an interior {what} at {} needs points on both sides of it.",
                    self.x_name,
                    fmt_sig(target, 3)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {} on both sides of {}",
                self.x_name,
                fmt_sig(target, 3)
            )))
            .rows(self.point_rows(&p, Outcome::Inconclusive));
        }
        let m = p.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let plain = self.plain();
        let crit = format!(
            "{base}the most significant interior {what} resolved beyond {} sigma on both sides (k = {} corrected for {m} interior points); with none resolved, refuted when every step across the window is resolved beyond {} sigma in one direction (a missing feature).",
            fmt_k(km),
            fmt_k(k),
            fmt_k(k)
        );
        let unsteady = Self::unsteady(&p);
        if let Some(e) = trend::extremum(&plain, kind, km) {
            let near = e.x >= target / factor && e.x <= target * factor;
            let ours = p.iter().find(|q| q.x == e.x).and_then(|q| q.ours);
            let quantity = match ours {
                Some(o) => format!("{} of the {what} (ours {})", self.x_name, fmt_sig(o, 3)),
                None => format!("{} of the {what}", self.x_name),
            };
            return Test::new(
                if near {
                    Outcome::Reproduced
                } else {
                    Outcome::NotReproduced
                },
                crit,
            )
            .deciding(quantity, Estimate::new(e.x, 0.0))
            .rows(self.step_rows(&p, k))
            .gated(&unsteady);
        }
        let lo = p.iter().rposition(|q| q.x < target / factor).unwrap_or(0);
        let hi = p
            .iter()
            .position(|q| q.x > target * factor)
            .unwrap_or(p.len() - 1);
        let window = &p[lo..=hi];
        let steps: Vec<f64> = window.windows(2).map(|w| signif(w[0].y, w[1].y)).collect();
        let resolved_one_way =
            !steps.is_empty() && (steps.iter().all(|&s| s > k) || steps.iter().all(|&s| s < -k));
        let outcome = if resolved_one_way {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(outcome, crit)
            .rows(self.step_rows(window, k))
            .gated(&unsteady)
    }

    /// "y changes sign": reproduced when one point is above zero and another below, each
    /// beyond k_m (m = points, rule 5); not reproduced when every point is beyond k on the same
    /// side; otherwise inconclusive. The deciding number is the crossing, interpolated in log x.
    pub fn sign_change(&self, k: f64) -> Test {
        let p = self.sorted();
        let km = k_family(k, p.len());
        let plain = self.plain();
        let (changed, x) = trend::sign_change(&plain, km);
        let all_one_side = !p.is_empty()
            && (p.iter().all(|q| q.y.value > k * q.y.stderr)
                || p.iter().all(|q| q.y.value < -k * q.y.stderr));
        let outcome = match changed {
            Outcome::Reproduced => Outcome::Reproduced,
            _ if all_one_side => Outcome::NotReproduced,
            _ => Outcome::Inconclusive,
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{} changes sign along {}: a point above zero and one below, each beyond {} sigma (k = {} corrected for {} points); refuted when every point is beyond {} sigma on one side.",
                self.y_name,
                self.x_name,
                fmt_k(km),
                fmt_k(k),
                p.len(),
                fmt_k(k)
            ),
        )
        .rows(
            p.iter()
                .map(|q| Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: None,
                    outcome: q.y.sign_test(true, k),
                })
                .collect(),
        );
        if let Some(x) = x {
            test = test.deciding(
                format!("{} of the sign change", self.x_name),
                Estimate::new(x, 0.0),
            );
        }
        test.gated(&Self::unsteady(&p))
    }

    /// "this curve lies above `other` at the same x": `self` is interpolated in log x at each
    /// point of `other` inside its range. Reproduced when every difference is positive beyond
    /// k (all must hold: no correction), not reproduced when any is negative beyond k_m
    /// (m = differences, rule 5), otherwise inconclusive.
    pub fn above(&self, other: &Curve, k: f64) -> Test {
        let a = self.plain();
        let b = other.sorted();
        let diffs: Vec<(CurvePt, Estimate)> = b
            .iter()
            .filter_map(|q| trend::interp_log(&a, q.x).map(|ya| (q.clone(), ya.minus(q.y))))
            .collect();
        let km = k_family(k, diffs.len());
        let outcome = if diffs.is_empty() {
            Outcome::Inconclusive
        } else if diffs.iter().any(|(_, d)| d.value < -km * d.stderr) {
            Outcome::NotReproduced
        } else if diffs.iter().all(|(_, d)| d.value > k * d.stderr) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let weakest = diffs
            .iter()
            .map(|(_, d)| *d)
            .min_by(|x, y| (x.value / x.stderr).total_cmp(&(y.value / y.stderr)));
        let mut unsteady = Self::unsteady(&self.sorted());
        unsteady.extend(Self::unsteady(&b));
        let mut test = Test::new(
            outcome,
            format!(
                "{} above {} at the same {}: every difference positive beyond {} sigma; refuted when any is negative beyond {} sigma (k corrected for {} differences).",
                self.y_name,
                other.y_name,
                self.x_name,
                fmt_k(k),
                fmt_k(km),
                diffs.len()
            ),
        )
        .rows(
            diffs
                .iter()
                .map(|(q, d)| Row {
                    at: other.where_(q),
                    value: *d,
                    thesis: None,
                    outcome: d.sign_test(true, k),
                })
                .collect(),
        );
        if let Some(w) = weakest {
            test = test.deciding("smallest difference (in sigma)", w);
        }
        test.gated(&unsteady)
    }
}

/// "the estimate is positive" (or negative): decided beyond k standard errors either way.
pub fn sign(what: &str, e: Estimate, positive: bool, k: f64) -> Test {
    let part = e.sign_part(positive, k);
    let mut t = Test::new(
        part.outcome,
        format!(
            "{what} {} zero beyond {} sigma (refuted beyond {} sigma the other way).",
            if positive { "above" } else { "below" },
            fmt_k(k),
            fmt_k(k)
        ),
    )
    .deciding(what, e);
    t.needs = part.needs;
    t
}

/// "the estimate equals `reference` within `tolerance`": an equivalence test whose whole
/// k-sigma interval must lie inside the band (refuted when it lies wholly outside).
pub fn matches(what: &str, e: Estimate, reference: f64, tolerance: f64, k: f64) -> Test {
    let part = e.match_part(reference, tolerance, k);
    let mut t = Test::new(
        part.outcome,
        format!(
            "{what} equals {} within {}: its {}-sigma interval inside the band (refuted when wholly outside).",
            fmt_sig(reference, 4),
            fmt_sig(tolerance, 3),
            fmt_k(k)
        ),
    )
    .deciding(what, e);
    t.needs = part.needs;
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(v: &[(f64, f64, f64)]) -> Curve {
        let mut c = Curve::new("Q", "Kn");
        for &(x, y, e) in v {
            c.push(CurvePt {
                x,
                ours: None,
                y: Estimate::new(y, e),
                steady: true,
                at: format!("x = {x}"),
            });
        }
        c
    }

    /// Rule 5: the family threshold grows with the number of tests; at k = 2 and 12 tests
    /// a single 2.4-sigma point no longer decides.
    #[test]
    fn family_thresholds_are_bonferroni_corrected() {
        assert_eq!(k_family(2.0, 1), 2.0);
        assert!(
            (k_family(2.0, 12) - 2.895).abs() < 0.001,
            "{}",
            k_family(2.0, 12)
        );
        assert!(
            (k_family(2.0, 5) - 2.61).abs() < 0.01,
            "{}",
            k_family(2.0, 5)
        );
        assert!(k_family(2.0, 12) > 2.4);
        let mut pts: Vec<(f64, f64, f64)> = (1..=4).map(|i| (i as f64, 1.0, 0.1)).collect();
        pts.push((5.0, 0.76, 0.1)); // one 2.4-sigma fall among 10 pairs of a flat curve
        let t = curve(&pts).monotonic(Dir::Increasing, 2.0);
        assert_ne!(t.outcome, Outcome::NotReproduced, "{}", t.criterion);
        assert!(t.criterion.contains("corrected for 10 pairs"));
    }

    /// Rule 2: a minimum at or below the smallest sampled x is out of range, not refuted.
    #[test]
    fn a_feature_outside_the_sampled_range_is_out_of_range() {
        let c = curve(&[(0.027, 9.4, 0.1), (0.15, 9.0, 0.1), (2.19, 12.0, 0.1)]);
        let t = c.extremum_near(Turn::Min, 0.012, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("out of range"), "{}", t.criterion);
        let edge = curve(&[(0.012, 9.3, 0.1), (0.027, 9.4, 0.1), (0.15, 9.0, 0.1)]);
        assert!(edge
            .extremum_near(Turn::Min, 0.012, 3.0, 2.0)
            .criterion
            .contains("out of range"));
    }

    /// Rule 4: a claimed maximum that a resolved, rising curve does not show is refuted; an
    /// unresolved one is inconclusive; a resolved one in the window is reproduced.
    #[test]
    fn a_missing_feature_is_refuted_where_the_curve_is_resolved() {
        let rising = curve(&[
            (0.5, 1.0, 0.01),
            (0.6, 1.2, 0.01),
            (0.7, 1.4, 0.01),
            (0.8, 1.6, 0.01),
        ]);
        let t = rising.extremum_near(Turn::Max, 0.7, 1.2, 2.0);
        assert_eq!(t.outcome, Outcome::NotReproduced, "{}", t.criterion);
        let noisy = curve(&[
            (0.5, 1.0, 0.5),
            (0.6, 1.2, 0.5),
            (0.7, 1.4, 0.5),
            (0.8, 1.6, 0.5),
        ]);
        assert_eq!(
            noisy.extremum_near(Turn::Max, 0.7, 1.2, 2.0).outcome,
            Outcome::Inconclusive
        );
        let peak = curve(&[(0.5, 1.0, 0.01), (0.7, 2.0, 0.01), (0.9, 1.0, 0.01)]);
        let t = peak.extremum_near(Turn::Max, 0.6, 1.5, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(t.value, Some(Estimate::new(0.7, 0.0)));
        assert_eq!(
            peak.extremum_near(Turn::Max, 5.0, 1.5, 2.0).outcome,
            Outcome::Inconclusive
        );
        let far = curve(&[
            (0.5, 1.0, 0.01),
            (0.7, 2.0, 0.01),
            (0.9, 1.0, 0.01),
            (9.0, 0.5, 0.01),
        ]);
        assert_eq!(
            far.extremum_near(Turn::Max, 5.0, 1.5, 2.0).outcome,
            Outcome::NotReproduced
        );
    }

    /// Rule 3 inside a test: an unsteady point gates the test that uses it.
    #[test]
    fn tests_are_gated_on_their_own_points() {
        let mut c = curve(&[(1.0, 1.0, 0.01), (2.0, 2.0, 0.01)]);
        assert_eq!(
            c.monotonic(Dir::Increasing, 2.0).outcome,
            Outcome::Reproduced
        );
        c.pts[1].steady = false;
        let t = c.monotonic(Dir::Increasing, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("not steady"));
    }

    #[test]
    fn sign_changes_and_orderings_write_their_rows() {
        let c = curve(&[(0.01, -1.0, 0.1), (0.1, -0.5, 0.1), (1.0, 0.5, 0.1)]);
        let t = c.sign_change(2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(t.rows.len(), 3);
        let lower = curve(&[(0.01, -2.0, 0.1), (1.0, -1.0, 0.1)]);
        let upper = curve(&[(0.01, 0.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(upper.above(&lower, 2.0).outcome, Outcome::Reproduced);
        assert_eq!(lower.above(&upper, 2.0).outcome, Outcome::NotReproduced);
        assert_eq!(
            sign("d", Estimate::new(1.0, 0.1), true, 2.0).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            matches("r", Estimate::new(1.0, 0.001), 1.0, 0.01, 2.0).outcome,
            Outcome::Reproduced
        );
    }
}
