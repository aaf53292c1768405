//! Fig. 2.8: mass-flow rate Q (2.16) against Kn at beta_w = -0.9 for e_n = 1, 0.99 and 0.8
//! (the Table 2.1 widths; e_n = 1 runs shared with fig2_07's elastic curve at the profile's
//! length).

use anyhow::Result;
use serde::Serialize;

use super::channel::{self, Ch2, ChannelStats, Dir, Pt};
use super::sweep::{falls_as_key_rises, fmt_parts, kn_values, refs, Keyed};
use super::{Chapter2, ENSweeps, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// "Plateau": the relative change of Q over the step nearest Kn = 1 is below this.
const PLATEAU_TOLERANCE: f64 = 0.1;
/// The plateau's Kn.
const PLATEAU_KN: f64 = 1.0;

/// The `fig2_08` stage.
pub struct Fig2_08;

#[derive(Serialize)]
struct Curve {
    e_n: f64,
    kn: Vec<f64>,
    q: Vec<f64>,
}

#[derive(Serialize)]
struct Metrics {
    curves: Vec<Curve>,
    verdict_parts: Vec<(String, Outcome)>,
}

/// Relative change of Q over the sampled step whose log-midpoint is nearest `kn`.
fn step_near(pts: &[Pt], kn: f64) -> Option<(f64, f64, Estimate)> {
    let mut p: Vec<Pt> = pts
        .iter()
        .copied()
        .filter(|p| p.x > 0.0 && p.y.value.is_finite())
        .collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x));
    p.windows(2)
        .min_by(|a, b| {
            let d = |w: &[Pt]| (0.5 * (w[0].x.ln() + w[1].x.ln()) - kn.ln()).abs();
            d(a).total_cmp(&d(b))
        })
        .map(|w| {
            let mean = 0.5 * (w[0].y.value + w[1].y.value);
            (w[0].x, w[1].x, w[1].y.minus(w[0].y).scale(1.0 / mean))
        })
}

impl Chapter2 for Fig2_08 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_08";
    const TITLE: &'static str = "Fig. 2.8: Q(Kn) at beta_w = -0.9 for e_n = 1, 0.99, 0.8";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.7",
        statement: "e_n = 0.99: plateau of Q(Kn) near Kn ~ 1; e_n = 0.8: Q(Kn) monotonic; Q rises as e_n falls at fixed Kn",
    }];

    fn runs(&self, p: &Ch2<ENSweeps>) -> Result<Vec<RunConfig>> {
        p.own.runs(p.common())
    }

    fn analyse(&self, p: &Ch2<ENSweeps>, runs: &[&Run]) -> Result<StageOutput> {
        let stats = channel::stats_of(runs)?;
        let sweeps = Keyed::new(&p.own.e_n, &stats, p.common().table_widths.len());
        let q = |g: &[ChannelStats]| channel::kn_curve(g, |s| s.q);
        let by_e = |e: f64| sweeps.get(e);

        let mut parts: Vec<(String, Outcome)> = Vec::new();
        let mut tests = Vec::new();
        let mut details = Vec::new();
        let mut headline = Estimate::new(f64::NAN, f64::NAN);
        if let Some(g) = by_e(0.99) {
            let unsampled = |what: &str| Part::not_error_limited(Outcome::Inconclusive, what);
            let t = match step_near(&q(g), PLATEAU_KN) {
                Some((a, b, d)) => {
                    headline = d;
                    details.push(format!(
                        "e_n 0.99: relative change of Q over Kn {a:.3}-{b:.3}: {d}"
                    ));
                    if a <= PLATEAU_KN * 3.0 && b >= PLATEAU_KN / 3.0 {
                        d.match_part(0.0, PLATEAU_TOLERANCE, K_SIGMA)
                    } else {
                        unsampled("a sampled Kn step within a factor 3 of Kn = 1")
                    }
                }
                None => unsampled("two or more sampled Kn"),
            };
            parts.push(("e_n 0.99 plateau near Kn 1".into(), t.outcome));
            tests.push(t);
        }
        if let Some(g) = by_e(0.8) {
            parts.push((
                "e_n 0.8 monotonic (decreasing)".into(),
                channel::monotonic(&q(g), Dir::Decreasing, K_SIGMA),
            ));
            tests.push(Part::new(parts[parts.len() - 1].1));
        }
        let rises = falls_as_key_rises(&sweeps, q, "Q", "e_n", &mut details);
        parts.push(("Q rises as e_n falls".into(), rises));
        tests.push(Part::new(rises));
        for (e, g) in sweeps.sorted() {
            details.push(format!("Q(Kn) at e_n {e}: {}", channel::fmt_curve(&q(g))));
        }
        let all = refs(&stats);
        let outcome = channel::steady_gate_part(Part::all_of(tests), &all);

        let mut panel =
            Panel::new(format!("Q vs Kn, beta_w = {}", p.own.beta_w), "Kn", "Q").log_x();
        let mut curves = Vec::new();
        for (e, g) in sweeps.iter() {
            panel = panel.with(channel::curve_series(format!("e_n = {e}"), &q(g)));
            curves.push(Curve {
                e_n: e,
                kn: kn_values(g),
                q: g.iter()
                    .map(|s| crate::analysis::round_sig(s.q.mean, 2))
                    .collect(),
            });
        }
        let fmt_parts = fmt_parts(&parts);
        Ok(StageOutput::new(&Metrics { curves, verdict_parts: parts.clone() })?
            .verdict(
                Verdict::of_part("C2.7", outcome, "relative change of Q (e_n = 0.99) over the Kn step nearest 1", headline)
                    .thesis("e_n = 0.99: Q falls to Kn ~ 0.2, plateau at Kn = O(1), falls again; e_n = 0.8 monotonically decreasing; Q larger at lower e_n")
                    .criterion(format!(
                        "all runs at the E(t) plateau (else inconclusive) and all parts: plateau = relative change of Q over the sampled step nearest Kn = {PLATEAU_KN} (within a factor 3) within {}% with its {K_SIGMA}-sigma interval; monotonic = no reversal and a net fall beyond {K_SIGMA} sigma; Q(lower e_n) - Q(higher e_n) > {K_SIGMA} sigma at every common Kn (log-Kn interpolation). {fmt_parts}",
                        PLATEAU_TOLERANCE * 100.0
                    ))
                    .detail(details.join("; ")),
            )
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "Widths {:?} at L/d = {} (N scaled from Table 2.1); Kn on the {:?} definition. The thesis gives no width for 'plateau'; {}% relative change over one Kn step is our choice.",
                p.common().table_widths,
                p.common().length,
                channel::KN_AXIS,
                PLATEAU_TOLERANCE * 100.0
            ))
            .assume(channel::steady_state_note(&all)))
    }
}
