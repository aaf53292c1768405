//! Fig. 2.8: mass-flow rate Q (2.16) against Kn (2.7) at beta_w = -0.9 for e_n = 1, 0.99 and
//! 0.8 (the Table 2.1 widths; the e_n = 1 runs are fig2_07's elastic curve at the profile's
//! length).

use anyhow::Result;

use super::channel::{kn_sweep_curve_on, ChannelCommon, Dir};
use super::{ChRun, Channel, ENSweeps, K_SIGMA};
use crate::analysis::axis::ThesisAxis;
use crate::analysis::readings::judged_under;
use crate::analysis::{key, Claim, ClaimSpec, Curve, Keyed, RunSet};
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
/// Table 2.1 has no beta_w = -0.9 column. The column that maps W/d to the thesis's Kn here
/// (reading A): beta_w = -0.95, the nearest roughness, whose Q(Kn) line 480 calls similar to
/// -0.9's ...
const AXIS_A: (f64, f64) = (-0.95, 0.9999);
/// ... and the other plausible one (reading B): beta_w = 0 at e_n = 0.9999, the next listed
/// roughness on the rough side of -0.9.
const AXIS_B: (f64, f64) = (0.0, 0.9999);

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
        let axis_a = ThesisAxis::table_2_1(AXIS_A.0, AXIS_A.1);
        let axis_b = ThesisAxis::table_2_1(AXIS_B.0, AXIS_B.1);
        let q_on = |axis: Option<&ThesisAxis>, e: f64| -> Curve {
            kn_sweep_curve_on(
                &format!("Q (e_n = {e})"),
                axis,
                r.select(&key!(e_n = e)).iter().map(|(_, x)| &x.s),
                |s| s.q,
            )
        };
        let q = |e| q_on(axis_a.as_ref(), e);
        let plateau = judged_under(vec![
            (
                format!("A (Kn from Table 2.1's beta_w = {} column)", AXIS_A.0),
                q_on(axis_a.as_ref(), PLATEAU_E).plateau_near(PLATEAU_KN, NEAR, K_SIGMA),
            ),
            (
                format!("B (Kn from Table 2.1's beta_w = {} column)", AXIS_B.0),
                q_on(axis_b.as_ref(), PLATEAU_E).plateau_near(PLATEAU_KN, NEAR, K_SIGMA),
            ),
        ]);
        let mut e_n = p.e_n.clone();
        e_n.sort_by(f64::total_cmp);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                format!("Q plateau near Kn {PLATEAU_KN} at e_n = {PLATEAU_E}"),
                plateau,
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
        let mut panel = Panel::new(
            format!("Q vs Kn, beta_w = {}", p.beta_w),
            format!("Kn (Table 2.1, beta_w = {} column)", AXIS_A.0),
            "Q",
        )
        .log_x();
        for &e in &p.e_n {
            panel = panel.with(curve_series(format!("e_n = {e}"), &q(e).plain()));
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "Widths {} at L/d = {} (N scaled from Table 2.1). Revised 2026-12-23 after review; from thesis lines 480 and 499 (rule 1): features are located on W/d and mapped to the thesis's Kn through Table 2.1, which has no column for beta_w = {}. Every part uses the beta_w = {} column (reading A: the nearest roughness, whose Q(Kn) line 480 calls similar); the plateau is judged also on the beta_w = {} column (reading B, the other neighbour listed), and is inconclusive (thesis ambiguous) where the two disagree. The parts comparing e_n at fixed Kn compare the same widths under either column. Our Enskog Kn is shown beside each point.",
                c.widths_note(), c.length, p.beta_w, AXIS_A.0, AXIS_B.0
            ))
            .assume(format!(
                "The thesis gives no width for its plateau: it is read as a stretch of Q(Kn) flatter than on both sides of it within a factor {NEAR} of Kn = {PLATEAU_KN} (Kn = O(1)), with no tolerance on flatness."
            )))
    }
}
