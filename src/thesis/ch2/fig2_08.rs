//! Fig. 2.8: mass-flow rate Q (2.16) against Kn (2.7) at beta_w = -0.9 for e_n = 1, 0.99 and
//! 0.8 (the Table 2.1 widths; the e_n = 1 runs are fig2_07's elastic curve at the profile's
//! length).

use anyhow::Result;

use super::channel::{ChannelCommon, Dir};
use super::{sweep_curve, ChRun, Channel, ENSweeps, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel};

/// The plateau's Kn ("Kn = O(1)") ...
const PLATEAU_KN: f64 = 1.0;
/// ... and its window, a factor either way (the Table 2.1 Kn grid steps by a factor 2-5).
const NEAR: f64 = 3.0;
/// The restitution with the plateau ...
const PLATEAU_E: f64 = 0.99;
/// ... and the one whose Q(Kn) is monotonic.
const MONOTONIC_E: f64 = 0.8;

/// The `fig2_08` stage.
pub struct Fig2_08;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.7",
    statement: "e_n = 0.99: Q(Kn) falls to Kn ~ 0.2, has a plateau at Kn = O(1) and falls again; e_n = 0.8: Q(Kn) monotonically decreasing; Q rises as e_n falls at fixed Kn",
}];

impl Channel for Fig2_08 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_08";
    const TITLE: &'static str = "Fig. 2.8: Q(Kn) at beta_w = -0.9 for e_n = 1, 0.99, 0.8";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &ENSweeps) -> Result<RunSet> {
        Ok(c.kn_sweeps(p.e_n.iter().map(|&e| (p.beta_w, e)))?
            .require(key!(e_n = PLATEAU_E))
            .require(key!(e_n = MONOTONIC_E)))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &ENSweeps,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let q = |e| sweep_curve(r, &key!(e_n = e), &format!("Q (e_n = {e})"), |s| s.q);
        let mut e_n = p.e_n.clone();
        e_n.sort_by(f64::total_cmp);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                format!("Q plateau near Kn {PLATEAU_KN} at e_n = {PLATEAU_E}"),
                q(PLATEAU_E).plateau_near(PLATEAU_KN, NEAR, K_SIGMA),
            )
            .part(
                format!("Q falls with Kn at e_n = {MONOTONIC_E}"),
                q(MONOTONIC_E).monotonic(Dir::Decreasing, K_SIGMA),
            )
            .each(e_n.windows(2), |w| {
                (
                    format!("Q(e_n = {}) above Q(e_n = {})", w[0], w[1]),
                    q(w[0]).above(&q(w[1]), K_SIGMA),
                )
            });
        let mut panel =
            Panel::new(format!("Q vs Kn, beta_w = {}", p.beta_w), "Kn (ours)", "Q").log_x();
        for &e in &p.e_n {
            panel = panel.with(curve_series(format!("e_n = {e}"), &q(e).plain()));
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "Widths {} at L/d = {} (N scaled from Table 2.1). Table 2.1 has no Kn column for beta_w = {}, so every feature is located on our Kn; where Table 2.1 has a column, its Kn is up to 5 times ours at the same width (tab2_1), so a feature at the thesis's Kn ~ 1 may lie near our Kn ~ 0.2.",
                c.widths_note(), c.length, p.beta_w
            ))
            .assume(format!(
                "The thesis gives no width for its plateau: it is read as a stretch of Q(Kn) flatter than on both sides of it within a factor {NEAR} of Kn = {PLATEAU_KN} (Kn = O(1)), with no tolerance on flatness."
            )))
    }
}
