//! Fig. 2.13: first normal stress difference N_1(y) (2.20) at Kn ~ 0.1 for e_n = 0.8, 0.99 and
//! 1 (beta_w = -0.9, W/d = 549.77, N = 3500 at L/d = 500): the runs of `fig2_10` panel (b).
//!
//! "Dissipation raises N_1 across the channel" is judged on the channel-averaged N_1 and on
//! the central half |y| <= W/4 separately.

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, Dir, Pt};
use super::runs::Set;
use super::sweep::{bulk_mean, fmt_parts, gate_parts, refs, with_profiles};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::rnd;
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, StageOutput, Verdict};

/// Half-width of the central region, in units of W.
const BULK: f64 = 0.25;

/// The `fig2_13` stage.
pub struct Fig2_13;

/// Own block of `fig2_13`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: -0.9).
    pub beta_w: f64,
    /// The runs (as `fig2_10`'s `profiles`).
    pub profiles: Set,
}

#[derive(Serialize)]
struct RunMetrics {
    e_n: f64,
    kn: Estimate,
    n1_mean: Estimate,
    n1_bulk: Estimate,
}

#[derive(Serialize)]
struct Metrics {
    runs: Vec<RunMetrics>,
    verdicts: Vec<(String, Outcome)>,
}

impl Chapter2 for Fig2_13 {
    type Own = Own;
    const ID: &'static str = "fig2_13";
    const TITLE: &'static str =
        "Fig. 2.13: N_1(y) at Kn ~ 0.1 for e_n = 0.8, 0.99, 1 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.13",
        statement: "dissipation (lower e_n) raises N_1 across the channel",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own.profiles.configs(p.common(), p.own.beta_w))
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let c = p.common();
        let stats = channel::stats_of(runs)?;
        // N_1 against e_n: must fall as e_n rises.
        let mean_pts: Vec<Pt> = stats.iter().map(|s| Pt::new(s.e_n, s.n1_mean)).collect();
        let bulk_pts: Vec<Pt> = stats
            .iter()
            .map(|s| Pt::new(s.e_n, bulk_mean(s, &s.profiles.n1, BULK)))
            .collect();
        let parts: Vec<(String, Outcome)> = vec![
            (
                "channel-mean N_1 falls as e_n rises".into(),
                channel::monotonic(&mean_pts, Dir::Decreasing, K_SIGMA),
            ),
            (
                format!("bulk (|y| <= {BULK} W) N_1 falls as e_n rises"),
                channel::monotonic(&bulk_pts, Dir::Decreasing, K_SIGMA),
            ),
        ];
        let all = refs(&stats);
        let outcome = gate_parts(&parts, &all);
        let mut sorted = mean_pts.clone();
        sorted.sort_by(|a, b| a.x.total_cmp(&b.x));
        let head = match (sorted.first(), sorted.last()) {
            (Some(a), Some(b)) if sorted.len() > 1 => a.y.minus(b.y),
            _ => Estimate::new(f64::NAN, f64::NAN),
        };

        let panel = with_profiles(
            Panel::new(
                format!(
                    "N_1(y), W/d = {}, beta_w = {}",
                    p.own.profiles.width, p.own.beta_w
                ),
                "y / W",
                "N_1 (2.20)",
            ),
            &stats,
            |s| format!("e_n = {}, Kn = {:.3}", s.e_n, s.kn().value),
            |s| &s.profiles.n1,
        );
        let details = format!(
            "channel-mean N_1(e_n): {}; bulk N_1(e_n): {}",
            channel::fmt_curve(&mean_pts),
            channel::fmt_curve(&bulk_pts)
        );
        Ok(StageOutput::new(&Metrics {
            runs: stats
                .iter()
                .zip(&bulk_pts)
                .map(|(s, b)| RunMetrics {
                    e_n: s.e_n,
                    kn: rnd(s.kn()),
                    n1_mean: channel::rounded(s.n1_mean, 2),
                    n1_bulk: rnd(b.y),
                })
                .collect(),
            verdicts: parts.clone(),
        })?
        .verdict(
            Verdict::of_part("C2.13", outcome, "channel-mean N_1(lowest e_n) - N_1(highest e_n)", head)
                .thesis("N_1(y) larger at every y for lower e_n (0.8 > 0.99 > 1)")
                .criterion(format!(
                    "runs at the E(t) plateau (else inconclusive); both the channel-mean N_1 and the bulk N_1 monotonically decreasing in e_n: no reversal and a net fall beyond {K_SIGMA} sigma. {}",
                    fmt_parts(&parts)
                ))
                .detail(details),
        )
        .figure(Figure::new(vec![panel]))
        .assume(format!(
            "Runs as fig2_10 panel (b) (shared): W/d = {}, N = {} at L/d = 500 scaled to L/d = {}. \"Across the channel\" judged by the channel mean and the central half |y| <= {BULK} W (bins combined as independent), not bin by bin.",
            p.own.profiles.width, p.own.profiles.n, c.length
        ))
        .assume(channel::steady_state_note(&all)))
    }
}
