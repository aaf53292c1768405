//! Fig. 2.6: velocity U(y) and density nu(y) profiles for smooth (beta_w = -0.95) and rough
//! (beta_w = 0.95) walls at several Kn (the Table 2.1 widths; runs shared with fig2_07).

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, ChannelStats, Dir, Pt};
use super::sweep::{fmt_diffs, fmt_parts, gate_parts, refs};
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, StageOutput, Verdict};

/// The `fig2_06` stage.
pub struct Fig2_06;

/// Own block of `fig2_06`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Smooth and rough roughness (the thesis: -0.95, 0.95).
    pub smooth_beta_w: f64,
    /// Rough wall.
    pub rough_beta_w: f64,
    /// Restitution coefficient (0.9999, as fig2_07).
    pub e_n: f64,
}

#[derive(Serialize)]
struct Row {
    beta_w: f64,
    width: f64,
    kn: f64,
    slip_ratio: f64,
    u0: f64,
}

#[derive(Serialize)]
struct Metrics {
    rows: Vec<Row>,
    verdict_parts: Vec<(String, Outcome)>,
}

fn slip_ratio(s: &ChannelStats) -> Estimate {
    Estimate::from(s.u_slip).ratio(s.u0.into())
}

impl Chapter2 for Fig2_06 {
    type Own = Own;
    const ID: &'static str = "fig2_06";
    const TITLE: &'static str = "Fig. 2.6: U(y) and nu(y) for smooth and rough walls at several Kn";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.4",
        statement: "large slip for smooth walls, growing with Kn; small slip for rough walls, where U_0 falls with Kn",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        p.common().table_sweeps([
            (p.own.smooth_beta_w, p.own.e_n),
            (p.own.rough_beta_w, p.own.e_n),
        ])
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let stats = channel::stats_of(runs)?;
        let m = p.common().table_widths.len().max(1);
        let (smooth, rough) = stats.split_at(m.min(stats.len()));
        let ratio_curve = |g: &[ChannelStats]| -> Vec<Pt> {
            g.iter()
                .map(|s| Pt::new(s.kn().value, slip_ratio(s)))
                .collect()
        };
        let (rs, rr) = (ratio_curve(smooth), ratio_curve(rough));

        let (larger, diffs) = channel::above_at_same_x(&rs, &rr, K_SIGMA);
        let grows = channel::monotonic(&rs, Dir::Increasing, K_SIGMA);
        let u0_falls = channel::monotonic(
            &channel::kn_curve(rough, |s| s.u0),
            Dir::Decreasing,
            K_SIGMA,
        );
        let parts = vec![
            ("slip ratio smooth > rough at same Kn".to_string(), larger),
            ("smooth slip ratio grows with Kn".to_string(), grows),
            ("rough U_0 falls with Kn".to_string(), u0_falls),
        ];
        let all = refs(&stats);
        let outcome = gate_parts(&parts, &all);
        let headline = diffs
            .iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(Estimate::new(f64::NAN, f64::NAN), |d| d.1);

        let mut panels = Vec::new();
        for (tag, g) in [("a", smooth), ("b", rough)] {
            let b = g.first().map_or(f64::NAN, |s| s.beta_w);
            let mut pu = Panel::new(
                format!("({tag}) U(y), beta_w = {b}"),
                "y / W",
                "U / sqrt(gW)",
            );
            let mut pn = Panel::new(format!("({tag}') nu(y), beta_w = {b}"), "y / W", "nu");
            for s in g {
                let label = format!("Kn = {:.3} (W/d = {})", s.kn().value, s.width);
                pu = pu.with(channel::profile_series(
                    label.clone(),
                    &s.profiles.y,
                    &s.profiles.u,
                ));
                pn = pn.with(channel::profile_series(
                    label,
                    &s.profiles.y,
                    &s.profiles.nu,
                ));
            }
            panels.push(pu);
            panels.push(pn);
        }
        let mut pr = Panel::new("U_slip / U_0 vs Kn", "Kn", "U_slip / U_0").log_x();
        pr = pr
            .with(channel::curve_series(
                format!("beta_w = {}", p.own.smooth_beta_w),
                &rs,
            ))
            .with(channel::curve_series(
                format!("beta_w = {}", p.own.rough_beta_w),
                &rr,
            ));
        panels.push(pr);

        let rows = stats
            .iter()
            .map(|s| Row {
                beta_w: s.beta_w,
                width: s.width,
                kn: crate::analysis::round_sig(s.kn().value, 2),
                slip_ratio: crate::analysis::round_sig(slip_ratio(s).value, 1),
                u0: crate::analysis::round_sig(s.u0.mean, 1),
            })
            .collect();
        let detail = format!(
            "U_slip/U_0 smooth: {}; rough: {}; rough U_0: {}; smooth - rough at Kn: {}",
            channel::fmt_curve(&rs),
            channel::fmt_curve(&rr),
            channel::fmt_curve(&channel::kn_curve(rough, |s| s.u0)),
            fmt_diffs(&diffs)
        );
        let fmt_parts = fmt_parts(&parts);
        Ok(StageOutput::new(&Metrics { rows, verdict_parts: parts.clone() })?
            .verdict(
                Verdict::of_part("C2.4", outcome, "U_slip/U_0 smooth minus rough at the smallest common Kn", headline)
                    .thesis("large slip at smooth walls, increasing with Kn; small slip at rough walls, U_0 decreasing with Kn")
                    .criterion(format!(
                        "all runs at the E(t) plateau (else inconclusive) and all parts beyond {K_SIGMA} sigma: smooth U_slip/U_0 above rough at every common Kn (log-Kn interpolation); smooth U_slip/U_0 increasing in Kn and rough U_0 decreasing in Kn (no resolved reversal, resolved net change). {fmt_parts}"
                    ))
                    .detail(detail),
            )
            .figure(Figure::new(panels))
            .assume(format!(
                "'Slip' is measured relative to the centreline velocity, U_slip/U_0 (U_slip (2.18) alone is non-monotonic, C2.6). Widths {:?} at L/d = {}, e_n = {} (runs shared with fig2_07).",
                p.common().table_widths,
                p.common().length,
                p.own.e_n
            ))
            .assume(channel::steady_state_note(&all)))
    }
}
