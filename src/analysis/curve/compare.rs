//! Tests on two curves: one above the other, coinciding within a band, meeting, moving
//! together, and a majority departing from a reference (rule 5 over the pairs).

use super::*;

impl Curve {
    /// "this curve and `other`, sampled at the same runs, change in the same direction at
    /// every step where both changes are resolved beyond k": reproduced when at least one step
    /// is resolved in both and all such steps agree; not reproduced when one disagrees.
    pub fn co_moves(&self, other: &Curve, k: f64) -> Test {
        self.recording(Spec::of(Kind::CoMoves, k, &[self, other]), &[other], || {
        let (a, b) = (self.sorted(), other.sorted());
        let mut rows = Vec::new();
        for i in 1..a.len().min(b.len()) {
            let da = a[i].y.minus(a[i - 1].y);
            let db = b[i].y.minus(b[i - 1].y);
            let (sa, sb) = (da.sign_test(true, k), db.sign_test(true, k));
            if sa != Outcome::Inconclusive && sb != Outcome::Inconclusive {
                rows.push(Row {
                    at: format!("{} to {}", self.where_(&a[i - 1]), self.where_(&a[i])),
                    value: db,
                    thesis: None,
                    outcome: if sa == sb {
                        Outcome::Reproduced
                    } else {
                        Outcome::NotReproduced
                    },
                });
            }
        }
        let mut unsteady = Self::unsteady(&a);
        unsteady.extend(Self::unsteady(&b));
        Test::new(
            Outcome::all_of(rows.iter().map(|r| r.outcome)),
            format!(
                "{} follows {}: at every step where both changes are resolved beyond {} sigma they have the same sign (at least one such step).",
                other.y_name,
                self.y_name,
                fmt_kt(k, self.dof())
            ),
        )
        .rows(rows)
        .gated(&unsteady)
        })
    }

