//! Fig. 2.13: first normal stress difference N_1(y) (2.20) at Kn ~ 0.1 for e_n = 0.8, 0.99 and
//! 1 (beta_w = -0.9, W/d = 549.77, N = 3500 at L/d = 500): the runs of `fig2_10` panel (b).
//!
//! "Dissipation raises N_1 across the channel" is judged on the channel-averaged N_1 and on
//! the central half |y| <= W/4 separately.

use anyhow::Result;
use serde::Deserialize;

use super::channel::{bulk_n1, profile_series, ChannelCommon, Dir, Set};
use super::runs::e_n_curve;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

/// Half-width of the central region, in units of W.
const BULK: f64 = 0.25;
/// The thesis's restitution coefficients.
const E_N: [f64; 3] = [0.8, 0.99, 1.0];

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

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.13",
    statement: "dissipation (lower e_n) raises N_1 across the channel",
}];

impl Channel for Fig2_13 {
    type Own = Own;
    const ID: &'static str = "fig2_13";
    const TITLE: &'static str =
        "Fig. 2.13: N_1(y) at Kn ~ 0.1 for e_n = 0.8, 0.99, 1 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let set = p.profiles.runs(c, p.beta_w);
        Ok(E_N.iter().fold(set, |s, &e| s.require(key!(e_n = e))))
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let stats = || r.iter().map(|(_, x)| &x.s);
        let mean = e_n_curve("channel-mean N_1", stats().map(|s| (s, s.n1_mean.into())));
        let name = format!("bulk (|y| <= {BULK} W) N_1");
        let bulk = r.iter().map(|(_, x)| {
            let b = bulk_n1(&x.run.config, &x.run.result, BULK)?;
            Ok((&x.s, b.into()))
        });
        let bulk = e_n_curve(&name, bulk.collect::<Result<Vec<_>>>()?);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "channel-mean N_1 falls as e_n rises",
                mean.monotonic(Dir::Decreasing, K_SIGMA),
            )
            .part(
                format!("{name} falls as e_n rises"),
                bulk.monotonic(Dir::Decreasing, K_SIGMA),
            );
        let title = format!("N_1(y), W/d = {}, beta_w = {}", p.profiles.width, p.beta_w);
        let mut panel = Panel::new(title, "y / W", "N_1 (2.20)");
        for s in stats() {
            let label = format!("e_n = {}, Kn = {:.3}", s.e_n, s.kn().value);
            panel = panel.with(profile_series(label, &s.profiles.y, &s.profiles.n1));
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "Runs as fig2_10 panel (b) (shared): W/d = {}, N = {} at L/d = 500 scaled to L/d = {} (the thesis: 549.77, 3500). \"Across the channel\" judged by the channel mean (per batch) and the central half |y| <= {BULK} W (per batch the mean of its bins, then batch means of that average, so the correlation of neighbouring bins is in the error), not bin by bin.",
                p.profiles.width, p.profiles.n, c.length
            )))
    }
}
