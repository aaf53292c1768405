//! Stage `fig2_14`: temperature profiles T(y)/T_0 against y/lambda_0 at beta_w = 0 for
//! e_n = 1 and e_n = 0.99, each at a small and a large Kn (thesis Fig. 2.14, sec. 2.5). The
//! shape analysis (T''(0) (2.22), Delta T (2.21), lambda_0) is the one sec. 2.5 estimator,
//! [`shape`].

use anyhow::Result;

use super::channel::{ChannelCommon, Panels};
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::curve::sign;
use crate::analysis::temperature::{shape, shape_assumption, Shape};
use crate::analysis::{Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel, Series, Style};

/// The `fig2_14` stage.
pub struct Fig2_14;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.14",
    statement: "e_n = 1 unimodal at Kn = 0.012, bimodal at 0.11; e_n = 0.99 bimodal at both, more so at the lower Kn",
}];

impl Channel for Fig2_14 {
    type Own = Panels;
    const ID: &'static str = "fig2_14";
    const TITLE: &'static str =
        "Temperature profiles T/T_0 against y/lambda_0 at two Kn, e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Panels) -> Result<RunSet> {
        Ok(p.runs(c))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &Panels,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut panels = Vec::new();
        for (i, (e, thesis)) in Panels::THESIS.iter().enumerate() {
            let runs = Panels::panel(r, *e)?;
            let (lo, hi) = (runs[0], runs[runs.len() - 1]);
            let (slo, shi) = (shape(&lo.s)?, shape(&hi.s)?);
            let at = |x: &ChRun<'_>, kn: f64| format!("Kn {kn} (thesis; here W/d = {})", x.s.width);
            let modal = |x: &ChRun<'_>, sh: &Shape, bi: bool| {
                sign("T''(0) (2.22)", sh.t2, bi, K_SIGMA).gated(&x.unsteady())
            };
            let (klo, khi) = (thesis[0].2, thesis[1].2);
            let word = |bi: bool| if bi { "bimodal" } else { "unimodal" };
            let lo_bi = *e != 1.0;
            claim = claim
                .part(
                    format!("e_n = {e}: {} at {}", word(lo_bi), at(lo, klo)),
                    modal(lo, &slo, lo_bi),
                )
                .part(
                    format!("e_n = {e}: bimodal at {}", at(hi, khi)),
                    modal(hi, &shi, true),
                );
            if lo_bi {
                let both: Vec<String> = lo.unsteady().into_iter().chain(hi.unsteady()).collect();
                let what = "Delta T (2.21) at the lower Kn minus at the higher Kn";
                let more = sign(what, slo.delta_t.minus(shi.delta_t), true, K_SIGMA).gated(&both);
                claim = claim.part(format!("e_n = {e}: more bimodal at the lower Kn"), more);
            }
            let tag = (b'a' + i as u8) as char;
            let mut panel = Panel::new(format!("({tag}) e_n = {e}"), "y / lambda_0", "T(y) / T_0");
            for x in &runs {
                let (sh, pr) = (shape(&x.s)?, &x.s.profiles);
                let pts = pr.y.iter().zip(&pr.t).filter(|(_, m)| m.mean.is_finite());
                let pts = pts.map(|(&y, m)| {
                    (
                        y / sh.kn0.value,
                        m.mean / sh.t0.value,
                        Some(m.stderr / sh.t0.value),
                    )
                });
                let label = format!("Kn = {:.3} (W/d = {})", sh.kn.value, x.s.width);
                panel = panel.with(Series::new(label, Style::LinePoints, pts));
            }
            panels.push(panel);
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(shape_assumption())
            .assume(format!("{} Unimodal is T''(0) < 0, bimodal T''(0) > 0, each beyond {K_SIGMA} sigma; 'more bimodal' is the larger Delta T. Every part must hold (an intersection of single tests), so no family correction applies.", p.versus_thesis(c.length))))
    }
}
