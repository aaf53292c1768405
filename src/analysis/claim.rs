//! Claims judged from named parts. Each part is a [`Test`]: an outcome, the criterion the test
//! applied (written by the test itself, so the text cannot drift from the code), the number
//! that decides it with its standard error, and one [`Row`] per point, step or pair it tested.
//! A [`Claim`] combines its parts into one [`Verdict`] (rule 5: refuted only when a part's
//! refutation survives Holm over all its parts; reproduced when every part is; otherwise
//! inconclusive), and takes the statement from its [`ClaimSpec`], so the claim text is
//! written once.

use serde::{Deserialize, Serialize};

use super::lean::Lean;
use super::multiplicity::{holm, Significance};
use super::spec::{Join, Spec};
use super::{ClaimSpec, Estimate, Needs, Outcome, Part, Verdict};

/// The label of a part or row refuted on its own whose refutation does not survive the
/// correction for its family (rule 5).
pub const REFUTED_ALONE: &str = "refuted alone, not after correction";

/// One tested point, step or pair of a part: where, our value, the thesis's, the outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The parameter values (e.g. `W/d = 62.83 (thesis Kn 2.19, ours 0.435)`).
    pub at: String,
    /// Our value with its standard error.
    pub value: Estimate,
    /// The thesis's value there, where it gives one.
    pub thesis: Option<String>,
    /// That point's outcome.
    pub outcome: Outcome,
}

/// The result of one test on measured numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Test {
    /// The part's verdict.
    pub outcome: Outcome,
    /// The rule applied, with its thresholds (one sentence).
    pub criterion: String,
    /// What the deciding number is (e.g. `Kn of the Q maximum`).
    pub quantity: String,
    /// The deciding number (stderr 0 for an exact value such as a location on a grid).
    pub value: Option<Estimate>,
    /// What the deciding number must do for the part to hold (e.g. `above zero beyond 2
    /// sigma`, `Kn in 0.0033-0.03`), written by the test beside its criterion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<String>,
    /// For an inconclusive part, what would decide it.
    pub needs: Option<Needs>,
    /// The points, steps or pairs tested.
    pub rows: Vec<Row>,
    /// The significance of its refutation (rule 5): how far its estimate lies against the
    /// claim and for how many tests that is corrected. None where the test records none (a
    /// refuted one then enters its family as an exact refutation, p = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub significance: Option<Significance>,
    /// The lean of a test decided by bounds rather than by an estimate's error (a count
    /// between a lower and an upper bound, [`Lean::count_bound`]), where it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound_lean: Option<Lean>,
    /// The replayable specs of the trend tests behind it ([`super::spec`]): one for a test of
    /// [`super::curve`], one per point or reading for [`Test::every`] and
    /// [`super::readings::judged_under`], none for a test built by hand (a count, a not-run
    /// part).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub specs: Vec<Spec>,
    /// How those specs combine into its outcome.
    #[serde(default, skip_serializing_if = "Join::is_single")]
    pub join: Join,
    /// Reported, not judged (rule 11): inconclusive by design, whatever its numbers (a
    /// number the thesis gives no definition or run length for), so it records no spec and
    /// the reachability section lists it apart ([`Test::not_judged`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub not_judged: bool,
}

impl Test {
    /// A test with no rows and no deciding number yet.
    pub fn new(outcome: Outcome, criterion: impl Into<String>) -> Test {
        Test {
            outcome,
            criterion: criterion.into(),
            quantity: String::new(),
            value: None,
            threshold: None,
            needs: None,
            rows: Vec::new(),
            significance: None,
            bound_lean: None,
            specs: Vec::new(),
            join: Join::Single,
            not_judged: false,
        }
    }

    /// Mark it reported, not judged: inconclusive by design (rule 11's reachability section
    /// lists it apart, as needing no spec).
    pub fn not_judged(mut self) -> Test {
        self.not_judged = true;
        self
    }

    /// Record the lean of a test decided by bounds (rule 7, [`Lean::count_bound`]).
    pub fn leaning(mut self, lean: Lean) -> Test {
        self.bound_lean = Some(lean);
        self
    }

