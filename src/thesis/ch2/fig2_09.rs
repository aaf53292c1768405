//! Fig. 2.9: phase diagram in the (beta_w, 1 - e_n) plane of Delta Q (2.17), the rise
//! Q_max - Q_min of Q(Kn) out of its Knudsen minimum, on a grid of Kn sweeps (runs shared with
//! fig2_07 and fig2_08 where the grid points coincide).

use anyhow::Result;
use serde::Deserialize;

use super::channel::ChannelCommon;
use super::{sweep_curve, ChRun, Channel, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, Outcome, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel, Series};

/// The thesis's boundaries: Delta Q > 0 only for e_n above this ...
const E_N_EDGE: f64 = 0.989;
/// ... and beta_w below this.
const BETA_EDGE: f64 = -0.6;

/// The `fig2_09` stage.
pub struct Fig2_09;

/// Own block of `fig2_09`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses of the grid.
    pub beta_w: Vec<f64>,
    /// Restitution coefficients of the grid.
    pub e_n: Vec<f64>,
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.8",
    statement: "Delta Q > 0 (Knudsen minimum) only for e_n > ~0.989 and beta_w < ~-0.6",
}];

impl Channel for Fig2_09 {
    type Own = Own;
    const ID: &'static str = "fig2_09";
    const TITLE: &'static str = "Fig. 2.9: phase diagram of Delta Q in the (beta_w, 1 - e_n) plane";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        c.kn_sweeps(
            p.beta_w
                .iter()
                .flat_map(|&b| p.e_n.iter().map(move |&e| (b, e))),
        )
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut inset = Panel::new("Q vs Kn on the grid", "Kn (ours)", "Q").log_x();
        let mut cells: [Vec<(f64, f64, Option<f64>)>; 3] = Default::default();
        for &b in &p.beta_w {
            for &e in &p.e_n {
                let q = sweep_curve(r, &key!(beta_w = b, e_n = e), "Q", |s| s.q);
                inset = inset.with(curve_series(
                    format!("beta_w = {b}, e_n = {e}"),
                    &q.clone().on_our_axis("Kn").plain(),
                ));
                let rise = q.rise(K_SIGMA);
                let class = [Outcome::Reproduced, Outcome::NotReproduced]
                    .iter()
                    .position(|&o| o == rise.outcome);
                cells[class.unwrap_or(2)].push((b, 1.0 - e, None));
                if (b - BETA_EDGE).abs() < 1e-9 || (e - E_N_EDGE).abs() < 1e-9 {
                    continue;
                }
                claim = if e > E_N_EDGE && b < BETA_EDGE {
                    claim.part(format!("Delta Q > 0 at beta_w = {b}, e_n = {e}"), rise)
                } else {
                    let text = format!("Delta Q = 0, the negation of: {}", rise.criterion);
                    claim.part(
                        format!("Delta Q = 0 at beta_w = {b}, e_n = {e}"),
                        rise.negated(text),
                    )
                };
            }
        }
        let mut phase = Panel::new("Phase diagram of Delta Q", "beta_w", "1 - e_n").log_y();
        let labels = [
            "Delta Q > 0 (resolved)",
            "Delta Q = 0 (resolved)",
            "unresolved",
        ];
        for (label, pts) in labels.into_iter().zip(cells).filter(|(_, p)| !p.is_empty()) {
            phase = phase.with(Series::points(label, pts));
        }
        let (y, x) = (1.0 - E_N_EDGE, BETA_EDGE);
        let edge = [(-1.0, y), (x, y), (x, 1e-5)];
        phase = phase.with(Series::line(
            format!("thesis boundary: e_n = {E_N_EDGE}, beta_w = {x}"),
            edge,
        ));
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![phase, inset]))
            .assume(format!(
                "Grid beta_w {:?} x e_n {:?}, widths {} at L/d = {}. Delta Q (2.17) is the rise of Q(Kn) out of its (local) Knudsen minimum, estimated on the sampled curve as the largest rise, max over Kn_i < Kn_j of Q_j - Q_i: a lower bound where the minimum or maximum lies outside the sampled Kn, and biased upward by noise (it picks extremes), so Delta Q > 0 is decided by the most significant rising pair and Delta Q = 0 by every step falling.",
                p.beta_w, p.e_n, c.widths_note(), c.length
            ))
            .assume(format!("Cells on the thesis's approximate boundaries (beta_w = {BETA_EDGE} or e_n = {E_N_EDGE}) are plotted but not judged."))
            .assume(format!("The e_n = 0.99 cells lie 0.001 above the thesis's ~{E_N_EDGE} (line 499), closer than the '~' can resolve; they are judged on the side the thesis's own number puts them (e_n > {E_N_EDGE}: Delta Q > 0 expected), the thesis's value taken as printed. Line 499 itself describes Q(Kn) at e_n = 0.99, beta_w = -0.9 as falling, a plateau at Kn = O(1), then falling again, i.e. a marginal Delta Q, so a refutation in those cells says the boundary lies above 0.99 rather than that there is none.")))
    }
}
