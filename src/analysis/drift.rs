//! Rule 3b of the verdict rules: the drift inside a sampling window cannot change the
//! verdict. A part is "inconclusive: drifts inside the window" only when (a) the second half's
//! estimate minus the first half's, Delta, is resolved beyond k (a t quantile with the stated
//! degrees of freedom), and (b) moving the whole window's estimate by |Delta| towards a
//! threshold changes the part's outcome. Both halves' numbers are shown. Requiring each half
//! alone to give the whole window's outcome would flag noise: a part decided at 3 sigma would
//! fail it most of the time with no drift at all, since each half has sqrt(2) times the error.

use super::claim::{Claim, Test};
use super::multiplicity::{k_t, Significance};
use super::{fmt_sig, ClaimSpec, Estimate, Needs, Outcome, Verdict};

/// Whether the drift rule applies to a part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drift {
    /// It applies.
    Applies,
    /// The part's claim is about steadiness or drift itself (C2.2, C4.2, C4.9, C5.1, C5.6), or
    /// its estimator has no batches to halve (spectra, collision-interval histograms): exempt.
    Exempt,
}

/// The estimate of one sampling window and of its two halves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Halves {
    /// The whole window.
    pub whole: Estimate,
    /// Its first half.
    pub first: Estimate,
    /// Its second half.
    pub second: Estimate,
    /// Degrees of freedom of Delta's error (e.g. Welch-Satterthwaite of the halves' batch
    /// counts minus 1); None: normal quantile.
    pub dof: Option<f64>,
}

impl Halves {
    /// Delta = second - first, errors in quadrature (the halves share no batch).
    pub fn delta(&self) -> Estimate {
        self.second.minus(self.first)
    }
}

/// Apply rule 3b to `test`, decided by `rejudge` on the whole window's estimate (the same
/// test on a moved estimate): the test unchanged when exempt, when Delta is not resolved
/// beyond k_t(k, dof), or when moving the whole window's estimate by |Delta| either way (towards
/// either threshold) changes nothing; otherwise inconclusive, "drifts inside the window", with
/// both halves' numbers.
pub fn drift_gate(
    test: Test,
    h: &Halves,
    k: f64,
    rule: Drift,
    rejudge: impl Fn(Estimate) -> Outcome,
) -> Test {
    if rule == Drift::Exempt {
        return test;
    }
    let d = h.delta();
    let kt = k_t(k, h.dof);
    let dof = h.dof.map_or("normal quantile".to_string(), |v| {
        format!("{} dof", fmt_sig(v, 2))
    });
    let resolved = d.value.abs() > kt * d.stderr;
    if !resolved {
        return test;
    }
    let moved = |sign: f64| Estimate::new(h.whole.value + sign * d.value.abs(), h.whole.stderr);
    let changes = [1.0, -1.0]
        .iter()
        .any(|&s| rejudge(moved(s)) != test.outcome);
    if !changes {
        return test;
    }
    let why = format!(
        "drifts inside the window: first half {}, second half {}, difference {} resolved beyond {} sigma ({dof}), and moving the whole window's {} by it changes the outcome",
        h.first,
        h.second,
        d,
        fmt_sig(kt, 3),
        h.whole
    );
    let mut t = test;
    t.outcome = Outcome::Inconclusive;
    t.criterion = format!(
        "{} Inconclusive: {why} (rule 3b, revised 2026-12-23 after review).",
        t.criterion
    );
    t.needs = Some(Needs::Other(format!("longer runs: {why}")));
    t
}

/// Claims about steadiness or drift itself, exempt from rule 3b.
pub const EXEMPT: [&str; 5] = ["C2.2", "C4.2", "C4.9", "C5.1", "C5.6"];