    /// "every point holds": one row per (where, thesis value, test on that point), each decided
    /// by its own test. Reproduced only when every point is (an intersection-union test: no
    /// correction). Refuted when some point's refutation survives Bonferroni over the m points
    /// (rule 5: adjusted p = p x m within the point's own level; Holm's first step); the rows
    /// are labelled by Holm, and a point refuted on its own that does not survive is shown
    /// "refuted alone, not after correction" and leaves the part inconclusive. The deciding
    /// number is that of the worst point: the most significant refutation, else the
    /// inconclusive point needing most, else the point closest to failing.
    pub fn every(
        criterion: impl Into<String>,
        points: Vec<(String, Option<String>, Test)>,
    ) -> Test {
        let m = points.len();
        // (index, adjusted p within the point's own correction, level)
        let refuted: Vec<(usize, f64, f64)> = points
            .iter()
            .enumerate()
            .filter_map(|(i, (_, _, t))| {
                let s = t.refutation()?;
                Some((i, s.adjusted(), s.alpha()))
            })
            .collect();
        let kept = holm(m, &refuted);
        let worst = refuted.iter().min_by(|a, b| a.1.total_cmp(&b.1)).copied();
        let survives = !kept.is_empty();
        let mut parts: Vec<Part> = points.iter().map(|(_, _, t)| t.part()).collect();
        for &(i, _, _) in &refuted {
            if !kept.contains(&i) {
                parts[i] = Part {
                    outcome: Outcome::Inconclusive,
                    needs: Some(to_survive(&points[i].2, m)),
                };
            }
        }
        let combined = Part::all_of(parts.iter().cloned());
        let outcome = if survives {
            Outcome::NotReproduced
        } else {
            combined.outcome
        };
        let closest = |ts: &[(String, Option<String>, Test)]| {
            ts.iter()
                .enumerate()
                .filter(|(_, (_, _, t))| t.significance.is_some())
                .max_by(|a, b| {
                    let z = |t: &Test| t.significance.map_or(f64::NEG_INFINITY, |s| s.z);
                    z(&a.1 .2).total_cmp(&z(&b.1 .2))
                })
                .map(|(i, _)| i)
        };
        let deciding = match (outcome, worst) {
            (_, Some((i, _, _))) if outcome != Outcome::Reproduced => Some(i),
            (Outcome::Inconclusive, _) => points
                .iter()
                .position(|(_, _, t)| t.outcome == combined.outcome && t.needs == combined.needs)
                .or_else(|| closest(&points)),
            _ => closest(&points),
        }
        .or((m > 0).then_some(0))
        .map(|i| {
            let (at, _, t) = &points[i];
            (
                format!("{} at {at}", t.quantity),
                t.value,
                t.threshold.clone(),
            )
        });
        let rows = points
            .iter()
            .enumerate()
            .map(|(i, (at, thesis, t))| {
                let alone = t.outcome == Outcome::NotReproduced && !kept.contains(&i);
                Row {
                    at: if alone {
                        format!("{at} ({REFUTED_ALONE})")
                    } else {
                        at.clone()
                    },
                    value: t.value.unwrap_or(Estimate::new(f64::NAN, f64::NAN)),
                    thesis: thesis.clone(),
                    outcome: if alone {
                        Outcome::Inconclusive
                    } else {
                        t.outcome
                    },
                }
            })
            .collect();
        let criterion = criterion.into();
        let stop = if criterion.ends_with('.') { "" } else { "." };
        let mut test = Test::new(
            outcome,
            format!(
                "{criterion}{stop} Refuted when a point's refutation survives Bonferroni over the {m} points (rows labelled by Holm)."
            ),
        )
        .rows(rows);
        // A point's single-estimate spec takes the point's place, so a replay (rule 3b's
        // drift) names it.
        test.specs = points
            .iter()
            .flat_map(|(at, _, t)| {
                t.specs.iter().cloned().map(move |mut s| {
                    for p in s.curves.iter_mut().flatten().filter(|p| p.at.is_empty()) {
                        p.at = at.clone();
                    }
                    s
                })
            })
            .collect();
        test.join = Join::of(Join::Every, points.iter().map(|(_, _, t)| t));
        test.not_judged = m > 0 && points.iter().all(|(_, _, t)| t.not_judged);
        test.needs = if outcome == Outcome::Inconclusive {
            combined.needs
        } else {
            None
        };
        test.significance = points
            .iter()
            .filter_map(|(_, _, t)| t.significance)
            .max_by(|a, b| a.z.total_cmp(&b.z))
            .map(|s| Significance {
                family: s.family * m.max(1),
                ..s
            });
        if let Some((i, _, _)) = worst {
            // An exact refutation (no recorded significance) decides the part's significance.
            if points[i].2.significance.is_none() {
                test.significance = points[i].2.refutation();
            }
        }
        if let Some((quantity, Some(value), threshold)) = deciding {
            test = test.deciding(quantity, value);
            test.threshold = threshold;
        }
        test
    }

