//! Curves with error bars and the trend tests a stage judges them by. Each test returns a
//! [`Test`] that carries its own criterion text, one [`Row`] per point or step, its deciding
//! number, and the steady-state gate on the runs its points come from. The verdict rules
//! (docs/VERDICTS.md) live here, once:
//!
//! * rule 1: a curve's x is the thesis's axis where the thesis defines one through its table
//!   ([`super::axis::ThesisAxis`]); our own axis value is kept beside it ([`CurvePt::ours`]);
//! * rule 2: a feature whose thesis location lies outside the sampled range is inconclusive,
//!   "out of range at this profile" ([`Curve::extremum_near`]);
//! * rule 3: an unsteady run gates a single-curve test only when the test's outcome changes
//!   with that run's points left out or moved far above or below the rest ([`Curve::judged`]);
//!   two-curve tests are gated on the points they read ([`Test::gated`]);
//! * rule 4: a claimed extremum that the curve, resolved across its window, does not show is
//!   not reproduced ([`Curve::extremum_near`]);
//! * rule 5: a test over m points, steps or pairs where any one of them can decide uses the
//!   Bonferroni-corrected threshold [`k_family`] (for "any one decides", Holm's first step);
//!   tests that need every one of them (intersection-union tests) use k itself; tests whose
//!   refutation has a significance record it ([`Test::significance`]) for the claim-level
//!   Holm correction ([`super::multiplicity`]).
//!
//! Layout: this module holds the curve itself, its points and the helpers every test shares
//! (windows, slopes, significances as normal deviates of t tails, thresholds in words); one
//! module per test family holds the tests: `monotonic` (trends, rises, saturation),
//! `extremum` (extrema and plateaus near a location), `sign_change`, `signs` (signs at every
//! point and the single-estimate tests) and `compare` (two curves). Multiplicity is in
//! [`super::multiplicity`], leans in [`super::lean`], gating by influence in
//! [`super::influence`].

use super::claim::{Row, Test};
use super::multiplicity::{k_t, Significance};
use super::spec::{Kind, Spec};
use super::trend::signif;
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
    /// The run behind the point when it never reached its steady state (its label, for the
    /// gate of [`Test::gated`]); `None` when steady.
    pub unsteady: Option<String>,
    /// Where the point is, for tables (e.g. `W/d = 62.83`).
    pub at: String,
}

impl CurvePt {
    /// A steady point at `x` (the thesis's axis, no separate value of ours) with ordinate `y`,
    /// placed `at` for tables.
    pub fn new(x: f64, y: Estimate, at: impl Into<String>) -> CurvePt {
        CurvePt {
            x,
            ours: None,
            y,
            unsteady: None,
            at: at.into(),
        }
    }
}

