//! Stage `fig2_15`: excess temperature Delta T (2.21) and centreline curvature T''(0) (2.22)
//! against Kn (2.7) at beta_w = 0 for e_n = 1, 0.9997, 0.9995, 0.99 (thesis Fig. 2.15,
//! sec. 2.5.1).
//!
//! The temperature-shape analysis of sec. 2.5 is [`crate::analysis::temperature`].

use anyhow::Result;
use serde::Serialize;

use super::channel::{self, curve_series, fmt_curve, sign_change, Ch2, ChannelStats, Pt};
use super::sweep::sweep_shapes;
use super::{Chapter2, ENSweeps, K_SIGMA};
use crate::analysis::temperature::{rnd, shape_assumption, Modality, Shape};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// The `fig2_15` stage.
pub struct Fig2_15;

#[derive(Serialize)]
struct PointMetrics {
    e_n: f64,
    width: f64,
    n: usize,
    kn: Estimate,
    delta_t: Estimate,
    t2: Estimate,
    modality: Modality,
}

#[derive(Serialize)]
struct Metrics {
    points: Vec<PointMetrics>,
    kn_c_elastic: Option<f64>,
}

/// Tolerance for "the curves meet": the difference at the largest Kn must lie within this
/// fraction of the difference at the smallest Kn.
const MEET_FRACTION: f64 = 0.25;
/// Kn_c within this factor of the thesis's 0.01 counts as "~ 0.01".
const KN_C_FACTOR: f64 = 3.0;

/// "The e_n = 0.99 and e_n = 1 curves of q coincide at the largest Kn": the difference there
/// must lie within [`MEET_FRACTION`] of the (resolved) difference at the smallest Kn. While
/// the small-Kn difference is unresolved, resolving it is what decides.
fn meet_test(low: Estimate, high: Estimate) -> Part {
    let gap = low.sign_part(low.value > 0.0, K_SIGMA);
    if gap.outcome != Outcome::Reproduced {
        return Part {
            outcome: Outcome::Inconclusive,
            ..gap
        };
    }
    high.match_part(0.0, MEET_FRACTION * low.value.abs(), K_SIGMA)
}