    /// The outcome of a test judged against a null reference: not reproduced when `test` is,
    /// reproduced when it and the null reference `null` both are, otherwise inconclusive.
    pub fn null_outcome(test: Outcome, null: Outcome) -> Outcome {
        match (test, null) {
            (Outcome::NotReproduced, _) => Outcome::NotReproduced,
            (Outcome::Reproduced, Outcome::Reproduced) => Outcome::Reproduced,
            _ => Outcome::Inconclusive,
        }
    }

    /// `test` judged against the null reference `null` under `criterion`
    /// ([`Test::null_outcome`]), keeping both tests' specs ([`Join::AgainstNull`]); rows and
    /// deciding number are the caller's.
    pub fn against_null(criterion: impl Into<String>, test: &Test, null: &Test) -> Test {
        let mut t = Test::new(Test::null_outcome(test.outcome, null.outcome), criterion);
        t.specs = test.specs.iter().chain(&null.specs).cloned().collect();
        t.join = Join::of(Join::AgainstNull, [test, null]);
        t
    }

    /// Record the significance of the test's refutation (rule 5).
    pub fn significance(mut self, s: Significance) -> Test {
        self.significance = Some(s);
        self
    }

    /// The refutation this test enters its family with: None unless it is refuted; its
    /// recorded significance, or an exact refutation (p = 0) where it records none.
    pub fn refutation(&self) -> Option<Significance> {
        (self.outcome == Outcome::NotReproduced)
            .then(|| self.significance.unwrap_or(Significance::exact(2.0)))
    }

    /// Which way an inconclusive test leans (rule 7), from its recorded significance; None
    /// when decided or when it records none.
    pub fn lean(&self) -> Option<Lean> {
        if self.outcome != Outcome::Inconclusive {
            return None;
        }
        self.bound_lean
            .or_else(|| self.significance.as_ref().map(Lean::of))
    }

    /// Rule 7 in words: the lean, or why the part has none, and what would decide it.
    pub fn lean_text(&self) -> Option<String> {
        if self.outcome != Outcome::Inconclusive {
            return None;
        }
        let decide = match &self.needs {
            Some(Needs::Error {
                error,
                decisive_error,
            }) => format!(
                "decided at a standard error of {} (now {}): cost x {}",
                super::fmt_sig(*decisive_error, 2),
                super::fmt_sig(*error, 2),
                super::fmt_sig((error / decisive_error).powi(2), 2)
            ),
            Some(Needs::Other(what)) => format!("needs {what}"),
            None => "no single estimate decides it: see its rows".to_string(),
        };
        Some(match self.lean() {
            Some(l) => format!("{l}; {decide}"),
            None => format!("has no lean (its test records no significance); {decide}"),
        })
    }

    /// Set the deciding number.
    pub fn deciding(mut self, quantity: impl Into<String>, value: Estimate) -> Test {
        self.quantity = quantity.into();
        self.value = Some(value);
        self
    }

    /// Set what the deciding number must do for the part to hold.
    pub fn threshold(mut self, threshold: impl Into<String>) -> Test {
        self.threshold = Some(threshold.into());
        self
    }

