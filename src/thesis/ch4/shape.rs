//! Shape comparisons of two radial profiles, for the thesis's words that give no number
//! ("similar behaviour, independent of dissipation", line 981; "nearly independent of e_n",
//! line 1013; "does not affect the temperature", line 1022): the same sign of slope at every
//! step both profiles resolve, and the maximum at the same place within a bin. Both are taken
//! over the bins the walls' contact layer does not cut, on the bins' own-volume profiles.
//! Revised 2026-12-23 after review (issue 28, "Bands"), in place of 10 % bands.

use crate::analysis::curve::matches;
use crate::analysis::radial::{Field, RadialStats};
use crate::analysis::{Estimate, Outcome, Row, Test};
use crate::observe::stats::MeanErr;

/// The sign of each step i -> i + 1 over bins `lo..=hi` resolved beyond `k` standard errors
/// (the two bins' errors in quadrature): +1, -1, or 0 where unresolved (or not finite).
pub fn resolved_slopes(v: &[MeanErr], lo: usize, hi: usize, k: f64) -> Vec<i8> {
    (lo..hi)
        .map(|i| {
            let d = v[i + 1].mean - v[i].mean;
            let e = (v[i].stderr.powi(2) + v[i + 1].stderr.powi(2)).sqrt();
            if !d.is_finite() || !e.is_finite() || d.abs() <= k * e {
                0
            } else if d > 0.0 {
                1
            } else {
                -1
            }
        })
        .collect()
}

/// Same sign of slope at every step that both profiles resolve: not reproduced at a step
/// resolved in both with opposite signs; inconclusive when no step is resolved in both;
/// else reproduced. The deciding number is the count of steps resolved in both with
/// opposite signs.
pub fn same_slopes(
    what: &str,
    a: &[MeanErr],
    b: &[MeanErr],
    (lo, hi): (usize, usize),
    k: f64,
) -> Test {
    if hi <= lo || a.len() <= hi || b.len() <= hi {
        return Test::new(
            Outcome::Inconclusive,
            format!("{what}: fewer than two uncut bins"),
        );
    }
    let (sa, sb) = (resolved_slopes(a, lo, hi, k), resolved_slopes(b, lo, hi, k));
    let mut rows = Vec::new();
    let (mut both, mut opposite) = (0, 0);
    for (j, (&x, &y)) in sa.iter().zip(&sb).enumerate() {
        if x != 0 && y != 0 {
            both += 1;
            let agree = x == y;
            if !agree {
                opposite += 1;
            }
            rows.push(Row {
                at: format!("bins {} -> {}", lo + j, lo + j + 1),
                value: Estimate::new(f64::from(x * y), 0.0),
                thesis: None,
                outcome: if agree {
                    Outcome::Reproduced
                } else {
                    Outcome::NotReproduced
                },
            });
        }
    }
    let outcome = match (both, opposite) {
        (0, _) => Outcome::Inconclusive,
        (_, 0) => Outcome::Reproduced,
        _ => Outcome::NotReproduced,
    };
    Test::new(
        outcome,
        format!("{what}: the same sign of slope at every step between uncut bins {lo}-{hi} that both profiles resolve beyond {k} sigma ({both} such steps); revised 2026-12-23 after review (the thesis gives no number)."),
    )
    .deciding("steps resolved in both with opposite signs", Estimate::new(f64::from(opposite), 0.0))
    .rows(rows)
}

/// The maximum of `field` at the same place within one bin in the two runs: the difference
/// of the located maxima ([`RadialStats::extremum`], independent runs: errors in quadrature)
/// within one bin width, beyond `k` sigma.
pub fn same_maximum(what: &str, a: &RadialStats, b: &RadialStats, field: Field, k: f64) -> Test {
    match (a.extremum(field, true), b.extremum(field, true)) {
        (Some(x), Some(y)) => {
            let d = Estimate::from(x.at).minus(Estimate::from(y.at));
            matches(
                &format!("{what}: location of the maximum (gap fraction), difference"),
                d,
                0.0,
                a.bin_fraction(),
                k,
            )
        }
        _ => Test::new(
            Outcome::Inconclusive,
            format!("{what}: fewer than three uncut bins to locate a maximum"),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prof(v: &[f64], e: f64) -> Vec<MeanErr> {
        v.iter()
            .map(|&m| MeanErr {
                mean: m,
                stderr: e,
                n: 10,
            })
            .collect()
    }

    /// Steps smaller than K times the combined error count as unresolved; a rise against a
    /// fall at a step both resolve refutes the shape, and agreeing steps reproduce it.
    #[test]
    fn slopes_compare_only_resolved_steps() {
        let a = prof(&[1.0, 2.0, 3.0, 3.05, 2.0], 0.1);
        assert_eq!(resolved_slopes(&a, 0, 4, 2.0), vec![1, 1, 0, -1]);
        let same = prof(&[0.5, 1.5, 2.5, 2.0, 1.0], 0.1);
        assert_eq!(
            same_slopes("x", &a, &same, (0, 4), 2.0).outcome,
            Outcome::Reproduced
        );
        let other = prof(&[3.0, 2.0, 1.0, 1.0, 1.0], 0.1);
        assert_eq!(
            same_slopes("x", &a, &other, (0, 4), 2.0).outcome,
            Outcome::NotReproduced
        );
        let noisy = prof(&[1.0, 1.1, 1.0, 1.1, 1.0], 1.0);
        assert_eq!(
            same_slopes("x", &a, &noisy, (0, 4), 2.0).outcome,
            Outcome::Inconclusive
        );
    }
}
