//! Stage `fig2_14`: temperature profiles T(y)/T_0 against y/lambda_0 at beta_w = 0 for
//! e_n = 1 and e_n = 0.99, each at a small and a large Kn (thesis Fig. 2.14, sec. 2.5). The
//! shape analysis (T''(0) (2.22), Delta T (2.21), lambda_0) is `fig2_15`'s [`shape`].

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::{self, channel_run, Ch2, ChannelStats};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::{rnd, shape, shape_assumption, Modality, Shape};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Part, StageOutput, Verdict};

/// The `fig2_14` stage.
pub struct Fig2_14;

/// One panel: a restitution coefficient and its (W/d, N at L/d = 500) runs.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelRuns {
    /// Normal restitution coefficient.
    pub e_n: f64,
    /// (W/d, N at L/d = 500) pairs; N is scaled to the profile's channel length.
    pub runs: Vec<(f64, usize)>,
}

/// Own profile block of `fig2_14` (also read by `fig2_20`, whose runs are the same).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// Panel (a) e_n = 1 and panel (b) e_n = 0.99, each with two widths.
    pub panels: Vec<PanelRuns>,
}

impl Own {
    /// The runs of every panel in order.
    pub(super) fn configs(&self, p: &Ch2<Own>) -> Vec<RunConfig> {
        self.panels
            .iter()
            .flat_map(|pan| {
                pan.runs
                    .iter()
                    .map(|&(w, n)| channel_run(p.common(), w, n, self.beta_w, pan.e_n))
            })
            .collect()
    }

    /// Channel statistics of `runs` grouped by panel, each group sorted by Kn.
    pub(super) fn grouped(&self, runs: &[&Run]) -> Result<Vec<(f64, Vec<ChannelStats>)>> {
        let mut it = runs.iter();
        self.panels
            .iter()
            .map(|pan| {
                let mut stats = pan
                    .runs
                    .iter()
                    .map(|_| match it.next() {
                        Some(r) => channel::analyse(r),
                        None => bail!("fewer runs than the profile block lists"),
                    })
                    .collect::<Result<Vec<_>>>()?;
                stats.sort_by(|a, b| a.kn().value.total_cmp(&b.kn().value));
                Ok((pan.e_n, stats))
            })
            .collect()
    }
}

#[derive(Serialize)]
struct RunMetrics {
    e_n: f64,
    width: f64,
    n: usize,
    kn: Estimate,
    kn0: Estimate,
    t0: Estimate,
    t2: Estimate,
    delta_t: Estimate,
    modality: Modality,
}

#[derive(Serialize)]
struct Metrics {
    runs: Vec<RunMetrics>,
}

/// Verdict on "the profile is unimodal": T''(0) < 0 resolved; bimodal resolved contradicts.
fn unimodal(sh: &Shape) -> Part {
    sh.t2.sign_part(false, K_SIGMA)
}

/// Verdict on "the profile is bimodal": T''(0) > 0 resolved.
fn bimodal(sh: &Shape) -> Part {
    sh.t2.sign_part(true, K_SIGMA)
}

