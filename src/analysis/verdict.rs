//! Claim verdicts from measured numbers with standard errors. A verdict is `reproduced` only
//! when the error bars exclude the opposite conclusion, `not reproduced` when they exclude the
//! claim, and `inconclusive` when they are too wide at this profile to tell.
//!
//! An inconclusive verdict also says what would decide it ([`Needs`]): for an error-limited
//! test, the standard error at which it would be decided given the current value
//! ([`Estimate::sign_decisive_error`], [`Estimate::match_decisive_error`]); since batch-means
//! errors scale as cost^(-1/2) (the `conv` stage measures the exponent), the run cost must
//! grow by (error / decisive error)^2 ([`Needs::cost_multiplier`]). Claims built from parts
//! carry this through [`Part`] and [`Part::all_of`].

use std::fmt;

use serde::{Deserialize, Serialize};

use super::multiplicity::k_t;

/// The three possible verdicts on a claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The measurement supports the claim beyond its error bars.
    Reproduced,
    /// The measurement contradicts the claim beyond its error bars.
    NotReproduced,
    /// The error bars are too wide to decide.
    Inconclusive,
}

impl Outcome {
    /// Combine the verdicts of the parts of one claim: any part contradicted makes the claim
    /// not reproduced; all parts reproduced makes it reproduced; otherwise inconclusive. An
    /// empty list is inconclusive.
    pub fn all_of(parts: impl IntoIterator<Item = Outcome>) -> Outcome {
        let mut any = false;
        let mut all_reproduced = true;
        for p in parts {
            any = true;
            match p {
                Outcome::NotReproduced => return Outcome::NotReproduced,
                Outcome::Inconclusive => all_reproduced = false,
                Outcome::Reproduced => {}
            }
        }
        if any && all_reproduced {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Outcome::Reproduced => "reproduced",
            Outcome::NotReproduced => "not reproduced",
            Outcome::Inconclusive => "inconclusive",
        })
    }
}

/// A measured value and its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Best estimate.
    pub value: f64,
    /// Standard error (one sigma).
    pub stderr: f64,
    /// Degrees of freedom of the error (blocks - 1 at the blocking level the error carries,
    /// [`super::blocking::BatchBlocking::dof`]), for t quantiles
    /// ([`super::multiplicity::k_t`]); `None`: a normal quantile. Left out of the text when
    /// `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof: Option<f64>,
}

impl Estimate {
    /// A value with its standard error (normal quantiles: no degrees of freedom).
    pub fn new(value: f64, stderr: f64) -> Self {
        Estimate {
            value,
            stderr,
            dof: None,
        }
    }

    /// The same estimate with its error's degrees of freedom.
    pub fn with_dof(self, dof: f64) -> Self {
        Estimate {
            dof: Some(dof),
            ..self
        }
    }

    /// [`Estimate::from_samples`] of batch values, carrying batches - 1 degrees of freedom.
    pub fn from_batches(batches: &[f64]) -> Self {
        Estimate::from_samples(batches).with_dof(batches.len().saturating_sub(1) as f64)
    }

    /// Welch-Satterthwaite degrees of freedom of a combination whose variance is the sum of
    /// `va` (from an error of `da` dof) and `vb` (of `db`); `None` (normal) counts as infinite,
    /// and two normal errors give `None`.
    fn combined_dof(va: f64, da: Option<f64>, vb: f64, db: Option<f64>) -> Option<f64> {
        if da.is_none() && db.is_none() {
            return None;
        }
        let term = |v: f64, d: Option<f64>| d.map_or(0.0, |d| v * v / d);
        Some((va + vb).powi(2) / (term(va, da) + term(vb, db)))
    }