    /// Set what would decide it (kept only when the outcome is inconclusive).
    pub fn needs(mut self, needs: Needs) -> Test {
        if self.outcome == Outcome::Inconclusive {
            self.needs = Some(needs);
        }
        self
    }

    /// Add the tested rows.
    pub fn rows(mut self, rows: Vec<Row>) -> Test {
        self.rows = rows;
        self
    }

    /// The steady-state gate (rule 3 of the verdict rules): a part that uses a run short of
    /// its steady state is inconclusive, whatever its numbers say, and needs longer runs. Only
    /// the parts that use such a run are gated.
    pub fn gated(mut self, unsteady: &[String]) -> Test {
        if unsteady.is_empty() {
            return self;
        }
        self.outcome = Outcome::Inconclusive;
        self.criterion = format!(
            "{} Gated: inconclusive (not steady) because {} of the runs it uses never reached a steady state (no E(t) plateau, or a collision rate that grew during the sampling window).",
            self.criterion,
            unsteady.len()
        );
        self.needs = Some(Needs::Other(format!(
            "longer transients (not steady: {})",
            unsteady.join("; ")
        )));
        self
    }

    /// The reverse claim: "not reproduced" for "reproduced" and vice versa.
    pub fn negated(mut self, criterion: impl Into<String>) -> Test {
        self.outcome = match self.outcome {
            Outcome::Reproduced => Outcome::NotReproduced,
            Outcome::NotReproduced => Outcome::Reproduced,
            Outcome::Inconclusive => Outcome::Inconclusive,
        };
        self.criterion = criterion.into();
        self.significance = self
            .significance
            .map(|s| Significance::new(-s.z, s.k, s.family).with_dof(s.dof));
        for s in &mut self.specs {
            s.negated = !s.negated;
            s.outcome = s.outcome.map(|o| match o {
                Outcome::Reproduced => Outcome::NotReproduced,
                Outcome::NotReproduced => Outcome::Reproduced,
                Outcome::Inconclusive => Outcome::Inconclusive,
            });
        }
        self
    }

    fn part(&self) -> Part {
        Part {
            outcome: self.outcome,
            needs: self.needs.clone(),
        }
    }
}

/// One judged part of a claim, as the report shows it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartVerdict {
    /// What the part states (e.g. `Q max near Kn 2.5`).
    pub name: String,
    /// Its test.
    pub test: Test,
}

/// A claim being judged: its spec and its parts so far.
pub struct Claim {
    spec: &'static ClaimSpec,
    parts: Vec<PartVerdict>,
}

impl Claim {
    /// Start judging `spec`.
    pub fn new(spec: &'static ClaimSpec) -> Claim {
        Claim {
            spec,
            parts: Vec::new(),
        }
    }

    /// Add a part.
    pub fn part(mut self, name: impl Into<String>, test: Test) -> Claim {
        self.parts.push(PartVerdict {
            name: name.into(),
            test,
        });
        self
    }

    /// Add one part per item.
    pub fn each<I>(
        mut self,
        items: impl IntoIterator<Item = I>,
        f: impl Fn(I) -> (String, Test),
    ) -> Claim {
        for item in items {
            let (name, test) = f(item);
            self = self.part(name, test);
        }
        self
    }

