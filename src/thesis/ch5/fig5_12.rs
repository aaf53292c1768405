//! Fig. 5.12: E(t) of the inelastic cylinder, reflecting ends, L/d_w = 4, e_n = 0.99 and 0.9
//! (C5.6: steady state).

use anyhow::Result;

use super::{case, cylinder_stage, energy, not_run, rule13, steady, with_common, Common, NoOwn};
use crate::analysis::{Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::Ends;

/// The `fig5_12` stage.
pub struct Fig5_12;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.6",
    statement: "E(t) of the inelastic system (e_n = 0.99 and 0.9, reflecting ends, L/d_w = 4) reaches a statistical steady state",
}];

cylinder_stage!(
    Fig5_12,
    "fig5_12",
    "Fig. 5.12: E(t), e_n = 0.99 and 0.9, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

impl Fig5_12 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for s in c.inelastic_specs(Ends::Reflecting).iter().skip(1) {
            c.push(&mut set, s)?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut panels = Vec::new();
        for (i, s) in c
            .inelastic_specs(Ends::Reflecting)
            .iter()
            .skip(1)
            .enumerate()
        {
            let x = case(runs, s)?;
            claim = claim.part(
                format!("E steady at {}", s.label()),
                rule13(c, &[s], steady(&x)?),
            );
            panels.push(
                Panel::new(
                    format!("({}) e_n = {}", (b'a' + i as u8) as char, s.e_n),
                    "collisions per particle",
                    "E(t) per particle",
                )
                .with(Series::line("E(t)", energy(&x)?)),
            );
        }
        for s in c.not_run_specs(Ends::Reflecting) {
            claim = claim.part(format!("E steady at {}", s.label()), not_run(c, &s));
        }
        let out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels));
        Ok(with_common(out, c, runs).assume(format!(
            "Steady as for C5.1: plateau-gated, the two halves of the averaging window agree within {}.",
            super::STEADY_TOLERANCE
        )))
    }
}