    /// The linear combination sum_i w_i e_i of independent estimates `terms` (w_i, e_i):
    /// variance sum_i w_i^2 sigma_i^2, degrees of freedom by Welch-Satterthwaite over the
    /// terms ((sum v_i)^2 / sum v_i^2 / d_i, v_i = w_i^2 sigma_i^2; a term without dof counts
    /// as infinite, and none with dof gives None). A quantity read from several points that
    /// share some (two slopes through one point) is one such combination of the points, so
    /// its error carries their covariance.
    pub fn combination(terms: &[(f64, Estimate)]) -> Estimate {
        let value = terms.iter().map(|(w, e)| w * e.value).sum();
        let vars: Vec<(f64, Option<f64>)> = terms
            .iter()
            .map(|(w, e)| ((w * e.stderr).powi(2), e.dof))
            .collect();
        let var: f64 = vars.iter().map(|v| v.0).sum();
        let dof = if vars.iter().all(|v| v.1.is_none()) {
            None
        } else {
            let denom: f64 = vars.iter().map(|(v, d)| d.map_or(0.0, |d| v * v / d)).sum();
            Some(var * var / denom)
        };
        Estimate {
            dof,
            ..Estimate::new(value, var.sqrt())
        }
    }

    /// Mean and standard error of the mean of independent samples (e.g. batch means). A
    /// single sample has an infinite error; no samples give NaN.
    pub fn from_samples(samples: &[f64]) -> Self {
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        if samples.len() < 2 {
            return Estimate::new(mean, f64::INFINITY);
        }
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        Estimate::new(mean, (var / n).sqrt())
    }

    /// `self - other`, errors added in quadrature (independent estimates).
    /// Degrees of freedom follow Welch-Satterthwaite ([`super::multiplicity::welch_dof`]).
    pub fn minus(self, other: Estimate) -> Estimate {
        Estimate {
            dof: Self::combined_dof(
                self.stderr.powi(2),
                self.dof,
                other.stderr.powi(2),
                other.dof,
            ),
            ..Estimate::new(self.value - other.value, self.stderr.hypot(other.stderr))
        }
    }

    /// `self / other` with first-order error propagation (independent estimates), degrees of
    /// freedom by Welch-Satterthwaite on the relative variances.
    pub fn ratio(self, other: Estimate) -> Estimate {
        let r = self.value / other.value;
        let (ra, rb) = (self.stderr / self.value, other.stderr / other.value);
        let rel = ra.hypot(rb);
        Estimate {
            dof: Self::combined_dof(ra * ra, self.dof, rb * rb, other.dof),
            ..Estimate::new(r, (r * rel).abs())
        }
    }

    /// Scale value and error by a constant (the degrees of freedom stay).
    pub fn scale(self, factor: f64) -> Estimate {
        Estimate {
            dof: self.dof,
            ..Estimate::new(self.value * factor, (self.stderr * factor).abs())
        }
    }

    /// Verdict on "this quantity is positive" (`expect_positive = true`) or negative: the
    /// sign must be resolved beyond `k` standard errors either way (k = 2 is the usual
    /// choice for sign claims).
    ///
    /// The threshold is the t quantile of the estimate's degrees of freedom at k's level
    /// ([`k_t`], rule 6); k itself for an estimate without them.
    pub fn sign_test(self, expect_positive: bool, k: f64) -> Outcome {
        let k = k_t(k, self.dof);
        let signed = if expect_positive {
            self.value
        } else {
            -self.value
        };
        if !(signed.is_finite() && self.stderr.is_finite()) {
            Outcome::Inconclusive
        } else if signed > k * self.stderr {
            Outcome::Reproduced
        } else if signed < -k * self.stderr {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        }
    }

    /// Verdict on "this quantity equals `reference` to within `tolerance`" (an equivalence
    /// test): reproduced when the whole `k`-sigma interval lies within the tolerance band,
    /// not reproduced when it lies wholly outside, inconclusive otherwise.
    /// The interval is k_t(k, dof) standard errors wide on each side ([`k_t`], rule 6).
    pub fn match_test(self, reference: f64, tolerance: f64, k: f64) -> Outcome {
        let k = k_t(k, self.dof);
        let dev = (self.value - reference).abs();
        let half = k * self.stderr;
        if !(dev.is_finite() && half.is_finite()) {
            Outcome::Inconclusive
        } else if dev + half <= tolerance {
            Outcome::Reproduced
        } else if dev - half > tolerance {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        }
    }

