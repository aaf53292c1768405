//! Tests of located vortex centres, exact (no standard error): C3.6's "V_r(z) periodic in
//! z" (the spacings between centres each near their mean) and C5.7's "the vortices sit
//! where the elastic ones do" (each centre near its elastic counterpart). Each records a
//! [`Spec`] (rule 11) holding the counts' bounds and the centres, and its replay calls the
//! same function on them.

use super::claim::Test;
use super::exact::{exact, Bounded, ExactRule};
use super::spec::{Kind, Point, Spec};
use super::{fmt_sig, Estimate, Needs, Outcome};

fn range(b: Bounded) -> String {
    if b.exact() {
        b.count.to_string()
    } else {
        format!("{} to {}", b.count, b.max)
    }
}

fn centre_points(xs: &[f64]) -> Vec<Point> {
    xs.iter()
        .enumerate()
        .map(|(i, &x)| Point {
            x: i as f64,
            y: Estimate::new(x, 0.0),
            at: format!("centre {}", i + 1),
        })
        .collect()
}

fn centres_of(spec: &Spec, i: usize) -> Vec<f64> {
    spec.curves
        .get(i)
        .map_or(Vec::new(), |c| c.iter().map(|p| p.y.value).collect())
}

fn bounds_of(spec: &Spec, i: usize) -> Bounded {
    Bounded::of_points(spec.curves.get(i).map_or(&[], Vec::as_slice))
}

