//! C2.5's "the overall shape of Q-curves does not depend on the length" (thesis line 480),
//! judged step by step at two lengths, with a replayable spec (rule 11): the steps' estimates
//! at each length, paired by place.

use super::claim::{Row, Test};
use super::curve::k_family;
use super::spec::{Kind, Point, Spec};
use super::{fmt_sig, Estimate, Needs, Outcome};

/// "The overall shape of Q-curves does not depend on the length" (line 480), judged as the
/// shape itself, since the thesis gives no number (revised 2026-12-23 after review; from thesis
/// line 480; before, Q at each width within a 10 % band at the two lengths): each step of Q
/// between neighbouring widths has the same sign at both lengths. Per step the agreement is
/// sign(d_1 d_2) min(|d_1|/sigma_1, |d_2|/sigma_2): the step holds when it exceeds k (both
/// resolved, same sign), fails when below -k_m (both resolved beyond k_m = Bonferroni over the m
/// steps, opposite signs, rule 5), and is otherwise unresolved. The part holds when every step
/// holds or is flat at both lengths (neither resolved), fails when any step fails, and is
/// otherwise inconclusive. Steps using an unsteady run are gated.
pub fn same_shape(
    steps: &[(String, Estimate, Estimate, Vec<String>)],
    l: (f64, f64),
    k: f64,
) -> Test {
    let km = k_family(k, steps.len());
    let z = |e: Estimate| e.value / e.stderr;
    let mut rows = Vec::new();
    let mut worst: Option<(f64, String)> = None;
    let mut unsteady = Vec::new();
    for (at, a, b) in steps.iter().map(|(at, a, b, u)| {
        unsteady.extend(u.iter().cloned());
        (at, a, b)
    }) {
        let (za, zb) = (z(*a), z(*b));
        let agree = (za * zb).signum() * za.abs().min(zb.abs());
        let flat = za.abs() < k && zb.abs() < k;
        let outcome = if agree > k || flat {
            Outcome::Reproduced
        } else if agree < -km {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        if worst.as_ref().is_none_or(|(w, _)| agree < *w) && !flat {
            worst = Some((agree, at.clone()));
        }
        rows.push(Row {
            at: format!("{at}: step {a} at L/d = {}, {b} at L/d = {}", l.0, l.1),
            value: Estimate::new(agree, 0.0),
            thesis: None,
            outcome,
        });
    }
    let outcome = Outcome::all_of(rows.iter().map(|r| r.outcome));
    let criterion = format!(
        "revised 2026-12-23 after review; from thesis line 480 ('the overall shape of Q-curves does not depend on the length'): each step of Q between neighbouring widths has the same sign at L/d = {} and {}; per step the agreement sign(d_1 d_2) min(|z_1|, |z_2|) must exceed {k} (or both steps be below {k} sigma: flat at both), and refutes below -{} (Bonferroni over {} steps).",
        l.0,
        l.1,
        fmt_sig(km, 3),
        steps.len()
    );
    let spec = Spec {
        kind: Kind::SameSteps {
            lengths: [l.0, l.1],
        },
        k,
        curves: [true, false]
            .iter()
            .map(|&first| {
                steps
                    .iter()
                    .enumerate()
                    .map(|(i, s)| Point {
                        x: i as f64,
                        y: if first { s.1 } else { s.2 },
                        at: s.0.clone(),
                    })
                    .collect()
            })
            .collect(),
        negated: false,
        outcome: None,
    };
    let mut test = Test::new(outcome, criterion).rows(rows);
    if let Some((v, at)) = worst {
        test = test
            .deciding(
                format!("least agreeing step ({at}), in sigma"),
                Estimate::new(v, 0.0),
            )
            .threshold(format!("above {k}; refuted below -{}", fmt_sig(km, 3)));
    }
    if outcome == Outcome::Inconclusive {
        test = test.needs(Needs::Other(
            "steps resolved at one length only: longer runs at both lengths".to_string(),
        ));
    }
    test.recorded(spec, unsteady.is_empty()).gated(&unsteady)
}

/// [`same_shape`] again on a spec's two lengths' steps (paired by place, all steady).
pub(crate) fn replay(spec: &Spec, lengths: [f64; 2]) -> Test {
    let curve = |i: usize| spec.curves.get(i).map_or(&[][..], Vec::as_slice);
    let steps: Vec<(String, Estimate, Estimate, Vec<String>)> = curve(0)
        .iter()
        .zip(curve(1))
        .map(|(p, q)| (p.at.clone(), p.y, q.y, Vec::new()))
        .collect();
    same_shape(&steps, (lengths[0], lengths[1]), spec.k)
}
