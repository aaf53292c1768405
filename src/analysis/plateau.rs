//! C4.2's "steady state after a few hundred collisions per particle", judged on a run's own
//! E(t) plateau test: reproduced when the plateau came within the limit, not reproduced when
//! it came only after it, or never within a transient allowed at least that long. Its spec
//! (rule 11) records the transient's length and whether the plateau was reached.

use super::claim::Test;
use super::spec::{Kind, Point, Spec};
use super::{Estimate, Needs, Outcome};

/// The plateau test of a run whose transient lasted `cpp` collisions per particle, ending on
/// a plateau when `reached`, against `limit`, with at most `max_transient` allowed.
pub fn plateau_within(reached: bool, cpp: f64, limit: f64, max_transient: f64) -> Test {
    let (outcome, why) = match (reached, cpp <= limit) {
        (true, true) => (Outcome::Reproduced, "plateau reached within"),
        (true, false) => (Outcome::NotReproduced, "plateau reached only after"),
        (false, _) if max_transient >= limit => (Outcome::NotReproduced, "no plateau by"),
        (false, _) => (
            Outcome::Inconclusive,
            "no plateau within the transient allowed, shorter than",
        ),
    };
    let point = |x: f64, v: f64, at: &str| Point {
        x,
        y: Estimate::new(v, 0.0),
        at: at.to_string(),
    };
    let spec = Spec {
        kind: Kind::Plateau {
            limit,
            max_transient,
        },
        k: 0.0,
        curves: vec![vec![
            point(0.0, cpp, "transient, collisions per particle"),
            point(
                1.0,
                f64::from(u8::from(reached)),
                "plateau reached (1) or not (0)",
            ),
        ]],
        negated: false,
        outcome: None,
    };
    Test::new(
        outcome,
        format!("E(t) plateau test of the engine: {why} {limit} collisions per particle."),
    )
    .deciding(
        "transient, collisions per particle",
        Estimate::new(cpp, 0.0),
    )
    .needs(Needs::Other(format!(
        "a transient of at least {limit} collisions per particle"
    )))
    .recorded(spec, true)
}

/// [`plateau_within`] again on a spec's recorded transient.
pub(crate) fn replay(spec: &Spec, limit: f64, max_transient: f64) -> Test {
    let at = |i: usize| {
        spec.curves
            .first()
            .and_then(|c| c.get(i))
            .map_or(f64::NAN, |p| p.y.value)
    };
    plateau_within(at(1) > 0.5, at(0), limit, max_transient)
}

/// C4.2's "steady after a few hundred collisions per particle" on a run's sampling window:
/// its second-half over first-half mean `ratio` of `what` within `tolerance` of 1
/// ([`super::curve::matches`]) when the window starts (after a transient of `start`
/// collisions per particle) by `limit`; out of range at this profile otherwise (rule 2). Its
/// spec records the ratio and the window's start.
pub fn window_flat(
    what: &str,
    ratio: Estimate,
    start: f64,
    limit: f64,
    tolerance: f64,
    k: f64,
) -> Test {
    let mut t = if start <= limit {
        super::curve::matches(what, ratio, 1.0, tolerance, k)
    } else {
        super::curve::out_of_range(
            what,
            ratio,
            &format!("the window starts after {limit} collisions per particle"),
        )
    };
    let mut spec = Spec::single(Kind::WindowFlat { limit, tolerance }, k, ratio);
    spec.curves.push(vec![Point {
        x: 0.0,
        y: Estimate::new(start, 0.0),
        at: "window start, collisions per particle".into(),
    }]);
    t.specs.clear();
    t.recorded(spec, true)
}

/// [`window_flat`] again on a spec's recorded ratio and window start.
pub(crate) fn replay_window_flat(spec: &Spec, limit: f64, tolerance: f64) -> Test {
    let at = |i: usize| {
        spec.curves
            .get(i)
            .and_then(|c| c.first())
            .map_or(Estimate::new(f64::NAN, f64::NAN), |p| p.y)
    };
    window_flat("replayed", at(0), at(1).value, limit, tolerance, spec.k)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A window starting by the limit is judged by its halves' ratio, both ways; one starting
    /// after it is out of range whatever the ratio; each replays the same.
    #[test]
    fn a_window_is_flat_when_it_starts_in_time() {
        use crate::analysis::reach::{reach, Reachability};
        let r = |v: f64| Estimate::new(v, 0.01);
        for (ratio, start, want) in [
            (1.0, 500.0, Outcome::Reproduced),
            (1.5, 500.0, Outcome::NotReproduced),
            (1.0, 1500.0, Outcome::Inconclusive),
        ] {
            let t = window_flat("E", r(ratio), start, 1000.0, 0.1, 2.0);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs.len(), 1);
            assert_eq!(t.specs[0].replay().outcome, want);
            let what = reach(&t.specs[0]).unwrap().1;
            let expect = if start <= 1000.0 {
                Reachability::Both
            } else {
                Reachability::OutOfRange
            };
            assert_eq!(what, expect);
        }
    }

    /// Within, after, never (with a long enough transient allowed, or not), each replayed.
    #[test]
    fn a_plateau_within_the_limit_holds() {
        for (reached, cpp, max, want) in [
            (true, 300.0, 5000.0, Outcome::Reproduced),
            (true, 3000.0, 5000.0, Outcome::NotReproduced),
            (false, 5000.0, 5000.0, Outcome::NotReproduced),
            (false, 500.0, 500.0, Outcome::Inconclusive),
        ] {
            let t = plateau_within(reached, cpp, 1000.0, max);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs[0].replay().outcome, want);
        }
    }
}