/// "V_r(z) is periodic": with at least two spacings between the `centres` (axial bins of
/// `dz`), each within two bins of their mean, and the count bounded exactly; refuted when one
/// is more than four bins off, or the count is bounded exactly below three centres.
pub fn periodic(count: Bounded, centres: &[f64], dz: f64) -> Test {
    let spec = Spec {
        kind: Kind::Periodic { dz },
        k: 0.0,
        curves: vec![count.points(), centre_points(centres)],
        negated: false,
        outcome: None,
    };
    let crit = "V_r(z) periodic: at least three vortex centres, bounded exactly, their spacings each within two axial bins of the mean spacing (refuted beyond four bins).";
    let exact = count.exact();
    let gaps: Vec<f64> = centres.windows(2).map(|w| w[1] - w[0]).collect();
    if gaps.len() < 2 {
        let outcome = if exact {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        return Test::new(outcome, crit)
            .deciding("vortex centres", Estimate::new(count.count as f64, 0.0))
            .needs(Needs::Other(format!(
                "longer runs: count between {}",
                range(count)
            )))
            .recorded(spec, true);
    }
    let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let worst = gaps.iter().map(|g| (g - mean).abs()).fold(0.0, f64::max) / dz;
    let outcome = if !exact {
        Outcome::Inconclusive
    } else if worst <= 2.0 {
        Outcome::Reproduced
    } else if worst > 4.0 {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    };
    Test::new(outcome, crit)
        .deciding(
            format!(
                "largest deviation of a spacing from the mean {} (axial bins)",
                fmt_sig(mean, 3)
            ),
            Estimate::new(worst, 0.0),
        )
        .needs(Needs::Other(format!(
            "longer runs: count between {}",
            range(count)
        )))
        .recorded(spec, true)
}

/// "The vortices sit where the reference's do" under `criterion`: with equal, exactly
/// bounded, non-zero counts `a` and `b`, every centre of `a` within `shift` gaps of `b`'s
/// (matched in order; a `gap` long), by [`exact`]; not reproduced when one is further;
/// inconclusive when the counts are not both exact and equal.
pub fn same_place(
    criterion: String,
    a: (Bounded, &[f64]),
    b: (Bounded, &[f64]),
    gap: f64,
    shift: f64,
) -> Test {
    let spec = Spec {
        kind: Kind::SamePlace { gap, shift },
        k: 0.0,
        curves: vec![
            a.0.points(),
            centre_points(a.1),
            b.0.points(),
            centre_points(b.1),
        ],
        negated: false,
        outcome: None,
    };
    if !(a.0.exact() && b.0.exact() && a.0.count == b.0.count) || a.0.count == 0 {
        return Test::new(Outcome::Inconclusive, criterion)
            .needs(Needs::Other(
                "equal vortex counts, each bounded exactly".into(),
            ))
            .recorded(spec, true);
    }
    let worst =
        a.1.iter()
            .zip(b.1)
            .map(|(x, y)| (x - y).abs() / gap)
            .fold(0.0, f64::max);
    let mut t = exact(
        ExactRule::AtMost(shift),
        criterion,
        "largest shift of a vortex centre / d_w",
        worst,
    );
    t.specs.clear();
    t.recorded(spec, true)
}

/// [`periodic`] again on a spec's count and centres.
pub(crate) fn replay_periodic(spec: &Spec, dz: f64) -> Test {
    periodic(bounds_of(spec, 0), &centres_of(spec, 1), dz)
}

/// [`same_place`] again on a spec's counts and centres.
pub(crate) fn replay_same_place(spec: &Spec, gap: f64, shift: f64) -> Test {
    same_place(
        "replayed".into(),
        (bounds_of(spec, 0), &centres_of(spec, 1)),
        (bounds_of(spec, 2), &centres_of(spec, 3)),
        gap,
        shift,
    )
}

/// `spec` (of [`Kind::Periodic`] or [`Kind::SamePlace`]) with constructed counts and
/// centres: exact counts of evenly spaced centres, matched (inside); exact counts of centres
/// far off the spacing or far from the reference's (outside); counts left open (on the
/// threshold).
pub(crate) fn constructed(spec: &Spec, inside: bool, on: bool, far: f64) -> Option<Spec> {
    let n = 4usize;
    let even = |step: f64| (0..n).map(|i| step * i as f64).collect::<Vec<f64>>();
    let bounds = Bounded {
        count: n,
        max: if on { n + 2 } else { n },
    };
    match spec.kind {
        Kind::Periodic { dz } => {
            let mut c = even(10.0 * dz);
            if !inside && !on {
                c[n - 1] += far * dz;
            }
            let t = periodic(bounds, &c, dz);
            t.specs.into_iter().next()
        }
        Kind::SamePlace { gap, shift } => {
            let b = even(10.0 * gap);
            let a: Vec<f64> = if inside || on {
                b.clone()
            } else {
                b.iter().map(|x| x + far * shift * gap).collect()
            };
            let t = same_place(String::new(), (bounds, &a), (bounds, &b), gap, shift);
            t.specs.into_iter().next()
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::reach::{reach, Reachability};

    const EXACT4: Bounded = Bounded { count: 4, max: 4 };

    /// Even spacings are periodic, one far off is not, an open count is undecided; each
    /// replays the same, and the kind reaches both verdicts.
    #[test]
    fn periodic_centres_decide_and_replay() {
        let open = Bounded { count: 2, max: 4 };
        for (b, c, want) in [
            (EXACT4, vec![0.0, 10.0, 20.0, 30.0], Outcome::Reproduced),
            (EXACT4, vec![0.0, 10.0, 20.0, 60.0], Outcome::NotReproduced),
            (open, vec![0.0, 10.0], Outcome::Inconclusive),
        ] {
            let t = periodic(b, &c, 1.0);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs[0].replay().outcome, want);
            assert_eq!(reach(&t.specs[0]).unwrap().1, Reachability::Both);
        }
    }

    /// Matched centres sit in place, shifted ones do not, unequal counts leave it open; each
    /// replays the same, and the kind reaches both verdicts.
    #[test]
    fn centres_in_place_decide_and_replay() {
        let b = [0.0, 10.0, 20.0, 30.0];
        let three = Bounded { count: 3, max: 3 };
        for (na, a, want) in [
            (EXACT4, vec![0.0, 10.0, 20.0, 30.1], Outcome::Reproduced),
            (EXACT4, vec![0.0, 10.0, 25.0, 30.0], Outcome::NotReproduced),
            (three, vec![0.0, 10.0, 20.0], Outcome::Inconclusive),
        ] {
            let t = same_place("c".into(), (na, &a), (EXACT4, &b), 1.0, 0.25);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs.len(), 1);
            assert_eq!(t.specs[0].replay().outcome, want);
            assert_eq!(reach(&t.specs[0]).unwrap().1, Reachability::Both);
        }
    }
}