impl Default for CurvePt {
    /// A point without a value (NaN), steady, unplaced: the base of struct literals that set
    /// only some fields.
    fn default() -> CurvePt {
        CurvePt::new(f64::NAN, Estimate::new(f64::NAN, f64::NAN), "")
    }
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

pub use super::multiplicity::k_family;

/// The points in [target / factor, target x factor] and the nearest point outside it on each
/// side (of points sorted by x; at least one point).
fn window(p: &[CurvePt], target: f64, factor: f64) -> &[CurvePt] {
    let lo = p.iter().rposition(|q| q.x < target / factor).unwrap_or(0);
    let hi = p
        .iter()
        .position(|q| q.x > target * factor)
        .unwrap_or(p.len() - 1);
    &p[lo..=hi]
}

/// The points of `p` (sorted by x) that [`trend::interp_log`] reads at `x`.
fn bracket(p: &[CurvePt], x: f64) -> Vec<CurvePt> {
    match p.windows(2).position(|w| w[0].x <= x && x <= w[1].x) {
        None => Vec::new(),
        Some(i) if p[i].x == x => vec![p[i].clone()],
        Some(i) if p[i + 1].x == x => vec![p[i + 1].clone()],
        Some(i) => vec![p[i].clone(), p[i + 1].clone()],
    }
}

/// Significance of an estimate's value (its distance from zero in standard errors).
fn z(e: Estimate) -> f64 {
    signif(Estimate::new(0.0, 0.0), e)
}

/// Slope dy / d ln x of the step from `a` to `b` (dy / dx where x is not positive), with its
/// error.
fn slope(a: &CurvePt, b: &CurvePt) -> Estimate {
    let dx = if a.x > 0.0 && b.x > 0.0 {
        (b.x / a.x).ln()
    } else {
        b.x - a.x
    };
    b.y.minus(a.y).scale(1.0 / dx)
}

/// How much steeper the span between points `a.0` and `a.1` of `p` is than the span `b`:
/// |dy / d ln x| of `a` minus that of `b` ([`slope`]'s spans, each slope's sign its
/// estimate's), as one linear combination of the points ([`Estimate::combination`]): where the
/// spans share a point, its noise enters the two slopes with opposite signs and the error
/// carries that covariance (for adjacent steps of equal sign and error, sqrt(3/2) times the
/// two slopes' errors in quadrature), with Welch-Satterthwaite degrees of freedom.
fn steeper(p: &[CurvePt], a: (usize, usize), b: (usize, usize)) -> Estimate {
    let run = |(i, j): (usize, usize)| {
        if p[i].x > 0.0 && p[j].x > 0.0 {
            (p[j].x / p[i].x).ln()
        } else {
            p[j].x - p[i].x
        }
    };
    let sign = |s: (usize, usize)| (p[s.1].y.value - p[s.0].y.value).signum() / run(s);
    let (wa, wb) = (sign(a), sign(b));
    let mut weights: Vec<(usize, f64)> = Vec::new();
    for (i, w) in [(a.1, wa), (a.0, -wa), (b.1, -wb), (b.0, wb)] {
        match weights.iter_mut().find(|(j, _)| *j == i) {
            Some((_, v)) => *v += w,
            None => weights.push((i, w)),
        }
    }
    let terms: Vec<(f64, Estimate)> = weights.into_iter().map(|(i, w)| (w, p[i].y)).collect();
    Estimate::combination(&terms)
}

fn fmt_k(k: f64) -> String {
    fmt_sig(k, 3)
}

/// A threshold in words: `2.61`, or, where the estimates state degrees of freedom,
/// `2.61 (t: 2.74 at 19 dof)`, the t quantile at that level they are judged against (rule 6,
/// [`Estimate::sign_test`]).
fn fmt_kt(k: f64, dof: Option<f64>) -> String {
    match dof {
        Some(d) if d.is_finite() && d > 0.0 => format!(
            "{} (t: {} at {} dof)",
            fmt_k(k),
            fmt_k(k_t(k, dof)),
            if d.fract() == 0.0 {
                format!("{d:.0}")
            } else {
                fmt_sig(d, 2)
            }
        ),
        _ => fmt_k(k),
    }
}

mod compare;
mod extremum;
mod monotonic;
mod sign_change;
mod signs;

pub use signs::{among_top, beyond, matches, not_run, out_of_range, sign};

impl Curve {
    /// Degrees of freedom of the curve's errors: the fewest any point states (rule 6); None
    /// when no point states them (normal quantiles).
    pub fn dof(&self) -> Option<f64> {
        self.pts.iter().filter_map(|p| p.y.dof).reduce(f64::min)
    }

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

    /// Whether some point comes from a run short of its steady state (such tests go through
    /// [`Curve::judged`], rule 3 by influence).
    fn has_unsteady(&self) -> bool {
        self.pts.iter().any(|p| p.unsteady.is_some())
    }

