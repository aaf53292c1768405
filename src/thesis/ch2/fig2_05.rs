//! Fig. 2.5: local Knudsen number Kn(y) across the channel: (a) beta_w = -0.95 and
//! (b) beta_w = 0.95 at several widths (e_n = 0.9999), (c) one channel at beta_w = -0.9 for
//! several e_n (the thesis: W/d = 549.77, N = 3500; e_n = 0.8, 0.99, 1).

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, Dir, Pt};
use super::sweep::{panel_tag, refs, with_profiles};
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// The `fig2_05` stage.
pub struct Fig2_05;

/// Panel (c): one channel, several e_n.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inelastic {
    /// W/d.
    pub width: f64,
    /// N at L/d = 500 (scaled to the profile's length).
    pub n: usize,
    /// Wall roughness.
    pub beta_w: f64,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
}

/// Own block of `fig2_05`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Roughnesses of panels (a), (b).
    pub beta_w: Vec<f64>,
    /// Table 2.1 widths of panels (a), (b).
    pub widths: Vec<f64>,
    /// Their e_n.
    pub e_n: f64,
    /// Panel (c).
    pub inelastic: Inelastic,
}

#[derive(Serialize)]
struct Case {
    beta_w: f64,
    e_n: f64,
    width: f64,
    kn: f64,
    kn_contrast: f64,
}

#[derive(Serialize)]
struct Metrics {
    cases: Vec<Case>,
    verdict_parts: Vec<(String, Outcome)>,
}

impl Chapter2 for Fig2_05 {
    type Own = Own;
    const ID: &'static str = "fig2_05";
    const TITLE: &'static str =
        "Fig. 2.5: Kn(y) profiles, smooth and rough walls; e_n dependence at beta_w = -0.9";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.3",
        statement: "Kn(y) varies modestly across the channel; its modulation grows as e_n falls",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        let c = p.common();
        let mut runs = c.width_runs(&p.own.beta_w, &p.own.widths, p.own.e_n)?;
        let i = &p.own.inelastic;
        for &e in &i.e_n {
            runs.push(channel::channel_run(c, i.width, i.n, i.beta_w, e));
        }
        Ok(runs)
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let stats = channel::stats_of(runs)?;
        let nw = p.own.widths.len();
        let n_ab = p.own.beta_w.len() * nw;
        let (ab, inel) = stats.split_at(n_ab.min(stats.len()));

        let mut panels = Vec::new();
        for (k, g) in ab.chunks(nw.max(1)).enumerate() {
            let b = p.own.beta_w[k];
            let title = format!("({}) beta_w = {b}, e_n = {}", panel_tag(k), p.own.e_n);
            panels.push(with_profiles(
                Panel::new(title, "y / W", "Kn(y)"),
                g,
                |s| format!("W/d = {} (Kn = {:.3})", s.width, s.kn().value),
                |s| s.kn_profile(),
            ));
        }
        let i = &p.own.inelastic;
        let title = format!(
            "({}) W/d = {}, beta_w = {}",
            panel_tag(p.own.beta_w.len()),
            i.width,
            i.beta_w
        );
        panels.push(with_profiles(
            Panel::new(title, "y / W", "Kn(y)"),
            inel,
            |s| format!("e_n = {} (Kn = {:.3})", s.e_n, s.kn().value),
            |s| s.kn_profile(),
        ));

        // Modulation of Kn(y) (Kn(0) - Kn(wall))/<Kn>, oriented by its sign at the lowest e_n.
        let lowest = inel
            .iter()
            .min_by(|a, b| a.e_n.total_cmp(&b.e_n))
            .map(|s| s.kn_contrast.mean.signum())
            .unwrap_or(1.0);
        let sign = if lowest == 0.0 { 1.0 } else { lowest };
        let contrast: Vec<Pt> = inel
            .iter()
            .map(|s| Pt::new(s.e_n, Estimate::from(s.kn_contrast).scale(sign)))
            .collect();
        let grows = channel::monotonic(&contrast, Dir::Decreasing, K_SIGMA);
        let parts = vec![("|Kn(y) modulation| grows as e_n falls".to_string(), grows)];
        let outcome = channel::steady_gate_part(Part::new(grows), &refs(inel));
        let headline = inel
            .iter()
            .min_by(|a, b| a.e_n.total_cmp(&b.e_n))
            .map_or(Estimate::new(f64::NAN, f64::NAN), |s| s.kn_contrast.into());
        let detail = stats
            .iter()
            .map(|s| {
                format!(
                    "{}: Kn {}, contrast {}",
                    s.label(),
                    s.kn(),
                    Estimate::from(s.kn_contrast)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let cases = stats
            .iter()
            .map(|s| Case {
                beta_w: s.beta_w,
                e_n: s.e_n,
                width: s.width,
                kn: crate::analysis::round_sig(s.kn().value, 2),
                kn_contrast: crate::analysis::round_sig(s.kn_contrast.mean, 1),
            })
            .collect();
        Ok(StageOutput::new(&Metrics { cases, verdict_parts: parts })?
            .verdict(
                Verdict::of_part("C2.3", outcome, "Kn(y) contrast (Kn(0) - Kn(wall))/<Kn> at the lowest e_n of panel (c)", headline)
                    .thesis("Kn(y) varies modestly; its modulation increases with decreasing e_n")
                    .criterion(format!(
                        "panel (c) runs at the E(t) plateau (else inconclusive); the contrast (Kn(0) - Kn(wall))/<Kn(y)>, signed as at the lowest e_n, falls with e_n: no step reversed beyond {K_SIGMA} sigma and a net change resolved beyond {K_SIGMA} sigma. 'Modest' is not judged (the thesis gives no scale); contrasts are listed in the detail"
                    ))
                    .detail(detail),
            )
            .figure(Figure::new(panels))
            .assume(format!(
                "Kn(y) = lambda(y)/W on the {:?} lambda definition (see tab2_1). Panel (c) at W/d = {}, N_500 = {} (thesis: 549.77, 3500), L/d = {}.",
                channel::KN_AXIS,
                i.width,
                i.n,
                p.common().length
            ))
            .assume(channel::steady_state_note(&refs(&stats))))
    }
}
