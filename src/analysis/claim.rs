//! Claims judged from named parts. Each part is a [`Test`]: an outcome, the criterion the test
//! applied (written by the test itself, so the text cannot drift from the code), the number
//! that decides it with its standard error, and one [`Row`] per point, step or pair it tested.
//! A [`Claim`] combines its parts into one [`Verdict`] (any part not reproduced makes the claim
//! not reproduced; all reproduced make it reproduced; otherwise inconclusive), and takes the
//! statement from its [`ClaimSpec`], so the claim text is written once.

use serde::{Deserialize, Serialize};

use super::{ClaimSpec, Estimate, Needs, Outcome, Part, Verdict};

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
        }
    }

    /// "every point holds": one row per (where, thesis value, test on that point), each decided
    /// by its own test (an intersection-union test: all must hold, so no multiplicity
    /// correction). The deciding number is that of the point furthest from holding: the first
    /// refuted one, else the inconclusive one needing most, else the first.
    pub fn every(
        criterion: impl Into<String>,
        points: Vec<(String, Option<String>, Test)>,
    ) -> Test {
        let combined = Part::all_of(points.iter().map(|(_, _, t)| t.part()));
        let deciding = points
            .iter()
            .find(|(_, _, t)| t.outcome == combined.outcome && t.needs == combined.needs)
            .or(points.first())
            .map(|(at, _, t)| {
                (
                    format!("{} at {at}", t.quantity),
                    t.value,
                    t.threshold.clone(),
                )
            });
        let rows = points
            .iter()
            .map(|(at, thesis, t)| Row {
                at: at.clone(),
                value: t.value.unwrap_or(Estimate::new(f64::NAN, f64::NAN)),
                thesis: thesis.clone(),
                outcome: t.outcome,
            })
            .collect();
        let mut test = Test::new(combined.outcome, criterion).rows(rows);
        test.needs = combined.needs;
        if let Some((quantity, Some(value), threshold)) = deciding {
            test = test.deciding(quantity, value);
            test.threshold = threshold;
        }
        test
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

    /// The verdict: parts combined by [`Part::all_of`]. The deciding part is the first part not
    /// reproduced when the claim is not reproduced, the inconclusive part that needs most when
    /// it is inconclusive, and the first part when it is reproduced; its number is the
    /// headline. A claim with no parts is inconclusive.
    pub fn verdict(self) -> Verdict {
        let combined = Part::all_of(self.parts.iter().map(|p| p.test.part()));
        let deciding = self
            .parts
            .iter()
            .find(|p| p.test.outcome == combined.outcome && p.test.needs == combined.needs)
            .or_else(|| {
                self.parts
                    .iter()
                    .find(|p| p.test.outcome == combined.outcome)
            })
            .or(self.parts.first());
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
        let value = value.unwrap_or(Estimate::new(f64::NAN, f64::NAN));
        let n = self.parts.len();
        let passed = self
            .parts
            .iter()
            .filter(|p| p.test.outcome == Outcome::Reproduced)
            .count();
        Verdict {
            needs: combined.needs,
            criterion: format!("{passed} of {n} parts reproduced; every part must be."),
            thesis: self.spec.statement.to_string(),
            threshold,
            parts: self.parts,
            ..Verdict::new(self.spec.id, combined.outcome, &quantity, value)
        }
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
        assert_eq!(v.criterion, "1 of 3 parts reproduced; every part must be.");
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
}
