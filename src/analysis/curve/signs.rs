//! Sign and band tests: the sign of a curve at every point (`signed`, `of_sign`), and the
//! single-estimate tests every stage uses: a sign, a threshold, an equivalence band, a rank
//! among competitors, and the out-of-range and not-run parts (rules 2, 5 and 6).

use super::*;

impl Curve {
    /// "y is above zero at every point" (below zero when `positive` is false): reproduced when
    /// every point is on that side beyond k (all must hold), not reproduced when any point is
    /// beyond k_m on the other side (m = points, rule 5), otherwise inconclusive; with no point
    /// sampled, out of range at this profile (rule 2). The deciding number is the point least
    /// on the claimed side, in sigma.
    pub fn signed(&self, positive: bool, k: f64) -> Test {
        self.recording(Spec::of(Kind::Signed { positive }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.signed(positive, k));
        }
        let p = self.sorted();
        let side = if positive { "above" } else { "below" };
        let base = format!("{} {side} zero at every point: ", self.y_name);
        if p.is_empty() {
            return Test::new(
                Outcome::Inconclusive,
                format!("{base}out of range at this profile: it samples no such point."),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {}",
                self.y_name
            )));
        }
        let km = k_family(k, p.len());
        let toward = |q: &CurvePt| if positive { z(q.y) } else { -z(q.y) };
        let outcome = if p.iter().any(|q| toward(q) < -km) {
            Outcome::NotReproduced
        } else if p.iter().all(|q| toward(q) > k) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let weakest = p
            .iter()
            .min_by(|a, b| toward(a).total_cmp(&toward(b)))
            .expect("at least one point");
        Test::new(
            outcome,
            format!(
                "{base}each beyond {} sigma; refuted when any is beyond {} sigma on the other side (k = {} corrected for {} points).",
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .deciding(
            format!("{} at the point least {side} zero, {}", self.y_name, self.where_(weakest)),
            weakest.y,
        )
        .threshold(format!("{side} zero beyond {} sigma", fmt_kt(k, self.dof())))
        .significance(Significance::new(-toward(weakest), k, p.len()))
        .rows(self.sign_rows(&p, positive, k))
        .gated(&Self::unsteady(&p))
        })
    }

    /// "y has the sign `positive` at every point": reproduced when every point is beyond k on
    /// that side (every one must hold: no correction); not reproduced when any point is beyond
    /// k_m on the other side (m = points, rule 5); otherwise inconclusive. The deciding number is
    /// the least significant point.
    pub fn of_sign(&self, positive: bool, k: f64) -> Test {
        self.recording(Spec::of(Kind::OfSign { positive }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.of_sign(positive, k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len());
        let s = if positive { 1.0 } else { -1.0 };
        let z = |q: &CurvePt| s * z(q.y);
        let outcome = if p.is_empty() {
            Outcome::Inconclusive
        } else if p.iter().any(|q| z(q) < -km) {
            Outcome::NotReproduced
        } else if p.iter().all(|q| z(q) > k) {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let side = if positive { "above" } else { "below" };
        let mut test = Test::new(
            outcome,
            format!(
                "{} {side} zero at every point: each beyond {} sigma; refuted when any point is beyond {} sigma on the other side (k = {} corrected for {} points).",
                self.y_name,
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .rows(self.sign_rows(&p, positive, k));
        if let Some(w) = p.iter().min_by(|a, b| z(a).total_cmp(&z(b))) {
            test = test
                .deciding(
                    format!("{} at its least significant point ({})", self.y_name, w.at),
                    w.y,
                )
                .threshold(format!(
                    "{} zero beyond {} sigma",
                    if positive { "above" } else { "below" },
                    fmt_kt(k, self.dof())
                ))
                .significance(Significance::new(-z(w), k, p.len()));
        }
        test.gated(&Self::unsteady(&p))
        })
    }
}

/// "`a` is among the `r` largest of itself and `others`": reproduced when at most r - 1 of the
/// others are not resolved below it beyond k (every other comparison must hold: no correction);
/// not reproduced when at least r others are above it beyond k_m (m = others, rule 5);
/// otherwise inconclusive. The deciding number is a minus the r-th largest other; the rows are
/// a minus each of the r + 2 largest others, and the criterion counts the rest.
pub fn among_top(what: &str, a: Estimate, others: &[(String, Estimate)], r: usize, k: f64) -> Test {
    let km = k_family(k, others.len());
    let mut sorted: Vec<&(String, Estimate)> = others.iter().collect();
    sorted.sort_by(|x, y| y.1.value.total_cmp(&x.1.value));
    let diff = |o: &Estimate| a.minus(*o);
    let not_below = sorted
        .iter()
        .filter(|(_, o)| diff(o).sign_test(true, k) != Outcome::Reproduced)
        .count();
    let above = sorted
        .iter()
        .filter(|(_, o)| diff(o).sign_test(false, km) == Outcome::Reproduced)
        .count();
    let outcome = if not_below < r {
        Outcome::Reproduced
    } else if above >= r {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    };
    let rows = sorted
        .iter()
        .take(r + 2)
        .map(|(at, o)| Row {
            at: at.clone(),
            value: diff(o),
            thesis: None,
            outcome: diff(o).sign_test(true, k),
        })
        .collect();
    let mut test = Test::new(
        outcome,
        format!(
            "{what} among the {r} largest of {} values: at most {} others not resolved below it beyond {} sigma; refuted when {r} or more are above it beyond {} sigma (k = {} corrected for {} comparisons). Here {not_below} others are not resolved below it and {above} are above it; rows: {what} minus each of the {} largest others.",
            others.len() + 1,
            r - 1,
            fmt_kt(k, a.dof),
            fmt_kt(km, a.dof),
            fmt_kt(k, a.dof),
            others.len(),
            (r + 2).min(others.len())
        ),
    )
    .rows(rows);
    if let Some((at, o)) = sorted.get(r - 1) {
        test = test
            .deciding(format!("{what} minus {at}"), diff(o))
            .threshold(format!("above zero beyond {} sigma", fmt_kt(km, a.dof)));
    }
    let mut spec = Spec::single(Kind::AmongTop { r }, k, a);
    spec.curves.push(
        others
            .iter()
            .map(|(at, e)| super::super::spec::Point {
                x: 0.0,
                y: *e,
                at: at.clone(),
            })
            .collect(),
    );
    test.recorded(spec, true)
}

/// A part whose thesis value or feature lies outside what this profile runs (rule 2):
/// inconclusive, "out of range at this profile" with the reason `why`, and the current estimate
/// `value` of `what` as its number (rule 7).
pub fn out_of_range(what: &str, value: Estimate, why: &str) -> Test {
    not_run(why).deciding(what, value)
}

/// A part this profile does not run at all (no number to give): inconclusive, out of range
/// at this profile, `why` saying what would decide it.
pub fn not_run(why: &str) -> Test {
    Test::new(
        Outcome::Inconclusive,
        format!("Out of range at this profile: {why}."),
    )
    .needs(Needs::Other(format!("out of range at this profile: {why}")))
}

/// "the estimate is positive" (or negative): decided beyond k standard errors either way.
pub fn sign(what: &str, e: Estimate, positive: bool, k: f64) -> Test {
    let part = e.sign_part(positive, k);
    let mut t = Test::new(
        part.outcome,
        format!(
            "{what} {} zero beyond {} sigma (refuted beyond {} sigma the other way).",
            if positive { "above" } else { "below" },
            fmt_kt(k, e.dof),
            fmt_kt(k, e.dof)
        ),
    )
    .deciding(what, e)
    .threshold(format!(
        "{} zero beyond {} sigma",
        if positive { "above" } else { "below" },
        fmt_kt(k, e.dof)
    ))
    .significance(
        Significance::new(
            against(if positive { -e.value } else { e.value }, e.stderr),
            k,
            1,
        )
        .with_dof(e.dof),
    );
    t.needs = part.needs;
    t.recorded(Spec::single(Kind::Sign { positive }, k, e), true)
}

/// A distance `d` beyond the line between holding and not, in standard errors `s` (infinite
/// for an exact value off the line).
fn against(d: f64, s: f64) -> f64 {
    if s > 0.0 {
        d / s
    } else if d == 0.0 {
        0.0
    } else {
        d.signum() * f64::INFINITY
    }
}

/// "the estimate exceeds `threshold`" (`above`) or lies below it, beyond k standard errors
/// either way: the headline is the estimate itself beside that threshold (rule 9), not its
/// difference from it.
pub fn beyond(what: &str, e: Estimate, threshold: f64, above: bool, k: f64) -> Test {
    let side = if above { "above" } else { "below" };
    let mut t = sign(
        &format!("{what} - {}", fmt_sig(threshold, 3)),
        e.minus(Estimate::new(threshold, 0.0)),
        above,
        k,
    );
    t.criterion = format!(
        "{what} {side} {} beyond {} sigma (refuted beyond {} sigma the other way).",
        fmt_sig(threshold, 3),
        fmt_kt(k, e.dof),
        fmt_kt(k, e.dof)
    );
    t.quantity = what.to_string();
    t.value = Some(e);
    t.threshold = Some(format!(
        "{side} {} beyond {} sigma",
        fmt_sig(threshold, 3),
        fmt_kt(k, e.dof)
    ));
    t.specs.clear();
    t.recorded(Spec::single(Kind::Beyond { threshold, above }, k, e), true)
}

/// "the estimate equals `reference` within `tolerance`": an equivalence test whose whole
/// k-sigma interval must lie inside the band (refuted when it lies wholly outside).
pub fn matches(what: &str, e: Estimate, reference: f64, tolerance: f64, k: f64) -> Test {
    let part = e.match_part(reference, tolerance, k);
    let mut t = Test::new(
        part.outcome,
        format!(
            "{what} equals {} within {}: its {}-sigma interval inside the band (refuted when wholly outside).",
            fmt_sig(reference, 4),
            fmt_sig(tolerance, 3),
            fmt_kt(k, e.dof)
        ),
    )
    .deciding(what, e)
    .threshold(format!("{} +- {} with its {}-sigma interval", fmt_sig(reference, 4), fmt_sig(tolerance, 3), fmt_kt(k, e.dof)))
    .significance(Significance::new(
        against((e.value - reference).abs() - tolerance, e.stderr),
        k,
        1,
    ).with_dof(e.dof));
    t.needs = part.needs;
    t.recorded(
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
