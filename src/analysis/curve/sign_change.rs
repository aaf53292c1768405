//! Sign-change tests on one curve: a change of sign anywhere, near the thesis's location, and
//! in a stated direction (rules 2 and 4).

use super::*;

impl Curve {
    /// "y changes sign": reproduced when one point is above zero and another below, each
    /// beyond k_m (m = points, rule 5); not reproduced when every point is beyond k on the same
    /// side; otherwise inconclusive. The deciding number is the crossing, interpolated in log x.
    pub fn sign_change(&self, k: f64) -> Test {
        self.recording(Spec::of(Kind::SignChange, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.sign_change(k));
        }
        let p = self.sorted();
        let km = k_family(k, p.len());
        let plain = self.plain();
        let (changed, x) = trend::sign_change(&plain, km);
        let all_one_side = !p.is_empty()
            && (p.iter().all(|q| q.y.value > k_t(k, q.y.dof) * q.y.stderr)
                || p.iter().all(|q| q.y.value < -k_t(k, q.y.dof) * q.y.stderr));
        let outcome = match changed {
            Outcome::Reproduced => Outcome::Reproduced,
            _ if all_one_side => Outcome::NotReproduced,
            _ => Outcome::Inconclusive,
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{} changes sign along {}: a point above zero and one below, each beyond {} sigma (k = {} corrected for {} points); refuted when every point is beyond {} sigma on one side.",
                self.y_name,
                self.x_name,
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                p.len(),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.sign_rows(&p, true, k));
        if let Some(x) = x {
            test = test
                .deciding(
                    format!("{} of the sign change", self.x_name),
                    Estimate::new(x, 0.0),
                )
                .threshold(format!(
                    "a point beyond {} sigma on each side of zero",
                    fmt_kt(km, self.dof())
                ));
        }
        test.gated(&Self::unsteady(&p))
        })
    }

    /// "y changes sign near x = `target`, within a factor `factor`":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on
    ///   one side;
    /// * over the points in [target / factor, target x factor] and the nearest point outside it
    ///   on each side: reproduced when one is above zero and another below, each beyond k_m
    ///   (m = those points, rule 5), with the crossing (interpolated in log x) in the window;
    ///   not reproduced when the crossing lies outside it, or (a missing feature, rule 4) when
    ///   every one of those points is beyond k on one side; otherwise inconclusive.
    pub fn sign_change_near(&self, target: f64, factor: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::SignChangeNear { target, factor }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.sign_change_near(target, factor, k));
        }
        let p = self.sorted();
        let base = format!(
            "{} changes sign near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        if let Some(t) = self.out_of_range(&p, target, &base, "a sign change") {
            return t;
        }
        let w = window(&p, target, factor);
        let km = k_family(k, w.len());
        let (lo, hi) = (target / factor, target * factor);
        let found = crossings(w, km, None);
        let one_side = w.iter().all(|q| z(q.y) > k) || w.iter().all(|q| z(q.y) < -k);
        let (outcome, chosen) = judge_crossings(w, &found, lo, hi);
        let outcome = match outcome {
            Outcome::Inconclusive if found.is_empty() && one_side => Outcome::NotReproduced,
            o => o,
        };
        let mut test = Test::new(
            outcome,
            format!(
                "{base}over the points in {}-{} and the nearest outside it on each side, consecutive resolved points of opposite sign, each beyond {} sigma (k = {} corrected for {} points), bound the crossing: reproduced when both lie in the window, refuted when every such pair lies beyond one edge of it, or when every one of those points is beyond {} sigma on one side (a missing feature). Revised 2026-12-24 after calibration: the interpolated crossing has no error, and reading it alone judged a crossing on the window's edge wrongly half the time.",
                fmt_sig(lo, 3),
                fmt_sig(hi, 3),
                fmt_kt(km, self.dof()),
                fmt_kt(k, self.dof()),
                w.len(),
                fmt_kt(k, self.dof())
            ),
        )
        .rows(self.sign_rows(w, true, k));
        test = match chosen {
            Some(c) => self.crossing_deciding(test, w, c, target, factor),
            None => {
                // The point most against the sign of the most resolved one.
                let lead = w
                    .iter()
                    .map(|q| z(q.y))
                    .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                    .unwrap_or(0.0)
                    .signum();
                let other = w
                    .iter()
                    .min_by(|a, b| (lead * z(a.y)).total_cmp(&(lead * z(b.y))))
                    .expect("at least one point");
                test.deciding(
                    format!(
                        "{} at the point most against the sign of the rest, {}",
                        self.y_name,
                        self.where_(other)
                    ),
                    other.y,
                )
                .threshold(format!(
                    "a point beyond {} sigma on each side of zero",
                    fmt_kt(km, self.dof())
                ))
            }
        };
        test.gated(&Self::unsteady(w))
        })
    }

    /// "y changes sign near x = `target` (within a factor `factor`), from negative to positive
    /// as x grows (`Dir::Increasing`) or the reverse":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on one
    ///   side; the deciding number is then the sampled x nearest the target;
    /// * reproduced when a change that way is resolved (consecutive resolved points of opposite
    ///   sign, each beyond k_m, m = points, rule 5) and its crossing, interpolated in log x, lies
    ///   within the factor; not reproduced when it lies outside;
    /// * a missing feature (rule 4): with none resolved, not reproduced when every point in
    ///   [target / factor, target x factor] (and the points just outside it) is beyond k and no
    ///   two consecutive ones change sign that way; otherwise inconclusive.
    pub fn directed_sign_change_near(&self, dir: Dir, target: f64, factor: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::DirectedSignChangeNear { dir, target, factor }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.directed_sign_change_near(dir, target, factor, k));
        }
        let p = self.sorted();
        let way = match dir {
            Dir::Increasing => "from negative to positive",
            Dir::Decreasing => "from positive to negative",
        };
        let base = format!(
            "{} changes sign {way} near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        let rows = |pts: &[CurvePt], k: f64| self.sign_rows(pts, true, k);
        let below = p.iter().any(|q| q.x < target * (1.0 - 1e-6));
        let above = p.iter().any(|q| q.x > target * (1.0 + 1e-6));
        if !(below && above) {
            let nearest = p
                .iter()
                .map(|q| q.x)
                .min_by(|a, b| (a / target).ln().abs().total_cmp(&(b / target).ln().abs()));
            let mut test = Test::new(
                Outcome::Inconclusive,
                format!(
                    "{base}out of range at this profile: a change at {} needs sampled points on both sides of it.",
                    fmt_sig(target, 3)
                ),
            )
            .needs(Needs::Other(format!(
                "out of range at this profile: points of {} on both sides of {}",
                self.x_name,
                fmt_sig(target, 3)
            )))
            .rows(rows(&p, k));
            if let Some(x) = nearest {
                test = test
                    .deciding(
                        format!("{} sampled nearest {}", self.x_name, fmt_sig(target, 3)),
                        Estimate::new(x, 0.0),
                    )
                    .threshold(self.x_window(target, factor));
            }
            return test;
        }
        let km = k_family(k, p.len());
        let d = match dir {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        };
        let sign = |q: &CurvePt, k: f64| {
            if q.y.value > k_t(k, q.y.dof) * q.y.stderr {
                1.0
            } else if q.y.value < -k_t(k, q.y.dof) * q.y.stderr {
                -1.0
            } else {
                0.0
            }
        };
        let found = crossings(&p, km, Some(d));
        let crit = format!(
            "{base}consecutive resolved points of opposite sign that way, each beyond {} sigma (k = {} corrected for {} points), bound the crossing: reproduced when both lie within the factor, refuted when every such pair lies beyond one edge; with none resolved, refuted when every point across the window is beyond {} sigma and none changes sign that way (a missing feature). Revised 2026-12-24 after calibration: the interpolated crossing has no error, and reading it alone judged a crossing on the window's edge wrongly half the time.",
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof()),
            p.len(),
            fmt_kt(k, self.dof())
        );
        let unsteady = Self::unsteady(&p);
        if let (outcome, Some(c)) = judge_crossings(&p, &found, target / factor, target * factor) {
            let test = Test::new(outcome, crit).rows(rows(&p, km)).gated(&unsteady);
            return self.crossing_deciding(test, &p, c, target, factor);
        }
        let lo = p.iter().rposition(|q| q.x < target / factor).unwrap_or(0);
        let hi = p
            .iter()
            .position(|q| q.x > target * factor)
            .unwrap_or(p.len() - 1);
        let window = &p[lo..=hi];
        let resolved_all = window.iter().all(|q| sign(q, k) != 0.0);
        let that_way = window
            .windows(2)
            .any(|w| sign(&w[0], k) == -d && sign(&w[1], k) == d);
        Test::new(
            if resolved_all && !that_way {
                Outcome::NotReproduced
            } else {
                Outcome::Inconclusive
            },
            crit,
        )
        .rows(rows(window, k))
        .gated(&unsteady)
        })
    }
}

