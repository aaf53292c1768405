//! Fig. 2.12: density profiles nu(y) and the excess centreline density Delta nu (2.19)
//! against Kn (2.7) at beta_w = 0 for e_n = 1 and 0.99. The beta_w = 0 sweeps are
//! `fig2_15`'s (the same `table_sweep` calls), so they are computed once.

use anyhow::Result;
use serde::Serialize;

use super::channel::{self, Ch2, ChannelStats, Pt};
use super::sweep::{fmt_parts, kn_values, refs, relative, Keyed};
use super::{Chapter2, ENSweeps, K_SIGMA};
use crate::analysis::temperature::rnd;
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// The thesis's Kn of the sign change / of the coincidence threshold.
const KN_SPLIT: f64 = 0.2;
/// The crossing counts as "near Kn ~ 0.2" within this factor.
const NEAR: f64 = 3.0;
/// |Delta nu(0.99) - Delta nu(1)| within which the two curves "coincide".
const COINCIDE_TOLERANCE: f64 = 0.05;

/// The `fig2_12` stage.
pub struct Fig2_12;

#[derive(Serialize)]
struct Curve {
    e_n: f64,
    kn: Vec<f64>,
    delta_nu: Vec<Estimate>,
}

#[derive(Serialize)]
struct Metrics {
    curves: Vec<Curve>,
    kn_crossing: Option<f64>,
    verdicts: Vec<(String, Outcome)>,
}