    /// The verdict (rule 5). A claim is reproduced only when every part is (an
    /// intersection-union test: no correction). It is refuted only when some part's refutation
    /// survives Holm over all its m parts (each part's p-value already corrected for its own
    /// points, steps or pairs; a part without a p-value enters as an exact refutation, p = 0;
    /// every part counts in m). A part refuted on its own whose refutation does not survive
    /// becomes inconclusive, "refuted alone, not after correction", and so does the claim.
    /// The deciding part is the most significant surviving refutation when the claim is not
    /// reproduced; when inconclusive, the most significant refutation that did not survive,
    /// else the inconclusive part that needs most; the first part when reproduced. Its number
    /// is the headline. A claim with no parts is inconclusive.
    pub fn verdict(mut self) -> Verdict {
        let m = self.parts.len();
        let refuted: Vec<(usize, f64, f64)> = self
            .parts
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let s = p.test.refutation()?;
                Some((i, s.adjusted(), s.alpha()))
            })
            .collect();
        let kept = holm(m, &refuted);
        let worst = |among: &[usize]| {
            refuted
                .iter()
                .filter(|r| among.contains(&r.0))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|r| r.0)
        };
        let alone: Vec<usize> = refuted
            .iter()
            .map(|r| r.0)
            .filter(|i| !kept.contains(i))
            .collect();
        for &i in &alone {
            let t = &mut self.parts[i].test;
            let p = refuted.iter().find(|r| r.0 == i).map_or(0.0, |r| r.1);
            t.outcome = Outcome::Inconclusive;
            t.criterion = format!(
                "{} Refuted alone (p = {}), not after correction: Holm over the claim's {m} parts needs p <= {} for the most significant.",
                t.criterion,
                super::fmt_sig(p, 2),
                super::fmt_sig(refuted.iter().find(|r| r.0 == i).map_or(0.0, |r| r.2) / m as f64, 2)
            );
            t.needs = Some(to_survive(t, m));
            t.significance = t.significance.map(|s| Significance {
                family: s.family * m,
                ..s
            });
        }
        let combined = Part::all_of(self.parts.iter().map(|p| p.test.part()));
        let index = match combined.outcome {
            Outcome::NotReproduced => worst(&kept),
            Outcome::Inconclusive => worst(&alone).or_else(|| {
                self.parts
                    .iter()
                    .position(|p| {
                        p.test.outcome == combined.outcome && p.test.needs == combined.needs
                    })
                    .or_else(|| {
                        self.parts
                            .iter()
                            .position(|p| p.test.outcome == combined.outcome)
                    })
            }),
            Outcome::Reproduced => None,
        }
        .or((m > 0).then_some(0));
        let deciding = index.map(|i| &self.parts[i]);
        let (quantity, value, threshold) = match deciding {
            Some(p) => (
                if p.test.quantity.is_empty() {
                    p.name.clone()
                } else {
                    format!("{}: {}", p.name, p.test.quantity)
                },
                p.test.value,
                p.test.threshold.clone(),
            ),
            None => ("no part could be judged".to_string(), None, None),
        };
        let lean = (combined.outcome == Outcome::Inconclusive).then(|| {
            if !alone.is_empty() {
                format!(
                    "leans not reproduced: {} of {m} parts {REFUTED_ALONE}",
                    alone.len()
                )
            } else {
                claim_lean(&self.parts)
            }
        });
        let value = value.unwrap_or(Estimate::new(f64::NAN, f64::NAN));
        let passed = self
            .parts
            .iter()
            .filter(|p| p.test.outcome == Outcome::Reproduced)
            .count();
        let mut criterion = format!("{passed} of {m} parts reproduced; every part must be.");
        if m > 1 {
            criterion += &format!(
                " Refuted only when a part's refutation survives Holm over the {m} parts."
            );
        }
        Verdict {
            needs: combined.needs,
            criterion,
            thesis: self.spec.statement.to_string(),
            threshold,
            lean,
            parts: self.parts,
            ..Verdict::new(self.spec.id, combined.outcome, &quantity, value)
        }
    }
}

/// What a test refuted alone needs to survive a correction over `m` tests (Holm's first
/// step, Bonferroni): its error shrunk until its distance from the line, z standard errors
/// now, reaches k corrected for m times its own family (error-limited where its estimate has
/// a finite error; otherwise a reason).
fn to_survive(t: &Test, m: usize) -> Needs {
    let s = t.significance.unwrap_or(Significance::exact(2.0));
    let needed = Significance {
        family: s.family * m.max(1),
        ..s
    }
    .k_refute();
    match t.value {
        Some(e) if e.stderr.is_finite() && e.stderr > 0.0 && s.z.is_finite() && s.z > 0.0 => {
            Needs::Error {
                error: e.stderr,
                decisive_error: e.stderr * s.z / needed,
            }
        }
        _ => Needs::Other(format!(
            "{REFUTED_ALONE}: a refutation beyond {} sigma (corrected for {m} tests)",
            super::fmt_sig(needed, 3)
        )),
    }
}