impl Chapter2 for Fig2_15 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_15";
    const TITLE: &'static str =
        "Excess temperature Delta T and T''(0) against Kn for four e_n (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.15",
        statement: "e_n = 1 turns bimodal at Kn_c ~ 0.01; e_n <= 0.9995 bimodal at every Kn; the curves meet at Kn ~ O(1)",
    }];

    fn runs(&self, p: &Ch2<ENSweeps>) -> Result<Vec<RunConfig>> {
        p.own.runs(p.common())
    }

    fn analyse(&self, p: &Ch2<ENSweeps>, runs: &[&Run]) -> Result<StageOutput> {
        let widths = p.common().table_widths.len();
        let sweep = sweep_shapes(&p.own.e_n, widths, runs)?;
        let curve = |rows: &[(ChannelStats, Shape)], f: fn(&Shape) -> Estimate| -> Vec<Pt> {
            rows.iter()
                .map(|(_, sh)| Pt::new(sh.kn.value, f(sh)))
                .collect()
        };
        let find = |e: f64| sweep.iter().find(|(x, _)| *x == e).map(|(_, r)| r);

        // (a) e_n = 1: T''(0) changes sign along Kn, near 0.01.
        let (part_a, kn_c, detail_a) = match find(1.0) {
            Some(rows) => {
                let pts = curve(rows, |s| s.t2);
                let (o, x) = sign_change(&pts, K_SIGMA);
                let o = match (o, x) {
                    (Outcome::Reproduced, Some(x))
                        if !(0.01 / KN_C_FACTOR..=0.01 * KN_C_FACTOR).contains(&x) =>
                    {
                        Outcome::NotReproduced
                    }
                    (o, _) => o,
                };
                (o, x, format!("e_n = 1 T''(0): {}", fmt_curve(&pts)))
            }
            None => (Outcome::Inconclusive, None, "no e_n = 1 sweep".into()),
        };
        // (b) every e_n <= 0.9995: T''(0) > 0 at every Kn.
        let mut parts_b = Vec::new();
        let mut detail_b = Vec::new();
        for (e, rows) in sweep.iter().filter(|(e, _)| *e <= 0.9995) {
            parts_b.extend(rows.iter().map(|(_, sh)| sh.t2.sign_part(true, K_SIGMA)));
            detail_b.push(format!(
                "e_n = {e} T''(0): {}",
                fmt_curve(&curve(rows, |s| s.t2))
            ));
        }
        let part_b = Part::all_of(parts_b);
        // (c) the e_n = 0.99 and e_n = 1 curves meet at the largest Kn (same widths).
        let (part_c, detail_c) = match (find(0.99), find(1.0)) {
            (Some(d), Some(el)) if !d.is_empty() && d.len() == el.len() => {
                let pick = |rows: &[(ChannelStats, Shape)], i: usize, f: fn(&Shape) -> Estimate| {
                    f(&rows[i].1)
                };
                // Sweep order follows the profile's width list; find smallest and largest Kn.
                let order: Vec<usize> = {
                    let mut idx: Vec<usize> = (0..d.len()).collect();
                    idx.sort_by(|&a, &b| el[a].1.kn.value.total_cmp(&el[b].1.kn.value));
                    idx
                };
                let (lo, hi) = (order[0], order[order.len() - 1]);
                let mut parts = Vec::new();
                let mut text = Vec::new();
                for (name, f) in [
                    ("Delta T", (|s: &Shape| s.delta_t) as fn(&Shape) -> Estimate),
                    ("T''(0)", |s: &Shape| s.t2),
                ] {
                    let low = pick(d, lo, f).minus(pick(el, lo, f));
                    let high = pick(d, hi, f).minus(pick(el, hi, f));
                    parts.push(meet_test(low, high));
                    text.push(format!(
                        "{name}(0.99) - {name}(1): {low} at Kn {}, {high} at Kn {}",
                        round_sig(el[lo].1.kn.value, 3),
                        round_sig(el[hi].1.kn.value, 3)
                    ));
                }
                (Part::all_of(parts), text.join("; "))
            }
            _ => (
                Part::new(Outcome::Inconclusive),
                "needs e_n = 0.99 and 1 on the same widths".into(),
            ),
        };
        let (o_b, o_c) = (part_b.outcome, part_c.outcome);
        let outcome = Part::all_of([Part::new(part_a), part_b, part_c]);
        let kn_c_est = Estimate::new(kn_c.unwrap_or(f64::NAN), f64::NAN);

        let points = sweep
            .iter()
            .flat_map(|(e, rows)| {
                rows.iter().map(move |(s, sh)| PointMetrics {
                    e_n: *e,
                    width: s.width,
                    n: s.n,
                    kn: rnd(sh.kn),
                    delta_t: rnd(sh.delta_t),
                    t2: rnd(sh.t2),
                    modality: sh.modality(),
                })
            })
            .collect();
        let metrics = Metrics {
            points,
            kn_c_elastic: kn_c.map(|x| round_sig(x, 2)),
        };
        let mut panel_a = Panel::new("(a) excess temperature (2.21)", "Kn", "Delta T").log_x();
        let mut panel_b =
            Panel::new("(b) centreline curvature (2.22)", "Kn", "T''(0) [g/W]").log_x();
        for (e, rows) in &sweep {
            panel_a = panel_a.with(curve_series(
                format!("e_n = {e}"),
                &curve(rows, |s| s.delta_t),
            ));
            panel_b = panel_b.with(curve_series(format!("e_n = {e}"), &curve(rows, |s| s.t2)));
        }
        let stats: Vec<&ChannelStats> = sweep
            .iter()
            .flat_map(|(_, r)| r.iter().map(|x| &x.0))
            .collect();
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part("C2.15", outcome, "Kn_c of e_n = 1 (T''(0) sign change)", kn_c_est)
                    .thesis("Kn_c ~ 0.01 for e_n = 1; Delta T, T''(0) > 0 at every Kn for e_n <= 0.9995; curves coincide at Kn ~ O(1)")
                    .criterion(format!(
                        "all of: (a) e_n = 1 T''(0) changes sign beyond {K_SIGMA} sigma along Kn, crossing (log-interpolated) within a factor {KN_C_FACTOR} of 0.01 [{part_a}]; \
                         (b) T''(0) > {K_SIGMA} sigma at every Kn for every e_n <= 0.9995 [{o_b}]; \
                         (c) for Delta T and T''(0), the e_n = 0.99 minus e_n = 1 difference at the largest Kn lies within {MEET_FRACTION} of the \
                         (resolved) difference at the smallest Kn, with its {K_SIGMA}-sigma interval [{o_c}]"
                    ))
                    .detail(format!("{detail_a}; {}; {detail_c}", detail_b.join("; "))),
            )
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(shape_assumption())
            .assume(format!(
                "Kn sweep: the Table 2.1 widths of the profile's shared channel block with N scaled to L/d = {} (nu_av = 0.01 kept), beta_w = {}. \
                 Kn on the axis is the shared channel analysis's (2.7).",
                p.common().length,
                p.own.beta_w
            ))
            .assume(
                "Relaxation of the widest channels takes O(1/Kn^2) collisions per particle (momentum and heat diffuse across W); \
                 at short profiles their profiles may not be steady (see the steady-state note), which mostly affects the smallest-Kn points.",
            )
            .assume(channel::steady_state_note(&stats)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_meet_only_relative_to_a_resolved_low_kn_gap() {
        // Gap 1.0 +- 0.1 at small Kn: 0.05 +- 0.05 at large Kn is within 25 % (with 2 sigma).
        let low = Estimate::new(1.0, 0.1);
        assert_eq!(
            meet_test(low, Estimate::new(0.05, 0.05)).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            meet_test(low, Estimate::new(0.8, 0.1)).outcome,
            Outcome::NotReproduced
        );
        // No resolved gap at small Kn: nothing to compare with.
        let unresolved = Estimate::new(0.1, 0.1);
        assert_eq!(
            meet_test(unresolved, Estimate::new(0.0, 0.01)).outcome,
            Outcome::Inconclusive
        );
    }
}