impl Chapter2 for Fig2_12 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_12";
    const TITLE: &'static str =
        "Fig. 2.12: nu(y) and Delta nu vs Kn for e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.12",
        statement: "e_n = 1: Delta nu changes sign near Kn ~ 0.2; e_n = 0.99: Delta nu > 0 for Kn < 0.2; the two coincide for Kn >= 0.2",
    }];

    fn runs(&self, p: &Ch2<ENSweeps>) -> Result<Vec<RunConfig>> {
        p.own.runs(p.common())
    }

    fn analyse(&self, p: &Ch2<ENSweeps>, runs: &[&Run]) -> Result<StageOutput> {
        let c = p.common();
        let stats = channel::stats_of(runs)?;
        let sweeps = Keyed::new(&p.own.e_n, &stats, c.table_widths.len());
        let by_e = |e: f64| sweeps.get(e);
        let dn = |g: &[ChannelStats]| channel::kn_curve(g, |s| s.delta_nu);

        let mut parts: Vec<(String, Outcome)> = Vec::new();
        let mut tests = Vec::new();
        let mut details = Vec::new();
        let mut crossing = None;
        match by_e(1.0) {
            Some(g) => {
                let (o, x) = channel::sign_change(&dn(g), K_SIGMA);
                crossing = x;
                let o = match (o, x) {
                    (Outcome::Reproduced, Some(x))
                        if !(KN_SPLIT / NEAR..=KN_SPLIT * NEAR).contains(&x) =>
                    {
                        Outcome::NotReproduced
                    }
                    (o, _) => o,
                };
                parts.push((
                    format!("e_n 1: sign change near Kn {KN_SPLIT} (at {x:?})"),
                    o,
                ));
                tests.push(Part::new(o));
            }
            None => {
                parts.push(("no e_n = 1 sweep".into(), Outcome::Inconclusive));
                tests.push(Part::new(Outcome::Inconclusive));
            }
        }
        let dissipative = by_e(0.99);
        match dissipative {
            Some(g) => {
                let low: Vec<Part> = dn(g)
                    .iter()
                    .filter(|q| q.x < KN_SPLIT)
                    .map(|q| q.y.sign_part(true, K_SIGMA))
                    .collect();
                let t = if low.is_empty() {
                    Part::not_error_limited(
                        Outcome::Inconclusive,
                        format!("e_n = 0.99 runs at Kn below {KN_SPLIT}"),
                    )
                } else {
                    Part::all_of(low)
                };
                parts.push((
                    format!("e_n 0.99: Delta nu > 0 for Kn < {KN_SPLIT}"),
                    t.outcome,
                ));
                tests.push(t);
            }
            None => {
                parts.push(("no e_n = 0.99 sweep".into(), Outcome::Inconclusive));
                tests.push(Part::new(Outcome::Inconclusive));
            }
        }
        if let (Some(a), Some(b)) = (dissipative, by_e(1.0)) {
            // Same widths: compare run by run where the elastic Kn >= KN_SPLIT.
            let mut co = Vec::new();
            for (sa, sb) in a.iter().zip(b.iter()) {
                if sb.kn().value >= KN_SPLIT {
                    let d = Estimate::from(sa.delta_nu).minus(sb.delta_nu.into());
                    details.push(format!(
                        "W {}: Delta nu(0.99) - Delta nu(1) = {d} at Kn {}",
                        sa.width,
                        crate::analysis::fmt_sig(sb.kn().value, 3)
                    ));
                    co.push(d.match_part(0.0, COINCIDE_TOLERANCE, K_SIGMA));
                }
            }
            let t = if co.is_empty() {
                Part::not_error_limited(
                    Outcome::Inconclusive,
                    format!("runs at Kn of at least {KN_SPLIT}"),
                )
            } else {
                Part::all_of(co)
            };
            parts.push((format!("curves coincide for Kn >= {KN_SPLIT}"), t.outcome));
            tests.push(t);
        }
        for (e, g) in sweeps.iter() {
            details.push(format!(
                "e_n {e}: Delta nu(Kn) {}",
                channel::fmt_curve(&dn(g))
            ));
        }
        let all = refs(&stats);
        let outcome = channel::steady_gate_part(Part::all_of(tests), &all);

        let mut panel_a = Panel::new(
            format!(
                "(a) nu(y) / nu_av, e_n = {}",
                p.own.e_n.first().copied().unwrap_or(1.0)
            ),
            "y / W",
            "nu / nu_av",
        );
        if let Some(g) = sweeps.groups.first() {
            for s in g.iter() {
                panel_a = panel_a.with(channel::profile_series(
                    format!("Kn = {:.3}", s.kn().value),
                    &s.profiles.y,
                    &relative(&s.profiles.nu, s.nu_av),
                ));
            }
        }
        let mut panel_b = Panel::new(
            format!("(b) Delta nu vs Kn, beta_w = {}", p.own.beta_w),
            "Kn",
            "Delta nu = nu(0)/nu_av - 1",
        )
        .log_x();
        let mut curves = Vec::new();
        for (e, g) in sweeps.iter() {
            let pts: Vec<Pt> = dn(g);
            panel_b = panel_b.with(channel::curve_series(format!("e_n = {e}"), &pts));
            curves.push(Curve {
                e_n: e,
                kn: kn_values(g),
                delta_nu: g.iter().map(|s| rnd(s.delta_nu.into())).collect(),
            });
        }
        let head = Estimate::new(crossing.unwrap_or(f64::NAN), f64::NAN);
        Ok(StageOutput::new(&Metrics {
            curves,
            kn_crossing: crossing.map(|x| crate::analysis::round_sig(x, 2)),
            verdicts: parts.clone(),
        })?
        .verdict(
            Verdict::of_part("C2.12", outcome, "Kn of the e_n = 1 sign change of Delta nu", head)
                .thesis("Delta nu(e_n = 1) changes sign at Kn ~ 0.2; Delta nu(e_n = 0.99) > 0 below Kn = 0.2; the curves coincide for Kn >= 0.2")
                .criterion(format!(
                    "runs at the E(t) plateau (else inconclusive) and all parts beyond {K_SIGMA} sigma: e_n = 1 has resolved points of both signs with the log-interpolated crossing within a factor {NEAR} of {KN_SPLIT}; every e_n = 0.99 point with Kn < {KN_SPLIT} positive; at each width with Kn >= {KN_SPLIT} the difference within {COINCIDE_TOLERANCE} with its interval. {}",
                    fmt_parts(&parts)
                ))
                .detail(details.join("; ")),
        )
        .figure(Figure::new(vec![panel_a, panel_b]))
        .assume(format!(
            "Runs are fig2_15's Kn sweep (widths {:?} at L/d = {}, N scaled from Table 2.1). Kn on the {:?} definition. The coincidence tolerance {COINCIDE_TOLERANCE} in Delta nu is our choice (the thesis judges by eye).",
            c.table_widths, c.length, channel::KN_AXIS
        ))
        .assume(channel::steady_state_note(&all)))
    }
}