    /// The standard error at which [`Estimate::sign_test`] with the same `k` is decided at
    /// the current value: the sign is resolved once |value| > k stderr, i.e. below
    /// |value| / k (either way: the value's own sign says which verdict).
    pub fn sign_decisive_error(self, k: f64) -> f64 {
        self.value.abs() / k_t(k, self.dof)
    }

    /// The standard error at which [`Estimate::match_test`] with the same `reference`,
    /// `tolerance` and `k` is decided at the current value: with dev = |value - reference|,
    /// the interval dev +- k stderr leaves the band edge `tolerance` once k stderr <
    /// |dev - tolerance|, i.e. below |dev - tolerance| / k (reproduced when dev < tolerance,
    /// not reproduced when dev > tolerance).
    pub fn match_decisive_error(self, reference: f64, tolerance: f64, k: f64) -> f64 {
        ((self.value - reference).abs() - tolerance).abs() / k_t(k, self.dof)
    }

    /// [`Estimate::sign_test`] as a claim part, with what would decide it.
    pub fn sign_part(self, expect_positive: bool, k: f64) -> Part {
        Part::tested(
            self.sign_test(expect_positive, k),
            self.stderr,
            self.sign_decisive_error(k),
        )
    }

    /// [`Estimate::match_test`] as a claim part, with what would decide it.
    pub fn match_part(self, reference: f64, tolerance: f64, k: f64) -> Part {
        Part::tested(
            self.match_test(reference, tolerance, k),
            self.stderr,
            self.match_decisive_error(reference, tolerance, k),
        )
    }
}

/// What would decide an inconclusive verdict.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Needs {
    /// Error-limited: the deciding estimate has standard error `error` and the test is
    /// decided once it falls below `decisive_error` (its value unchanged).
    Error {
        /// Standard error of the deciding estimate now.
        error: f64,
        /// Standard error at which the test is decided.
        decisive_error: f64,
    },
    /// Not error-limited: what it needs instead (e.g. a Kn range this profile does not run).
    Other(String),
}

impl Needs {
    /// Factor by which the cost must grow to decide: (error / decisive_error)^2, since the
    /// batch-means standard error scales as cost^(-1/2). None when not error-limited.
    pub fn cost_multiplier(&self) -> Option<f64> {
        match self {
            Needs::Error {
                error,
                decisive_error,
            } => Some((error / decisive_error).powi(2)),
            Needs::Other(_) => None,
        }
    }
}

/// One part of a claim: its outcome and, when inconclusive, what would decide it (None:
/// unknown, e.g. a trend test whose deciding estimate is not a single number).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The part's verdict.
    pub outcome: Outcome,
    /// What would decide it when inconclusive.
    pub needs: Option<Needs>,
}

impl Part {
    /// A part whose deciding estimate is unknown.
    pub fn new(outcome: Outcome) -> Part {
        Part {
            outcome,
            needs: None,
        }
    }

    /// A part decided by a test on one estimate of standard error `error`, decided at
    /// `decisive_error`: error-limited when inconclusive with finite, positive errors
    /// (otherwise unknown).
    pub fn tested(outcome: Outcome, error: f64, decisive_error: f64) -> Part {
        let limited = outcome == Outcome::Inconclusive
            && error.is_finite()
            && decisive_error.is_finite()
            && decisive_error > 0.0;
        Part {
            outcome,
            needs: limited.then_some(Needs::Error {
                error,
                decisive_error,
            }),
        }
    }

