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
        let (lo, hi) = (target / factor, target * factor);
        // Two ways to refute (a located extremum outside, a missing one), Bonferroni over
        // them for the second: at the boundary between a feature on the window's edge and
        // none, a spurious located one adds its rate to the missing feature's.
        let k_missing = k_family(k, 2);
        let log = p.iter().all(|q| q.x > 0.0);
        let u_name = if log {
            format!("ln {}", self.x_name)
        } else {
            self.x_name.clone()
        };
        let crit = format!(
            "{base}the most significant interior {what}, resolved beyond {} sigma on both sides (k = {} corrected for {m} interior points), is located by the parabola in {u_name} through it and its two neighbours: its vertex lies in the window when the parabola's slope at the window's lower edge points up to the {what} and at its upper edge back down, each beyond {} sigma (reproduced; slopes are linear in the three ordinates, so these are exact t tests); refuted when the slope at one edge points away from the window beyond {} sigma and the curvature is resolved beyond {} sigma the {what}'s way; with none resolved, refuted when every step across the window is resolved beyond {} sigma in one direction (a missing feature; k corrected for the two ways to refute). Revised 2026-12-24 after calibration: a grid point's location has no error, and reading it alone put a true {what} on the window's edge outside it up to 46 % of the time.",
            fmt_kt(km, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k, self.dof()),
            fmt_kt(k_missing, self.dof()),
        );
        let unsteady = Self::unsteady(&p);
        if let Some(e) = located(&p, kind, km) {
            let par = Parabola::through(&p[e - 1..=e + 1], log);
            let to_u = |x: f64| if log { x.ln() } else { x };
            // Positive where the curve climbs towards the extremum as u grows.
            let way = match kind {
                Turn::Max => 1.0,
                Turn::Min => -1.0,
            };
            let towards = |x: f64| par.slope_at(to_u(x)).scale(way);
            let (at_lo, at_hi) = (towards(lo), towards(hi));
            let (z_lo, z_hi) = (z(at_lo), -z(at_hi));
            let curved = -way * z(par.curvature) > k;
            let (outcome, edge, slope) = if z_lo > k && z_hi > k {
                let (edge, slope) = if z_lo <= z_hi { ("lower", at_lo) } else { ("upper", at_hi) };
                (Outcome::Reproduced, edge, slope)
            } else if curved && z_hi < -k {
                (Outcome::NotReproduced, "upper", at_hi)
            } else if curved && z_lo < -k {
                (Outcome::NotReproduced, "lower", at_lo)
            } else if z_lo <= z_hi {
                (Outcome::Inconclusive, "lower", at_lo)
            } else {
                (Outcome::Inconclusive, "upper", at_hi)
            };
            let at = &p[e];
            let ours = at.ours.map(|o| format!(", ours {}", fmt_sig(o, 3))).unwrap_or_default();
            let vertex = par.vertex().map(|v| if log { v.exp() } else { v });
            let lower = edge == "lower";
            let quantity = format!(
                "slope d{} / d{u_name} of the parabola through {} {}{ours} and its neighbours, at the window's {edge} edge ({} {}; vertex at {})",
                self.y_name,
                self.x_name,
                fmt_sig(at.x, 3),
                self.x_name,
                fmt_sig(if lower { lo } else { hi }, 3),
                vertex.map_or("none".to_string(), |v| fmt_sig(v, 3))
            );
            // The slope climbs towards the extremum: up at the lower edge for a maximum.
            let up = (way > 0.0) == lower;
            let threshold = format!(
                "{} zero beyond {} sigma here, {} zero at the {} edge",
                if up { "above" } else { "below" },
                fmt_kt(k, slope.dof),
                if up { "below" } else { "above" },
                if lower { "upper" } else { "lower" }
            );
            let slope = slope.scale(way);
            let mut test = Test::new(outcome, crit)
                .deciding(quantity, slope)
                .threshold(threshold)
                .rows(self.step_rows(&p, k))
                .gated(&unsteady);
            if outcome == Outcome::Inconclusive {
                test = test.needs(Needs::Other(format!(
                    "the {what}'s location resolved against the window's edge: a finer grid or longer runs"
                )));
            }
            return test;
        }
        let window = window(&p, target, factor);
        let steps: Vec<f64> = window.windows(2).map(|w| signif(w[0].y, w[1].y)).collect();
        let resolved_one_way = !steps.is_empty()
            && (steps.iter().all(|&s| s > k_missing) || steps.iter().all(|&s| s < -k_missing));
        let outcome = if resolved_one_way {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        Test::new(outcome, crit)
            .rows(self.step_rows(window, k_missing))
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
        // (step index, slope) of the steps in region r.
        let of = |r: usize| -> Vec<(usize, Estimate)> {
            steps.iter().filter(|s| s.0 == r).map(|s| (s.1, s.2)).collect()
        };
        let (inside, sides) = (of(1), [of(0), of(2)]);
        // How much steeper side step o is than window step i, the covariance of a point they
        // share included.
        let margin = |o: usize, i: usize| steeper(&p, (o, o + 1), (i, i + 1));
        // Weakest margin of side step o over the window steps.
        let weakest = |o: usize| {
            inside
                .iter()
                .map(|&(i, _)| margin(o, i))
                .min_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let score = |side: &[(usize, Estimate)]| {
            side.iter()
                .filter_map(|&(o, _)| weakest(o))
                .max_by(|a, b| z(*a).total_cmp(&z(*b)))
        };
        let scores = [score(&sides[0]), score(&sides[1])];
        let m = inside.len() * (sides[0].len() + sides[1].len());
        let km = k_family(k, m);
        let crit = format!(
            "reproduced when each side has a step steeper than every window step beyond {} sigma; refuted when on one side every step is less steep than some window step beyond {} sigma (k = {} corrected for {m} comparisons); each margin's error carries the covariance of a point the two steps share (revised 2026-12-24 after calibration: without it a straight line was refuted 5.2 % of the time).",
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
        let row_outcome = |r: usize, s: usize| {
            let (ok, bad) = if r == 1 {
                let vs = |side: &[(usize, Estimate)]| {
                    side.iter().map(|&(o, _)| z(margin(o, s))).collect::<Vec<_>>()
                };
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
                outcome: row_outcome(r, i),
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

/// The most significant interior extremum of `kind` of the sorted points `p`, resolved beyond
/// `k` on both sides (the point [`trend::extremum`] picks), by its index. Judging the location
/// of each of several resolved points instead would test it once per candidate.
fn located(p: &[CurvePt], kind: Turn, k: f64) -> Option<usize> {
    // Positive when p[m] lies beyond q the way the extremum does.
    let way = match kind {
        Turn::Min => 1.0,
        Turn::Max => -1.0,
    };
    let beyond = |m: usize, q: usize| way * signif(p[m].y, p[q].y);
    let best = |m: usize, r: &mut dyn Iterator<Item = usize>| {
        r.map(|q| beyond(m, q)).fold(f64::NEG_INFINITY, f64::max)
    };
    (1..p.len().saturating_sub(1))
        .map(|m| (m, best(m, &mut (0..m)).min(best(m, &mut (m + 1..p.len())))))
        .filter(|&(_, s)| s > k)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(m, _)| m)
}

/// The parabola y = a u^2 + b u + c through three points (u = ln x when `log`, x otherwise).
/// Its curvature a and its slope 2 a u + b at any u are linear in the three ordinates, so
/// each is an estimate whose error and Welch degrees of freedom follow exactly
/// ([`Estimate::combination`]); its vertex -b / 2a lies beyond u exactly when the slope at u
/// points towards it, which makes a location test of slopes an exact t test.
struct Parabola {
    /// The abscissae u of the three points.
    u: [f64; 3],
    /// Their ordinates.
    y: [Estimate; 3],
    /// The curvature a.
    curvature: Estimate,
}

impl Parabola {
    fn through(q: &[CurvePt], log: bool) -> Parabola {
        let u = [0, 1, 2].map(|i| if log { q[i].x.ln() } else { q[i].x });
        let y = [q[0].y, q[1].y, q[2].y];
        let curvature = Estimate::combination(
            &Self::curvature_weights(&u)
                .iter()
                .copied()
                .zip(y)
                .collect::<Vec<_>>(),
        );
        Parabola { u, y, curvature }
    }

    /// The weights of the three ordinates in the curvature a (the second divided difference).
    fn curvature_weights(u: &[f64; 3]) -> [f64; 3] {
        let c0 = 1.0 / ((u[1] - u[0]) * (u[2] - u[0]));
        let c2 = 1.0 / ((u[2] - u[1]) * (u[2] - u[0]));
        [c0, -(c0 + c2), c2]
    }

    /// The slope 2 a u + b at `at`: b = (y1 - y0) / (u1 - u0) - a (u0 + u1).
    fn slope_at(&self, at: f64) -> Estimate {
        let u = &self.u;
        let a = Self::curvature_weights(u);
        let d = 1.0 / (u[1] - u[0]);
        let first = [-d, d, 0.0];
        let along = 2.0 * at - u[0] - u[1];
        let terms: Vec<(f64, Estimate)> = (0..3)
            .map(|i| (first[i] + along * a[i], self.y[i]))
            .collect();
        Estimate::combination(&terms)
    }

    /// The vertex -b / 2a (None for a straight line).
    fn vertex(&self) -> Option<f64> {
        let a = self.curvature.value;
        let b = self.slope_at(0.0).value;
        (a != 0.0).then(|| -b / (2.0 * a))
    }
}
