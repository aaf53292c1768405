//! Location tests on one curve: an interior extremum near the thesis's location (rules 2 and
//! 4: out of range, or refuted where the curve is resolved and shows none), and a plateau near
//! it.

use super::*;

impl Curve {
    /// "y has an interior extremum of `kind` near x = `target`, within a factor `factor`":
    /// * out of range (rule 2): inconclusive when no sampled point lies beyond the target on
    ///   one side, since an interior extremum there cannot be resolved;
    /// * reproduced when the most significant extremum of that kind (resolved beyond k_m on
    ///   both sides) lies within the factor, not reproduced when it lies outside;
    /// * a missing feature (rule 4): with none resolved, not reproduced when every step between
    ///   points in [target / factor, target x factor] (and the points just outside it) is
    ///   resolved beyond k in one direction; otherwise inconclusive.
    pub fn extremum_near(&self, kind: Turn, target: f64, factor: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::ExtremumNear { turn: kind, target, factor }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.extremum_near(kind, target, factor, k));
        }
        let p = self.sorted();
        let what = match kind {
            Turn::Min => "minimum",
            Turn::Max => "maximum",
        };
        let base = format!(
            "{} {what} near {} {} (within a factor {}): ",
            self.y_name,
            self.x_name,
            fmt_sig(target, 3),
            fmt_sig(factor, 2)
        );
        if let Some(t) = self.out_of_range(&p, target, &base, &format!("an interior {what}")) {
            return t;
        }
        let m = p.len().saturating_sub(2).max(1);
        let km = k_family(k, m);
        let plain = self.plain();
        let crit = format!(
            "{base}the most significant interior {what} resolved beyond {} sigma on both sides (k = {} corrected for {m} interior points); with none resolved, refuted when every step across the window is resolved beyond {} sigma in one direction (a missing feature).",
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof())
        );
        let unsteady = Self::unsteady(&p);
        if let Some(e) = trend::extremum(&plain, kind, km) {
            let near = e.x >= target / factor && e.x <= target * factor;
            let ours = p.iter().find(|q| q.x == e.x).and_then(|q| q.ours);
            let quantity = match ours {
                Some(o) => format!("{} of the {what} (ours {})", self.x_name, fmt_sig(o, 3)),
                None => format!("{} of the {what}", self.x_name),
            };
            return Test::new(
                if near {
                    Outcome::Reproduced
                } else {
                    Outcome::NotReproduced
                },
                crit,
            )
            .deciding(quantity, Estimate::new(e.x, 0.0))
            .threshold(self.x_window(target, factor))
            .rows(self.step_rows(&p, k))
            .gated(&unsteady);
        }
        let window = window(&p, target, factor);
        let steps: Vec<f64> = window.windows(2).map(|w| signif(w[0].y, w[1].y)).collect();
        let resolved_one_way =
            !steps.is_empty() && (steps.iter().all(|&s| s > k) || steps.iter().all(|&s| s < -k));
        let outcome = if resolved_one_way {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(outcome, crit)
            .rows(self.step_rows(window, k))
            .gated(&unsteady)
        })
    }

    /// "y has a plateau near x = `target`" (within a factor `factor`): on a log-x axis, a
    /// stretch where the curve is flatter than on both sides of it. Each step between
    /// consecutive points is placed by its log-midpoint in the window [target / factor,
    /// target x factor], below it or above it, and |dy / d ln x| of each window step is compared
    /// with that of each step on either side. Per side, the score is the best side step's
    /// weakest margin (in sigma) over the window steps:
    /// * reproduced when both sides score beyond k (each side has a step steeper than every
    ///   window step; all must hold);
    /// * not reproduced (rule 4) when one side scores below -k_m (m = comparisons, rule 5):
    ///   every step there is less steep than some window step, so the resolved curve is no
    ///   flatter in the window than on that side;
    /// * otherwise inconclusive: out of range at this profile (rule 2) when no step lies in the
    ///   window or none on one side of it.
    pub fn plateau_near(&self, target: f64, factor: f64, k: f64) -> Test {
        self.recording(Spec::of(Kind::PlateauNear { target, factor }, k, &[self]), &[], || {
        if self.has_unsteady() {
            return self.judged(|c| c.plateau_near(target, factor, k));
        }
        let p = self.sorted();
        let (lo, hi) = (target / factor, target * factor);
        let (y, x) = (&self.y_name, &self.x_name);
        let base = format!(
            "{y} plateau near {x} {} (within a factor {}): flatter in the window {}-{} than on both sides of it, steps between consecutive points placed by their log-midpoint and compared by |d{y} / d ln {x}|; ",
            fmt_sig(target, 3),
            fmt_sig(factor, 2),
            fmt_sig(lo, 3),
            fmt_sig(hi, 3)
        );
        // (region: 0 below, 1 window, 2 above; step index; slope)
        let steps: Vec<(usize, usize, Estimate)> = p
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let mid = if w[0].x > 0.0 && w[1].x > 0.0 {
                    (w[0].x * w[1].x).sqrt()
                } else {
                    0.5 * (w[0].x + w[1].x)
                };
                let region = if mid < lo {
                    0
                } else if mid > hi {
                    2
                } else {
                    1
                };
                (region, i, slope(&w[0], &w[1]))
            })
            .collect();
        let of = |r: usize| -> Vec<Estimate> {
            steps.iter().filter(|s| s.0 == r).map(|s| s.2).collect()
        };
        let (inside, sides) = (of(1), [of(0), of(2)]);
        let margin = |o: &Estimate, i: &Estimate| {
            Estimate::new(o.value.abs() - i.value.abs(), o.stderr.hypot(i.stderr))
        };
        // Weakest margin of side step o over the window steps.
        let weakest = |o: &Estimate| {
            inside
                .iter()
                .map(|i| margin(o, i))
                .min_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let score = |side: &[Estimate]| {
            side.iter()
                .filter_map(weakest)
                .max_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let scores = [score(&sides[0]), score(&sides[1])];
        let m = inside.len() * (sides[0].len() + sides[1].len());
        let km = k_family(k, m);
        let crit = format!(
            "reproduced when each side has a step steeper than every window step beyond {} sigma; refuted when on one side every step is less steep than some window step beyond {} sigma (k = {} corrected for {m} comparisons).",
            fmt_kt(k, self.dof()),
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof())
        );
        let deciding = scores
            .iter()
            .flatten()
            .copied()
            .min_by(|a, b| z(*a).total_cmp(&z(*b)));
        // A row's outcome: a window step flatter than some step on each side (reproduced) or
        // steeper than every step on one side (not); a side step steeper than every window
        // step (reproduced) or less steep than one (not).
        let row_outcome = |r: usize, s: &Estimate| {
            let (ok, bad) = if r == 1 {
                let vs =
                    |side: &[Estimate]| side.iter().map(|o| z(margin(o, s))).collect::<Vec<_>>();
                let v = [vs(&sides[0]), vs(&sides[1])];
                (
                    v.iter().all(|m| m.iter().any(|&m| m > k)),
                    v.iter()
                        .any(|m| !m.is_empty() && m.iter().all(|&m| m < -km)),
                )
            } else {
                let w = weakest(s).map(z);
                (w.is_some_and(|w| w > k), w.is_some_and(|w| w < -km))
            };
            match (ok, bad) {
                (true, _) => Outcome::Reproduced,
                (_, true) => Outcome::NotReproduced,
                _ => Outcome::Inconclusive,
            }
        };
        let region_name = ["below the window", "in the window", "above the window"];
        let rows: Vec<Row> = steps
            .iter()
            .map(|&(r, i, s)| Row {
                at: format!(
                    "{} to {} ({})",
                    self.where_(&p[i]),
                    self.where_(&p[i + 1]),
                    region_name[r]
                ),
                value: s,
                thesis: None,
                outcome: row_outcome(r, &s),
            })
            .collect();
        let refuted = deciding.is_some_and(|d| z(d) < -km);
        let (outcome, why) = if inside.is_empty() {
            let note = if p.iter().all(|q| q.x < lo) || p.iter().all(|q| q.x > hi) {
                "out of range at this profile"
            } else {
                "too coarse at this profile"
            };
            (
                Outcome::Inconclusive,
                Some(format!("{note}: no step has its midpoint in the window")),
            )
        } else if refuted {
            (Outcome::NotReproduced, None)
        } else if let Some(r) = scores.iter().position(Option::is_none) {
            let edge = if r == 0 { lo } else { hi };
            let dir = if r == 0 { "below" } else { "above" };
            (
                Outcome::Inconclusive,
                Some(format!(
                    "out of range at this profile: no step {dir} {x} {}",
                    fmt_sig(edge, 3)
                )),
            )
        } else if deciding.is_some_and(|d| z(d) > k) {
            (Outcome::Reproduced, None)
        } else {
            (Outcome::Inconclusive, None)
        };
        let mut test = Test::new(
            outcome,
            match &why {
                Some(w) => format!("{base}{crit} Here {w}."),
                None => format!("{base}{crit}"),
            },
        )
        .rows(rows);
        if let Some(w) = why {
            test = test.needs(Needs::Other(w));
        }
        if let Some(d) = deciding {
            test = test
                .deciding(
                    format!("weaker side's margin of |d{y} / d ln {x}| over the window steps"),
                    d,
                )
                .threshold(format!("above zero beyond {} sigma", fmt_kt(k, self.dof())));
        }
        test.gated(&Self::unsteady(&p))
        })
    }
}