    /// The runs behind unsteady points, each once (a profile's points share one run), for
    /// [`Test::gated`].
    fn unsteady(pts: &[CurvePt]) -> Vec<String> {
        let mut runs: Vec<String> = Vec::new();
        for r in pts.iter().filter_map(|p| p.unsteady.as_ref()) {
            if !runs.contains(r) {
                runs.push(r.clone());
            }
        }
        runs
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

    /// The threshold "x in target/factor-target*factor" of a feature located within a factor
    /// of the thesis's x.
    fn x_window(&self, target: f64, factor: f64) -> String {
        format!(
            "{} in {}-{}",
            self.x_name,
            fmt_sig(target / factor, 3),
            fmt_sig(target * factor, 3)
        )
    }

    /// Rule 2: None when the sampled x reaches beyond `target` on both sides; otherwise the
    /// inconclusive "out of range at this profile" test, its criterion `base` followed by why
    /// `feature` (e.g. `an interior minimum`) at `target` cannot be resolved.
    fn out_of_range(&self, p: &[CurvePt], target: f64, base: &str, feature: &str) -> Option<Test> {
        let below = p.iter().any(|q| q.x < target * (1.0 - 1e-6));
        let above = p.iter().any(|q| q.x > target * (1.0 + 1e-6));
        if below && above {
            return None;
        }
        let range = match (p.first(), p.last()) {
            (Some(a), Some(b)) => format!("{}-{}", fmt_sig(a.x, 3), fmt_sig(b.x, 3)),
            _ => "nothing".to_string(),
        };
        Some(
            Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: it samples {} {range}, and {feature} at {} needs points on both sides of it.",
                    self.x_name,
                    fmt_sig(target, 3)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {} on both sides of {}",
                self.x_name,
                fmt_sig(target, 3)
            )))
            .rows(self.point_rows(p, Outcome::Inconclusive)),
        )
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

