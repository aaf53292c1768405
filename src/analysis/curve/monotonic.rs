//! Trend tests on one curve: monotonic (with its step rows), non-monotonic, a rise from the
//! first point, and saturation onto a plateau (rule 5: Bonferroni over the pairs or steps).

use super::*;

impl Curve {
    /// "y is monotonic in direction `dir`": not reproduced when some pair of points changes
    /// against `dir` beyond k_m (m = the number of pairs, rule 5); reproduced when none does and
    /// some pair changes along `dir` beyond k_m; otherwise inconclusive. The deciding number is
    /// the change from the first point to the last.
    pub fn monotonic(&self, dir: Dir, k: f64) -> Test {
        self.recording(Spec::of(Kind::Monotonic { dir }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.monotonic(dir, k));
        }
        let p = self.sorted();
        let m = p.len() * p.len().saturating_sub(1) / 2;
        let km = k_family(k, m);
        let outcome = trend::monotonic(&self.plain(), dir, km);
        let word = match dir {
            Dir::Increasing => "rises",
            Dir::Decreasing => "falls",
        };
        let net = match (p.first(), p.last()) {
            (Some(a), Some(b)) if p.len() >= 2 => b.y.minus(a.y),
            _ => Estimate::new(f64::NAN, f64::NAN),
        };
        let sgn = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        // The most reversing pair (rule 9: a refuted part shows its worst point).
        let mut reversal: Option<(usize, usize, f64)> = None;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let against = -sgn * signif(p[i].y, p[j].y);
                if reversal.is_none_or(|r| against > r.2) {
                    reversal = Some((i, j, against));
                }
            }
        }
        let (quantity, value) = match reversal {
            Some((i, j, _)) if outcome == Outcome::NotReproduced => (
                format!(
                    "{} change of the most reversing pair, {} to {}",
                    self.y_name,
                    self.where_(&p[i]),
                    self.where_(&p[j])
                ),
                p[j].y.minus(p[i].y),
            ),
            _ => (
                format!("{} change over the sampled range", self.y_name),
                net,
            ),
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{y} {word} with {x}: no pair of points reverses beyond {} sigma and some pair changes that way beyond it (k = {} corrected for {m} pairs).",
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                y = self.y_name,
                x = self.x_name
            ),
        )
        .deciding(quantity, value)
        .threshold(format!("{word} beyond {} sigma, no pair reversing beyond it", fmt_kt(km, self.dof())))
        .rows(self.directed_step_rows(&p, dir, km));
        if let Some((_, _, against)) = reversal {
            test = test.significance(Significance::new(against, k, m));
        }
        test.gated(&Self::unsteady(&p))
        })
    }

    /// Rows of consecutive steps judged against a direction: along it beyond k reproduced,
    /// against it beyond k not reproduced (a reversing step is never labelled reproduced),
    /// otherwise inconclusive.
    pub(super) fn directed_step_rows(&self, pts: &[CurvePt], dir: Dir, k: f64) -> Vec<Row> {
        let sgn = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        pts.windows(2)
            .map(|w| {
                let s = sgn * signif(w[0].y, w[1].y);
                Row {
                    at: format!("{} to {}", self.where_(&w[0]), self.where_(&w[1])),
                    value: w[1].y.minus(w[0].y),
                    thesis: None,
                    outcome: if s > k {
                        Outcome::Reproduced
                    } else if s < -k {
                        Outcome::NotReproduced
                    } else {
                        Outcome::Inconclusive
                    },
                }
            })
            .collect()
    }

    /// "y is non-monotonic": reproduced when an interior extremum is resolved beyond k_m on both
    /// sides (m = interior points, rule 5), not reproduced when every consecutive step is
    /// resolved beyond k in one direction, otherwise inconclusive.
    pub fn non_monotonic(&self, k: f64) -> Test {
        self.recording(Spec::of(Kind::NonMonotonic, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.non_monotonic(k));
        }
        let p = self.sorted();
        let m = p.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let plain = self.plain();
        let found =
            trend::extremum(&plain, Turn::Min, km).or(trend::extremum(&plain, Turn::Max, km));
        let monotone = trend::strictly_monotonic(&plain, k);
        let outcome = if found.is_some() {
            Outcome::Reproduced
        } else if monotone {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{} non-monotonic in {}: an interior extremum resolved on both sides beyond {} sigma (k = {} corrected for {m} interior points); refuted when every step is resolved beyond {} sigma in one direction.",
                self.y_name,
                self.x_name,
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.step_rows(&p, k));
        if let Some(e) = found {
            test = test
                .deciding(
                    format!(
                        "{} of the resolved extremum ({} sigma)",
                        self.x_name,
                        fmt_sig(e.significance, 2)
                    ),
                    Estimate::new(e.x, 0.0),
                )
                .threshold(format!(
                    "an interior extremum beyond {} sigma on both sides",
                    fmt_kt(km, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
        })
    }

    /// "y rises somewhere along x": the deciding number is the largest rise, the maximum over
    /// x_i < x_j of y_j - y_i (e.g. the rise of Q out of a Knudsen minimum; noise biases it
    /// upward, since it picks extremes). Reproduced when some pair of points rises beyond k_m
    /// (m = pairs, rule 5); not reproduced when every step falls beyond k (the sampled curve is
    /// resolved as falling, so no pair rises: rule 4); otherwise inconclusive.
    pub fn rise(&self, k: f64) -> Test {
        self.recording(Spec::of(Kind::Rise, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.rise(k));
        }
        let p = self.sorted();
        let m = p.len() * p.len().saturating_sub(1) / 2;
        let km = k_family(k, m);
        let mut largest: Option<Estimate> = None;
        let mut strongest = f64::NEG_INFINITY;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = p[j].y.minus(p[i].y);
                if largest.is_none_or(|l| d.value > l.value) {
                    largest = Some(d);
                }
                strongest = strongest.max(signif(p[i].y, p[j].y));
            }
        }
        let falls = p.len() >= 2 && p.windows(2).all(|w| signif(w[0].y, w[1].y) < -k);
        let outcome = if strongest > km {
            Outcome::Reproduced
        } else if falls {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let (y, x) = (&self.y_name, &self.x_name);
        let mut test = Test::new(
            outcome,
            format!(
                "{y} rises somewhere along {x}: some pair of points rises beyond {} sigma (k = {} corrected for {m} pairs); refuted when every step falls beyond {} sigma.",
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.step_rows(&p, k));
        if let Some(l) = largest {
            test = test
                .deciding(
                    format!("largest rise of {y}, max over {x}_i < {x}_j of {y}_j - {y}_i"),
                    l,
                )
                .threshold(format!(
                    "above zero beyond {} sigma",
                    fmt_kt(km, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
        })
    }

    /// "y saturates along x": the plateau starts at the first point from which every later
    /// point (at least one) agrees with it within k combined standard errors while some earlier
    /// point differs from it beyond k_m (m = points - 1, rule 5), so the curve does vary before
    /// it saturates. Reproduced when such a start exists; otherwise inconclusive, never refuted:
    /// a claimed plateau without a location may lie beyond the sampled range (rule 4 needs the
    /// thesis's location to refute).
    pub fn saturates(&self, k: f64) -> Test {
        self.recording(Spec::of(Kind::Saturates, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.saturates(k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len().saturating_sub(1));
        let last = p.len().saturating_sub(1);
        let kc = k_family(k, last.saturating_sub(1));
        let start = (1..last).find(|&i| {
            let plateau = p[i + 1..].iter().all(|q| signif(p[i].y, q.y).abs() <= k);
            let varies = p[..i].iter().any(|q| signif(p[i].y, q.y).abs() > km);
            let flattens = z(steeper(&p, (0, i), (i, last))) > kc;
            plateau && varies && flattens
        });
        let mut test = Test::new(
            if start.is_some() {
                Outcome::Reproduced
            } else {
                Outcome::Inconclusive
            },
            format!(
                "{} saturates along {}: from some point on, every later point agrees with it within {} sigma, some earlier one differs beyond {} sigma (k = {} corrected for {} comparisons), and the curve is flatter from it to the last point than from the first point to it, |d{y} / d ln {x}| resolved beyond {} sigma (corrected for {} candidate starts; revised 2026-12-24 after calibration: without it a curve rising by k sigma per step was taken to saturate 53 % of the time); never refuted without a location to test.",
                self.y_name,
                self.x_name,
                fmt_kt(k, self.dof()),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len().saturating_sub(1),
                fmt_kt(kc, self.dof()),
                last.saturating_sub(1),
                y = self.y_name,
                x = self.x_name
            ),
        )
        .rows(self.step_rows(&p, km));
        if let Some(i) = start {
            test = test
                .deciding(
                    format!("{} where {} saturates", self.x_name, self.y_name),
                    Estimate::new(p[i].x, 0.0),
                )
                .threshold(format!(
                    "no later point differs beyond {} sigma",
                    fmt_kt(k, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
        })
    }
}
