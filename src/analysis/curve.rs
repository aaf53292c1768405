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

use super::claim::{Row, Test};
use super::multiplicity::{k_t, Significance};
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

/// A threshold in words: `2.61`, or, where the estimates state degrees of freedom,
/// `2.61 (t: 2.74 at 19 dof)`, the t quantile at that level they are judged against (rule 6,
/// [`Estimate::sign_test`]).
fn fmt_kt(k: f64, dof: Option<f64>) -> String {
    match dof {
        Some(d) if d.is_finite() && d > 0.0 => format!(
            "{} (t: {} at {} dof)",
            fmt_k(k),
            fmt_k(k_t(k, dof)),
            fmt_sig(d, 2)
        ),
        _ => fmt_k(k),
    }
}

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
                fmt_kt(k, self.dof())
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
        if self.has_unsteady() {
            return self.judged(|c| c.monotonic(dir, k));
        }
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
        let sgn = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        // The most reversing pair (rule 9: a refuted part shows its worst point).
        let mut reversal: Option<(usize, usize, f64)> = None;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let against = -sgn * signif(p[i].y, p[j].y);
                if reversal.is_none_or(|r| against > r.2) {
                    reversal = Some((i, j, against));
                }
            }
        }
        let (quantity, value) = match reversal {
            Some((i, j, _)) if outcome == Outcome::NotReproduced => (
                format!(
                    "{} change of the most reversing pair, {} to {}",
                    self.y_name,
                    self.where_(&p[i]),
                    self.where_(&p[j])
                ),
                p[j].y.minus(p[i].y),
            ),
            _ => (
                format!("{} change over the sampled range", self.y_name),
                net,
            ),
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{y} {word} with {x}: no pair of points reverses beyond {} sigma and some pair changes that way beyond it (k = {} corrected for {m} pairs).",
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                y = self.y_name,
                x = self.x_name
            ),
        )
        .deciding(quantity, value)
        .threshold(format!("{word} beyond {} sigma, no pair reversing beyond it", fmt_kt(km, self.dof())))
        .rows(self.directed_step_rows(&p, dir, km));
        if let Some((_, _, against)) = reversal {
            test = test.significance(Significance::new(against, k, m).with_dof(self.dof()));
        }
        test.gated(&Self::unsteady(&p))
    }

    /// Rows of consecutive steps judged against a direction: along it beyond k reproduced,
    /// against it beyond k not reproduced (a reversing step is never labelled reproduced),
    /// otherwise inconclusive.
    fn directed_step_rows(&self, pts: &[CurvePt], dir: Dir, k: f64) -> Vec<Row> {
        let sgn = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        pts.windows(2)
            .map(|w| {
                let s = sgn * signif(w[0].y, w[1].y);
                Row {
                    at: format!("{} to {}", self.where_(&w[0]), self.where_(&w[1])),
                    value: w[1].y.minus(w[0].y),
                    thesis: None,
                    outcome: if s > k {
                        Outcome::Reproduced
                    } else if s < -k {
                        Outcome::NotReproduced
                    } else {
                        Outcome::Inconclusive
                    },
                }
            })
            .collect()
    }

    /// "y is non-monotonic": reproduced when an interior extremum is resolved beyond k_m on both
    /// sides (m = interior points, rule 5), not reproduced when every consecutive step is
    /// resolved beyond k in one direction, otherwise inconclusive.
    pub fn non_monotonic(&self, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.non_monotonic(k));
        }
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
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.step_rows(&p, k));
        if let Some(e) = found {
            test = test
                .deciding(
                    format!(
                        "{} of the resolved extremum ({} sigma)",
                        self.x_name,
                        fmt_sig(e.significance, 2)
                    ),
                    Estimate::new(e.x, 0.0),
                )
                .threshold(format!(
                    "an interior extremum beyond {} sigma on both sides",
                    fmt_kt(km, self.dof())
                ));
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
        if self.has_unsteady() {
            return self.judged(|c| c.extremum_near(kind, target, factor, k));
        }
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
        if let Some(t) = self.out_of_range(&p, target, &base, &format!("an interior {what}")) {
            return t;
        }
        let m = p.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let plain = self.plain();
        let crit = format!(
            "{base}the most significant interior {what} resolved beyond {} sigma on both sides (k = {} corrected for {m} interior points); with none resolved, refuted when every step across the window is resolved beyond {} sigma in one direction (a missing feature).",
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof())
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
            .threshold(self.x_window(target, factor))
            .rows(self.step_rows(&p, k))
            .gated(&unsteady);
        }
        let window = window(&p, target, factor);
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
        if self.has_unsteady() {
            return self.judged(|c| c.sign_change(k));
        }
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
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len(),
                fmt_kt(k, self.dof())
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
            test = test
                .deciding(
                    format!("{} of the sign change", self.x_name),
                    Estimate::new(x, 0.0),
                )
                .threshold(format!(
                    "a point beyond {} sigma on each side of zero",
                    fmt_kt(km, self.dof())
                ));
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
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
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
            test = test
                .deciding("smallest difference (in sigma)", w)
                .threshold(format!(
                    "every difference above zero beyond {} sigma",
                    fmt_kt(k, self.dof())
                ))
                .significance(Significance::new(-z(w), k, diffs.len()).with_dof(self.dof()));
        }
        test.gated(&unsteady)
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

    /// "y is above zero at every point" (below zero when `positive` is false): reproduced when
    /// every point is on that side beyond k (all must hold), not reproduced when any point is
    /// beyond k_m on the other side (m = points, rule 5), otherwise inconclusive; with no point
    /// sampled, out of range at this profile (rule 2). The deciding number is the point least
    /// on the claimed side, in sigma.
    pub fn signed(&self, positive: bool, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.signed(positive, k));
        }
        let p = self.sorted();
        let side = if positive { "above" } else { "below" };
        let base = format!("{} {side} zero at every point: ", self.y_name);
        if p.is_empty() {
            return Test::new(
                Outcome::Inconclusive,
                format!("{base}out of range at this profile: it samples no such point."),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {}",
                self.y_name
            )));
        }
        let km = k_family(k, p.len());
        let toward = |q: &CurvePt| if positive { z(q.y) } else { -z(q.y) };
        let outcome = if p.iter().any(|q| toward(q) < -km) {
            Outcome::NotReproduced
        } else if p.iter().all(|q| toward(q) > k) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let weakest = p
            .iter()
            .min_by(|a, b| toward(a).total_cmp(&toward(b)))
            .expect("at least one point");
        Test::new(
            outcome,
            format!(
                "{base}each beyond {} sigma; refuted when any is beyond {} sigma on the other side (k = {} corrected for {} points).",
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .deciding(
            format!("{} at the point least {side} zero, {}", self.y_name, self.where_(weakest)),
            weakest.y,
        )
        .threshold(format!("{side} zero beyond {} sigma", fmt_kt(k, self.dof())))
        .significance(Significance::new(-toward(weakest), k, p.len()).with_dof(self.dof()))
        .rows(
            p.iter()
                .map(|q| Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: None,
                    outcome: q.y.sign_test(positive, k),
                })
                .collect(),
        )
        .gated(&Self::unsteady(&p))
    }

    /// "this curve equals `other` within `tolerance` at the same x": this curve is interpolated
    /// in log x at each point of `other` inside its range and each difference is tested as an
    /// equivalence. Reproduced when every difference's k-sigma interval lies inside
    /// +-tolerance (all must hold), not reproduced when any difference lies outside the band by
    /// more than k_m sigma (m = differences, rule 5), otherwise inconclusive; with no common x,
    /// out of range at this profile (rule 2). Gated on the points it uses: `other`'s and the
    /// points of this curve that each interpolation reads.
    pub fn coincides(&self, other: &Curve, tolerance: f64, k: f64) -> Test {
        let a = self.sorted();
        let plain = self.plain();
        let mut unsteady = Vec::new();
        let mut diffs: Vec<(CurvePt, Estimate)> = Vec::new();
        for q in other.sorted() {
            let Some(ya) = trend::interp_log(&plain, q.x) else {
                continue;
            };
            let d = ya.minus(q.y);
            let mut read = bracket(&a, q.x);
            read.push(q.clone());
            unsteady.extend(Self::unsteady(&read));
            diffs.push((q, d));
        }
        unsteady.sort();
        unsteady.dedup();
        let base = format!(
            "{} equals {} within {} at the same {}: ",
            self.y_name,
            other.y_name,
            fmt_sig(tolerance, 3),
            self.x_name
        );
        if diffs.is_empty() {
            return Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: the curves share no range of {}.",
                    self.x_name
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: {} at the {} of {}",
                self.y_name, self.x_name, other.y_name
            )));
        }
        let km = k_family(k, diffs.len());
        let outside = |d: &Estimate| d.value.abs() - km * d.stderr > tolerance;
        let outcome = if diffs.iter().any(|(_, d)| outside(d)) {
            Outcome::NotReproduced
        } else if diffs
            .iter()
            .all(|(_, d)| d.value.abs() + k * d.stderr <= tolerance)
        {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let (q, d) = diffs
            .iter()
            .find(|(_, d)| outside(d))
            .or_else(|| {
                diffs.iter().max_by(|(_, x), (_, y)| {
                    (x.value.abs() + k * x.stderr).total_cmp(&(y.value.abs() + k * y.stderr))
                })
            })
            .expect("at least one difference");
        Test::new(
            outcome,
            format!(
                "{base}every difference's {}-sigma interval inside the band; refuted when any lies outside it by more than {} sigma (k corrected for {} differences).",
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                diffs.len()
            ),
        )
        .deciding(format!("difference farthest from the band, {}", other.where_(q)), *d)
        .threshold(format!("|difference| within {} beyond {} sigma", fmt_sig(tolerance, 3), fmt_kt(k, self.dof())))
        .significance(Significance::new(
            diffs
                .iter()
                .map(|(_, d)| (d.value.abs() - tolerance) / d.stderr)
                .fold(f64::NEG_INFINITY, f64::max),
            k,
            diffs.len(),
        ).with_dof(self.dof()))
        .rows(
            diffs
                .iter()
                .map(|(q, d)| Row {
                    at: other.where_(q),
                    value: *d,
                    thesis: None,
                    outcome: d.match_test(0.0, tolerance, k),
                })
                .collect(),
        )
        .gated(&unsteady)
    }

    /// "y rises somewhere along x": the deciding number is the largest rise, the maximum over
    /// x_i < x_j of y_j - y_i (e.g. the rise of Q out of a Knudsen minimum; noise biases it
    /// upward, since it picks extremes). Reproduced when some pair of points rises beyond k_m
    /// (m = pairs, rule 5); not reproduced when every step falls beyond k (the sampled curve is
    /// resolved as falling, so no pair rises: rule 4); otherwise inconclusive.
    pub fn rise(&self, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.rise(k));
        }
        let p = self.sorted();
        let m = p.len() * p.len().saturating_sub(1) / 2;
        let km = k_family(k, m);
        let mut largest: Option<Estimate> = None;
        let mut strongest = f64::NEG_INFINITY;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = p[j].y.minus(p[i].y);
                if largest.is_none_or(|l| d.value > l.value) {
                    largest = Some(d);
                }
                strongest = strongest.max(signif(p[i].y, p[j].y));
            }
        }
        let falls = p.len() >= 2 && p.windows(2).all(|w| signif(w[0].y, w[1].y) < -k);
        let outcome = if strongest > km {
            Outcome::Reproduced
        } else if falls {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let (y, x) = (&self.y_name, &self.x_name);
        let mut test = Test::new(
            outcome,
            format!(
                "{y} rises somewhere along {x}: some pair of points rises beyond {} sigma (k = {} corrected for {m} pairs); refuted when every step falls beyond {} sigma.",
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.step_rows(&p, k));
        if let Some(l) = largest {
            test = test
                .deciding(
                    format!("largest rise of {y}, max over {x}_i < {x}_j of {y}_j - {y}_i"),
                    l,
                )
                .threshold(format!(
                    "above zero beyond {} sigma",
                    fmt_kt(km, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
    }

    /// "y changes sign near x = `target`, within a factor `factor`":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on
    ///   one side;
    /// * over the points in [target / factor, target x factor] and the nearest point outside it
    ///   on each side: reproduced when one is above zero and another below, each beyond k_m
    ///   (m = those points, rule 5), with the crossing (interpolated in log x) in the window;
    ///   not reproduced when the crossing lies outside it, or (a missing feature, rule 4) when
    ///   every one of those points is beyond k on one side; otherwise inconclusive.
    pub fn sign_change_near(&self, target: f64, factor: f64, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.sign_change_near(target, factor, k));
        }
        let p = self.sorted();
        let base = format!(
            "{} changes sign near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        if let Some(t) = self.out_of_range(&p, target, &base, "a sign change") {
            return t;
        }
        let w = window(&p, target, factor);
        let km = k_family(k, w.len());
        let plain: Vec<Pt> = w.iter().map(|q| Pt::new(q.x, q.y)).collect();
        let (changed, at) = trend::sign_change(&plain, km);
        let near = |x: f64| x >= target / factor && x <= target * factor;
        let one_side = w.iter().all(|q| z(q.y) > k) || w.iter().all(|q| z(q.y) < -k);
        let outcome = match (changed, at) {
            (Outcome::Reproduced, Some(x)) if near(x) => Outcome::Reproduced,
            (Outcome::Reproduced, _) => Outcome::NotReproduced,
            _ if one_side => Outcome::NotReproduced,
            _ => Outcome::Inconclusive,
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{base}over the points in {}-{} and the nearest outside it on each side, one above zero and one below, each beyond {} sigma (k = {} corrected for {} points), with the crossing (log-interpolated) in the window; refuted when the crossing lies outside it, or when every one of those points is beyond {} sigma on one side (a missing feature).",
                fmt_sig(target / factor, 3),
                fmt_sig(target * factor, 3),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                w.len(),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.point_rows(w, Outcome::Inconclusive));
        for (row, q) in test.rows.iter_mut().zip(w) {
            row.outcome = q.y.sign_test(true, k);
        }
        test = match at {
            Some(x) => test
                .deciding(
                    format!("{} of the sign change", self.x_name),
                    Estimate::new(x, 0.0),
                )
                .threshold(self.x_window(target, factor)),
            None => {
                // The point most against the sign of the most resolved one.
                let lead = w
                    .iter()
                    .map(|q| z(q.y))
                    .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                    .unwrap_or(0.0)
                    .signum();
                let other = w
                    .iter()
                    .min_by(|a, b| (lead * z(a.y)).total_cmp(&(lead * z(b.y))))
                    .expect("at least one point");
                test.deciding(
                    format!(
                        "{} at the point most against the sign of the rest, {}",
                        self.y_name,
                        self.where_(other)
                    ),
                    other.y,
                )
                .threshold(format!(
                    "a point beyond {} sigma on each side of zero",
                    fmt_kt(km, self.dof())
                ))
            }
        };
        test.gated(&Self::unsteady(w))
    }

    /// "y has a plateau near x = `target`" (within a factor `factor`): on a log-x axis, a
    /// stretch where the curve is flatter than on both sides of it. Each step between
    /// consecutive points is placed by its log-midpoint in the window [target / factor,
    /// target x factor], below it or above it, and |dy / d ln x| of each window step is compared
    /// with that of each step on either side. Per side, the score is the best side step's
    /// weakest margin (in sigma) over the window steps:
    /// * reproduced when both sides score beyond k (each side has a step steeper than every
    ///   window step; all must hold);
    /// * not reproduced (rule 4) when one side scores below -k_m (m = comparisons, rule 5):
    ///   every step there is less steep than some window step, so the resolved curve is no
    ///   flatter in the window than on that side;
    /// * otherwise inconclusive: out of range at this profile (rule 2) when no step lies in the
    ///   window or none on one side of it.
    pub fn plateau_near(&self, target: f64, factor: f64, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.plateau_near(target, factor, k));
        }
        let p = self.sorted();
        let (lo, hi) = (target / factor, target * factor);
        let (y, x) = (&self.y_name, &self.x_name);
        let base = format!(
            "{y} plateau near {x} {} (within a factor {}): flatter in the window {}-{} than on both sides of it, steps between consecutive points placed by their log-midpoint and compared by |d{y} / d ln {x}|; ",
            fmt_sig(target, 3),
            fmt_sig(factor, 2),
            fmt_sig(lo, 3),
            fmt_sig(hi, 3)
        );
        // (region: 0 below, 1 window, 2 above; step index; slope)
        let steps: Vec<(usize, usize, Estimate)> = p
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let mid = if w[0].x > 0.0 && w[1].x > 0.0 {
                    (w[0].x * w[1].x).sqrt()
                } else {
                    0.5 * (w[0].x + w[1].x)
                };
                let region = if mid < lo {
                    0
                } else if mid > hi {
                    2
                } else {
                    1
                };
                (region, i, slope(&w[0], &w[1]))
            })
            .collect();
        let of = |r: usize| -> Vec<Estimate> {
            steps.iter().filter(|s| s.0 == r).map(|s| s.2).collect()
        };
        let (inside, sides) = (of(1), [of(0), of(2)]);
        let margin = |o: &Estimate, i: &Estimate| {
            Estimate::new(o.value.abs() - i.value.abs(), o.stderr.hypot(i.stderr))
        };
        // Weakest margin of side step o over the window steps.
        let weakest = |o: &Estimate| {
            inside
                .iter()
                .map(|i| margin(o, i))
                .min_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let score = |side: &[Estimate]| {
            side.iter()
                .filter_map(weakest)
                .max_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let scores = [score(&sides[0]), score(&sides[1])];
        let m = inside.len() * (sides[0].len() + sides[1].len());
        let km = k_family(k, m);
        let crit = format!(
            "reproduced when each side has a step steeper than every window step beyond {} sigma; refuted when on one side every step is less steep than some window step beyond {} sigma (k = {} corrected for {m} comparisons).",
            fmt_kt(k, self.dof()),
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof())
        );
        let deciding = scores
            .iter()
            .flatten()
            .copied()
            .min_by(|a, b| z(*a).total_cmp(&z(*b)));
        // A row's outcome: a window step flatter than some step on each side (reproduced) or
        // steeper than every step on one side (not); a side step steeper than every window
        // step (reproduced) or less steep than one (not).
        let row_outcome = |r: usize, s: &Estimate| {
            let (ok, bad) = if r == 1 {
                let vs =
                    |side: &[Estimate]| side.iter().map(|o| z(margin(o, s))).collect::<Vec<_>>();
                let v = [vs(&sides[0]), vs(&sides[1])];
                (
                    v.iter().all(|m| m.iter().any(|&m| m > k)),
                    v.iter()
                        .any(|m| !m.is_empty() && m.iter().all(|&m| m < -km)),
                )
            } else {
                let w = weakest(s).map(z);
                (w.is_some_and(|w| w > k), w.is_some_and(|w| w < -km))
            };
            match (ok, bad) {
                (true, _) => Outcome::Reproduced,
                (_, true) => Outcome::NotReproduced,
                _ => Outcome::Inconclusive,
            }
        };
        let region_name = ["below the window", "in the window", "above the window"];
        let rows: Vec<Row> = steps
            .iter()
            .map(|&(r, i, s)| Row {
                at: format!(
                    "{} to {} ({})",
                    self.where_(&p[i]),
                    self.where_(&p[i + 1]),
                    region_name[r]
                ),
                value: s,
                thesis: None,
                outcome: row_outcome(r, &s),
            })
            .collect();
        let refuted = deciding.is_some_and(|d| z(d) < -km);
        let (outcome, why) = if inside.is_empty() {
            let note = if p.iter().all(|q| q.x < lo) || p.iter().all(|q| q.x > hi) {
                "out of range at this profile"
            } else {
                "too coarse at this profile"
            };
            (
                Outcome::Inconclusive,
                Some(format!("{note}: no step has its midpoint in the window")),
            )
        } else if refuted {
            (Outcome::NotReproduced, None)
        } else if let Some(r) = scores.iter().position(Option::is_none) {
            let edge = if r == 0 { lo } else { hi };
            let dir = if r == 0 { "below" } else { "above" };
            (
                Outcome::Inconclusive,
                Some(format!(
                    "out of range at this profile: no step {dir} {x} {}",
                    fmt_sig(edge, 3)
                )),
            )
        } else if deciding.is_some_and(|d| z(d) > k) {
            (Outcome::Reproduced, None)
        } else {
            (Outcome::Inconclusive, None)
        };
        let mut test = Test::new(
            outcome,
            match &why {
                Some(w) => format!("{base}{crit} Here {w}."),
                None => format!("{base}{crit}"),
            },
        )
        .rows(rows);
        if let Some(w) = why {
            test = test.needs(Needs::Other(w));
        }
        if let Some(d) = deciding {
            test = test
                .deciding(
                    format!("weaker side's margin of |d{y} / d ln {x}| over the window steps"),
                    d,
                )
                .threshold(format!("above zero beyond {} sigma", fmt_kt(k, self.dof())));
        }
        test.gated(&Self::unsteady(&p))
    }
}