    /// One row per point, each labelled by its own sign test (above zero when `positive`,
    /// below otherwise) at k.
    fn sign_rows(&self, pts: &[CurvePt], positive: bool, k: f64) -> Vec<Row> {
        pts.iter()
            .map(|q| Row {
                at: self.where_(q),
                value: q.y,
                thesis: None,
                outcome: q.y.sign_test(positive, k),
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

    /// The points with lo <= x < hi (a bound may be infinite), the range named in the ordinate
    /// so that the criteria of tests on the result state it.
    pub fn between(&self, lo: f64, hi: f64) -> Curve {
        let x = &self.x_name;
        let range = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => format!("{} <= {x} < {}", fmt_sig(lo, 3), fmt_sig(hi, 3)),
            (true, false) => format!("{x} >= {}", fmt_sig(lo, 3)),
            (false, true) => format!("{x} < {}", fmt_sig(hi, 3)),
            (false, false) => return self.clone(),
        };
        Curve {
            y_name: format!("{} at {range}", self.y_name),
            x_name: x.clone(),
            pts: self
                .pts
                .iter()
                .filter(|p| p.x >= lo && p.x < hi)
                .cloned()
                .collect(),
        }
    }

    /// The same curve with `tag` before each point's place (e.g. `e_n = 0.99, W/d = 62.83`),
    /// for tests over points pooled from several curves.
    pub fn tagged(mut self, tag: &str) -> Curve {
        for p in &mut self.pts {
            p.at = format!("{tag}, {}", p.at);
        }
        self
    }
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
                unsteady: None,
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
        let t = peak.extremum_near(Turn::Max, 0.6, 1.6, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        // Decided by the parabola's slope at the window's upper edge 0.96, which must fall
        // (the weaker of the two edges: the vertex, 0.671, lies nearer it on ln x).
        let v = t.value.unwrap();
        assert!(v.value < -2.0 * v.stderr, "{v:?}");
        assert!(
            t.quantity.contains("upper edge") && t.quantity.contains("vertex at 0.671"),
            "{}",
            t.quantity
        );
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

    /// Rule 9 for monotonic tests: a test refuted by a reversal headlines the reversing pair,
    /// not the net change, and its step table labels the reversing step not reproduced.
    #[test]
    fn a_reversal_headlines_the_reversing_step() {
        let c = curve(&[
            (1.0, 1.0, 0.01),
            (2.0, 3.0, 0.01),
            (3.0, 2.0, 0.01),
            (4.0, 5.0, 0.01),
        ]);
        let t = c.monotonic(Dir::Increasing, 2.0);
        assert_eq!(t.outcome, Outcome::NotReproduced);
        assert!(
            (t.value.unwrap().value + 1.0).abs() < 1e-12,
            "{:?}",
            t.value
        );
        assert_eq!(t.rows[1].outcome, Outcome::NotReproduced);
        assert_eq!(t.rows[0].outcome, Outcome::Reproduced);
        assert!(t.significance.is_some_and(|s| s.family == 6));
    }

    /// Rule 3 inside a test: an unsteady point gates the test that uses it.
    #[test]
    fn tests_are_gated_on_their_own_points() {
        let mut c = curve(&[(1.0, 1.0, 0.01), (2.0, 2.0, 0.01)]);
        assert_eq!(
            c.monotonic(Dir::Increasing, 2.0).outcome,
            Outcome::Reproduced
        );
        c.pts[1].unsteady = Some("run 1".into());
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
        let t = out_of_range(
            "Kn_0",
            Estimate::new(0.26, 0.01),
            "the thesis's channel is W/d = 400",
        );
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(matches!(t.needs, Some(Needs::Other(ref s)) if s.starts_with("out of range")));
        assert_eq!(t.value, Some(Estimate::new(0.26, 0.01)));
    }

    /// Rule 5 for "every point has this sign": one 2.4-sigma point of the wrong sign among 12
    /// no longer refutes; a 3.5-sigma one does; all points resolved reproduce.
    #[test]
    fn a_sign_at_every_point_is_refuted_only_beyond_the_family_threshold() {
        let mut v: Vec<(f64, f64, f64)> = (1..=11).map(|i| (i as f64, 1.0, 0.1)).collect();
        assert_eq!(curve(&v).of_sign(true, 2.0).outcome, Outcome::Reproduced);
        v.push((12.0, -0.24, 0.1));
        let t = curve(&v).of_sign(true, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive, "{}", t.criterion);
        assert_eq!(t.value, Some(Estimate::new(-0.24, 0.1)));
        v[11].1 = -0.35;
        assert_eq!(curve(&v).of_sign(true, 2.0).outcome, Outcome::NotReproduced);
    }

    /// Rules 2 and 4 for a sign change at a location: out of range below the sampled x (with
    /// the nearest sampled x as its number), reproduced near, refuted far or when the curve
    /// keeps one resolved sign across the window.
    #[test]
    fn a_sign_change_is_located_out_of_range_or_refuted_when_missing() {
        let c = curve(&[(0.2, -1.0, 0.1), (0.5, 1.0, 0.1), (1.5, 2.0, 0.1)]);
        let t = c.directed_sign_change_near(Dir::Increasing, 0.01, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("out of range"), "{}", t.criterion);
        assert_eq!(t.value, Some(Estimate::new(0.2, 0.0)));
        let t = c.directed_sign_change_near(Dir::Increasing, 0.3, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced, "{}", t.criterion);
        let x = t.value.unwrap().value;
        assert!((x - (0.2f64.ln() + 0.5 * (0.5f64.ln() - 0.2f64.ln())).exp()).abs() < 1e-12);
        let far = curve(&[
            (0.01, -1.0, 0.1),
            (0.1, -1.0, 0.1),
            (1.0, 1.0, 0.1),
            (10.0, 1.0, 0.1),
        ]);
        assert_eq!(
            far.directed_sign_change_near(Dir::Increasing, 0.02, 2.0, 2.0)
                .outcome,
            Outcome::NotReproduced
        );
        assert_eq!(
            far.directed_sign_change_near(Dir::Decreasing, 0.3, 2.0, 2.0)
                .outcome,
            Outcome::NotReproduced,
            "a resolved change the other way is not the claimed one"
        );
        let positive = curve(&[(0.01, 1.0, 0.1), (0.1, 1.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(
            positive
                .directed_sign_change_near(Dir::Increasing, 0.1, 2.0, 2.0)
                .outcome,
            Outcome::NotReproduced
        );
        let noisy = curve(&[(0.01, 1.0, 1.0), (0.1, 1.0, 1.0), (1.0, 1.0, 1.0)]);
        assert_eq!(
            noisy
                .directed_sign_change_near(Dir::Increasing, 0.1, 2.0, 2.0)
                .outcome,
            Outcome::Inconclusive
        );
    }

    #[test]
    fn curves_meet_only_relative_to_a_resolved_gap_and_in_range() {
        let base = curve(&[(0.1, 0.0, 0.05), (1.0, 0.0, 0.05)]);
        let meeting = curve(&[(0.1, 1.0, 0.05), (1.0, 0.05, 0.02)]);
        assert_eq!(
            meeting.meets(&base, 0.5, 0.25, 2.0).outcome,
            Outcome::Reproduced
        );
        let apart = curve(&[(0.1, 1.0, 0.05), (1.0, 0.8, 0.05)]);
        assert_eq!(
            apart.meets(&base, 0.5, 0.25, 2.0).outcome,
            Outcome::NotReproduced
        );
        let unresolved = curve(&[(0.1, 0.05, 0.05), (1.0, 0.0, 0.01)]);
        assert_eq!(
            unresolved.meets(&base, 0.5, 0.25, 2.0).outcome,
            Outcome::Inconclusive
        );
        let t = meeting.meets(&base, 5.0, 0.25, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("out of range"), "{}", t.criterion);
    }

    #[test]
    fn saturation_is_the_start_of_a_resolved_plateau() {
        // Falls from 10 to a plateau at 2 (errors 0.5): the plateau starts at x = 0.1.
        let c = curve(&[
            (0.01, 10.0, 0.5),
            (0.1, 2.2, 0.5),
            (1.0, 2.0, 0.5),
            (2.0, 1.9, 0.5),
        ]);
        let t = c.saturates(2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(t.value, Some(Estimate::new(0.1, 0.0)));
        // A curve that never varies beyond its errors has no saturation to find.
        let flat = curve(&[(0.01, 2.0, 0.5), (0.1, 2.2, 0.5), (1.0, 1.9, 0.5)]);
        assert_eq!(flat.saturates(2.0).outcome, Outcome::Inconclusive);
        // Still changing at the last step: only the last point could start a plateau, which
        // needs a later point, so none is found (and nothing is refuted).
        let steep = curve(&[(0.01, 10.0, 0.1), (0.1, 5.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(steep.saturates(2.0).outcome, Outcome::Inconclusive);
    }

    #[test]
    fn departure_from_a_reference_is_decided_by_the_majority_of_points() {
        let far = curve(&[(0.2, 3.0, 0.1), (0.6, 3.0, 0.1), (1.0, 1.0, 0.1)]);
        let t = far.departs_from("theory", |_| 1.0, 0.3, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(t.value, Some(Estimate::new(2.0, 0.0)));
        let near = curve(&[(0.2, 1.0, 0.01), (0.6, 1.05, 0.01), (1.0, 3.0, 0.1)]);
        assert_eq!(
            near.departs_from("theory", |_| 1.0, 0.3, 2.0).outcome,
            Outcome::NotReproduced
        );
        let noisy = curve(&[(0.2, 1.5, 1.0), (0.6, 1.5, 1.0)]);
        assert_eq!(
            noisy.departs_from("theory", |_| 1.0, 0.3, 2.0).outcome,
            Outcome::Inconclusive
        );
    }

    #[test]
    fn a_value_among_the_largest_is_decided_against_the_rth_competitor() {
        let others: Vec<(String, Estimate)> = [3.0, 1.0, 0.5, 0.2]
            .iter()
            .enumerate()
            .map(|(i, &v)| (format!("m{i}"), Estimate::new(v, 0.1)))
            .collect();
        let t = among_top("P", Estimate::new(5.0, 0.1), &others, 1, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced);
        assert_eq!(t.rows.len(), 3, "the r + 2 largest competitors");
        // Second of five: below m0, above the rest.
        let t = among_top("P", Estimate::new(2.0, 0.1), &others, 1, 2.0);
        assert_eq!(t.outcome, Outcome::NotReproduced);
        assert_eq!(
            among_top("P", Estimate::new(2.0, 0.1), &others, 2, 2.0).outcome,
            Outcome::Reproduced
        );
        // Tied with m1 within the errors: among the two largest is undecided.
        let t = among_top("P", Estimate::new(1.1, 0.1), &others, 2, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert_eq!(t.value.unwrap().value, 1.1 - 1.0);
    }

    /// Rules 2 and 4 for plateaus: a flat stretch between resolved falls is one; a curve that
    /// is flat below the window and falls in it, or a convex decay (steepest below, flattest
    /// above), is refuted; noise is inconclusive; a side the profile does not sample is out of
    /// range.
    #[test]
    fn a_plateau_is_flatter_than_both_sides_of_it() {
        let shoulder = curve(&[
            (0.1, 10.0, 0.05),
            (0.3, 8.0, 0.05),
            (1.0, 7.9, 0.05),
            (3.0, 7.8, 0.05),
            (10.0, 5.0, 0.05),
        ]);
        let t = shoulder.plateau_near(1.0, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced, "{}", t.criterion);
        assert_eq!(t.rows.len(), 4);
        let flat_then_falls = curve(&[(0.17, 8.3, 0.05), (0.44, 8.3, 0.05), (1.7, 7.2, 0.05)]);
        let t = flat_then_falls.plateau_near(1.0, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::NotReproduced, "{}", t.criterion);
        assert!(t.value.is_some_and(|v| v.value < 0.0));
        let convex: Vec<(f64, f64, f64)> = [0.1, 0.3, 1.0, 3.0, 10.0]
            .iter()
            .map(|&x| (x, 1.0 / x, 0.001))
            .collect();
        assert_eq!(
            curve(&convex).plateau_near(1.0, 3.0, 2.0).outcome,
            Outcome::NotReproduced
        );
        let noisy = curve(&[
            (0.1, 10.0, 3.0),
            (0.3, 8.0, 3.0),
            (1.0, 7.9, 3.0),
            (3.0, 7.8, 3.0),
            (10.0, 5.0, 3.0),
        ]);
        assert_eq!(
            noisy.plateau_near(1.0, 3.0, 2.0).outcome,
            Outcome::Inconclusive
        );
        let short = curve(&[
            (0.1, 10.0, 0.05),
            (0.3, 8.0, 0.05),
            (1.0, 7.9, 0.05),
            (2.0, 7.85, 0.05),
        ]);
        let t = short.plateau_near(1.0, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert!(t.criterion.contains("out of range"), "{}", t.criterion);
    }

    /// A sign change is located like an extremum: near the target it is reproduced, far from
    /// it refuted, absent from a resolved window refuted (rule 4), beyond the sampled range
    /// out of range (rule 2).
    #[test]
    fn a_sign_change_is_located_on_its_window() {
        let near = curve(&[
            (0.05, -1.0, 0.1),
            (0.15, -0.5, 0.1),
            (0.45, 0.5, 0.1),
            (1.5, 0.6, 0.1),
        ]);
        let t = near.sign_change_near(0.2, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Reproduced, "{}", t.criterion);
        let x = t.value.unwrap();
        assert!(x.value > 0.15 && x.value < 0.45 && x.stderr == 0.0);
        let far = curve(&[
            (0.005, -1.0, 0.1),
            (0.01, 1.0, 0.1),
            (0.2, 1.0, 0.1),
            (1.5, 1.0, 0.1),
        ]);
        assert_eq!(
            far.sign_change_near(0.2, 3.0, 2.0).outcome,
            Outcome::NotReproduced
        );
        let none = curve(&[
            (0.005, -1.0, 0.1),
            (0.05, 1.0, 0.1),
            (0.2, 1.0, 0.1),
            (1.5, 1.0, 0.1),
        ]);
        assert_eq!(
            none.sign_change_near(0.2, 3.0, 2.0).outcome,
            Outcome::NotReproduced,
            "the window (0.05-1.5) is resolved positive: the change lies outside it"
        );
        let open = curve(&[(0.1, -0.1, 0.1), (0.3, 0.1, 0.1), (1.0, 0.2, 0.1)]);
        let t = open.sign_change_near(0.2, 3.0, 2.0);
        assert_eq!(t.outcome, Outcome::Inconclusive);
        assert_eq!(
            t.value,
            Some(Estimate::new(-0.1, 0.1)),
            "the candidate for the other sign decides"
        );
        let above = curve(&[(0.3, -1.0, 0.1), (1.0, 1.0, 0.1)]);
        assert!(above
            .sign_change_near(0.2, 3.0, 2.0)
            .criterion
            .contains("out of range"));
    }

    /// Signs over a range, coincidence within a band, and the largest rise: each refutable
    /// and each gated on only the points it reads (rule 3).
    #[test]
    fn signs_coincidences_and_rises_decide_both_ways() {
        let c = curve(&[(0.1, 1.0, 0.1), (0.15, 0.5, 0.1), (0.5, -1.0, 0.1)]);
        assert_eq!(
            c.between(0.0, 0.2).signed(true, 2.0).outcome,
            Outcome::Reproduced
        );
        assert!(c.between(0.0, 0.2).y_name.contains("Kn < 0.2"));
        assert_eq!(c.signed(true, 2.0).outcome, Outcome::NotReproduced);
        let t = c.between(2.0, f64::INFINITY).signed(true, 2.0);
        assert!(t.criterion.contains("out of range"), "{}", t.criterion);

        let a = curve(&[(0.1, 1.0, 0.01), (0.4, 2.0, 0.01), (1.0, 3.0, 0.01)]);
        let same = curve(&[(0.4, 2.01, 0.01), (1.0, 2.99, 0.01)]);
        assert_eq!(a.coincides(&same, 0.1, 2.0).outcome, Outcome::Reproduced);
        let off = curve(&[(0.4, 2.5, 0.01), (1.0, 3.0, 0.01)]);
        assert_eq!(a.coincides(&off, 0.1, 2.0).outcome, Outcome::NotReproduced);
        let mut gated = a.clone();
        gated.pts[0].unsteady = Some("run 0".into());
        assert_eq!(
            gated.coincides(&same, 0.1, 2.0).outcome,
            Outcome::Reproduced,
            "the unsteady point at 0.1 is not read at 0.4 or 1.0"
        );
        gated.pts[1].unsteady = Some("run 1".into());
        assert_eq!(
            gated.coincides(&same, 0.1, 2.0).outcome,
            Outcome::Inconclusive
        );

        let hump = curve(&[(0.1, 7.2, 0.05), (0.4, 7.5, 0.05), (1.0, 6.9, 0.05)]);
        let t = hump.rise(2.0);
        assert_eq!(t.outcome, Outcome::Reproduced, "{}", t.criterion);
        assert!((t.value.unwrap().value - 0.3).abs() < 1e-12);
        let falling = curve(&[(0.1, 7.9, 0.05), (0.4, 7.5, 0.05), (1.0, 6.9, 0.05)]);
        assert_eq!(falling.rise(2.0).outcome, Outcome::NotReproduced);
        let flat = curve(&[(0.1, 7.5, 0.05), (0.4, 7.5, 0.05), (1.0, 6.9, 0.05)]);
        assert_eq!(flat.rise(2.0).outcome, Outcome::Inconclusive);
    }
}
