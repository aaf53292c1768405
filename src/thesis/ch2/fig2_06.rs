//! Fig. 2.6: velocity U(y) and density nu(y) profiles for smooth (beta_w = -0.95) and rough
//! (beta_w = 0.95) walls at several Kn (the Table 2.1 widths; runs shared with fig2_07).

use std::collections::BTreeMap;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::Dir::{Decreasing, Increasing};
use super::channel::{curve_series, profile_series, ChannelCommon, ChannelStats};
use super::{sweep_curve, ChRun, Channel, K_SIGMA};
use crate::analysis::{key, round_sig, Claim, ClaimSpec, Curve, Estimate, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

/// "U_slip increases with increasing Kn, reaches a maximum at Kn ~ 2" (line 490): the growth
/// is judged over the Table 2.1 points up to the first at or beyond this Kn.
const SLIP_PEAK_KN: f64 = 2.0;

/// The `fig2_06` stage.
pub struct Fig2_06;

/// Own block of `fig2_06`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Smooth wall (the thesis: -0.95).
    pub smooth_beta_w: f64,
    /// Rough wall (the thesis: 0.95).
    pub rough_beta_w: f64,
    /// Restitution coefficient (0.9999, as fig2_07).
    pub e_n: f64,
}

/// U_slip/U_0 of each run, by run key: reported beside U_slip (2.18), never judged.
#[derive(Serialize)]
struct Metrics {
    u_slip_over_u0: BTreeMap<String, Estimate>,
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.4",
    statement: "large slip for smooth walls, growing with Kn; small slip for rough walls, where U_0 falls with Kn",
}];

impl Channel for Fig2_06 {
    type Own = Own;
    const ID: &'static str = "fig2_06";
    const TITLE: &'static str = "Fig. 2.6: U(y) and nu(y) for smooth and rough walls at several Kn";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let walls = [p.smooth_beta_w, p.rough_beta_w];
        let mut set = c.kn_sweeps(walls.map(|b| (b, p.e_n)))?;
        for b in walls {
            set = set.require(key!(beta_w = b, e_n = p.e_n));
        }
        Ok(set)
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let at = |b: f64| key!(beta_w = b, e_n = p.e_n);
        let us = |b: f64| sweep_curve(r, &at(b), &format!("U_slip (beta_w = {b})"), |s| s.u_slip);
        let (smooth, rough) = (us(p.smooth_beta_w), us(p.rough_beta_w));
        let u0_rough = sweep_curve(r, &at(p.rough_beta_w), "U_0 (rough)", |s| s.u0);
        let ours = |c: &Curve| c.clone().on_our_axis("Kn (ours)");
        let larger = ours(&smooth).above(&ours(&rough), K_SIGMA);
        let last = smooth
            .pts
            .iter()
            .map(|p| p.x)
            .filter(|&x| x >= SLIP_PEAK_KN)
            .fold(f64::INFINITY, f64::min);
        let up_to = if last.is_finite() {
            last * (1.0 + 1e-9)
        } else {
            f64::INFINITY
        };
        let mut grows = smooth
            .between(f64::NEG_INFINITY, up_to)
            .monotonic(Increasing, K_SIGMA);
        grows.criterion = format!(
            "revised 2026-12-23 after review; from thesis line 490 (U_slip grows up to its maximum at Kn ~ {SLIP_PEAK_KN}, then falls): judged over the Table 2.1 points up to the first at or beyond Kn = {SLIP_PEAK_KN} (here Kn <= {}). {}",
            crate::analysis::fmt_sig(last, 3),
            grows.criterion
        );
        let falls = u0_rough.monotonic(Decreasing, K_SIGMA);
        let claim = Claim::new(&CLAIMS[0])
            .part("U_slip smooth above rough at the same Kn", larger)
            .part("smooth U_slip grows with Kn", grows)
            .part("rough U_0 falls with Kn", falls);

        let mut panels = Vec::new();
        let mut slip = Panel::new("U_slip (2.18) vs Kn", "Kn (ours)", "U_slip / sqrt(gW)").log_x();
        for (tag, b) in [("a", p.smooth_beta_w), ("b", p.rough_beta_w)] {
            let title = |what: &str| format!("({tag}) {what}, beta_w = {b}");
            let mut pu = Panel::new(title("U(y)"), "y / W", "U / sqrt(gW)");
            let mut pn = Panel::new(title("nu(y)"), "y / W", "nu");
            for (_, x) in r.select(&at(b)).iter() {
                let s = &x.s.profiles;
                let label = format!("W/d = {} (Kn = {:.3})", x.s.width, x.s.kn().value);
                pu = pu.with(profile_series(label.clone(), &s.y, &s.u));
                pn = pn.with(profile_series(label, &s.y, &s.nu));
            }
            panels.extend([pu, pn]);
            slip = slip.with(curve_series(format!("beta_w = {b}"), &ours(&us(b)).plain()));
        }
        panels.push(slip);
        // U_slip/U_0 is reported beside U_slip, never judged (rule 1).
        let ratio = |s: &ChannelStats| Estimate::from(s.u_slip).ratio(s.u0.into());
        let rounded = |q: Estimate| Estimate::new(round_sig(q.value, 2), round_sig(q.stderr, 2));
        let ratios: BTreeMap<String, Estimate> = r
            .iter()
            .map(|(k, x)| (k.to_string(), rounded(ratio(&x.s))))
            .collect();
        Ok(StageOutput::new(&Metrics { u_slip_over_u0: ratios })?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume("Slip is judged by U_slip (2.18) itself, the thesis's quantity (rule 1); U_slip/U_0 is reported beside it (metrics) and decides nothing.")
            .assume(format!(
                "Growth and fall are located on W/d through Table 2.1's Kn; smooth and rough walls are compared at the same Kn on our Kn, since Table 2.1 lists different Kn for them (see tab2_1). Widths {} at L/d = {}, e_n = {} (runs shared with fig2_07).",
                c.widths_note(), c.length, p.e_n
            )))
    }
}
