//! Rule 3b of the verdict rules: the drift inside a sampling window cannot change the
//! verdict. A part is "inconclusive: drifts inside the window" only when (a) the second half's
//! estimate minus the first half's, Delta, is resolved beyond k (a t quantile with the stated
//! degrees of freedom), and (b) moving the whole window's estimate by |Delta| towards a
//! threshold changes the part's outcome. Both halves' numbers are shown. Requiring each half
//! alone to give the whole window's outcome would flag noise: a part decided at 3 sigma would
//! fail it most of the time with no drift at all, since each half has sqrt(2) times the error.

use super::claim::{Claim, Test};
use super::multiplicity::{k_t, Significance};
use super::spec::{Point, Spec};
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
/// estimate by Delta moves z by Delta / s.e. That reading is used for single-estimate tests (a
/// sign, a threshold, a band: no rows), whose significance is linear in their estimate, and
/// only where it gives the test's present outcome. A curve test's deciding number is its
/// worst point, which can be another point in each half, so a curve test is replayed on the
/// moved curve instead ([`gate_curve`]).
fn gate_part(test: Test, first: &Test, second: &Test) -> Test {
    if !test.rows.is_empty() {
        return gate_curve(test, first, second);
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

/// Rule 3b on a curve test, from its replayable specs ([`super::spec`]): Delta is each point's
/// second-half minus first-half value (points matched by place). The part drifts when (a) some
/// point's Delta is resolved beyond k corrected for the m points of all its specs (any one of
/// them decides: Bonferroni, rule 5; t quantile of that Delta's degrees of freedom), and (b)
/// the part replayed ([`super::spec::Join::replay`]) on the whole window's curves moved by +Delta or by
/// -Delta at every point gives another outcome. Applied where the part's replay on its own
/// numbers gives its present outcome (so not to a part whose refutation did not survive its
/// claim's correction, nor to tests combined from combinations, [`super::spec::Join::Opaque`]).
fn gate_curve(test: Test, first: &Test, second: &Test) -> Test {
    let n = test.specs.len();
    if n == 0 || first.specs.len() != n || second.specs.len() != n {
        return test;
    }
    if test.join.replay(&test.specs) != Some(test.outcome) {
        return test;
    }
    // Points are the same runs' when their places agree; an abscissa measured from the runs
    // (our own Kn) differs between halves, so it decides only where a point has no place.
    let same = |x: &Point, y: &Point| x.at == y.at && (!x.at.is_empty() || x.x == y.x);
    let shape = |s: &Spec| s.curves.iter().map(Vec::len).collect::<Vec<_>>();
    let mut points: Vec<(&Point, &Point, &Point)> = Vec::new();
    for ((w, a), b) in test.specs.iter().zip(&first.specs).zip(&second.specs) {
        if a.kind != w.kind || b.kind != w.kind || shape(a) != shape(w) || shape(b) != shape(w) {
            return test;
        }
        let these = w.curves.iter().flatten();
        for ((p, q), r) in these
            .zip(a.curves.iter().flatten())
            .zip(b.curves.iter().flatten())
        {
            if !(same(p, q) && same(p, r)) {
                return test;
            }
            points.push((p, q, r));
        }
    }
    let deltas: Vec<Estimate> = points.iter().map(|(_, q, r)| r.y.minus(q.y)).collect();
    let m = deltas.len();
    let k = test.specs[0].k;
    let km = super::multiplicity::k_family(k, m);
    let Some(i) = (0..m)
        .filter(|&i| deltas[i].stderr > 0.0 && deltas[i].value.is_finite())
        .max_by(|&x, &y| {
            let z = |d: &Estimate| (d.value / d.stderr).abs();
            z(&deltas[x]).total_cmp(&z(&deltas[y]))
        })
    else {
        return test;
    };
    let (w, p, q) = points[i];
    let d = deltas[i];
    let kt = k_t(km, d.dof);
    if d.value.abs() <= kt * d.stderr {
        return test;
    }
    let moved = |sign: f64| {
        let mut i = 0;
        let specs: Vec<Spec> = test
            .specs
            .iter()
            .map(|s| {
                let ys: Vec<Vec<f64>> = s
                    .curves
                    .iter()
                    .map(|c| {
                        c.iter()
                            .map(|pt| {
                                let v = pt.y.value + sign * deltas[i].value;
                                i += 1;
                                v
                            })
                            .collect()
                    })
                    .collect();
                s.with_values(&ys)
            })
            .collect();
        test.join.replay(&specs)
    };
    if moved(1.0) == Some(test.outcome) && moved(-1.0) == Some(test.outcome) {
        return test;
    }
    let place = if w.at.is_empty() {
        fmt_sig(w.x, 3)
    } else {
        w.at.clone()
    };
    let dof = d.dof.map_or("normal quantile".to_string(), |v| {
        format!("{} dof", fmt_sig(v, 2))
    });
    let why = format!(
        "drifts inside the window: at {place}, first half {}, second half {}, difference {d} resolved beyond {} sigma (k = {} corrected for {m} points, {dof}), and moving the whole window's curve by each point's difference changes the outcome",
        p.y,
        q.y,
        fmt_sig(kt, 3),
        fmt_sig(k, 3),
    );
    let mut t = test;
    t.outcome = Outcome::Inconclusive;
    t.criterion = format!(
        "{} Inconclusive: {why} (rule 3b, revised 2026-12-24 for curve tests).",
        t.criterion
    );
    t.needs = Some(Needs::Other(format!("longer runs: {why}")));
    t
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

    /// A curve test under rule 3b: "y rises with x" over 4 points, reproduced on the whole
    /// window (0, 1, 2, 3 at s.e. 0.1). Halves whose last point moved by 4 (from 5 to 1,
    /// resolved far beyond k corrected for 4 points) reverse the rise when the whole curve is
    /// moved by that difference: inconclusive, with both halves' numbers at that point. Halves
    /// that differ by 0.1 (not resolved) leave it reproduced.
    #[test]
    fn a_curve_test_whose_points_drift_is_caught_by_its_replay() {
        use crate::analysis::trend::Dir;
        use crate::analysis::{Curve, CurvePt};
        let curve = |ys: [f64; 4], se: f64| {
            let mut c = Curve::new("y", "x");
            for (i, y) in ys.into_iter().enumerate() {
                let x = 1.0 + i as f64;
                c.push(CurvePt::new(
                    x,
                    Estimate::new(y, se).with_dof(9.0),
                    format!("x = {x}"),
                ));
            }
            c.monotonic(Dir::Increasing, 2.0)
        };
        let whole = curve([0.0, 1.0, 2.0, 3.0], 0.1);
        assert_eq!(whole.outcome, Outcome::Reproduced);
        let first = curve([0.0, 1.0, 2.0, 5.0], 0.14);
        let second = curve([0.0, 1.0, 2.0, 1.0], 0.14);
        let g = gate_part(whole.clone(), &first, &second);
        assert_eq!(g.outcome, Outcome::Inconclusive, "{}", g.criterion);
        assert!(
            g.criterion.contains("at x = 4, first half 5.00"),
            "{}",
            g.criterion
        );
        let close = curve([0.0, 1.0, 2.0, 3.05], 0.14);
        let g = gate_part(whole.clone(), &curve([0.0, 1.0, 2.0, 2.95], 0.14), &close);
        assert_eq!(g, whole);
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