/// The outcome a test with significance `s` would have at a refutation `z` standard errors
/// beyond its line: refuted at its corrected threshold, reproduced at the same distance on
/// the claimed side (the t quantile of its degrees of freedom), as [`super::lean::Lean`]
/// reads it.
fn outcome_at(s: &Significance, z: f64) -> Outcome {
    if z >= s.k_refute() {
        Outcome::NotReproduced
    } else if z <= -k_t(s.k, s.dof) {
        Outcome::Reproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Rule 3b on one part, from the same part judged on its runs' first and second halves: the
/// test's own significance says how far its estimate lies from each threshold, so moving the
/// estimate by Delta moves z by Delta / s.e. Applied only to single-estimate tests (a sign, a
/// threshold, a band: no rows), whose significance is linear in their estimate, and only
/// where that reading gives the test's present outcome. A curve test's deciding number is
/// its worst point, which can be another point in each half, and its z is the normal deviate
/// of a t tail: moving it needs the test replayed on the moved curve (rule 11's specs).
fn gate_part(test: Test, first: &Test, second: &Test) -> Test {
    if !test.rows.is_empty() {
        return test;
    }
    let (Some(whole), Some(s), Some(a), Some(b)) =
        (test.value, test.significance, first.value, second.value)
    else {
        return test;
    };
    let usable = |e: Estimate| e.value.is_finite() && e.stderr.is_finite() && e.stderr > 0.0;
    if !(usable(whole) && usable(a) && usable(b)) || outcome_at(&s, s.z) != test.outcome {
        return test;
    }
    let h = Halves {
        whole,
        first: a,
        second: b,
        dof: b.minus(a).dof,
    };
    drift_gate(test, &h, s.k, Drift::Applies, |moved| {
        outcome_at(&s, s.z + (moved.value - whole.value) / whole.stderr)
    })
}

/// Rule 3b over a stage's verdicts: every part of every claim not in [`EXEMPT`] is gated on
/// the same part judged on the first and the second half of its runs' windows (`first` and
/// `second`, the stage's verdicts there, matched by claim, part name and position), and a
/// claim with a gated part is judged again from its parts (rule 5). Verdicts without parts,
/// and parts missing from either half, are left as they are.
pub fn with_drift(
    verdicts: Vec<Verdict>,
    first: &[Verdict],
    second: &[Verdict],
    claims: &'static [ClaimSpec],
) -> Vec<Verdict> {
    let part_of = |vs: &[Verdict], claim: &str, name: &str, index: usize| -> Option<Test> {
        vs.iter()
            .find(|v| v.claim == claim)?
            .parts
            .iter()
            .filter(|p| p.name == name)
            .nth(index)
            .map(|p| p.test.clone())
    };
    verdicts
        .into_iter()
        .map(|v| {
            let Some(spec) = claims.iter().find(|c| c.id == v.claim) else {
                return v;
            };
            if v.parts.is_empty() || EXEMPT.contains(&spec.id) {
                return v;
            }
            let mut changed = false;
            let mut claim = Claim::new(spec);
            for (i, p) in v.parts.iter().enumerate() {
                let index = v.parts[..i].iter().filter(|q| q.name == p.name).count();
                let gated = match (
                    part_of(first, spec.id, &p.name, index),
                    part_of(second, spec.id, &p.name, index),
                ) {
                    (Some(a), Some(b)) => gate_part(p.test.clone(), &a, &b),
                    _ => p.test.clone(),
                };
                changed |= gated.outcome != p.test.outcome;
                claim = claim.part(p.name.clone(), gated);
            }
            if changed {
                Verdict {
                    detail: v.detail,
                    ..claim.verdict()
                }
            } else {
                v
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curve::sign;

    /// fig4_01's run (nu_av = 0.4, d_w = 75, e_n = 0.6, omega_i = 0.1): E falls 20 % inside its
    /// window, 0.797 +- 0.042 over the whole window (first half 0.88 +- 0.03, second 0.71 +-
    /// 0.03). A part "E above 0.7" is reproduced on the whole window (2.3 sigma), but the fall
    /// (5.7 sigma at 19 dof) moved towards 0.7 refutes it: caught, inconclusive. The same
    /// halves 0.01 apart are not resolved, and an exempt part is untouched.
    #[test]
    fn the_fig4_01_run_that_drifts_inside_its_window_is_caught() {
        let whole = Estimate::new(0.797, 0.042);
        let judge = |e: Estimate| sign("E - 0.7", e.minus(Estimate::new(0.7, 0.0)), true, 2.0);
        let h = Halves {
            whole,
            first: Estimate::new(0.88, 0.03),
            second: Estimate::new(0.71, 0.03),
            dof: Some(19.0),
        };
        let t = judge(whole);
        assert_eq!(t.outcome, Outcome::Reproduced);
        let g = drift_gate(t.clone(), &h, 2.0, Drift::Applies, |e| judge(e).outcome);
        assert_eq!(g.outcome, Outcome::Inconclusive);
        assert!(
            g.criterion.contains("first half 0.880 ± 0.030"),
            "{}",
            g.criterion
        );
        assert!(g.criterion.contains("19 dof"));
        let flat = Halves {
            second: Estimate::new(0.87, 0.03),
            ..h
        };
        let g = drift_gate(t.clone(), &flat, 2.0, Drift::Applies, |e| judge(e).outcome);
        assert_eq!(g.outcome, Outcome::Reproduced);
        let g = drift_gate(t, &h, 2.0, Drift::Exempt, |e| judge(e).outcome);
        assert_eq!(g.outcome, Outcome::Reproduced);
    }

    static SPECS: [ClaimSpec; 2] = [
        ClaimSpec {
            id: "X1",
            statement: "E stays above 0.7",
        },
        ClaimSpec {
            id: "C4.2",
            statement: "steadiness itself",
        },
    ];

    /// [`with_drift`] on whole claims: fig4_01's drifting E (as above) behind a part that the
    /// whole window reproduces makes the part, and so the claim, inconclusive, from the test's
    /// own significance (no re-judging function); the same part under a claim about
    /// steadiness (C4.2) is exempt; halves that agree leave the verdict as it was.
    #[test]
    fn a_claim_with_a_drifting_part_is_judged_again() {
        let part = |e: f64, se: f64| sign("E - 0.7", Estimate::new(e - 0.7, se), true, 2.0);
        let verdict = |spec: &'static ClaimSpec| {
            Claim::new(spec)
                .part("E above 0.7", part(0.797, 0.042))
                .verdict()
        };
        let halves = |second: f64| {
            let v = |e: f64| {
                SPECS
                    .iter()
                    .map(|s| Claim::new(s).part("E above 0.7", part(e, 0.03)).verdict())
                    .collect::<Vec<_>>()
            };
            (v(0.88), v(second))
        };
        let whole = vec![verdict(&SPECS[0]), verdict(&SPECS[1])];
        assert!(whole.iter().all(|v| v.verdict == Outcome::Reproduced));
        let (first, second) = halves(0.71);
        let gated = with_drift(whole.clone(), &first, &second, &SPECS);
        assert_eq!(gated[0].verdict, Outcome::Inconclusive);
        assert!(
            gated[0].parts[0]
                .test
                .criterion
                .contains("drifts inside the window"),
            "{}",
            gated[0].parts[0].test.criterion
        );
        assert_eq!(gated[1].verdict, Outcome::Reproduced, "exempt");
        let (first, second) = halves(0.87);
        let flat = with_drift(whole.clone(), &first, &second, &SPECS);
        assert_eq!(flat, whole);
    }
}
