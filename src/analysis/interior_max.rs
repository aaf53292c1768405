//! "The curve has an interior maximum" (C5.8's radial cluster at e_n = 0.9): a maximum
//! resolved on both sides beyond k corrected for the interior points (rule 5), refuted when
//! every step is resolved one way. Its spec (rule 11) is the curve, and its replay calls the
//! same function on it.

use super::claim::Test;
use super::curve::{k_family, Curve};
use super::spec::{Kind, Spec};
use super::trend::{self, Turn};
use super::{fmt_sig, Estimate, Outcome};

/// "`c` has an interior maximum": reproduced when a maximum is resolved beyond k_m on both
/// sides (m interior points, rule 5), not reproduced when every step is resolved beyond k one
/// way, otherwise inconclusive; gated by any unsteady point (rule 3).
pub fn interior_max(c: &Curve, k: f64) -> Test {
    c.recording(Spec::of(Kind::InteriorMax, k, &[c]), &[], || {
        let plain = c.plain();
        let m = plain.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let found = trend::extremum(&plain, Turn::Max, km);
        let outcome = if found.is_some() {
            Outcome::Reproduced
        } else if trend::strictly_monotonic(&plain, k) {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let test = Test::new(
            outcome,
            format!(
                "{} has an interior maximum resolved beyond {} sigma on both sides (k = {} corrected for {m} interior points); refuted when every step is resolved beyond {} sigma one way.",
                c.y_name,
                fmt_sig(km, 3),
                fmt_sig(k, 3),
                fmt_sig(k, 3)
            ),
        );
        let test = match found {
            Some(e) => test.deciding(
                format!("{} of the maximum", c.x_name),
                Estimate::new(e.x, 0.0),
            ),
            None => test,
        };
        test.gated(
            &c.pts
                .iter()
                .filter_map(|p| p.unsteady.clone())
                .take(1)
                .collect::<Vec<_>>(),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curve::CurvePt;
    use crate::analysis::reach::{reach, Reachability};

    fn curve(ys: &[f64]) -> Curve {
        let mut c = Curve::new("nu", "r");
        for (i, &y) in ys.iter().enumerate() {
            c.push(CurvePt::new(
                i as f64,
                Estimate::new(y, 0.01),
                format!("r = {i}"),
            ));
        }
        c
    }

    /// A peak is reproduced, a ramp refuted, a flat curve open; each replays the same, and
    /// the kind reaches both verdicts.
    #[test]
    fn an_interior_maximum_decides_and_replays() {
        for (ys, want) in [
            (vec![0.0, 1.0, 2.0, 1.0, 0.0], Outcome::Reproduced),
            (vec![0.0, 1.0, 2.0, 3.0, 4.0], Outcome::NotReproduced),
            (vec![0.0, 0.0, 0.0, 0.0, 0.0], Outcome::Inconclusive),
        ] {
            let t = interior_max(&curve(&ys), 2.0);
            assert_eq!(t.outcome, want, "{}", t.criterion);
            assert_eq!(t.specs[0].outcome, Some(want));
            assert_eq!(t.specs[0].replay().outcome, want);
            let (_, what) = reach(&t.specs[0]).unwrap();
            assert_eq!(what, Reachability::Both);
        }
    }
}
