//! Fig. 2.5: local Knudsen number Kn(y) across the channel: (a) beta_w = -0.95 and
//! (b) beta_w = 0.95 at several widths (e_n = 0.9999), (c) one channel at beta_w = -0.9 for
//! several e_n (the thesis: W/d = 549.77, N = 3500; e_n = 0.8, 0.99, 1).

use anyhow::Result;
use serde::Deserialize;

use super::channel::{channel_run, profile_series, ChannelCommon, Dir, KN_AXIS};
use super::runs::e_n_curve;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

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

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.3",
    statement: "Kn(y) varies modestly across the channel; its modulation grows as e_n falls",
}];

impl Channel for Fig2_05 {
    type Own = Own;
    const ID: &'static str = "fig2_05";
    const TITLE: &'static str =
        "Fig. 2.5: Kn(y) profiles, smooth and rough walls; e_n dependence at beta_w = -0.9";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let mut set = RunSet::new();
        for &b in &p.beta_w {
            set.extend(c.width_sweep(b, p.e_n, &p.widths)?.tagged("panel", "ab"));
        }
        let i = &p.inelastic;
        for &e in &i.e_n {
            let k = key!(panel = "c", beta_w = i.beta_w, e_n = e, W = i.width);
            set.push(k, channel_run(c, i.width, i.n, i.beta_w, e));
        }
        Ok(set.require(key!(panel = "c")))
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let i = &p.inelastic;
        let inel = r.select(&key!(panel = "c"));
        let stats = || inel.iter().map(|(_, x)| &x.s);
        // Modulation (Kn(0) - Kn(wall))/<Kn>, oriented by its sign at the lowest e_n.
        let lowest = stats().min_by(|a, b| a.e_n.total_cmp(&b.e_n));
        let sign = lowest.map_or(1.0, |s| if s.kn_contrast.mean < 0.0 { -1.0 } else { 1.0 });
        let name = "Kn(y) contrast (Kn(0) - Kn(wall))/<Kn>, signed as at the lowest e_n";
        let pts = stats().map(|s| (s, Estimate::from(s.kn_contrast).scale(sign)));
        let contrast = e_n_curve(name, pts);
        let claim = Claim::new(&CLAIMS[0]).part(
            format!("|Kn(y) modulation| grows as e_n falls at W/d = {}", i.width),
            contrast.monotonic(Dir::Decreasing, K_SIGMA),
        );
        let mut panels = Vec::new();
        for (k, &b) in p.beta_w.iter().enumerate() {
            let title = format!(
                "({}) beta_w = {b}, e_n = {}",
                (b'a' + k as u8) as char,
                p.e_n
            );
            let mut panel = Panel::new(title, "y / W", "Kn(y)");
            for (_, x) in r.select(&key!(panel = "ab", beta_w = b)).iter() {
                let label = format!("W/d = {} (Kn = {:.3})", x.s.width, x.s.kn().value);
                panel = panel.with(profile_series(label, &x.s.profiles.y, x.s.kn_profile()));
            }
            panels.push(panel);
        }
        let tag = (b'a' + p.beta_w.len() as u8) as char;
        let title = format!("({tag}) W/d = {}, beta_w = {}", i.width, i.beta_w);
        let mut panel = Panel::new(title, "y / W", "Kn(y)");
        for s in stats() {
            let label = format!("e_n = {} (Kn = {:.3})", s.e_n, s.kn().value);
            panel = panel.with(profile_series(label, &s.profiles.y, s.kn_profile()));
        }
        panels.push(panel);
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(format!(
                "Kn(y) = lambda(y)/W on the {KN_AXIS:?} lambda definition (see tab2_1). 'Modest' is not judged (the thesis gives no scale); the growth is judged on panel (c) only. Panel (c) at W/d = {}, N_500 = {} (the thesis: 549.77, 3500), L/d = {}.",
                i.width, i.n, c.length
            )))
    }
}