    /// A part that is not error-limited when inconclusive: it needs `what`.
    pub fn not_error_limited(outcome: Outcome, what: impl Into<String>) -> Part {
        Part {
            outcome,
            needs: (outcome == Outcome::Inconclusive).then(|| Needs::Other(what.into())),
        }
    }

    /// Combine the parts of one claim ([`Outcome::all_of`]). When the claim is inconclusive,
    /// it needs what its inconclusive parts need: a part that is not error-limited makes the
    /// claim so; otherwise, when every inconclusive part is error-limited, the one needing
    /// the largest cost multiplier (smallest relative error) decides; any unknown part makes
    /// the whole unknown.
    pub fn all_of(parts: impl IntoIterator<Item = Part>) -> Part {
        let parts: Vec<Part> = parts.into_iter().collect();
        let outcome = Outcome::all_of(parts.iter().map(|p| p.outcome));
        if outcome != Outcome::Inconclusive {
            return Part::new(outcome);
        }
        let open: Vec<&Option<Needs>> = parts
            .iter()
            .filter(|p| p.outcome == Outcome::Inconclusive)
            .map(|p| &p.needs)
            .collect();
        let other = open
            .iter()
            .find_map(|n| matches!(n, Some(Needs::Other(_))).then(|| (*n).clone()));
        let needs = match other {
            Some(n) => n,
            None if open.is_empty() || open.iter().any(|n| n.is_none()) => None,
            None => open
                .iter()
                .filter_map(|n| n.as_ref())
                .max_by(|a, b| {
                    let m = |n: &Needs| n.cost_multiplier().unwrap_or(f64::NAN);
                    m(a).total_cmp(&m(b))
                })
                .cloned(),
        };
        Part { outcome, needs }
    }

    /// "Not reproduced" for "reproduced" and vice versa (a claim part stated as the
    /// negation of a test); what would decide it is unchanged.
    pub fn negated(self) -> Part {
        let outcome = match self.outcome {
            Outcome::Reproduced => Outcome::NotReproduced,
            Outcome::NotReproduced => Outcome::Reproduced,
            Outcome::Inconclusive => Outcome::Inconclusive,
        };
        Part { outcome, ..self }
    }
}

impl From<crate::observe::stats::MeanErr> for Estimate {
    /// A batch-means result from `observe::stats` as an estimate, with n - 1 degrees of
    /// freedom for its n blocks (rule 6: the analysis layer sets n to the blocks of the
    /// blocking level whose error it carries); none below 2 blocks.
    fn from(m: crate::observe::stats::MeanErr) -> Self {
        let e = Estimate::new(m.mean, m.stderr);
        if m.n >= 2 {
            e.with_dof((m.n - 1) as f64)
        } else {
            e
        }
    }
}

impl fmt::Display for Estimate {
    /// `2.831 ± 0.012`: two significant figures in the error, the value to the same decimals;
    /// an exact value (error 0) without an error (an exact integer such as a count as an
    /// integer, `6`, not `6.000`), a value without a finite error as
    /// `1.234 (no error bar)`, and no value as `none`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.value.is_finite() {
            return f.write_str("none");
        }
        if self.stderr == 0.0 {
            if self.value.fract() == 0.0 && self.value.abs() < 1e15 {
                return write!(f, "{:.0}", self.value);
            }
            return f.write_str(&fmt_sig(self.value, 4));
        }
        if !self.stderr.is_finite() {
            return write!(f, "{} (no error bar)", fmt_sig(self.value, 4));
        }
        let decimals = (1 - self.stderr.abs().log10().floor() as i32).clamp(0, 12) as usize;
        write!(
            f,
            "{:.*} ± {:.*}",
            decimals, self.value, decimals, self.stderr
        )
    }
}

/// Format with `digits` significant figures (plain decimal notation for moderate magnitudes).
pub fn fmt_sig(x: f64, digits: u32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1) as usize, x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Round to `digits` significant figures, for snapshot metrics.
pub fn round_sig(x: f64, digits: u32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let mag = x.abs().log10().floor() as i32;
    let factor = 10f64.powi(digits as i32 - 1 - mag);
    (x * factor).round() / factor
}