impl Chapter2 for Fig2_14 {
    type Own = Own;
    const ID: &'static str = "fig2_14";
    const TITLE: &'static str =
        "Temperature profiles T/T_0 against y/lambda_0 at two Kn, e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.14",
        statement: "e_n = 1 unimodal at Kn = 0.012, bimodal at 0.11; e_n = 0.99 bimodal at both, more so at the lower Kn",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own.configs(p))
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let groups = p.own.grouped(runs)?;
        if groups.len() != 2 || groups.iter().any(|(_, s)| s.len() < 2) {
            bail!("fig2_14 needs two panels (e_n = 1 and 0.99) of at least two widths each");
        }
        let mut metrics = Metrics { runs: Vec::new() };
        let mut panels = Vec::new();
        let mut parts = Vec::new();
        let mut details = Vec::new();
        for (label, (e, stats)) in ["(a)", "(b)", "(c)", "(d)"].iter().zip(&groups) {
            let shapes = stats.iter().map(shape).collect::<Result<Vec<_>>>()?;
            let mut panel = Panel::new(format!("{label} e_n = {e}"), "y / lambda_0", "T(y) / T_0");
            for (s, sh) in stats.iter().zip(&shapes) {
                let pr = &s.profiles;
                let pts =
                    pr.y.iter()
                        .zip(&pr.t)
                        .filter(|(_, m)| m.mean.is_finite())
                        .map(|(&y, m)| {
                            (
                                y / sh.kn0.value,
                                m.mean / sh.t0.value,
                                Some(m.stderr / sh.t0.value),
                            )
                        });
                panel = panel.with(Series::new(
                    format!("Kn = {:.3} (W/d = {})", sh.kn.value, s.width),
                    Style::LinePoints,
                    pts,
                ));
                metrics.runs.push(RunMetrics {
                    e_n: *e,
                    width: s.width,
                    n: s.n,
                    kn: rnd(sh.kn),
                    kn0: rnd(sh.kn0),
                    t0: rnd(sh.t0),
                    t2: rnd(sh.t2),
                    delta_t: rnd(sh.delta_t),
                    modality: sh.modality(),
                });
                details.push(format!(
                    "e_n = {e}, Kn = {:.3}: T''(0) = {}, Delta T = {}",
                    sh.kn.value, sh.t2, sh.delta_t
                ));
            }
            panels.push(panel);
            let (lo, hi) = (&shapes[0], &shapes[shapes.len() - 1]);
            if *e == 1.0 {
                parts.push(unimodal(lo));
                parts.push(bimodal(hi));
            } else {
                parts.push(bimodal(lo));
                parts.push(bimodal(hi));
                parts.push(lo.delta_t.minus(hi.delta_t).sign_part(true, K_SIGMA));
            }
        }
        let parts_text: Vec<String> = parts.iter().map(|p| p.outcome.to_string()).collect();
        let outcome = Part::all_of(parts);
        let head = groups
            .iter()
            .find(|(e, _)| *e != 1.0)
            .map(|(_, s)| {
                let lo = shape(&s[0])?;
                let hi = shape(&s[s.len() - 1])?;
                Ok::<_, anyhow::Error>(lo.delta_t.minus(hi.delta_t))
            })
            .transpose()?
            .unwrap_or(Estimate::new(f64::NAN, f64::NAN));
        let stats: Vec<&ChannelStats> = groups.iter().flat_map(|(_, s)| s.iter()).collect();
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part(
                    "C2.14",
                    outcome,
                    "Delta T(lower Kn) - Delta T(higher Kn) at e_n = 0.99",
                    head,
                )
                .thesis("e_n = 1: unimodal at Kn = 0.012, bimodal at 0.11; e_n = 0.99: bimodal at Kn = 0.011 and 0.12, Delta T larger at 0.011")
                .criterion(format!(
                    "all of: e_n = 1 lower Kn T''(0) < 0, higher Kn T''(0) > 0; e_n = 0.99 T''(0) > 0 at both and \
                     Delta T(lower) > Delta T(higher); each beyond {K_SIGMA} sigma [parts: {}]",
                    parts_text.join(", ")
                ))
                .detail(details.join("; ")),
            )
            .figure(Figure::new(panels))
            .assume(shape_assumption())
            .assume(format!(
                "Runs (W/d, N at L/d = 500, scaled to L/d = {}): {}. At profiles other than paper the widths are \
                 Table 2.1 widths of the shared Kn sweep (so the runs are shared with fig2_15), not the thesis's \
                 1178.09/1570.79/235.61.",
                p.common().length,
                p.own
                    .panels
                    .iter()
                    .map(|pan| format!("e_n = {}: {:?}", pan.e_n, pan.runs))
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
            .assume(channel::steady_state_note(&stats)))
    }
}
