//! Rule 3b of the verdict rules: the drift inside a sampling window cannot change the
//! verdict. A part is "inconclusive: drifts inside the window" only when (a) the second half's
//! estimate minus the first half's, Delta, is resolved beyond k (a t quantile with the stated
//! degrees of freedom), and (b) moving the whole window's estimate by |Delta| towards a
//! threshold changes the part's outcome. Both halves' numbers are shown. Requiring each half
//! alone to give the whole window's outcome would flag noise: a part decided at 3 sigma would
//! fail it most of the time with no drift at all, since each half has sqrt(2) times the error.

use super::claim::Test;
use super::multiplicity::k_t;
use super::{fmt_sig, Estimate, Needs, Outcome};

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
}