/// One claim's verdict with the numbers behind it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Claim id, e.g. `C2.5`.
    pub claim: String,
    /// The verdict.
    pub verdict: Outcome,
    /// Headline measured number.
    pub measured: f64,
    /// Its standard error.
    pub error: f64,
    /// What `measured` is, with units.
    pub quantity: String,
    /// The thesis's number or statement to compare with.
    pub thesis: String,
    /// How the verdict was decided.
    pub criterion: String,
    /// Further numbers (one line).
    pub detail: String,
    /// For an inconclusive verdict, what would decide it (None: unknown, or decided).
    #[serde(default)]
    pub needs: Option<Needs>,
    /// What the deciding part's number must do for that part to hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<String>,
    /// For an inconclusive verdict, which way it leans and why (rule 7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lean: Option<String>,
    /// The judged parts, each with its own criterion and tested rows (empty for verdicts
    /// decided without parts).
    #[serde(default)]
    pub parts: Vec<super::claim::PartVerdict>,
}

impl Verdict {
    /// A verdict on `claim` with a headline `measured` quantity.
    pub fn new(claim: &str, verdict: Outcome, quantity: &str, measured: Estimate) -> Self {
        Verdict {
            claim: claim.to_string(),
            verdict,
            measured: measured.value,
            error: measured.stderr,
            quantity: quantity.to_string(),
            thesis: String::new(),
            criterion: String::new(),
            detail: String::new(),
            needs: None,
            threshold: None,
            lean: None,
            parts: Vec::new(),
        }
    }

    /// A verdict on `claim` from a claim [`Part`] (its outcome and what would decide it).
    pub fn of_part(claim: &str, part: Part, quantity: &str, measured: Estimate) -> Self {
        Verdict {
            needs: part.needs,
            ..Verdict::new(claim, part.outcome, quantity, measured)
        }
    }

    /// The thesis's value or statement.
    pub fn thesis(mut self, text: impl Into<String>) -> Self {
        self.thesis = text.into();
        self
    }

    /// The decision rule used.
    pub fn criterion(mut self, text: impl Into<String>) -> Self {
        self.criterion = text.into();
        self
    }

    /// Extra numbers.
    pub fn detail(mut self, text: impl Into<String>) -> Self {
        self.detail = text.into();
        self
    }