/// A change of sign between consecutive resolved points `below` and `above` of a sorted
/// curve, each beyond k: the curve crosses zero strictly between them, wherever the
/// interpolation puts it.
#[derive(Clone, Copy)]
struct Crossing {
    below: usize,
    above: usize,
    /// The crossing interpolated linearly in log x (x where not positive), for the headline.
    x: f64,
}

/// Every [`Crossing`] of the sorted points `p` resolved beyond `k` (significances as normal
/// deviates of t tails), only those from negative to positive (`dir` 1) or the reverse (-1)
/// when a direction is given.
fn crossings(p: &[CurvePt], k: f64, dir: Option<f64>) -> Vec<Crossing> {
    let resolved: Vec<(usize, f64)> = p
        .iter()
        .enumerate()
        .filter_map(|(i, q)| {
            let s = z(q.y);
            (s.abs() > k).then(|| (i, s.signum()))
        })
        .collect();
    resolved
        .windows(2)
        .filter(|w| w[0].1 != w[1].1 && dir.is_none_or(|d| w[1].1 == d))
        .map(|w| {
            let (a, b) = (&p[w[0].0], &p[w[1].0]);
            let f = a.y.value / (a.y.value - b.y.value);
            let x = if a.x > 0.0 && b.x > 0.0 {
                (a.x.ln() + f * (b.x.ln() - a.x.ln())).exp()
            } else {
                a.x + f * (b.x - a.x)
            };
            Crossing {
                below: w[0].0,
                above: w[1].0,
                x,
            }
        })
        .collect()
}