/// The lean of an inconclusive claim with no refutation (rule 7): reproduced when every
/// inconclusive part leans reproduced, not reproduced when one leans that way, and otherwise
/// none, with the count of parts that record no lean.
fn claim_lean(parts: &[PartVerdict]) -> String {
    let open: Vec<&PartVerdict> = parts
        .iter()
        .filter(|p| p.test.outcome == Outcome::Inconclusive)
        .collect();
    let leans: Vec<Option<Outcome>> = open
        .iter()
        .map(|p| p.test.lean().map(|l| l.towards))
        .collect();
    let against = leans
        .iter()
        .filter(|l| **l == Some(Outcome::NotReproduced))
        .count();
    let unknown = leans.iter().filter(|l| l.is_none()).count();
    let n = open.len();
    if against > 0 {
        format!("leans not reproduced: {against} of {n} open parts lean that way")
    } else if unknown == 0 && n > 0 {
        format!("leans reproduced: all {n} open parts lean that way")
    } else {
        format!(
            "leans neither way: {unknown} of {n} open parts record no lean (no single estimate decides them)"
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static SPEC: ClaimSpec = ClaimSpec {
        id: "C0.1",
        statement: "the thing holds",
    };

    fn t(o: Outcome, v: f64) -> Test {
        Test::new(o, "rule").deciding("x", Estimate::new(v, 0.1))
    }

    #[test]
    fn a_claim_takes_its_statement_once_and_its_headline_from_the_deciding_part() {
        use Outcome::*;
        let v = Claim::new(&SPEC)
            .part("a", t(Reproduced, 1.0))
            .part("b", t(NotReproduced, 2.0))
            .part("c", t(Inconclusive, 3.0))
            .verdict();
        assert_eq!(v.verdict, NotReproduced);
        assert_eq!(v.measured, 2.0, "the refuted part decides");
        assert_eq!(v.thesis, "the thing holds");
        assert!(v
            .criterion
            .starts_with("1 of 3 parts reproduced; every part must be."));
        let v = Claim::new(&SPEC).part("a", t(Reproduced, 1.0)).verdict();
        assert_eq!((v.verdict, v.measured), (Reproduced, 1.0));
        assert_eq!(Claim::new(&SPEC).verdict().verdict, Inconclusive);
    }

    /// Rule 3: an unsteady run gates only the part that uses it; another part's refutation
    /// still decides the claim.
    #[test]
    fn the_steady_state_gate_hides_no_other_part() {
        use Outcome::*;
        let gated = t(Reproduced, 1.0).gated(&["W/d = 5497.78".to_string()]);
        assert_eq!(gated.outcome, Inconclusive);
        assert!(matches!(gated.needs, Some(Needs::Other(ref s)) if s.contains("5497.78")));
        assert_eq!(t(NotReproduced, 1.0).gated(&[]).outcome, NotReproduced);
        let v = Claim::new(&SPEC)
            .part("uses the unsteady run", gated)
            .part("does not", t(NotReproduced, 2.0))
            .verdict();
        assert_eq!(v.verdict, NotReproduced);
    }

    fn point(z: f64) -> Test {
        crate::analysis::curve::sign("dV", Estimate::new(-z * 0.1, 0.1), true, 2.0)
    }

    fn points(worst: &[f64]) -> Vec<(String, Option<String>, Test)> {
        (0..12)
            .map(|i| {
                let z = worst.get(i).map_or(-3.0, |&w| w);
                (format!("point {i}"), None, point(z))
            })
            .collect()
    }

    /// Rule 5 inside a part (C4.5's case): one of 12 points 2.73 sigma against the claim is
    /// refuted on its own at k = 2 but not after Bonferroni over 12 (k_12 = 2.89): the part is
    /// inconclusive, the row says "refuted alone, not after correction", and the part leans
    /// not reproduced. At 3.5 sigma it survives and refutes.
    #[test]
    fn one_of_twelve_points_at_2_73_sigma_no_longer_refutes() {
        let t = Test::every("each point above zero.", points(&[2.73]));
        assert_eq!(t.outcome, Outcome::Inconclusive, "{}", t.criterion);
        assert_eq!(t.rows[0].outcome, Outcome::Inconclusive);
        assert!(t.rows[0].at.contains(REFUTED_ALONE));
        assert_eq!(t.lean().map(|l| l.towards), Some(Outcome::NotReproduced));
        // Decided once 2.73 sigma reaches k_12 = 2.895: cost x (2.895 / 2.73)^2 = 1.12.
        let m = t.needs.as_ref().and_then(Needs::cost_multiplier).unwrap();
        assert!((m - (2.895f64 / 2.73).powi(2)).abs() < 0.01, "{m}");
        assert!(t.criterion.contains("Bonferroni over the 12 points"));
        let t = Test::every("each point above zero.", points(&[3.5]));
        assert_eq!(t.outcome, Outcome::NotReproduced);
        assert_eq!(t.rows[0].outcome, Outcome::NotReproduced);
        assert_eq!(t.significance.map(|s| s.family), Some(12));
        let all = Test::every("each point above zero.", points(&[]));
        assert_eq!(all.outcome, Outcome::Reproduced);
    }

    /// Rule 9: a refuted `every` part headlines its worst point, not its first refuted one.
    #[test]
    fn a_refuted_part_headlines_its_worst_point() {
        let t = Test::every("each point above zero.", points(&[3.5, 6.0]));
        assert_eq!(t.outcome, Outcome::NotReproduced);
        assert!(
            (t.value.unwrap().value + 0.6).abs() < 1e-12,
            "{:?}",
            t.value
        );
        assert!(t.quantity.ends_with("at point 1"), "{}", t.quantity);
    }

    /// Rule 5 across parts: with 22 parts a single part refuted at 2.5 sigma (p = 0.012) does
    /// not survive Holm (it needs p <= 0.0455 / 22 = 0.0021): the claim is inconclusive, the
    /// part "refuted alone, not after correction", and the claim leans not reproduced. At 4
    /// sigma it survives; an exact refutation (no p-value) always survives.
    #[test]
    fn a_claim_is_refuted_only_when_a_refutation_survives_holm_over_its_parts() {
        let claim = |z: f64| {
            (0..22).fold(Claim::new(&SPEC), |c, i| {
                c.part(format!("p{i}"), if i == 5 { point(z) } else { point(-3.0) })
            })
        };
        let v = claim(2.5).verdict();
        assert_eq!(v.verdict, Outcome::Inconclusive, "{}", v.criterion);
        assert_eq!(v.parts[5].test.outcome, Outcome::Inconclusive);
        assert!(v.parts[5].test.criterion.contains("Refuted alone"));
        assert!(v
            .lean
            .as_deref()
            .is_some_and(|l| l.starts_with("leans not reproduced")));
        assert!(
            (v.measured + 0.25).abs() < 1e-12,
            "the refuted-alone part decides"
        );
        assert_eq!(claim(4.0).verdict().verdict, Outcome::NotReproduced);
        let exact = claim(-3.0)
            .part("exact", t(Outcome::NotReproduced, 1.0))
            .verdict();
        assert_eq!(exact.verdict, Outcome::NotReproduced);
        let one = Claim::new(&SPEC).part("a", point(2.5)).verdict();
        assert_eq!(
            one.verdict,
            Outcome::NotReproduced,
            "a single part needs no correction"
        );
    }

    /// Rule 7: an inconclusive claim says which way it leans.
    #[test]
    fn an_inconclusive_claim_leans() {
        let v = Claim::new(&SPEC)
            .part("a", point(-3.0))
            .part("b", point(-1.5))
            .verdict();
        assert_eq!(v.verdict, Outcome::Inconclusive);
        assert!(v
            .lean
            .as_deref()
            .is_some_and(|l| l.starts_with("leans reproduced")));
        let text = v.parts[1].test.lean_text().unwrap();
        assert!(
            text.starts_with("leans reproduced (0.5 s.e. short of reproduced"),
            "{text}"
        );
    }
}