    /// The headline number with its error.
    pub fn estimate(&self) -> Estimate {
        Estimate::new(self.measured, self.error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rule 6: an estimate 2.5 standard errors above zero is a resolved sign under a normal
    /// quantile (2.00) and at 19 degrees of freedom (t: 2.14), but not at 4 (t: 2.87, the
    /// batch level of 5 blocks); the decisive error follows the same quantile. A batch-means
    /// result converts with its blocks - 1. Tolerances: the quantiles are exact to 0.01.
    #[test]
    fn a_sign_is_judged_at_the_t_quantile_of_its_dof() {
        let e = Estimate::new(2.5, 1.0);
        assert_eq!(e.sign_test(true, 2.0), Outcome::Reproduced);
        assert_eq!(e.with_dof(19.0).sign_test(true, 2.0), Outcome::Reproduced);
        assert_eq!(e.with_dof(4.0).sign_test(true, 2.0), Outcome::Inconclusive);
        assert!((e.with_dof(4.0).sign_decisive_error(2.0) - 2.5 / 2.87).abs() < 0.01);
        assert_eq!(
            Estimate::new(0.0, 1.0)
                .with_dof(4.0)
                .match_test(0.0, 2.5, 2.0),
            Outcome::Inconclusive
        );
        let m = crate::observe::stats::MeanErr {
            mean: 1.0,
            stderr: 0.1,
            n: 10,
        };
        assert_eq!(Estimate::from(m).dof, Some(9.0));
        assert_eq!(
            Estimate::from(crate::observe::stats::MeanErr { n: 1, ..m }).dof,
            None
        );
    }

    #[test]
    fn degrees_of_freedom_follow_the_batches_and_welch() {
        // 20 batch values carry 19 dof; plain estimates carry none (normal quantiles). The
        // difference of two equal errors at 19 and 9 dof has Welch's (2 v)^2 / (v^2/19 +
        // v^2/9) = 24.4 dof; against a normal error of the same size, 4 / (1/19) = 76; two
        // normal errors stay normal. Scaling keeps the dof. Exact arithmetic, 1e-9.
        let values: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let a = Estimate::from_batches(&values);
        assert_eq!(a.dof, Some(19.0));
        assert_eq!(Estimate::from_samples(&values).dof, None);
        let b = Estimate::new(1.0, a.stderr).with_dof(9.0);
        let welch = 4.0 / (1.0 / 19.0 + 1.0 / 9.0);
        assert!((a.minus(b).dof.unwrap() - welch).abs() < 1e-9);
        let normal = Estimate::new(1.0, a.stderr);
        assert!((a.minus(normal).dof.unwrap() - 76.0).abs() < 1e-9);
        assert_eq!(normal.minus(normal).dof, None);
        assert_eq!(a.scale(-2.0).dof, Some(19.0));
        // A dof of None leaves the text of an estimate as it was.
        let text = ron::to_string(&normal).unwrap();
        assert!(!text.contains("dof"), "{text}");
    }

    #[test]
    fn sign_test_needs_k_sigma() {
        assert_eq!(
            Estimate::new(1.0, 0.4).sign_test(true, 2.0),
            Outcome::Reproduced
        );
        assert_eq!(
            Estimate::new(1.0, 0.6).sign_test(true, 2.0),
            Outcome::Inconclusive
        );
        assert_eq!(
            Estimate::new(-1.0, 0.4).sign_test(true, 2.0),
            Outcome::NotReproduced
        );
        assert_eq!(
            Estimate::new(-1.0, 0.4).sign_test(false, 2.0),
            Outcome::Reproduced
        );
        assert_eq!(
            Estimate::new(f64::NAN, 0.4).sign_test(true, 2.0),
            Outcome::Inconclusive
        );
    }

    #[test]
    fn match_test_is_an_equivalence_test() {
        assert_eq!(
            Estimate::new(1.0, 0.001).match_test(1.002, 0.01, 3.0),
            Outcome::Reproduced
        );
        assert_eq!(
            Estimate::new(1.0, 0.01).match_test(1.002, 0.01, 3.0),
            Outcome::Inconclusive
        );
        assert_eq!(
            Estimate::new(1.0, 0.001).match_test(1.1, 0.01, 3.0),
            Outcome::NotReproduced
        );
    }

    #[test]
    fn decisive_errors_are_where_the_tests_flip() {
        // Sign test, k = 2: 1.0 +- 0.6 is inconclusive; it resolves once 2 e < 1.0, i.e. at
        // e = 0.5, so the cost must grow by (0.6 / 0.5)^2 = 1.44.
        let e = Estimate::new(1.0, 0.6);
        assert!((e.sign_decisive_error(2.0) - 0.5).abs() < 1e-12);
        assert_eq!(
            Estimate::new(1.0, 0.49).sign_test(true, 2.0),
            Outcome::Reproduced
        );
        let part = e.sign_part(true, 2.0);
        assert_eq!(part.outcome, Outcome::Inconclusive);
        let m = part.needs.unwrap().cost_multiplier().unwrap();
        assert!((m - 1.44).abs() < 1e-12);
        // Match test, k = 3, tolerance 0.01: dev = 0.002 leaves 0.008 to the band edge, so
        // it is decided (reproduced) below e = 0.008 / 3; dev = 0.02 (outside) is decided
        // (not reproduced) below 0.01 / 3.
        let inside = Estimate::new(1.0, 0.01);
        let d = inside.match_decisive_error(1.002, 0.01, 3.0);
        assert!((d - 0.008 / 3.0).abs() < 1e-12);
        assert_eq!(
            Estimate::new(1.0, 0.99 * d).match_test(1.002, 0.01, 3.0),
            Outcome::Reproduced
        );
        let outside = Estimate::new(1.0, 0.01);
        let d = outside.match_decisive_error(1.02, 0.01, 3.0);
        assert!((d - 0.01 / 3.0).abs() < 1e-12);
        assert_eq!(
            Estimate::new(1.0, 0.99 * d).match_test(1.02, 0.01, 3.0),
            Outcome::NotReproduced
        );
        // Decided tests need nothing; non-finite estimates are unknown.
        assert_eq!(Estimate::new(1.0, 0.1).sign_part(true, 2.0).needs, None);
        assert_eq!(
            Estimate::new(f64::NAN, 0.1).sign_part(true, 2.0).needs,
            None
        );
    }

    #[test]
    fn claim_parts_need_their_most_expensive_open_part() {
        use Outcome::*;
        let cheap = Estimate::new(1.0, 0.6).sign_part(true, 2.0); // x 1.44
        let dear = Estimate::new(0.2, 0.3).sign_part(true, 2.0); // x 9
        let both = Part::all_of([cheap.clone(), dear.clone(), Part::new(Reproduced)]);
        assert_eq!(both.outcome, Inconclusive);
        let m = both.needs.unwrap().cost_multiplier().unwrap();
        assert!((m - 9.0).abs() < 1e-9);
        let other = Part::not_error_limited(Inconclusive, "a wider Kn range");
        assert_eq!(
            Part::all_of([cheap.clone(), other]).needs,
            Some(Needs::Other("a wider Kn range".into()))
        );
        assert_eq!(
            Part::all_of([dear.clone(), Part::new(Inconclusive)]).needs,
            None
        );
        let refuted = Part::all_of([dear, Part::new(NotReproduced)]);
        assert_eq!((refuted.outcome, refuted.needs), (NotReproduced, None));
        assert_eq!(cheap.clone().negated().needs, cheap.needs);
    }

    #[test]
    fn all_of_combines() {
        use Outcome::*;
        assert_eq!(Outcome::all_of([Reproduced, Reproduced]), Reproduced);
        assert_eq!(Outcome::all_of([Reproduced, Inconclusive]), Inconclusive);
        assert_eq!(
            Outcome::all_of([Inconclusive, NotReproduced]),
            NotReproduced
        );
        assert_eq!(Outcome::all_of([]), Inconclusive);
    }

    #[test]
    fn estimates_propagate() {
        let d = Estimate::new(3.0, 0.3).minus(Estimate::new(1.0, 0.4));
        assert!((d.value - 2.0).abs() < 1e-12 && (d.stderr - 0.5).abs() < 1e-12);
        let s = Estimate::from_samples(&[1.0, 2.0, 3.0, 4.0]);
        assert!((s.value - 2.5).abs() < 1e-12);
        assert!((s.stderr - (5.0f64 / 12.0).sqrt()).abs() < 1e-12);
        assert_eq!(
            format!("{}", Estimate::new(2.83125, 0.0123)),
            "2.831 ± 0.012"
        );
        assert_eq!(
            format!("{}", Estimate::new(6.0, 0.0)),
            "6",
            "counts print as integers"
        );
        assert_eq!(format!("{}", Estimate::new(0.25, 0.0)), "0.2500");
    }

    #[test]
    fn rounding() {
        assert_eq!(round_sig(2.83125, 3), 2.83);
        assert_eq!(round_sig(-0.0012345, 2), -0.0012);
        assert_eq!(fmt_sig(2.83125, 3), "2.83");
        assert_eq!(fmt_sig(1234567.0, 3), "1.23e6");
    }
}