/// The outcome of crossings located in the window [lo, hi] and the one that decides it:
/// reproduced when some crossing has both its bounding points in the window (that one),
/// refuted when every crossing has both beyond one edge (the first), otherwise inconclusive
/// (the first, if any).
fn judge_crossings(
    p: &[CurvePt],
    found: &[Crossing],
    lo: f64,
    hi: f64,
) -> (Outcome, Option<Crossing>) {
    let inside = |c: &&Crossing| p[c.below].x >= lo && p[c.above].x <= hi;
    let outside = |c: &Crossing| p[c.below].x >= hi || p[c.above].x <= lo;
    if let Some(c) = found.iter().find(inside) {
        (Outcome::Reproduced, Some(*c))
    } else if !found.is_empty() && found.iter().all(outside) {
        (Outcome::NotReproduced, found.first().copied())
    } else {
        (Outcome::Inconclusive, found.first().copied())
    }
}

impl Curve {
    /// The headline of a located crossing `c` of the sorted points `p`: its interpolated x and
    /// the resolved points bounding it, against the window.
    fn crossing_deciding(
        &self,
        test: Test,
        p: &[CurvePt],
        c: Crossing,
        target: f64,
        factor: f64,
    ) -> Test {
        let test = test
            .deciding(
                format!(
                    "{x} of the sign change (log-interpolated), between {x} {} and {}",
                    fmt_sig(p[c.below].x, 3),
                    fmt_sig(p[c.above].x, 3),
                    x = self.x_name
                ),
                Estimate::new(c.x, 0.0),
            )
            .threshold(format!(
                "both points bounding it in {}",
                self.x_window(target, factor)
            ));
        if test.outcome == Outcome::Inconclusive {
            test.needs(Needs::Other(
                "resolved points on both sides of the window's edge around the crossing: a finer grid or longer runs".into(),
            ))
        } else {
            test
        }
    }
}
