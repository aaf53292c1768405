//! Two estimates of one number that must agree, and one estimate inside a band, with the
//! caller's own criterion (K1-K4 of the convergence checks: "the stage's run matches its
//! replicas", "4x window against the stage's", "error falls as cost^-1/2"). Each records a
//! replayable [`Spec`] (rule 11).

use super::claim::Test;
use super::spec::{Kind, Spec};
use super::{Estimate, Outcome};

/// `a` and `b` agree within `within` combined standard errors: reproduced at |a - b| <=
/// `within` sigma, not reproduced beyond, inconclusive where the difference has no finite
/// z. The deciding number is the difference a - b.
pub fn agreement(what: &str, a: Estimate, b: Estimate, within: f64) -> Test {
    let d = a.minus(b);
    judge_agreement(what, d, within)
}

fn judge_agreement(what: &str, d: Estimate, within: f64) -> Test {
    let z = d.value.abs() / d.stderr;
    let outcome = if !z.is_finite() {
        Outcome::Inconclusive
    } else if z <= within {
        Outcome::Reproduced
    } else {
        Outcome::NotReproduced
    };
    Test::new(
        outcome,
        format!("{what} agree within {within} combined standard errors (beyond: not reproduced)."),
    )
    .deciding(format!("{what}: difference"), d)
    .threshold(format!("within {within} combined standard errors of 0"))
    .recorded(Spec::single(Kind::Agrees { within }, 0.0, d), true)
}

/// [`agreement`] again on a spec's recorded difference.
pub(crate) fn replay_agreement(spec: &Spec, within: f64) -> Test {
    let d = spec
        .curves
        .first()
        .and_then(|c| c.first())
        .map_or(Estimate::new(f64::NAN, f64::NAN), |p| p.y);
    judge_agreement("replayed", d, within)
}

/// `e` equals `reference` within `tolerance` with its k-sigma interval
/// ([`Estimate::match_test`]), under the caller's `criterion`; its spec is
/// [`Kind::Matches`], whose replay ([`super::curve::matches`]) applies the same test.
pub fn in_band(
    criterion: impl Into<String>,
    quantity: &str,
    e: Estimate,
    reference: f64,
    tolerance: f64,
    k: f64,
) -> Test {
    Test::new(e.match_test(reference, tolerance, k), criterion)
        .deciding(quantity, e)
        .recorded(
            Spec::single(
                Kind::Matches {
                    reference,
                    tolerance,
                },
                k,
                e,
            ),
            true,
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two estimates 2 combined errors apart agree; 4 apart do not; each replays the same.
    #[test]
    fn agreement_within_three_combined_errors() {
        let a = Estimate::new(1.0, 0.1);
        let near = agreement(
            "x",
            a,
            Estimate::new(1.0 + 2.0 * 0.1 * 2f64.sqrt(), 0.1),
            3.0,
        );
        assert_eq!(near.outcome, Outcome::Reproduced);
        assert_eq!(near.specs[0].replay().outcome, Outcome::Reproduced);
        let far = agreement(
            "x",
            a,
            Estimate::new(1.0 + 4.0 * 0.1 * 2f64.sqrt(), 0.1),
            3.0,
        );
        assert_eq!(far.outcome, Outcome::NotReproduced);
        assert_eq!(far.specs[0].replay().outcome, Outcome::NotReproduced);
    }
}