impl Curve {
    /// The same curve with `tag` before each point's place (e.g. `e_n = 0.99, W/d = 62.83`),
    /// for tests over points pooled from several curves.
    pub fn tagged(mut self, tag: &str) -> Curve {
        for p in &mut self.pts {
            p.at = format!("{tag}, {}", p.at);
        }
        self
    }

    /// "y has the sign `positive` at every point": reproduced when every point is beyond k on
    /// that side (every one must hold: no correction); not reproduced when any point is beyond
    /// k_m on the other side (m = points, rule 5); otherwise inconclusive. The deciding number is
    /// the least significant point.
    pub fn of_sign(&self, positive: bool, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.of_sign(positive, k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len());
        let s = if positive { 1.0 } else { -1.0 };
        let z = |q: &CurvePt| s * q.y.value / q.y.stderr;
        let outcome = if p.is_empty() {
            Outcome::Inconclusive
        } else if p.iter().any(|q| z(q) < -km) {
            Outcome::NotReproduced
        } else if p.iter().all(|q| z(q) > k) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let side = if positive { "above" } else { "below" };
        let mut test = Test::new(
            outcome,
            format!(
                "{} {side} zero at every point: each beyond {} sigma; refuted when any point is beyond {} sigma on the other side (k = {} corrected for {} points).",
                self.y_name,
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .rows(
            p.iter()
                .map(|q| Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: None,
                    outcome: q.y.sign_test(positive, k),
                })
                .collect(),
        );
        if let Some(w) = p.iter().min_by(|a, b| z(a).total_cmp(&z(b))) {
            test = test
                .deciding(
                    format!("{} at its least significant point ({})", self.y_name, w.at),
                    w.y,
                )
                .threshold(format!(
                    "{} zero beyond {} sigma",
                    if positive { "above" } else { "below" },
                    fmt_kt(k, self.dof())
                ))
                .significance(Significance::new(-z(w), k, p.len()).with_dof(self.dof()));
        }
        test.gated(&Self::unsteady(&p))
    }

    /// "y changes sign near x = `target` (within a factor `factor`), from negative to positive
    /// as x grows (`Dir::Increasing`) or the reverse":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on one
    ///   side; the deciding number is then the sampled x nearest the target;
    /// * reproduced when a change that way is resolved (consecutive resolved points of opposite
    ///   sign, each beyond k_m, m = points, rule 5) and its crossing, interpolated in log x, lies
    ///   within the factor; not reproduced when it lies outside;
    /// * a missing feature (rule 4): with none resolved, not reproduced when every point in
    ///   [target / factor, target x factor] (and the points just outside it) is beyond k and no
    ///   two consecutive ones change sign that way; otherwise inconclusive.
    pub fn directed_sign_change_near(&self, dir: Dir, target: f64, factor: f64, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.directed_sign_change_near(dir, target, factor, k));
        }
        let p = self.sorted();
        let way = match dir {
            Dir::Increasing => "from negative to positive",
            Dir::Decreasing => "from positive to negative",
        };
        let base = format!(
            "{} changes sign {way} near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        let rows = |pts: &[CurvePt], k: f64| -> Vec<Row> {
            pts.iter()
                .map(|q| Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: None,
                    outcome: q.y.sign_test(true, k),
                })
                .collect()
        };
        let below = p.iter().any(|q| q.x < target * (1.0 - 1e-6));
        let above = p.iter().any(|q| q.x > target * (1.0 + 1e-6));
        if !(below && above) {
            let nearest = p
                .iter()
                .map(|q| q.x)
                .min_by(|a, b| (a / target).ln().abs().total_cmp(&(b / target).ln().abs()));
            let mut test = Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: a change at {} needs sampled points on both sides of it.",
                    fmt_sig(target, 3)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {} on both sides of {}",
                self.x_name,
                fmt_sig(target, 3)
            )))
            .rows(rows(&p, k));
            if let Some(x) = nearest {
                test = test
                    .deciding(
                        format!("{} sampled nearest {}", self.x_name, fmt_sig(target, 3)),
                        Estimate::new(x, 0.0),
                    )
                    .threshold(self.x_window(target, factor));
            }
            return test;
        }
        let km = k_family(k, p.len());
        let d = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        let sign = |q: &CurvePt, k: f64| {
            if q.y.value > k * q.y.stderr {
                1.0
            } else if q.y.value < -k * q.y.stderr {
                -1.0
            } else {
                0.0
            }
        };
        let resolved: Vec<&CurvePt> = p.iter().filter(|q| sign(q, km) != 0.0).collect();
        let crossing = resolved
            .windows(2)
            .find(|w| sign(w[0], km) == -d && sign(w[1], km) == d)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let f = a.y.value / (a.y.value - b.y.value);
                if a.x > 0.0 && b.x > 0.0 {
                    (a.x.ln() + f * (b.x.ln() - a.x.ln())).exp()
                } else {
                    a.x + f * (b.x - a.x)
                }
            });
        let crit = format!(
            "{base}consecutive resolved points of opposite sign, each beyond {} sigma (k = {} corrected for {} points), crossing (log-interpolated) within the factor; with none resolved, refuted when every point across the window is beyond {} sigma and none changes sign that way (a missing feature).",
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof()),
            p.len(),
            fmt_kt(k, self.dof())
        );
        let unsteady = Self::unsteady(&p);
        if let Some(x) = crossing {
            let near = x >= target / factor && x <= target * factor;
            return Test::new(
                if near {
                    Outcome::Reproduced
                } else {
                    Outcome::NotReproduced
                },
                crit,
            )
            .deciding(
                format!("{} of the sign change", self.x_name),
                Estimate::new(x, 0.0),
            )
            .threshold(self.x_window(target, factor))
            .rows(rows(&p, km))
            .gated(&unsteady);
        }
        let lo = p.iter().rposition(|q| q.x < target / factor).unwrap_or(0);
        let hi = p
            .iter()
            .position(|q| q.x > target * factor)
            .unwrap_or(p.len() - 1);
        let window = &p[lo..=hi];
        let resolved_all = window.iter().all(|q| sign(q, k) != 0.0);
        let that_way = window
            .windows(2)
            .any(|w| sign(&w[0], k) == -d && sign(&w[1], k) == d);
        Test::new(
            if resolved_all && !that_way {
                Outcome::NotReproduced
            } else {
                Outcome::Inconclusive
            },
            crit,
        )
        .rows(rows(window, k))
        .gated(&unsteady)
    }

    /// "this curve and `other` meet at large x": with points paired by place (the same runs'
    /// parameters), the difference self - other at the largest paired x lies within `fraction`
    /// of the difference at the smallest, which must itself be resolved beyond k (otherwise
    /// there is nothing to meet: inconclusive). An equivalence test on one difference: its
    /// k-sigma interval inside the band reproduces, wholly outside refutes. Out of range
    /// (rule 2) when the largest paired x is below `at_least`.
    pub fn meets(&self, other: &Curve, at_least: f64, fraction: f64, k: f64) -> Test {
        let b = other.sorted();
        let pairs: Vec<(CurvePt, Estimate)> = self
            .sorted()
            .into_iter()
            .filter_map(|a| {
                let q = b.iter().find(|q| q.at == a.at)?;
                let d = a.y.minus(q.y);
                Some((a, d))
            })
            .collect();
        let base = format!(
            "{} - {} at the largest {x} within {} of its value at the smallest {x} (which must be resolved beyond {} sigma), with its {}-sigma interval; refuted when wholly outside",
            self.y_name,
            other.y_name,
            fmt_sig(fraction, 2),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof()),
            x = self.x_name
        );
        let (Some((lo_pt, low)), Some((hi_pt, high))) = (pairs.first(), pairs.last()) else {
            return Test::new(Outcome::Inconclusive, format!("{base}: no paired points."));
        };
        let row = |p: &CurvePt, d: Estimate, o: Outcome| Row {
            at: self.where_(p),
            value: d,
            thesis: None,
            outcome: o,
        };
        if hi_pt.x < at_least {
            return Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}: out of range at this profile, the largest {} sampled is below {}.",
                    self.x_name,
                    fmt_sig(at_least, 2)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: {} of at least {}",
                self.x_name,
                fmt_sig(at_least, 2)
            )))
            .deciding(
                format!("largest {} sampled", self.x_name),
                Estimate::new(hi_pt.x, 0.0),
            );
        }
        let gap = low.sign_test(low.value > 0.0, k);
        let outcome = if pairs.len() < 2 || gap != Outcome::Reproduced {
            Outcome::Inconclusive
        } else {
            high.match_test(0.0, fraction * low.value.abs(), k)
        };
        let mut unsteady = Self::unsteady(&self.sorted());
        unsteady.extend(Self::unsteady(&b));
        Test::new(outcome, format!("{base}."))
            .deciding(
                format!(
                    "{} - {} at {}",
                    self.y_name,
                    other.y_name,
                    self.where_(hi_pt)
                ),
                *high,
            )
            .rows(vec![row(lo_pt, *low, gap), row(hi_pt, *high, outcome)])
            .gated(&unsteady)
    }

    /// "y saturates along x": the plateau starts at the first point from which every later
    /// point (at least one) agrees with it within k combined standard errors while some earlier
    /// point differs from it beyond k_m (m = points - 1, rule 5), so the curve does vary before
    /// it saturates. Reproduced when such a start exists; otherwise inconclusive, never refuted:
    /// a claimed plateau without a location may lie beyond the sampled range (rule 4 needs the
    /// thesis's location to refute).
    pub fn saturates(&self, k: f64) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.saturates(k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len().saturating_sub(1));
        let start = (1..p.len().saturating_sub(1)).find(|&i| {
            let plateau = p[i + 1..].iter().all(|q| signif(p[i].y, q.y).abs() <= k);
            let varies = p[..i].iter().any(|q| signif(p[i].y, q.y).abs() > km);
            plateau && varies
        });
        let mut test = Test::new(
            if start.is_some() {
                Outcome::Reproduced
            } else {
                Outcome::Inconclusive
            },
            format!(
                "{} saturates along {}: from some point on, every later point agrees with it within {} sigma and some earlier one differs beyond {} sigma (k = {} corrected for {} comparisons); never refuted without a location to test.",
                self.y_name,
                self.x_name,
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len().saturating_sub(1)
            ),
        )
        .rows(self.step_rows(&p, km));
        if let Some(i) = start {
            test = test
                .deciding(
                    format!("{} where {} saturates", self.x_name, self.y_name),
                    Estimate::new(p[i].x, 0.0),
                )
                .threshold(format!(
                    "no later point differs beyond {} sigma",
                    fmt_kt(k, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
    }

    /// "y departs from the reference curve `reference(x)`": each point is outside the band
    /// reference x (1 +- `band`) when its k_m-sigma interval lies wholly outside it, inside when
    /// wholly inside (m = points, rule 5); reproduced when most points are outside, not
    /// reproduced when most are inside, otherwise inconclusive.
    pub fn departs_from(
        &self,
        name: &str,
        reference: impl Fn(f64) -> f64,
        band: f64,
        k: f64,
    ) -> Test {
        self.departs_from_reference(name, &reference, band, k)
    }

    /// [`Curve::departs_from`] on a reference behind a reference (one instance for every
    /// replay of [`Curve::judged`]).
    fn departs_from_reference(
        &self,
        name: &str,
        reference: &dyn Fn(f64) -> f64,
        band: f64,
        k: f64,
    ) -> Test {
        if self.has_unsteady() {
            return self.judged(|c| c.departs_from_reference(name, reference, band, k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len());
        let rows: Vec<Row> = p
            .iter()
            .map(|q| {
                let r = reference(q.x);
                Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: Some(format!("{name} {}", fmt_sig(r, 3))),
                    outcome: match q.y.match_test(r, band * r.abs(), km) {
                        Outcome::Reproduced => Outcome::NotReproduced,
                        Outcome::NotReproduced => Outcome::Reproduced,
                        Outcome::Inconclusive => Outcome::Inconclusive,
                    },
                }
            })
            .collect();
        let count = |o: Outcome| rows.iter().filter(|r| r.outcome == o).count();
        let (outside, inside) = (count(Outcome::Reproduced), count(Outcome::NotReproduced));
        let half = p.len() / 2 + 1;
        let outcome = if outside >= half {
            Outcome::Reproduced
        } else if inside >= half {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(
            outcome,
            format!(
                "{} departs from {name}: most of its {} points resolved outside {name} x (1 +- {}) with their {}-sigma intervals (k = {} corrected for {} points); refuted when most are resolved inside.",
                self.y_name,
                p.len(),
                fmt_sig(band, 2),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .deciding(
            format!("points resolved outside the band (of {})", p.len()),
            Estimate::new(outside as f64, 0.0),
        )
.threshold(format!("more than half of {} points", p.len()))
        .rows(rows)
        .gated(&Self::unsteady(&p))
    }
}

/// "`a` is among the `r` largest of itself and `others`": reproduced when at most r - 1 of the
/// others are not resolved below it beyond k (every other comparison must hold: no correction);
/// not reproduced when at least r others are above it beyond k_m (m = others, rule 5);
/// otherwise inconclusive. The deciding number is a minus the r-th largest other; the rows are
/// a minus each of the r + 2 largest others, and the criterion counts the rest.
pub fn among_top(what: &str, a: Estimate, others: &[(String, Estimate)], r: usize, k: f64) -> Test {
    let km = k_family(k, others.len());
    let mut sorted: Vec<&(String, Estimate)> = others.iter().collect();
    sorted.sort_by(|x, y| y.1.value.total_cmp(&x.1.value));
    let diff = |o: &Estimate| a.minus(*o);
    let not_below = sorted
        .iter()
        .filter(|(_, o)| diff(o).sign_test(true, k) != Outcome::Reproduced)
        .count();
    let above = sorted
        .iter()
        .filter(|(_, o)| diff(o).sign_test(false, km) == Outcome::Reproduced)
        .count();
    let outcome = if not_below < r {
        Outcome::Reproduced
    } else if above >= r {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    };
    let rows = sorted
        .iter()
        .take(r + 2)
        .map(|(at, o)| Row {
            at: at.clone(),
            value: diff(o),
            thesis: None,
            outcome: diff(o).sign_test(true, k),
        })
        .collect();
    let mut test = Test::new(
        outcome,
        format!(
            "{what} among the {r} largest of {} values: at most {} others not resolved below it beyond {} sigma; refuted when {r} or more are above it beyond {} sigma (k = {} corrected for {} comparisons). Here {not_below} others are not resolved below it and {above} are above it; rows: {what} minus each of the {} largest others.",
            others.len() + 1,
            r - 1,
            fmt_kt(k, a.dof),
            fmt_kt(km, a.dof),
            fmt_kt(k, a.dof),
            others.len(),
            (r + 2).min(others.len())
        ),
    )
    .rows(rows);
    if let Some((at, o)) = sorted.get(r - 1) {
        test = test
            .deciding(format!("{what} minus {at}"), diff(o))
            .threshold(format!("above zero beyond {} sigma", fmt_kt(km, a.dof)));
    }
    test
}

/// A part whose thesis value or feature lies outside what this profile runs (rule 2):
/// inconclusive, "out of range at this profile" with the reason `why`, and the current estimate
/// `value` of `what` as its number (rule 7).
pub fn out_of_range(what: &str, value: Estimate, why: &str) -> Test {
    not_run(why).deciding(what, value)
}

/// A part this profile does not run at all (no number to give): inconclusive, out of range
/// at this profile, `why` saying what would decide it.
pub fn not_run(why: &str) -> Test {
    Test::new(
        Outcome::Inconclusive,
        format!("Out of range at this profile: {why}."),
    )
    .needs(Needs::Other(format!("out of range at this profile: {why}")))
}

/// "the estimate is positive" (or negative): decided beyond k standard errors either way.
pub fn sign(what: &str, e: Estimate, positive: bool, k: f64) -> Test {
    let part = e.sign_part(positive, k);
    let mut t = Test::new(
        part.outcome,
        format!(
            "{what} {} zero beyond {} sigma (refuted beyond {} sigma the other way).",
            if positive { "above" } else { "below" },
            fmt_kt(k, e.dof),
            fmt_kt(k, e.dof)
        ),
    )
    .deciding(what, e)
    .threshold(format!(
        "{} zero beyond {} sigma",
        if positive { "above" } else { "below" },
        fmt_kt(k, e.dof)
    ))
    .significance(
        Significance::new(
            against(if positive { -e.value } else { e.value }, e.stderr),
            k,
            1,
        )
        .with_dof(e.dof),
    );
    t.needs = part.needs;
    t
}

/// A distance `d` beyond the line between holding and not, in standard errors `s` (infinite
/// for an exact value off the line).
fn against(d: f64, s: f64) -> f64 {
    if s > 0.0 {
        d / s
    } else if d == 0.0 {
        0.0
    } else {
        d.signum() * f64::INFINITY
    }
}

/// "the estimate exceeds `threshold`" (`above`) or lies below it, beyond k standard errors
/// either way: the headline is the estimate itself beside that threshold (rule 9), not its
/// difference from it.
pub fn beyond(what: &str, e: Estimate, threshold: f64, above: bool, k: f64) -> Test {
    let side = if above { "above" } else { "below" };
    let mut t = sign(
        &format!("{what} - {}", fmt_sig(threshold, 3)),
        e.minus(Estimate::new(threshold, 0.0)),
        above,
        k,
    );
    t.criterion = format!(
        "{what} {side} {} beyond {} sigma (refuted beyond {} sigma the other way).",
        fmt_sig(threshold, 3),
        fmt_kt(k, e.dof),
        fmt_kt(k, e.dof)
    );
    t.quantity = what.to_string();
    t.value = Some(e);
    t.threshold = Some(format!(
        "{side} {} beyond {} sigma",
        fmt_sig(threshold, 3),
        fmt_kt(k, e.dof)
    ));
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
            fmt_kt(k, e.dof)
        ),
    )
    .deciding(what, e)
    .threshold(format!("{} +- {} with its {}-sigma interval", fmt_sig(reference, 4), fmt_sig(tolerance, 3), fmt_kt(k, e.dof)))
    .significance(Significance::new(
        against((e.value - reference).abs() - tolerance, e.stderr),
        k,
        1,
    ).with_dof(e.dof));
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
