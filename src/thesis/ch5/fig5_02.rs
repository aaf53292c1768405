//! Fig. 5.2: kinetic energy per particle E(t) of the elastic cylinder, reflecting ends,
//! L/d_w = 4, quadrant (C5.1: the system reaches a statistical steady state).

use anyhow::Result;

use super::{case, cylinder_stage, energy, steady, with_common, Common, NoOwn};
use crate::analysis::{Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::Ends;

/// The `fig5_02` stage.
pub struct Fig5_02;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.1",
    statement:
        "E(t) of the elastic system (reflecting ends, L/d_w = 4) reaches a statistical steady state",
}];

cylinder_stage!(
    Fig5_02,
    "fig5_02",
    "Fig. 5.2: E(t), elastic spheres, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

impl Fig5_02 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        c.push(&mut set, &c.spec(4.0, Ends::Reflecting, 1.0))?;
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let x = case(runs, &c.spec(4.0, Ends::Reflecting, 1.0))?;
        let claim =
            Claim::new(&CLAIMS[0]).part(format!("E steady at {}", x.spec.label()), steady(&x)?);
        let panel = Panel::new(
            format!("(a) {}", x.spec.label()),
            "collisions per particle",
            "E(t) per particle",
        )
        .with(Series::line("E(t)", energy(&x)?));
        let mut out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel]));
        out = with_common(out, c, runs);
        Ok(out.assume(format!(
            "E(t) = sum |c|^2 / (2N) in the lab frame. Steady: the engine's plateau detector gates the run, and the mean E of the two halves of the averaging window must agree within {} (errors from 5 block means of each half).",
            super::STEADY_TOLERANCE
        )))
    }
}
