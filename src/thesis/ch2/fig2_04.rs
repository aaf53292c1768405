//! Fig. 2.4: kinetic energy per particle E(t) (2.15) for smooth (beta_w = -0.95) and rough
//! (beta_w = 0.95) walls at two Kn each, e_n = 0.9999.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2};
use super::sweep::panel_tag;
use super::{Chapter2, K_SIGMA};
use crate::observe::stats::blocked_mean;
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunConfig;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// "A few hundred collisions per particle": E is compared over [EARLY_CPP, 2 EARLY_CPP].
const EARLY_CPP: f64 = 300.0;
/// Relative agreement of that early mean with the sampling-window mean.
const TOLERANCE: f64 = 0.05;

/// The `fig2_04` stage.
pub struct Fig2_04;

/// Own block of `fig2_04`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses (panels).
    pub beta_w: Vec<f64>,
    /// Two Table 2.1 widths per panel.
    pub widths: Vec<f64>,
    /// Restitution coefficient.
    pub e_n: f64,
}

#[derive(Serialize)]
struct Case {
    beta_w: f64,
    width: f64,
    transient_cpp: f64,
    plateau: bool,
    relative_gap: f64,
    verdict: Outcome,
}

#[derive(Serialize)]
struct Metrics {
    cases: Vec<Case>,
}

impl Chapter2 for Fig2_04 {
    type Own = Own;
    const ID: &'static str = "fig2_04";
    const TITLE: &'static str = "Fig. 2.4: E(t) per particle, smooth and rough walls";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.2",
        statement:
            "E(t) reaches a statistical steady state after a few hundred collisions per particle",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        p.common()
            .width_runs(&p.own.beta_w, &p.own.widths, p.own.e_n)
    }
    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let mut cases = Vec::new();
        let mut panels = Vec::new();
        let mut details = Vec::new();
        let mut parts = Vec::new();
        let mut worst = Estimate::new(f64::NAN, f64::NAN);
        for (k, chunk) in runs.chunks(p.own.widths.len()).enumerate() {
            let b = p.own.beta_w[k];
            let mut panel = Panel::new(
                format!("({}) beta_w = {b}", panel_tag(k)),
                "collisions per particle",
                "E(t) / (g W)",
            );
            for run in chunk {
                let s = channel::analyse(run)?;
                let series = run
                    .result
                    .series
                    .as_ref()
                    .context("fig2_04: run has no E(t) series")?;
                let scale = 1.0 / (p.common().g * s.width);
                let window = |lo: f64, hi: f64| -> Vec<f64> {
                    series
                        .cpp
                        .iter()
                        .zip(&series.energy)
                        .filter(|(c, _)| **c >= lo && **c < hi)
                        .map(|(_, e)| e * scale)
                        .collect()
                };
                let est = |v: Vec<f64>| {
                    blocked_mean(&v).map_or(Estimate::new(f64::NAN, f64::NAN), Estimate::from)
                };
                let early = est(window(EARLY_CPP, 2.0 * EARLY_CPP));
                let late = est(window(s.transient_cpp, f64::INFINITY));
                let gap = early.minus(late).scale(1.0 / late.value);
                // A window without a blocking plateau (E drifting, or correlated over most of
                // the window) admits no error bar on its mean.
                let drifting = !gap.value.is_finite();
                let part = if !s.plateau_reached {
                    Part::not_error_limited(
                        Outcome::Inconclusive,
                        "a longer transient (no E(t) plateau)",
                    )
                } else if drifting {
                    Part::not_error_limited(
                        Outcome::Inconclusive,
                        "an error bar on E over the early window (no blocking plateau: E drifts or is correlated over most of the window); a denser E(t) record there",
                    )
                } else {
                    gap.match_part(0.0, TOLERANCE, K_SIGMA)
                };
                let verdict = part.outcome;
                parts.push(part);
                if !drifting && (worst.value.is_nan() || gap.value.abs() > worst.value.abs()) {
                    worst = gap;
                }
                let gap_text = if drifting {
                    "undefined (no blocking plateau in the window: drift or correlations as long as the window)".to_string()
                } else {
                    gap.to_string()
                };
                details.push(format!(
                    "W {} beta {b}: plateau {} after {:.0} cpp, (E[{EARLY_CPP}-{}] - E_sample)/E_sample = {gap_text}",
                    s.width, s.plateau_reached, s.transient_cpp, 2.0 * EARLY_CPP
                ));
                cases.push(Case {
                    beta_w: b,
                    width: s.width,
                    transient_cpp: s.transient_cpp,
                    plateau: s.plateau_reached,
                    relative_gap: round_sig(gap.value, 1),
                    verdict,
                });
                panel = panel.with(Series::line(
                    format!("W/d = {} (Kn = {:.3})", s.width, s.kn().value),
                    series
                        .cpp
                        .iter()
                        .zip(&series.energy)
                        .map(|(c, e)| (*c, e * scale)),
                ));
            }
            panels.push(panel);
        }
        let outcome = Part::all_of(parts);
        Ok(StageOutput::new(&Metrics { cases })?
            .verdict(
                Verdict::of_part("C2.2", outcome, "largest relative gap of E over 300-600 cpp from the sampling mean", worst)
                    .thesis("steady after a few hundred collisions per particle")
                    .criterion(format!(
                        "every run: the E(t) plateau test passed (else inconclusive), and the mean E over {EARLY_CPP}-{} cpp agrees with the sampling-window mean within {}% with its {K_SIGMA}-sigma interval (blocking errors)",
                        2.0 * EARLY_CPP,
                        TOLERANCE * 100.0
                    ))
                    .detail(details.join("; ")),
            )
            .figure(Figure::new(panels))
            .assume("E(t) = sum (c_x^2 + c_y^2)/(2N) in lab frame (2.15), scaled by gW; the steady-state test is the engine's plateau detector (two halves of the last half of E(t) agree) plus the early-window comparison above."))
    }
}