    /// "this curve lies above `other` at the same x": `self` is interpolated in log x at each
    /// point of `other` inside its range. Reproduced when every difference is positive beyond
    /// k (all must hold: no correction), not reproduced when any is negative beyond k_m
    /// (m = differences, rule 5), otherwise inconclusive.
    pub fn above(&self, other: &Curve, k: f64) -> Test {
        self.recording(Spec::of(Kind::Above, k, &[self, other]), &[other], || {
        let a = self.plain();
        let b = other.sorted();
        let diffs: Vec<(CurvePt, Estimate)> = b
            .iter()
            .filter_map(|q| trend::interp_log(&a, q.x).map(|ya| (q.clone(), ya.minus(q.y))))
            .collect();
        let km = k_family(k, diffs.len());
        let outcome = if diffs.is_empty() {
            Outcome::Inconclusive
        } else if diffs
            .iter()
            .any(|(_, d)| d.value < -k_t(km, d.dof) * d.stderr)
        {
            Outcome::NotReproduced
        } else if diffs
            .iter()
            .all(|(_, d)| d.value > k_t(k, d.dof) * d.stderr)
        {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let weakest = diffs
            .iter()
            .map(|(_, d)| *d)
            .min_by(|x, y| (x.value / x.stderr).total_cmp(&(y.value / y.stderr)));
        let mut unsteady = Self::unsteady(&self.sorted());
        unsteady.extend(Self::unsteady(&b));
        let mut test = Test::new(
            outcome,
            format!(
                "{} above {} at the same {}: every difference positive beyond {} sigma; refuted when any is negative beyond {} sigma (k corrected for {} differences).",
                self.y_name,
                other.y_name,
                self.x_name,
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                diffs.len()
            ),
        )
        .rows(
            diffs
                .iter()
                .map(|(q, d)| Row {
                    at: other.where_(q),
                    value: *d,
                    thesis: None,
                    outcome: d.sign_test(true, k),
                })
                .collect(),
        );
        if let Some(w) = weakest {
            test = test
                .deciding("smallest difference (in sigma)", w)
                .threshold(format!(
                    "every difference above zero beyond {} sigma",
                    fmt_kt(k, self.dof())
                ))
                .significance(Significance::new(-z(w), k, diffs.len()));
        }
        test.gated(&unsteady)
        })
    }

    /// "this curve equals `other` within `tolerance` at the same x": this curve is interpolated
    /// in log x at each point of `other` inside its range and each difference is tested as an
    /// equivalence. Reproduced when every difference's k-sigma interval lies inside
    /// +-tolerance (all must hold), not reproduced when any difference lies outside the band by
    /// more than k_m sigma (m = differences, rule 5), otherwise inconclusive; with no common x,
    /// out of range at this profile (rule 2). Gated on the points it uses: `other`'s and the
    /// points of this curve that each interpolation reads.
    pub fn coincides(&self, other: &Curve, tolerance: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::Coincides { tolerance }, k, &[self, other]), &[other], || {
        let a = self.sorted();
        let plain = self.plain();
        let mut unsteady = Vec::new();
        let mut diffs: Vec<(CurvePt, Estimate)> = Vec::new();
        for q in other.sorted() {
            let Some(ya) = trend::interp_log(&plain, q.x) else {
                continue;
            };
            let d = ya.minus(q.y);
            let mut read = bracket(&a, q.x);
            read.push(q.clone());
            unsteady.extend(Self::unsteady(&read));
            diffs.push((q, d));
        }
        unsteady.sort();
        unsteady.dedup();
        let base = format!(
            "{} equals {} within {} at the same {}: ",
            self.y_name,
            other.y_name,
            fmt_sig(tolerance, 3),
            self.x_name
        );
        if diffs.is_empty() {
            return Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: the curves share no range of {}.",
                    self.x_name
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: {} at the {} of {}",
                self.y_name, self.x_name, other.y_name
            )));
        }
        let km = k_family(k, diffs.len());
        let outside = |d: &Estimate| d.value.abs() - k_t(km, d.dof) * d.stderr > tolerance;
        let outcome = if diffs.iter().any(|(_, d)| outside(d)) {
            Outcome::NotReproduced
        } else if diffs
            .iter()
            .all(|(_, d)| d.value.abs() + k_t(k, d.dof) * d.stderr <= tolerance)
        {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let (q, d) = diffs
            .iter()
            .find(|(_, d)| outside(d))
            .or_else(|| {
                diffs.iter().max_by(|(_, x), (_, y)| {
                    (x.value.abs() + k_t(k, x.dof) * x.stderr)
                        .total_cmp(&(y.value.abs() + k_t(k, y.dof) * y.stderr))
                })
            })
            .expect("at least one difference");
        Test::new(
            outcome,
            format!(
                "{base}every difference's {}-sigma interval inside the band; refuted when any lies outside it by more than {} sigma (k corrected for {} differences).",
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                diffs.len()
            ),
        )
        .deciding(format!("difference farthest from the band, {}", other.where_(q)), *d)
        .threshold(format!("|difference| within {} beyond {} sigma", fmt_sig(tolerance, 3), fmt_kt(k, self.dof())))
        .significance(Significance::new(
            diffs
                .iter()
                .map(|(_, d)| (d.value.abs() - tolerance) / d.stderr)
                .fold(f64::NEG_INFINITY, f64::max),
            k,
            diffs.len(),
        ).with_dof(self.dof()))
        .rows(
            diffs
                .iter()
                .map(|(q, d)| Row {
                    at: other.where_(q),
                    value: *d,
                    thesis: None,
                    outcome: d.match_test(0.0, tolerance, k),
                })
                .collect(),
        )
        .gated(&unsteady)
        })
    }

    /// "this curve and `other` meet at large x": with points paired by place (the same runs'
    /// parameters), the difference self - other at the largest paired x lies within `fraction`
    /// of the difference at the smallest, which must itself be resolved beyond k (otherwise
    /// there is nothing to meet: inconclusive). An equivalence test on one difference: its
    /// k-sigma interval inside the band reproduces, wholly outside refutes. Out of range
    /// (rule 2) when the largest paired x is below `at_least`.
    pub fn meets(&self, other: &Curve, at_least: f64, fraction: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::Meets { at_least, fraction }, k, &[self, other]), &[other], || {
        let b = other.sorted();
        let pairs: Vec<(CurvePt, Estimate)> = self
            .sorted()
            .into_iter()
            .filter_map(|a| {
                let q = b.iter().find(|q| q.at == a.at)?;
                let d = a.y.minus(q.y);
                Some((a, d))
            })
            .collect();
        let base = format!(
            "{} - {} at the largest {x} within {} of its value at the smallest {x} (which must be resolved beyond {} sigma), each margin to the band's edges beyond {} sigma with the edge's own error (revised 2026-12-24 after calibration: without it 3.6 % of true edges were judged wrongly each way); refuted when one margin is resolved below zero",
            self.y_name,
            other.y_name,
            fmt_sig(fraction, 2),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof()),
            x = self.x_name
        );
        let (Some((lo_pt, low)), Some((hi_pt, high))) = (pairs.first(), pairs.last()) else {
            return Test::new(Outcome::Inconclusive, format!("{base}: no paired points."));
        };
        let row = |p: &CurvePt, d: Estimate, o: Outcome| Row {
            at: self.where_(p),
            value: d,
            thesis: None,
            outcome: o,
        };
        if hi_pt.x < at_least {
            return Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}: out of range at this profile, the largest {} sampled is below {}.",
                    self.x_name,
                    fmt_sig(at_least, 2)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: {} of at least {}",
                self.x_name,
                fmt_sig(at_least, 2)
            )))
            .deciding(
                format!("largest {} sampled", self.x_name),
                Estimate::new(hi_pt.x, 0.0),
            );
        }
        let gap = low.sign_test(low.value > 0.0, k);
        let outcome = if pairs.len() < 2 || gap != Outcome::Reproduced {
            Outcome::Inconclusive
        } else {
            within_band_of(*high, low.scale(fraction * low.value.signum()), k)
        };
        let mut unsteady = Self::unsteady(&self.sorted());
        unsteady.extend(Self::unsteady(&b));
        Test::new(outcome, format!("{base}."))
            .deciding(
                format!(
                    "{} - {} at {}",
                    self.y_name,
                    other.y_name,
                    self.where_(hi_pt)
                ),
                *high,
            )
            .rows(vec![row(lo_pt, *low, gap), row(hi_pt, *high, outcome)])
            .gated(&unsteady)
        })
    }

    /// "y departs from the reference curve `reference(x)`": each point is outside the band
    /// reference x (1 +- `band`) when its k_m-sigma interval lies wholly outside it, inside when
    /// wholly inside (m = points, rule 5); reproduced when most points are outside, not
    /// reproduced when most are inside, otherwise inconclusive.
    pub fn departs_from(
        &self,
        name: &str,
        reference: impl Fn(f64) -> f64,
        band: f64,
        k: f64,
    ) -> Test {
        self.departs_from_reference(name, &reference, band, k)
    }

    /// [`Curve::departs_from`] on a reference behind a reference (one instance for every
    /// replay of [`Curve::judged`]).
    pub(super) fn departs_from_reference(
        &self,
        name: &str,
        reference: &dyn Fn(f64) -> f64,
        band: f64,
        k: f64,
    ) -> Test {
        self.recording(Spec::of(Kind::DepartsFrom { band, reference: self.sorted().iter().map(|p| reference(p.x)).collect() }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.departs_from_reference(name, reference, band, k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len());
        let rows: Vec<Row> = p
            .iter()
            .map(|q| {
                let r = reference(q.x);
                Row {
                    at: self.where_(q),
                    value: q.y,
                    thesis: Some(format!("{name} {}", fmt_sig(r, 3))),
                    outcome: match q.y.match_test(r, band * r.abs(), km) {
                        Outcome::Reproduced => Outcome::NotReproduced,
                        Outcome::NotReproduced => Outcome::Reproduced,
                        Outcome::Inconclusive => Outcome::Inconclusive,
                    },
                }
            })
            .collect();
        let count = |o: Outcome| rows.iter().filter(|r| r.outcome == o).count();
        let (outside, inside) = (count(Outcome::Reproduced), count(Outcome::NotReproduced));
        let half = p.len() / 2 + 1;
        let outcome = if outside >= half {
            Outcome::Reproduced
        } else if inside >= half {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(
            outcome,
            format!(
                "{} departs from {name}: most of its {} points resolved outside {name} x (1 +- {}) with their {}-sigma intervals (k = {} corrected for {} points); refuted when most are resolved inside.",
                self.y_name,
                p.len(),
                fmt_sig(band, 2),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len()
            ),
        )
        .deciding(
            format!("points resolved outside the band (of {})", p.len()),
            Estimate::new(outside as f64, 0.0),
        )
.threshold(format!("more than half of {} points", p.len()))
        .rows(rows)
        .gated(&Self::unsteady(&p))
        })
    }
}

/// Whether `value` lies within +-`edge` (an estimate of a positive band half-width, with its
/// own error): reproduced when both margins edge - value and edge + value are above zero
/// beyond k (every one needed: no correction), not reproduced when one is below zero beyond
/// k (they cannot both be), otherwise inconclusive. Each margin is a difference of
/// independent estimates, so the edge's error widens it ([`Estimate::minus`], Welch dof).
fn within_band_of(value: Estimate, edge: Estimate, k: f64) -> Outcome {
    let margins = [edge.minus(value), edge.minus(value.scale(-1.0))];
    let signs = margins.map(|m| m.sign_test(true, k));
    if signs.iter().all(|&o| o == Outcome::Reproduced) {
        Outcome::Reproduced
    } else if signs.contains(&Outcome::NotReproduced) {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    }
}
